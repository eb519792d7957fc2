#include "grft/dem/swimmer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "grft/core/error.hpp"
#include "grft/dem/schema_util.hpp"

namespace grft::dem {

namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

Vec3 ZCross(Vec3 a) { return {-a.y, a.x, 0.0}; }  // ẑ × a

}  // namespace

// ---------------------------------------------------------------------------
// Body

bool SwimmerBody::IsValid(std::string* error) const {
  if (segments.size() < 2)
    return ValidationFail(error, name + ": a swimmer needs at least 2 segments (got " +
                                     std::to_string(segments.size()) + ")");
  for (std::size_t m = 0; m < segments.size(); ++m) {
    const SwimmerSegment& s = segments[m];
    const std::string where = name + ": segment " + std::to_string(m) + ": ";
    if (!Positive(s.length_m)) return ValidationFail(error, where + "length_m = " + FormatNumber(s.length_m) + " must be > 0");
    if (!Positive(s.width_m)) return ValidationFail(error, where + "width_m = " + FormatNumber(s.width_m) + " must be > 0");
    if (!Positive(s.height_m)) return ValidationFail(error, where + "height_m = " + FormatNumber(s.height_m) + " must be > 0");
    if (!Positive(s.mass_kg)) return ValidationFail(error, where + "mass_kg = " + FormatNumber(s.mass_kg) + " must be > 0");
  }
  return true;
}

double SwimmerBody::Length() const {
  double l = 0;
  for (const SwimmerSegment& s : segments) l += s.length_m;
  return l;
}

double SwimmerBody::Mass() const {
  double m = 0;
  for (const SwimmerSegment& s : segments) m += s.mass_kg;
  return m;
}

double SandfishTaperWidth(double s, double L, double b) {
  // Sec. 3.3: linear from the snout tip to L/6, constant to 3L/5, linear to the tail tip.
  if (s < L / 6) return b * s / (L / 6);
  if (s <= 0.6 * L) return b;
  return b * (L - s) / (0.4 * L);
}

namespace {
SwimmerBody EqualSegments(std::string name, int n, double L, double height, double mass,
                          const std::function<double(double)>& width_at) {
  SwimmerBody body;
  body.name = std::move(name);
  const double l = L / n;
  double volume = 0;
  for (int m = 0; m < n; ++m) {
    const double w = width_at((m + 0.5) * l);
    body.segments.push_back({l, w, height, 0.0});
    volume += l * w * height;
  }
  // Uniform density: mass in proportion to volume.
  for (SwimmerSegment& s : body.segments) s.mass_kg = mass * (s.length_m * s.width_m * s.height_m) / volume;
  return body;
}
}  // namespace

SwimmerBody SandfishTapered() {
  return EqualSegments("sandfish-tapered", 50, kSandfishLength_m, kSandfishWidth_m, kSandfishMass_kg,
                       [](double s) { return SandfishTaperWidth(s, kSandfishLength_m, kSandfishWidth_m); });
}

SwimmerBody SandfishUniform() {
  return EqualSegments("sandfish-uniform", 60, kSandfishLength_m, kSandfishWidth_m, kSandfishMass_kg,
                       [](double) { return kSandfishWidth_m; });
}

SwimmerBody RobotBody(int elements, double length_m, double width_m, double height_m, double mass_kg) {
  if (elements < 3) throw Error("robot: elements = " + std::to_string(elements) + " must be >= 3");
  if (!Positive(length_m) || !Positive(width_m) || !Positive(height_m))
    throw Error("robot: length, width and height must be > 0");
  if (std::isnan(mass_kg)) {
    // The thesis gives no mass: the uniform sandfish's density.
    const double density = kSandfishMass_kg / (kSandfishLength_m * kSandfishWidth_m * kSandfishWidth_m);
    mass_kg = density * length_m * width_m * height_m;
  }
  if (!Positive(mass_kg)) throw Error("robot: mass_kg = " + FormatNumber(mass_kg) + " must be > 0");
  return EqualSegments("robot", elements, length_m, height_m, mass_kg, [width_m](double) { return width_m; });
}

