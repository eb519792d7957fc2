#include "grft/dem/intruder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::dem {

namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

// Edge data of a convex counter-clockwise polygon in the (x, z) plane.
struct Edge {
  Vec2 a, b;
  Vec2 n;       // outward unit normal
  double len;
};

std::vector<Edge> PolygonEdges(const std::vector<Vec2>& poly) {
  std::vector<Edge> e;
  const std::size_t n = poly.size();
  e.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    const double tx = b.x - a.x, tz = b.z - a.z;
    const double len = std::hypot(tx, tz);
    // Counter-clockwise in (x, z) with x to the right and z up: the outward
    // normal is the edge direction turned clockwise, (t_z, −t_x).
    e.push_back({a, b, {tz / len, -tx / len}, len});
  }
  return e;
}

double PolygonArea(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    a += p.x * q.z - q.x * p.z;
  }
  return 0.5 * a;
}

// 2-D signed distance of q from the cross-section, outward normal, face.
double SectionDistance(const Shape& s, Vec2 q, Vec2* n, int* face) {
  switch (s.kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: {
      const double ax = std::abs(q.x) - s.hx_m, az = std::abs(q.z) - s.hz_m;
      const double sx = q.x >= 0 ? 1.0 : -1.0, sz = q.z >= 0 ? 1.0 : -1.0;
      const int fx = q.x >= 0 ? 0 : 1, fz = q.z >= 0 ? 2 : 3;
      if (ax > 0 && az > 0) {  // outside, nearest a corner
        const double d = std::hypot(ax, az);
        *n = {sx * ax / d, sz * az / d};
        *face = ax >= az ? fx : fz;
        return d;
      }
      if (ax >= az) {
        *n = {sx, 0.0};
        *face = fx;
        return ax;
      }
      *n = {0.0, sz};
      *face = fz;
      return az;
    }
    case ShapeKind::CYLINDER: {
      const double r = std::hypot(q.x, q.z);
      *face = 0;
      if (r > 0) {
        *n = {q.x / r, q.z / r};
      } else {
        *n = {1.0, 0.0};
      }
      return r - s.radius_m;
    }
    case ShapeKind::PRISM: {
      const std::vector<Edge> edges = PolygonEdges(s.polygon);
      double smax = -std::numeric_limits<double>::infinity();
      int best = 0;
      for (std::size_t i = 0; i < edges.size(); ++i) {
        const double d = (q.x - edges[i].a.x) * edges[i].n.x + (q.z - edges[i].a.z) * edges[i].n.z;
        if (d > smax) {
          smax = d;
          best = static_cast<int>(i);
        }
      }
      *face = best;
      if (smax <= 0.0) {  // inside: the nearest supporting line
        *n = edges[static_cast<std::size_t>(best)].n;
        return smax;
      }
      // Outside: the exact distance to the nearest edge segment.
      double dmin = std::numeric_limits<double>::infinity();
      Vec2 c{};
      for (const Edge& e : edges) {
        const double tx = e.b.x - e.a.x, tz = e.b.z - e.a.z;
        double u = ((q.x - e.a.x) * tx + (q.z - e.a.z) * tz) / (e.len * e.len);
        u = std::clamp(u, 0.0, 1.0);
        const Vec2 p{e.a.x + u * tx, e.a.z + u * tz};
        const double d = std::hypot(q.x - p.x, q.z - p.z);
        if (d < dmin) {
          dmin = d;
          c = p;
        }
      }
      *n = {(q.x - c.x) / dmin, (q.z - c.z) / dmin};
      return dmin;
    }
    case ShapeKind::SPHERE:
      break;
  }
  throw Error("SectionDistance: a sphere has no cross-section");
}

int CapFace(const Shape& s, bool plus) {
  const int base = s.FaceCount() - 2;
  return plus ? base + 1 : base;
}

}  // namespace

// ---------------------------------------------------------------------------
// Shape

Shape Shape::Box(double hx, double half_length, double hz) {
  Shape s;
  s.kind = ShapeKind::BOX;
  s.hx_m = hx;
  s.hz_m = hz;
  s.half_length_m = half_length;
  return s;
}

Shape Shape::Cylinder(double radius, double half_length) {
  Shape s;
  s.kind = ShapeKind::CYLINDER;
  s.radius_m = radius;
  s.half_length_m = half_length;
  return s;
}

Shape Shape::Plate(double half_thickness, double half_length, double half_width) {
  Shape s = Box(half_thickness, half_length, half_width);
  s.kind = ShapeKind::PLATE;
  return s;
}