kinematics::BodyShapeOptions SandfishKinematics(const SwimmerBody& body, double amplitude_ratio,
                                                double periods) {
  kinematics::BodyShapeOptions o;
  o.kind = kinematics::BodyKind::SEGMENTED_EQ31;
  o.amplitude_ratio = amplitude_ratio;
  o.periods = periods;
  o.body_length_m = body.Length();
  o.segments = static_cast<int>(body.segments.size());
  o.elements = o.segments;
  return o;
}

kinematics::BodyShapeOptions RobotKinematics(const SwimmerBody& body, int segments_N,
                                             double amplitude_ratio, double periods,
                                             double joint_amplitude_rad) {
  kinematics::BodyShapeOptions o;
  o.kind = kinematics::BodyKind::ROBOT_EQ32;
  o.amplitude_ratio = amplitude_ratio;
  o.periods = periods;
  o.body_length_m = body.Length();
  o.robot_elements = static_cast<int>(body.segments.size());
  o.elements = o.robot_elements;
  o.segments = segments_N;
  o.joint_amplitude_rad = joint_amplitude_rad;
  return o;
}

SwimmerBody SwimmerBodyFromToml(const TomlDoc& doc, std::string_view section) {
  SwimmerBodyTable t;
  schema_util::DeclareKeys(doc, section, t);
  schema::ReadToml(doc, section, t);
  const std::pair<const char*, std::vector<double>*> lists[] = {
      {"length_m", &t.length_m}, {"width_m", &t.width_m}, {"height_m", &t.height_m}, {"mass_kg", &t.mass_kg}};
  auto key = [&](const char* k) { return schema::Join(section, k); };
  SwimmerBody body;
  if (t.preset != SwimmerPreset::CUSTOM) {
    if (doc.Has(key("segments")))
      throw Error(doc.Where(key("segments")) + ": preset '" + std::string(EnumName(t.preset)) +
                  "' has its own segments (use preset = \"custom\")");
    for (const auto& [k, v] : lists)
      if (doc.Has(key(k)))
        throw Error(doc.Where(key(k)) + ": preset '" + std::string(EnumName(t.preset)) +
                    "' takes no segment lists (use preset = \"custom\")");
    switch (t.preset) {
      case SwimmerPreset::SANDFISH_TAPERED: body = SandfishTapered(); break;
      case SwimmerPreset::SANDFISH_UNIFORM: body = SandfishUniform(); break;
      case SwimmerPreset::ROBOT: body = RobotBody(); break;
      case SwimmerPreset::CUSTOM: break;
    }
  } else {
    std::size_t n = static_cast<std::size_t>(t.segments);
    for (const auto& [k, v] : lists) {
      if (v->empty())
        throw Error(doc.Where(key(k)) + ": missing; a custom body needs length_m, width_m, height_m "
                                        "and mass_kg (one entry per segment, or one for all)" +
                    doc.MisspellingHint(key(k)));
      if (t.segments == 0) n = std::max(n, v->size());
    }
    const std::string what = t.segments > 0 ? "segments = " + std::to_string(n) : std::to_string(n) + ", the longest list";
    for (const auto& [k, v] : lists)
      if (v->size() != n && v->size() != 1)
        throw Error(doc.Where(key(k)) + ": has " + std::to_string(v->size()) + " entries; give one per segment (" +
                    what + ") or one for all");
    body.name = "swimmer";
    for (std::size_t m = 0; m < n; ++m) {
      auto at = [m](const std::vector<double>& v) { return v.size() == 1 ? v[0] : v[m]; };
      body.segments.push_back({at(t.length_m), at(t.width_m), at(t.height_m), at(t.mass_kg)});
    }
  }
  if (!t.name.empty()) body.name = t.name;
  std::string err;
  if (!body.IsValid(&err)) throw Error(doc.Where(section) + ": " + err);
  return body;
}

SwimmerBody LoadSwimmerBody(const std::filesystem::path& path) {
  const TomlDoc doc = TomlDoc::FromFile(path);
  schema_util::DeclareKeys(doc, "body", SwimmerBodyTable{});
  doc.RefuseUnknownKeys();  // before reading: a misspelled key is named as such
  return SwimmerBodyFromToml(doc, "body");
}