Shape Shape::Prism(std::vector<Vec2> polygon, double half_length) {
  Shape s;
  s.kind = ShapeKind::PRISM;
  s.polygon = std::move(polygon);
  s.half_length_m = half_length;
  return s;
}

Shape Shape::Sphere(double radius) {
  Shape s;
  s.kind = ShapeKind::SPHERE;
  s.radius_m = radius;
  return s;
}

Shape Shape::HalfCylinder(double radius, double half_length, int segments) {
  if (segments < 2) throw Error("HalfCylinder: segments = " + std::to_string(segments) + " must be >= 2");
  std::vector<Vec2> p;
  // Arc from (r, 0) over the top to (−r, 0) (counter-clockwise), then the
  // flat side along z = 0 back to the start. Vertices lie on the circle
  // (inscribed polygon; its largest gap to the arc is r (1 − cos(π/2n))).
  for (int k = 0; k <= segments; ++k) {
    const double t = kPi * k / segments;
    p.push_back({radius * std::cos(t), radius * std::sin(t)});
  }
  p.back() = {-radius, 0.0};
  p.front() = {radius, 0.0};
  return Prism(std::move(p), half_length);
}

bool Shape::IsValid(std::string* error) const {
  const bool extruded = kind != ShapeKind::SPHERE;
  if (extruded && !Positive(half_length_m))
    return Fail(error, "shape " + ShapeKindToString(kind) + ": half_length = " +
                           FormatNumber(half_length_m) + " m must be > 0");
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE:
      if (!Positive(hx_m) || !Positive(hz_m))
        return Fail(error, "shape " + ShapeKindToString(kind) + ": half sizes hx = " +
                               FormatNumber(hx_m) + " m and hz = " + FormatNumber(hz_m) +
                               " m must be > 0");
      return true;
    case ShapeKind::CYLINDER:
    case ShapeKind::SPHERE:
      if (!Positive(radius_m))
        return Fail(error, "shape " + ShapeKindToString(kind) + ": radius = " +
                               FormatNumber(radius_m) + " m must be > 0");
      return true;
    case ShapeKind::PRISM: {
      const std::size_t n = polygon.size();
      if (n < 3)
        return Fail(error, "shape prism: the polygon has " + std::to_string(n) +
                               " vertices; at least 3 are needed");
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(polygon[i].x) || !std::isfinite(polygon[i].z))
          return Fail(error, "shape prism: vertex " + std::to_string(i) + " is not finite");
      }
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = polygon[i], b = polygon[(i + 1) % n], c = polygon[(i + 2) % n];
        if (std::hypot(b.x - a.x, b.z - a.z) <= 0)
          return Fail(error, "shape prism: vertices " + std::to_string(i) + " and " +
                                 std::to_string((i + 1) % n) + " coincide");
        const double cross = (b.x - a.x) * (c.z - b.z) - (b.z - a.z) * (c.x - b.x);
        if (cross < 0)
          return Fail(error, "shape prism: the polygon turns clockwise at vertex " +
                                 std::to_string((i + 1) % n) +
                                 "; it must be convex and counter-clockwise in (x, z)");
      }
      if (PolygonArea(polygon) <= 0)
        return Fail(error, "shape prism: the polygon has no area");
      return true;
    }
  }
  return Fail(error, "shape: unknown kind");
}

int Shape::FaceCount() const {
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: return 6;
    case ShapeKind::CYLINDER: return 3;
    case ShapeKind::PRISM: return static_cast<int>(polygon.size()) + 2;
    case ShapeKind::SPHERE: return 1;
  }
  return 0;
}

std::vector<std::string> Shape::FaceNames() const {
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: return {"x+", "x-", "z+", "z-", "cap-", "cap+"};
    case ShapeKind::CYLINDER: return {"side", "cap-", "cap+"};
    case ShapeKind::PRISM: {
      std::vector<std::string> v;
      for (std::size_t i = 0; i < polygon.size(); ++i) v.push_back("side" + std::to_string(i));
      v.push_back("cap-");
      v.push_back("cap+");
      return v;
    }
    case ShapeKind::SPHERE: return {"surface"};
  }
  return {};
}

std::vector<std::string> Shape::FaceGroups() const {
  switch (kind) {
    case ShapeKind::BOX: return {"side", "side", "side", "side", "cap", "cap"};
    case ShapeKind::PLATE: return {"front", "back", "edge", "edge", "edge", "edge"};
    case ShapeKind::CYLINDER: return {"side", "cap", "cap"};
    case ShapeKind::PRISM: {
      std::vector<std::string> v(polygon.size(), "side");
      v.push_back("cap");
      v.push_back("cap");
      return v;
    }
    case ShapeKind::SPHERE: return {"surface"};
  }
  return {};
}

std::vector<double> Shape::FaceAreas() const {
  const double L2 = 2.0 * half_length_m;
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: {
      const double ax = 2 * hz_m * L2, az = 2 * hx_m * L2, ac = 4 * hx_m * hz_m;
      return {ax, ax, az, az, ac, ac};
    }
    case ShapeKind::CYLINDER:
      return {2 * kPi * radius_m * L2, kPi * radius_m * radius_m, kPi * radius_m * radius_m};
    case ShapeKind::PRISM: {
      std::vector<double> v;
      for (const Edge& e : PolygonEdges(polygon)) v.push_back(e.len * L2);
      const double a = PolygonArea(polygon);
      v.push_back(a);
      v.push_back(a);
      return v;
    }
    case ShapeKind::SPHERE: return {4 * kPi * radius_m * radius_m};
  }
  return {};
}

Vec3 Shape::FaceNormal(int face) const {
  if (face < 0 || face >= FaceCount()) throw Error("FaceNormal: face " + std::to_string(face) + " does not exist");
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: {
      static const Vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, 1, 0}};
      return n[face];
    }
    case ShapeKind::CYLINDER:
      if (face == 0) return {};
      return face == 1 ? Vec3{0, -1, 0} : Vec3{0, 1, 0};
    case ShapeKind::PRISM: {
      const int np = static_cast<int>(polygon.size());
      if (face == np) return {0, -1, 0};
      if (face == np + 1) return {0, 1, 0};
      const Edge e = PolygonEdges(polygon)[static_cast<std::size_t>(face)];
      return {e.n.x, 0.0, e.n.z};
    }
    case ShapeKind::SPHERE: return {};
  }
  return {};
}

double Shape::Volume() const {
  const double L2 = 2.0 * half_length_m;
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE: return 4 * hx_m * hz_m * L2;
    case ShapeKind::CYLINDER: return kPi * radius_m * radius_m * L2;
    case ShapeKind::PRISM: return PolygonArea(polygon) * L2;
    case ShapeKind::SPHERE: return 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
  }
  return 0.0;
}

void Shape::BodyBounds(Vec3* lo, Vec3* hi) const {
  switch (kind) {
    case ShapeKind::BOX:
    case ShapeKind::PLATE:
      *lo = {-hx_m, -half_length_m, -hz_m};
      *hi = {hx_m, half_length_m, hz_m};
      return;
    case ShapeKind::CYLINDER:
      *lo = {-radius_m, -half_length_m, -radius_m};
      *hi = {radius_m, half_length_m, radius_m};
      return;
    case ShapeKind::PRISM: {
      double x0 = polygon[0].x, x1 = x0, z0 = polygon[0].z, z1 = z0;
      for (const Vec2& p : polygon) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        z0 = std::min(z0, p.z);
        z1 = std::max(z1, p.z);
      }
      *lo = {x0, -half_length_m, z0};
      *hi = {x1, half_length_m, z1};
      return;
    }
    case ShapeKind::SPHERE:
      *lo = {-radius_m, -radius_m, -radius_m};
      *hi = {radius_m, radius_m, radius_m};
      return;
  }
}

double SignedDistance(const Shape& s, Vec3 p, Vec3* normal, int* face) {
  if (s.kind == ShapeKind::SPHERE) {
    const double r = Norm(p);
    *face = 0;
    *normal = r > 0 ? (1.0 / r) * p : Vec3{0, 0, 1};
    return r - s.radius_m;
  }
  Vec2 n2;
  int f2 = 0;
  const double d2 = SectionDistance(s, {p.x, p.z}, &n2, &f2);
  const double dy = std::abs(p.y) - s.half_length_m;
  const double sy = p.y >= 0 ? 1.0 : -1.0;
  const int cap = CapFace(s, p.y >= 0);
  if (d2 > 0 && dy > 0) {  // beyond both the section and the cap: an edge
    const double d = std::hypot(d2, dy);
    *normal = {d2 * n2.x / d, sy * dy / d, d2 * n2.z / d};
    *face = d2 >= dy ? f2 : cap;
    return d;
  }
  if (d2 >= dy) {
    *normal = {n2.x, 0.0, n2.z};
    *face = f2;
    return d2;
  }
  *normal = {0.0, sy, 0.0};
  *face = cap;
  return dy;
}