// ---------------------------------------------------------------------------
// Kinematics

JointKinematics JointKinematics::FromBodyShape(const kinematics::BodyShapeOptions& options,
                                               double frequency_Hz, double start_time_s) {
  if (!Positive(frequency_Hz))
    throw Error("swimmer: frequency = " + FormatNumber(frequency_Hz) + " Hz must be > 0");
  if (!std::isfinite(start_time_s) || start_time_s < 0)
    throw Error("swimmer: start_time = " + FormatNumber(start_time_s) + " s must be >= 0");
  auto shape = std::make_shared<const kinematics::BodyShape>(options);
  JointKinematics k;
  k.links_ = shape->links();
  k.shape_ = shape;
  k.frequency_ = frequency_Hz;
  k.start_time_ = start_time_s;
  k.driven_.resize(static_cast<std::size_t>(k.links_ - 1));
  for (int j = 0; j + 1 < k.links_; ++j) k.driven_[static_cast<std::size_t>(j)] = shape->joint_driven(j) ? 1 : 0;
  const int n = k.links_;
  k.f_ = [shape, frequency_Hz, start_time_s, n](double t, double* angle, double* rate) {
    // τ = f (t − t_start): LinkAngles gives dθ/dτ, so dθ/dt = f dθ/dτ.
    const bool started = t >= start_time_s;
    shape->LinkAngles(started ? frequency_Hz * (t - start_time_s) : 0.0, angle, rate);
    const double scale = started ? frequency_Hz : 0.0;
    for (int m = 0; m < n; ++m) rate[m] *= scale;
  };
  return k;
}

JointKinematics JointKinematics::Custom(int links, Function f) {
  if (links < 2) throw Error("swimmer: kinematics need at least 2 links (got " + std::to_string(links) + ")");
  JointKinematics k;
  k.links_ = links;
  k.f_ = std::move(f);
  k.driven_.assign(static_cast<std::size_t>(links - 1), 1);
  return k;
}

JointKinematics JointKinematics::Frozen(std::vector<double> angles) {
  const int n = static_cast<int>(angles.size());
  JointKinematics k = Custom(n, [angles](double, double* a, double* r) {
    for (std::size_t m = 0; m < angles.size(); ++m) {
      a[m] = angles[m];
      r[m] = 0.0;
    }
  });
  k.driven_.assign(static_cast<std::size_t>(n - 1), 0);
  return k;
}

bool AxisCrossesItself(const SwimmerBody& body, const JointKinematics& kin, int samples,
                       double* tau_out, int* segment_a, int* segment_b) {
  if (kin.frequency_Hz() <= 0 || kin.links() != static_cast<int>(body.segments.size())) return false;
  const auto n = body.segments.size();
  std::vector<double> th(n), w(n), px(n + 1), py(n + 1);
  // Proper intersection of the open segments p_i p_{i+1} and p_j p_{j+1}.
  auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  for (int s = 0; s < samples; ++s) {
    const double tau = static_cast<double>(s) / samples;
    kin.Evaluate(kin.start_time_s() + tau / kin.frequency_Hz(), th.data(), w.data());
    px[0] = py[0] = 0;
    for (std::size_t m = 0; m < n; ++m) {
      px[m + 1] = px[m] - body.segments[m].length_m * std::cos(th[m]);
      py[m + 1] = py[m] - body.segments[m].length_m * std::sin(th[m]);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        const double d1 = orient(px[i], py[i], px[i + 1], py[i + 1], px[j], py[j]);
        const double d2 = orient(px[i], py[i], px[i + 1], py[i + 1], px[j + 1], py[j + 1]);
        const double d3 = orient(px[j], py[j], px[j + 1], py[j + 1], px[i], py[i]);
        const double d4 = orient(px[j], py[j], px[j + 1], py[j + 1], px[i + 1], py[i + 1]);
        if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
          if (tau_out) *tau_out = tau;
          if (segment_a) *segment_a = static_cast<int>(i);
          if (segment_b) *segment_b = static_cast<int>(j);
          return true;
        }
      }
  }
  return false;
}