// ---------------------------------------------------------------------------
// Pose

Pose Pose::FromYawPitch(Vec3 origin, double yaw_rad, double pitch_rad) {
  Pose q;
  q.origin = origin;
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const Vec3 ex{cy, sy, 0.0}, ey{-sy, cy, 0.0}, ez{0.0, 0.0, 1.0};
  // Pitch about the yawed body y axis (right-handed): z turns toward x.
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  q.ex = cp * ex - sp * ez;
  q.ey = ey;
  q.ez = sp * ex + cp * ez;
  return q;
}

Vec3 Pose::DirToLab(Vec3 d) const { return d.x * ex + d.y * ey + d.z * ez; }
Vec3 Pose::DirToBody(Vec3 d) const { return {Dot(d, ex), Dot(d, ey), Dot(d, ez)}; }
Vec3 Pose::ToLab(Vec3 p) const { return origin + DirToLab(p); }
Vec3 Pose::ToBody(Vec3 p) const { return DirToBody(p - origin); }

// ---------------------------------------------------------------------------
// Motion

bool Motion::IsValid(std::string* error) const {
  auto finite = [](Vec3 v) { return IsFinite(v); };
  switch (kind) {
    case Kind::FIXED: return true;
    case Kind::PRESCRIBED:
      if (!finite(velocity_m_s) || !finite(amplitude_m))
        return Fail(error, "motion: velocity and amplitude must be finite");
      if (!std::isfinite(frequency_Hz) || frequency_Hz < 0)
        return Fail(error, "motion: frequency = " + FormatNumber(frequency_Hz) + " Hz must be >= 0");
      if (Norm(amplitude_m) > 0 && frequency_Hz <= 0)
        return Fail(error, "motion: an oscillation amplitude needs frequency > 0");
      if (!std::isfinite(start_time_s) || start_time_s < 0)
        return Fail(error, "motion: start_time = " + FormatNumber(start_time_s) + " s must be >= 0");
      return true;
    case Kind::FREE:
      if (!Positive(mass_kg))
        return Fail(error, "motion: a free body needs mass > 0 (got " + FormatNumber(mass_kg) + " kg)");
      if (!finite(initial_velocity_m_s) || !finite(gravity_m_s2))
        return Fail(error, "motion: initial velocity and gravity must be finite");
      return true;
  }
  return Fail(error, "motion: unknown kind");
}

// ---------------------------------------------------------------------------
// RigidIntruder

RigidIntruder::RigidIntruder(Shape shape, Pose pose, Motion motion, ContactParams params,
                             std::string name)
    : shape_(std::move(shape)), pose0_(pose), pose_(pose), motion_(motion), params_(params),
      name_(std::move(name)) {
  std::string err;
  if (!shape_.IsValid(&err)) throw Error(name_ + ": " + err);
  if (!motion_.IsValid(&err)) throw Error(name_ + ": " + err);
  if (!Positive(params_.k) || !std::isfinite(params_.gn) || params_.gn < 0 ||
      !std::isfinite(params_.mu) || params_.mu < 0 || !std::isfinite(params_.x_t) ||
      params_.x_t < 0)
    throw Error(name_ + ": contact parameters need k > 0 and G_n, mu, x_t >= 0 (got k = " +
                FormatNumber(params_.k) + ", G_n = " + FormatNumber(params_.gn) +
                ", mu = " + FormatNumber(params_.mu) + ")");
  const Vec3 axes[3] = {pose.ex, pose.ey, pose.ez};
  for (int a = 0; a < 3; ++a) {
    if (!IsFinite(axes[a]) || std::abs(Norm(axes[a]) - 1.0) > 1e-9)
      throw Error(name_ + ": pose axes must be unit vectors");
    for (int b = a + 1; b < 3; ++b)
      if (std::abs(Dot(axes[a], axes[b])) > 1e-9) throw Error(name_ + ": pose axes must be orthogonal");
  }
  if (!IsFinite(pose.origin)) throw Error(name_ + ": pose origin must be finite");
  if (motion_.kind == Motion::Kind::FREE) velocity_ = motion_.initial_velocity_m_s;
  if (motion_.kind == Motion::Kind::PRESCRIBED && motion_.start_time_s <= 0)
    velocity_ = motion_.velocity_m_s +
                (2 * kPi * motion_.frequency_Hz) * motion_.amplitude_m;  // d/dt at τ = 0
  face_forces_.assign(static_cast<std::size_t>(shape_.FaceCount()), Vec3{});
  groups_ = shape_.FaceGroups();
  UpdateBounds();
}