bool SwimmerMotion::IsValid(std::string* error) const {
  if (!IsFinite(initial_cm_m) || !IsFinite(initial_velocity_m_s) || !IsFinite(gravity_m_s2) ||
      !std::isfinite(initial_yaw_rad) || !std::isfinite(initial_angular_momentum) ||
      !std::isfinite(initial_time_s))
    return ValidationFail(error, "swimmer: initial position, velocity, yaw, angular momentum, time and gravity must be finite");
  return true;
}

// ---------------------------------------------------------------------------
// ArticulatedSwimmer

ArticulatedSwimmer::ArticulatedSwimmer(SwimmerBody body, JointKinematics kinematics,
                                       SwimmerMotion motion, ContactParams params)
    : body_(std::move(body)), kin_(std::move(kinematics)), motion_(motion), params_(params) {
  std::string err;
  if (!body_.IsValid(&err)) throw Error(err);
  if (!motion_.IsValid(&err)) throw Error(body_.name + ": " + err);
  if (kin_.links() != segment_count())
    throw Error(body_.name + ": the kinematics have " + std::to_string(kin_.links()) +
                " links but the body has " + std::to_string(segment_count()) + " segments");
  double tau = 0;
  int sa = 0, sb = 0;
  if (AxisCrossesItself(body_, kin_, 256, &tau, &sa, &sb))
    throw Error(body_.name + ": the joint angles make the body's axis cross itself (segments " +
                std::to_string(sa) + " and " + std::to_string(sb) + " at tau = " + FormatNumber(tau) +
                " cycles): lower the amplitude");
  if (!Positive(params_.k) || !std::isfinite(params_.gn) || params_.gn < 0 ||
      !std::isfinite(params_.mu) || params_.mu < 0 || !std::isfinite(params_.x_t) || params_.x_t < 0)
    throw Error(body_.name + ": contact parameters need k > 0 and G_n, mu, x_t >= 0 (got k = " +
                FormatNumber(params_.k) + ", G_n = " + FormatNumber(params_.gn) +
                ", mu = " + FormatNumber(params_.mu) + ")");
  const auto n = static_cast<std::size_t>(segment_count());
  for (const SwimmerSegment& s : body_.segments) {
    shapes_.push_back(Shape::Box(0.5 * s.width_m, 0.5 * s.length_m, 0.5 * s.height_m));
    own_inertia_.push_back(s.mass_kg * (s.length_m * s.length_m + s.width_m * s.width_m) / 12.0);
    bound_radius_.push_back(0.5 * std::sqrt(s.length_m * s.length_m + s.width_m * s.width_m +
                                            s.height_m * s.height_m));
    mass_ += s.mass_kg;
  }
  for (ShapeFrame* f : {&now_, &mid_}) {
    f->angle.assign(n, 0.0);
    f->rate.assign(n, 0.0);
    f->rx.assign(n, 0.0);
    f->ry.assign(n, 0.0);
    f->rvx.assign(n, 0.0);
    f->rvy.assign(n, 0.0);
  }
  poses_.resize(n);
  seg_velocity_.resize(n);
  face_forces_.assign(6 * n, Vec3{});
  segment_forces_.assign(n, Vec3{});
  segment_torques_.assign(n, 0.0);
  pending_segment_torques_.assign(n, 0.0);
  Vec3 v = motion_.initial_velocity_m_s;
  if (!motion_.free_vertical) v.z = 0.0;
  SetState(motion_.initial_cm_m, v, motion_.initial_yaw_rad, motion_.initial_angular_momentum,
           motion_.initial_time_s);
}

void ArticulatedSwimmer::EvaluateShape(double t, ShapeFrame* f) const {
  const int n = segment_count();
  kin_.Evaluate(t, f->angle.data(), f->rate.data());
  // The chain from the head tip in the shape frame S: segment m runs from
  // p_m to p_{m+1} = p_m − ℓ_m t̂_m, t̂ = (cos θ, sin θ); its centre is
  // p_m − (ℓ_m/2) t̂_m and d t̂/dt = θ̇ n̂, n̂ = (−sin θ, cos θ).
  double px = 0, py = 0, vx = 0, vy = 0, mx = 0, my = 0, mvx = 0, mvy = 0;
  for (int m = 0; m < n; ++m) {
    const double l = body_.segments[m].length_m, mm = body_.segments[m].mass_kg;
    const double c = std::cos(f->angle[m]), s = std::sin(f->angle[m]), w = f->rate[m];
    f->rx[m] = px - 0.5 * l * c;
    f->ry[m] = py - 0.5 * l * s;
    f->rvx[m] = vx + 0.5 * l * w * s;
    f->rvy[m] = vy - 0.5 * l * w * c;
    mx += mm * f->rx[m];
    my += mm * f->ry[m];
    mvx += mm * f->rvx[m];
    mvy += mm * f->rvy[m];
    px -= l * c;
    py -= l * s;
    vx += l * w * s;
    vy -= l * w * c;
  }
  mx /= mass_;
  my /= mass_;
  mvx /= mass_;
  mvy /= mass_;
  // Relative to the shape's centre of mass: I(t) and S(t) (docs/dem-swimmer.md).
  double inertia = 0, shape_mom = 0;
  for (int m = 0; m < n; ++m) {
    const double mm = body_.segments[m].mass_kg;
    f->rx[m] -= mx;
    f->ry[m] -= my;
    f->rvx[m] -= mvx;
    f->rvy[m] -= mvy;
    inertia += mm * (f->rx[m] * f->rx[m] + f->ry[m] * f->ry[m]) + own_inertia_[m];
    shape_mom += mm * (f->rx[m] * f->rvy[m] - f->ry[m] * f->rvx[m]) + own_inertia_[m] * f->rate[m];
  }
  f->inertia = inertia;
  f->shape_mom = shape_mom;
}

void ArticulatedSwimmer::UpdateLab() {
  inertia_ = now_.inertia;
  shape_mom_ = now_.shape_mom;
  omega_ = (ang_mom_ - shape_mom_) / inertia_;
  const double cf = std::cos(yaw_), sf = std::sin(yaw_);
  const double inf = std::numeric_limits<double>::infinity();
  lo_ = {inf, inf, inf};
  hi_ = {-inf, -inf, -inf};
  for (int m = 0; m < segment_count(); ++m) {
    const auto k = static_cast<std::size_t>(m);
    const Vec3 rho{cf * now_.rx[k] - sf * now_.ry[k], sf * now_.rx[k] + cf * now_.ry[k], 0.0};
    const Vec3 rho_dot{cf * now_.rvx[k] - sf * now_.rvy[k], sf * now_.rvx[k] + cf * now_.rvy[k], 0.0};
    const double psi = yaw_ + now_.angle[k];
    const double c = std::cos(psi), s = std::sin(psi);
    Pose& p = poses_[k];
    p.origin = cm_ + rho;
    p.ey = {c, s, 0.0};
    p.ez = {0.0, 0.0, 1.0};
    p.ex = {s, -c, 0.0};  // ey × ez
    seg_velocity_[k] = velocity_ + omega_ * ZCross(rho) + rho_dot;
    const SwimmerSegment& g = body_.segments[k];
    const double ax = std::abs(0.5 * g.length_m * c) + std::abs(0.5 * g.width_m * s);
    const double ay = std::abs(0.5 * g.length_m * s) + std::abs(0.5 * g.width_m * c);
    const double az = 0.5 * g.height_m;
    lo_ = {std::min(lo_.x, p.origin.x - ax), std::min(lo_.y, p.origin.y - ay), std::min(lo_.z, p.origin.z - az)};
    hi_ = {std::max(hi_.x, p.origin.x + ax), std::max(hi_.y, p.origin.y + ay), std::max(hi_.z, p.origin.z + az)};
  }
}

void ArticulatedSwimmer::SetState(Vec3 cm, Vec3 velocity, double yaw_rad, double angular_momentum,
                                  double time_s) {
  cm_ = cm;
  velocity_ = velocity;
  yaw_ = yaw_rad;
  ang_mom_ = angular_momentum;
  time_ = time_s;
  pending_kick_ = false;
  EvaluateShape(time_, &now_);
  UpdateLab();
}