void RigidIntruder::UpdateBounds() {
  Vec3 lo, hi;
  shape_.BodyBounds(&lo, &hi);
  const double inf = std::numeric_limits<double>::infinity();
  lo_ = {inf, inf, inf};
  hi_ = {-inf, -inf, -inf};
  for (int c = 0; c < 8; ++c) {
    const Vec3 b{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
    const Vec3 w = pose_.ToLab(b);
    lo_ = {std::min(lo_.x, w.x), std::min(lo_.y, w.y), std::min(lo_.z, w.z)};
    hi_ = {std::max(hi_.x, w.x), std::max(hi_.y, w.y), std::max(hi_.z, w.z)};
  }
}

void RigidIntruder::Bounds(Vec3* lo, Vec3* hi) const {
  *lo = lo_;
  *hi = hi_;
}

bool RigidIntruder::Query(Vec3 centre, double radius, SurfaceContact* out) const {
  Vec3 nb;
  int face = 0;
  const double d = SignedDistance(shape_, pose_.ToBody(centre), &nb, &face);
  if (d >= radius) return false;
  out->normal = pose_.DirToLab(nb);
  out->overlap_m = radius - d;
  out->surface_velocity = velocity_;
  out->face = face;
  return true;
}

void RigidIntruder::ReceiveForces(const std::vector<Vec3>& force_per_face_N, long contacts) {
  face_forces_ = force_per_face_N;
  contacts_ = contacts;
  if (pending_kick_) {
    // Velocity Verlet, closing half kick with the new force.
    velocity_ += (0.5 * pending_dt_) * ((1.0 / motion_.mass_kg) * total_force() + motion_.gravity_m_s2);
    pending_kick_ = false;
  }
}

void RigidIntruder::AdvanceTo(double time_s) {
  const double dt = time_s - time_;
  switch (motion_.kind) {
    case Motion::Kind::FIXED:
      break;
    case Motion::Kind::PRESCRIBED: {
      // x(t) = x0 + v τ + A sin(ω τ); the surface velocity is the exact
      // derivative at the midpoint of the step just taken, the time level of
      // the particles' half-step velocities that enter Eq. 29's damping and
      // friction (velocity Verlet, system.hpp).
      const double w = 2 * kPi * motion_.frequency_Hz;
      auto tau = [&](double t) { return std::max(t - motion_.start_time_s, 0.0); };
      const double t1 = tau(time_s);
      pose_.origin = pose0_.origin + t1 * motion_.velocity_m_s + std::sin(w * t1) * motion_.amplitude_m;
      const double tm = 0.5 * (time_ + time_s);
      if (tm < motion_.start_time_s) {
        velocity_ = Vec3{};
      } else {
        velocity_ = motion_.velocity_m_s + (w * std::cos(w * tau(tm))) * motion_.amplitude_m;
      }
      break;
    }
    case Motion::Kind::FREE:
      // Velocity Verlet: half kick with the last force, drift.
      velocity_ += (0.5 * dt) * ((1.0 / motion_.mass_kg) * total_force() + motion_.gravity_m_s2);
      pose_.origin += dt * velocity_;
      pending_kick_ = true;
      pending_dt_ = dt;
      break;
  }
  time_ = time_s;
  UpdateBounds();
}

Vec3 RigidIntruder::total_force() const {
  Vec3 f;
  for (const Vec3& v : face_forces_) f += v;
  return f;
}

Vec3 RigidIntruder::GroupForce(const std::string& group) const {
  Vec3 f;
  bool any = false;
  for (std::size_t i = 0; i < face_forces_.size(); ++i)
    if (groups_[i] == group) {
      f += face_forces_[i];
      any = true;
    }
  if (!any) throw Error(name_ + ": shape " + ShapeKindToString(shape_.kind) + " has no face group '" + group + "'");
  return f;
}

void RigidIntruder::SetState(const Pose& pose, Vec3 velocity, double time_s) {
  pose_ = pose;
  velocity_ = velocity;
  time_ = time_s;
  pending_kick_ = false;
  UpdateBounds();
}

long RemoveOverlappingParticles(const RigidIntruder& body, double margin_m, Particles* particles,
                                const std::vector<Species>& species) {
  return particles->RemoveIf([&](std::size_t i) {
    const double r = species.at(particles->species[i]).radius_m;
    Vec3 n;
    int face = 0;
    return SignedDistance(body.shape(), body.pose().ToBody(particles->x[i]), &n, &face) < r + margin_m;
  });
}

}  // namespace grft::dem