SwimmerState ArticulatedSwimmer::State() const {
  return {time_, cm_, velocity_, yaw_, ang_mom_, total_force_, torque_z_};
}

void ArticulatedSwimmer::Restore(const SwimmerState& st) {
  if (!std::isfinite(st.time_s) || !IsFinite(st.cm_m) || !IsFinite(st.velocity_m_s) ||
      !std::isfinite(st.yaw_rad) || !std::isfinite(st.angular_momentum) || !IsFinite(st.force_N) ||
      !std::isfinite(st.torque_Nm))
    throw Error(body_.name + ": a restored state must be finite");
  SetState(st.cm_m, st.velocity_m_s, st.yaw_rad, st.angular_momentum, st.time_s);
  total_force_ = st.force_N;
  torque_z_ = st.torque_Nm;
}

Vec3 ArticulatedSwimmer::PointVelocity(int m, Vec3 p) const {
  const auto k = static_cast<std::size_t>(m);
  Vec3 r = p - poses_.at(k).origin;
  r.z = 0.0;
  return seg_velocity_[k] + (omega_ + now_.rate[k]) * ZCross(r);
}

double ArticulatedSwimmer::Nearest(Vec3 p, double cutoff, int* segment, Vec3* normal_body,
                                   int* face) const {
  double best = cutoff;
  *segment = -1;
  for (int m = 0; m < segment_count(); ++m) {
    const auto k = static_cast<std::size_t>(m);
    // Lower bound: the box lies inside the ball of its half diagonal.
    if (Norm(p - poses_[k].origin) - bound_radius_[k] >= best) continue;
    Vec3 nb;
    int f = 0;
    const double d = SignedDistance(shapes_[k], poses_[k].ToBody(p), &nb, &f);
    if (d < best) {
      best = d;
      *segment = m;
      *face = f;
      *normal_body = nb;
    }
  }
  return best;
}

double ArticulatedSwimmer::Distance(Vec3 p, int* segment, Vec3* normal, int* face) const {
  int m = -1, f = 0;
  Vec3 nb;
  const double d = Nearest(p, std::numeric_limits<double>::infinity(), &m, &nb, &f);
  if (segment) *segment = m;
  if (normal) *normal = poses_.at(static_cast<std::size_t>(m)).DirToLab(nb);
  if (face) *face = f;
  return d;
}

void ArticulatedSwimmer::Bounds(Vec3* lo, Vec3* hi) const {
  *lo = lo_;
  *hi = hi_;
}

bool ArticulatedSwimmer::Query(Vec3 centre, double radius, SurfaceContact* out) const {
  // The nearest segment within `radius` (the union of the boxes).
  int best_m = -1, best_face = 0;
  Vec3 best_n;
  const double best = Nearest(centre, radius, &best_m, &best_n, &best_face);
  if (best_m < 0) return false;
  out->normal = poses_[static_cast<std::size_t>(best_m)].DirToLab(best_n);
  out->overlap_m = radius - best;
  out->point = centre - best * out->normal;
  out->surface_velocity = PointVelocity(best_m, out->point);
  out->face = 6 * best_m + best_face;
  return true;
}

void ArticulatedSwimmer::ReceiveContact(const SurfaceContact& c, Vec3 f) {
  const Vec3 r = c.point - cm_;
  pending_torque_ += r.x * f.y - r.y * f.x;
  const auto m = static_cast<std::size_t>(c.face / 6);
  if (m < pending_segment_torques_.size()) {
    const Vec3 q = c.point - poses_[m].origin;
    pending_segment_torques_[m] += q.x * f.y - q.y * f.x;
  }
}

double ArticulatedSwimmer::KineticEnergy() const {
  double e = 0;
  for (int m = 0; m < segment_count(); ++m) {
    const auto k = static_cast<std::size_t>(m);
    const double w = segment_yaw_rate(m);
    e += 0.5 * body_.segments[k].mass_kg * Dot(seg_velocity_[k], seg_velocity_[k]) + 0.5 * own_inertia_[k] * w * w;
  }
  return e;
}

void ArticulatedSwimmer::JointLoads(SwimmerJointLoads* out) const {
  const int n = segment_count();
  const auto nn = static_cast<std::size_t>(n);
  // Shape derivatives by differences of the prescribed rates: central,
  // d/dt g ≈ (g(t + h) − g(t − h))/2h, or just after the start (where the
  // rates jump) one-sided, (4 g(t + h) − g(t + 2h) − 3 g(t))/2h. Either is
  // written as (plus − minus)/(2h) with plus, minus combinations below.
  const double h = 1e-6;
  const bool one_sided = time_ - h < kin_.start_time_s() && time_ >= kin_.start_time_s();
  ShapeFrame plus = now_, minus = now_;
  if (!one_sided) {
    EvaluateShape(time_ + h, &plus);
    EvaluateShape(time_ - h, &minus);
  } else {
    ShapeFrame p2 = now_;
    EvaluateShape(time_ + h, &plus);
    EvaluateShape(time_ + 2 * h, &p2);
    // plus ← 4 g(t+h) − g(t+2h) − 2 g(t), minus ← g(t): (plus − minus) = 4g₁ − g₂ − 3g₀.
    auto mix = [](double g1, double g2, double g0) { return 4 * g1 - g2 - 2 * g0; };
    for (std::size_t k = 0; k < now_.rate.size(); ++k) {
      plus.rate[k] = mix(plus.rate[k], p2.rate[k], now_.rate[k]);
      plus.rvx[k] = mix(plus.rvx[k], p2.rvx[k], now_.rvx[k]);
      plus.rvy[k] = mix(plus.rvy[k], p2.rvy[k], now_.rvy[k]);
    }
    plus.inertia = mix(plus.inertia, p2.inertia, now_.inertia);
    plus.shape_mom = mix(plus.shape_mom, p2.shape_mom, now_.shape_mom);
  }
  const double inertia_rate = (plus.inertia - minus.inertia) / (2 * h);
  const double shape_mom_rate = (plus.shape_mom - minus.shape_mom) / (2 * h);
  // Rigid accelerations: M V̇ = F (+ M g), φ̈ = (T − Ṡ − ω İ)/I.
  Vec3 acc = (1.0 / mass_) * total_force_ + motion_.gravity_m_s2;
  acc.z = 0.0;  // in-plane loads only (the vertical is held or free as a whole)
  const double w = omega_;
  const double alpha = (torque_z_ - shape_mom_rate - w * inertia_rate) / inertia_;
  const double cf = std::cos(yaw_), sf = std::sin(yaw_);
  auto rot = [&](double x, double y) { return Vec3{cf * x - sf * y, sf * x + cf * y, 0.0}; };
  out->force.assign(nn - 1, Vec3{});
  out->torque.assign(nn - 1, 0.0);
  out->power.assign(nn - 1, 0.0);
  Vec3 j_prev;          // J_{m−1}: force of segment m − 1 on m
  double tau_prev = 0;  // τ_{m−1}
  for (int m = 0; m < n; ++m) {
    const auto k = static_cast<std::size_t>(m);
    const SwimmerSegment& g = body_.segments[k];
    // ẍ_m = V̇ + φ̈ ẑ×Rρ − ω² Rρ + 2ω ẑ×Rρ̇ + Rρ̈;  α_m = φ̈ + θ̈_m.
    const Vec3 rho = rot(now_.rx[k], now_.ry[k]);
    const Vec3 rho_dot = rot(now_.rvx[k], now_.rvy[k]);
    const Vec3 rho_ddot = rot((plus.rvx[k] - minus.rvx[k]) / (2 * h), (plus.rvy[k] - minus.rvy[k]) / (2 * h));
    const Vec3 a = acc + alpha * ZCross(rho) - (w * w) * rho + (2 * w) * ZCross(rho_dot) + rho_ddot;
    const double theta_ddot = (plus.rate[k] - minus.rate[k]) / (2 * h);
    const double seg_alpha = alpha + theta_ddot;
    // Newton–Euler of segment m: m a = F + J_{m−1} − J_m;
    // I α = T + τ_{m−1} − τ_m + (p_m − c_m) × J_{m−1} − (p_{m+1} − c_m) × J_m.
    Vec3 fm = segment_forces_[k];
    fm.z = 0.0;
    const Vec3 jm = fm + j_prev - g.mass_kg * a;
    const Vec3 t_hat = poses_[k].ey;
    const Vec3 head_arm = (0.5 * g.length_m) * t_hat, tail_arm = (-0.5 * g.length_m) * t_hat;
    auto cross_z = [](Vec3 r, Vec3 f) { return r.x * f.y - r.y * f.x; };
    const double taum = segment_torques_[k] + tau_prev + cross_z(head_arm, j_prev) - cross_z(tail_arm, jm) -
                        own_inertia_[k] * seg_alpha;
    if (m + 1 < n) {
      out->force[k] = jm;
      out->torque[k] = taum;
      out->power[k] = taum * (now_.rate[k + 1] - now_.rate[k]);
    } else {
      out->tail_force_residual = jm;
      out->tail_torque_residual = taum;
    }
    j_prev = jm;
    tau_prev = taum;
  }
}

void ArticulatedSwimmer::ReceiveForces(const std::vector<Vec3>& force_per_face_N, long contacts) {
  if (force_per_face_N.size() != face_forces_.size())
    throw Error(body_.name + ": expected " + std::to_string(face_forces_.size()) + " face forces, got " +
                std::to_string(force_per_face_N.size()));
  face_forces_ = force_per_face_N;
  total_force_ = Vec3{};
  for (std::size_t m = 0; m < segment_forces_.size(); ++m) {
    Vec3 s;
    for (std::size_t f = 0; f < 6; ++f) s += face_forces_[6 * m + f];
    segment_forces_[m] = s;
  }
  for (const Vec3& f : face_forces_) total_force_ += f;
  torque_z_ = pending_torque_;
  pending_torque_ = 0.0;
  segment_torques_.swap(pending_segment_torques_);
  std::fill(pending_segment_torques_.begin(), pending_segment_torques_.end(), 0.0);
  contacts_ = contacts;
  if (pending_kick_) {
    // Velocity Verlet, closing half kick with the new force and torque.
    Vec3 a = (1.0 / mass_) * total_force_ + motion_.gravity_m_s2;
    if (!motion_.free_vertical) a.z = 0.0;
    velocity_ += (0.5 * pending_dt_) * a;
    ang_mom_ += 0.5 * pending_dt_ * torque_z_;
    pending_kick_ = false;
    UpdateLab();
  }
}

void ArticulatedSwimmer::AdvanceTo(double time_s) {
  const double dt = time_s - time_;
  // Velocity Verlet: half kick with the last force and torque ...
  Vec3 a = (1.0 / mass_) * total_force_ + motion_.gravity_m_s2;
  if (!motion_.free_vertical) a.z = 0.0;
  velocity_ += (0.5 * dt) * a;
  ang_mom_ += 0.5 * dt * torque_z_;
  // ... and drift: X with V(t + dt/2); φ by the midpoint rule on
  // dφ/dt = (L − S(t))/I(t) with L(t + dt/2) (exact for the rigid part).
  cm_ += dt * velocity_;
  EvaluateShape(time_ + 0.5 * dt, &mid_);
  yaw_ += dt * (ang_mom_ - mid_.shape_mom) / mid_.inertia;
  time_ = time_s;
  EvaluateShape(time_, &now_);
  UpdateLab();
  pending_kick_ = true;
  pending_dt_ = dt;
}

long RemoveOverlappingParticles(const ArticulatedSwimmer& body, double margin_m,
                                Particles* particles, const std::vector<Species>& species) {
  return particles->RemoveIf([&](std::size_t i) {
    const double r = species.at(particles->species[i]).radius_m;
    return body.Distance(particles->x[i], nullptr, nullptr, nullptr) < r + margin_m;
  });
}

}  // namespace grft::dem
