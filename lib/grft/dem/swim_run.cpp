#include "grft/dem/swim_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/time_step.hpp"
#include "grft/core/progress.hpp"
#include "grft/dem/run.hpp"

namespace grft::dem {

bool SwimRunOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(frequency_Hz) && frequency_Hz > 0))
    return fail("swimmer.frequency_Hz must be finite and > 0");
  if (!(std::isfinite(cycles) && cycles > 0)) return fail("swimmer.cycles must be finite and > 0");
  if (!(std::isfinite(average_cycles) && average_cycles > 0 && average_cycles <= cycles))
    return fail("swimmer.average_cycles must be in (0, cycles]");
  if (!IsFinite(start_cm_m) || !std::isfinite(start_yaw_rad))
    return fail("swimmer start position and yaw must be finite");
  if (!(std::isfinite(insert_margin_m) && insert_margin_m >= 0))
    return fail("run.insert_margin_m must be finite and >= 0");
  if (!std::isfinite(mu_body)) return fail("swimmer.mu_body must be finite");
  if (!std::isfinite(dt_s)) return fail("run.dt_s must be finite");
  if (sample_every < 1) return fail("run.sample_every must be >= 1");
  return true;
}

SwimRunResult RunSwimmer(const Simulation& bed, const SwimmerBody& body,
                         const kinematics::BodyShapeOptions& shape, const SwimRunOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  if (!body.IsValid(&err)) throw Error(err);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();

  JointKinematics kin = JointKinematics::FromBodyShape(shape, o.frequency_Hz, 0.0);
  SwimmerMotion mo;
  mo.initial_cm_m = o.start_cm_m;
  mo.initial_yaw_rad = o.start_yaw_rad;
  mo.initial_time_s = 0.0;
  mo.gravity_m_s2 = bed.scene().gravity;
  const Scene& sc = bed.scene();
  ContactParams cp = sc.medium.ParticleBody();
  if (o.mu_body >= 0) cp.mu = o.mu_body;
  auto swimmer = std::make_shared<ArticulatedSwimmer>(body, std::move(kin), mo, cp);

  if (sc.box_m.x > 0 && sc.box_m.y > 0) {  // a walled box: the body must start inside it
    Vec3 lo, hi;
    swimmer->Bounds(&lo, &hi);
    if (lo.x < 0 || lo.y < 0 || lo.z < 0 || hi.x > sc.box_m.x || hi.y > sc.box_m.y)
      throw Error("the swimmer does not fit in the bed: at the start its bounds span x " + FormatNumber(lo.x) + " - " +
                  FormatNumber(hi.x) + ", y " + FormatNumber(lo.y) + " - " + FormatNumber(hi.y) + ", z from " +
                  FormatNumber(lo.z) + " m; the box is " + FormatNumber(sc.box_m.x) + " x " +
                  FormatNumber(sc.box_m.y) + " m from the origin, floor at z = 0");
  }
  Particles p = bed.particles();
  const long removed = RemoveOverlappingParticles(*swimmer, o.insert_margin_m, &p, sc.species);
  if (p.size() == 0) throw Error("no grains are left after inserting the swimmer");
  EngineOptions eo = bed.options();
  if (o.dt_s > 0) eo.dt_s = o.dt_s;
  if (o.threads > 0) eo.threads = o.threads;
  Simulation sim(sc, std::move(p), eo);
  sim.AddIntruder(swimmer);
  sim.RecomputeForces();

  SwimRunResult r;
  r.particles = static_cast<long>(sim.particles().size());
  r.removed_particles = removed;
  r.dt_s = eo.dt_s;
  r.body_length_m = body.Length();
  r.body_mass_kg = body.Mass();
  r.wavelength_m = swimmer->kinematics().shape()->wavelength_m();
  const double period = 1.0 / o.frequency_Hz;
  const long steps = std::max(1L, std::lround(o.cycles * period / eo.dt_s));

  SwimmerJointLoads loads;
  auto sample = [&]() {
    SwimSeries& s = r.series;
    s.time_s.push_back(sim.time());
    s.cm_m.push_back(swimmer->cm());
    s.yaw_rad.push_back(swimmer->yaw());
    swimmer->JointLoads(&loads);
    double pw = 0;
    for (double x : loads.power) pw += x;
    s.power_W.push_back(pw);
    s.joint_torque_Nm.push_back(loads.torque);
    s.segment_force_N.push_back(swimmer->segment_forces());
  };
  // Segment centres of every sample, for the lateral displacement.
  std::vector<std::vector<Vec3>> centres;
  auto keep_centres = [&]() {
    std::vector<Vec3> c(static_cast<std::size_t>(swimmer->segment_count()));
    for (int m = 0; m < swimmer->segment_count(); ++m) c[static_cast<std::size_t>(m)] = swimmer->segment_pose(m).origin;
    centres.push_back(std::move(c));
  };
  sample();
  keep_centres();

  ProgressLine line;
  r.status = SwimStatus::COMPLETED;
  r.message = "swam the requested cycles";
  long done = 0;
  while (done < steps) {
    if (InterruptRequested()) {
      r.status = SwimStatus::INTERRUPTED;
      r.message = "interrupted by a signal at step " + std::to_string(done) + " of " + std::to_string(steps);
      break;
    }
    const long chunk = std::min(o.sample_every, steps - done);
    sim.Advance(chunk);  // throws on the guard
    done += chunk;
    sample();
    keep_centres();
    if (o.progress && line.Due()) {
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      const double rate = static_cast<double>(done) / std::max(el, 1e-9);
      char buf[512];
      std::snprintf(buf, sizeof buf, "[%s] step %ld/%ld  cycle %.3f/%g  x = %.4g m  ETA %.0f s", o.label.c_str(),
                    done, steps, sim.time() / period, o.cycles, swimmer->cm().x,
                    static_cast<double>(steps - done) / rate);
      line.Print(buf);
    }
  }
  if (o.progress) line.Finish();
  r.steps = done;
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const SwimSeries& s = r.series;
  r.displacement_m = s.cm_m.back() - s.cm_m.front();
  if (r.status != SwimStatus::COMPLETED) return r;

  // The window: the samples at or after T − average_cycles / f.
  const double t_end = s.time_s.back();
  const double t_from = t_end - o.average_cycles * period;
  std::size_t k0 = 0;
  while (k0 + 1 < s.time_s.size() && s.time_s[k0] < t_from - 0.5 * eo.dt_s) ++k0;
  const std::size_t k1 = s.time_s.size() - 1;
  const double span = s.time_s[k1] - s.time_s[k0];
  const Vec3 e{std::cos(o.start_yaw_rad), std::sin(o.start_yaw_rad), 0.0};
  r.mean_speed_m_s = span > 0 ? Dot(s.cm_m[k1] - s.cm_m[k0], e) / span : 0.0;
  r.wave_efficiency = r.mean_speed_m_s / (o.frequency_Hz * r.wavelength_m);
  r.speed_per_cycle = r.mean_speed_m_s / (o.frequency_Hz * r.body_length_m);
  double ymin = s.yaw_rad[k0], ymax = ymin, ysum = 0, psum = 0;
  for (std::size_t k = k0; k <= k1; ++k) {
    ymin = std::min(ymin, s.yaw_rad[k]);
    ymax = std::max(ymax, s.yaw_rad[k]);
    ysum += s.yaw_rad[k];
    psum += s.power_W[k];
  }
  const double n = static_cast<double>(k1 - k0 + 1);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  r.yaw_amplitude_deg = 0.5 * (ymax - ymin) * kDeg;
  r.mean_power_W = psum / n;
  const double g = Norm(sc.gravity) > 0 ? Norm(sc.gravity) : kStandardGravity;
  r.cost_of_transport = r.mean_speed_m_s > 0 ? r.mean_power_W / (r.body_mass_kg * g * r.mean_speed_m_s)
                                             : std::numeric_limits<double>::quiet_NaN();
  // Lateral offsets from the line through the centre of mass along the
  // window's mean heading.
  const double phi = ysum / n;
  const Vec3 lateral{-std::sin(phi), std::cos(phi), 0.0};
  const std::size_t segs = body.segments.size();
  r.lateral_rms_m.assign(segs, 0.0);
  for (std::size_t k = k0; k <= k1; ++k)
    for (std::size_t m = 0; m < segs; ++m) {
      const double d = Dot(centres[k][m] - s.cm_m[k], lateral);
      r.lateral_rms_m[m] += d * d;
    }
  double lsum = 0;
  for (double& v : r.lateral_rms_m) {
    v = std::sqrt(v / n);
    lsum += v;
  }
  r.lateral_rms_mean_m = lsum / static_cast<double>(segs);
  const std::size_t joints = s.joint_torque_Nm[k0].size();
  r.joint_torque_rms_Nm.assign(joints, 0.0);
  for (std::size_t k = k0; k <= k1; ++k)
    for (std::size_t j = 0; j < joints; ++j) r.joint_torque_rms_Nm[j] += s.joint_torque_Nm[k][j] * s.joint_torque_Nm[k][j];
  for (double& v : r.joint_torque_rms_Nm) v = std::sqrt(v / n);
  return r;
}

kinematics::BodyShapeOptions SwimScene::Shape() const {
  const SwimmerSpec& w = swimmer;
  if (w.kinematics == kinematics::BodyKind::ROBOT_EQ32)
    return RobotKinematics(body, w.segments > 0 ? w.segments : static_cast<int>(body.segments.size()),
                           w.amplitude_ratio, w.periods,
                           w.joint_amplitude_rad >= 0 ? w.joint_amplitude_rad
                                                      : std::numeric_limits<double>::quiet_NaN());
  return SandfishKinematics(body, w.amplitude_ratio, w.periods);
}

SwimScene LoadSwimScene(const std::filesystem::path& path) {
  const std::string text = ReadFile(path, kMaxTextInputBytes);
  SwimScene s = SwimSceneFromToml(TomlDoc::FromString(text, path.string()));
  s.text_hash = Fnv1a64Hex(text);
  return s;
}

SwimScene SwimSceneFromToml(const TomlDoc& doc) {
  namespace fs = std::filesystem;
  const fs::path path(doc.source());
  for (const auto& [key, node] : doc.root())
    if (!node.is_table())
      throw Error(doc.Where(std::string(key.str())) + ": must be a table [" + std::string(key.str()) + "]");
  for (const char* req : {"swimmer", "body", "bed"})
    if (!doc.root().contains(req))
      throw Error(path.string() + ": missing section [" + req + "]");
  SwimScene s;
  s.source = path.string();
  schema_util::DeclareKeys(doc, "", s);
  SwimmerBodyTable body_keys;
  schema_util::DeclareKeys(doc, "body", body_keys);
  doc.RefuseUnknownKeys();
  schema::ReadToml(doc, "", s);
  s.body = SwimmerBodyFromToml(doc, "body");
  if (s.swimmer.name.empty()) s.swimmer.name = path.stem().string();
  if (s.swimmer.kinematics == kinematics::BodyKind::SINUSOID)
    throw Error(doc.Where("swimmer.kinematics") + ": 'sinusoid' is not a chain of rigid segments (use "
                "segmented or robot)");
  if (s.swimmer.average_cycles > s.swimmer.cycles)
    throw Error(doc.Where("swimmer.average_cycles") + ": " + FormatNumber(s.swimmer.average_cycles) +
                " is more than swimmer.cycles = " + FormatNumber(s.swimmer.cycles));
  if (s.swimmer.kinematics != kinematics::BodyKind::ROBOT_EQ32)
    for (const char* k : {"swimmer.segments", "swimmer.joint_amplitude_rad"})
      if (doc.Has(k)) throw Error(doc.Where(k) + ": only for kinematics = \"robot\"");
  auto resolve = [&](const std::string& f) {
    fs::path q(f);
    return q.is_absolute() ? q : path.parent_path() / q;
  };
  BedSpec& b = s.bed;
  if (doc.Has("bed.file")) {
    for (const char* k : {"bed.medium", "bed.box_m", "bed.packing", "bed.seed"})
      if (doc.Has(k)) throw Error(doc.Where(k) + ": give either bed.file or the keys of a prepared bed, not both");
    b.file = resolve(b.file).string();
  } else {
    for (const char* k : {"bed.medium", "bed.box_m"})
      if (!doc.Has(k)) throw Error(doc.Where(k) + ": missing (required by a prepared bed, no bed.file)");
    const fs::path mf = resolve(b.medium_file);
    if (!fs::exists(mf)) throw Error(doc.Where("bed.medium") + ": medium file " + mf.string() + " does not exist");
    b.medium_file = mf.string();
    b.medium = LoadMedium(mf);
  }
  // Checks the kinematics and the body now (one-line errors before any DEM).
  try {
    (void)JointKinematics::FromBodyShape(s.Shape(), s.swimmer.frequency_Hz);
  } catch (const Error& e) {
    throw Error(doc.Where("swimmer") + ": " + e.what());
  }
  return s;
}

SwimSceneResult RunSwimScene(const SwimScene& scene, const SetUpOptions& setup, bool progress) {
  ExperimentScene es;  // the bed's loader takes a drag scene: only its bed, name and threads
  es.source = scene.source;
  es.name = scene.swimmer.name;
  es.bed = scene.bed;
  es.run.threads = scene.run.threads;
  SetUpOptions so = setup;
  so.progress = progress;
  SwimSceneResult out;
  const Simulation bed = LoadOrPrepareBed(es, so, &out.bed_path);
  const BedInfo info = MeasureBed(bed);
  out.surface_z_m = info.height_m;
  if (!(info.height_m > 0)) throw Error("bed " + out.bed_path + ": could not measure its surface height");
  Scene sc = bed.scene();
  sc.background_damping_per_s = 0.0;
  sc.mu_pp_override = -1.0;
  sc.prep_tangential_spring_k = 0.0;
  Particles p = bed.particles();
  for (Vec3& v : p.v) v = {};  // from rest
  EngineOptions eo;
  SetTimeStep(sc, scene.run.max_impact_speed_m_s, scene.run.steps_per_contact, &eo);
  eo.min_steps_per_contact = 10.0;
  eo.threads = setup.threads > 0 ? setup.threads : scene.run.threads;
  const SwimmerSpec& w = scene.swimmer;
  SwimRunOptions o;
  o.frequency_Hz = w.frequency_Hz;
  o.cycles = w.cycles;
  o.average_cycles = w.average_cycles;
  o.start_cm_m = {w.x_m >= 0 ? w.x_m : 0.5 * sc.box_m.x, w.y_m >= 0 ? w.y_m : 0.5 * sc.box_m.y,
                  info.height_m - w.depth_m};
  o.start_yaw_rad = w.yaw_deg * 3.14159265358979323846 / 180.0;
  o.insert_margin_m = scene.run.insert_margin_m;
  o.mu_body = w.mu_body;
  o.sample_every = scene.run.sample_every;
  o.progress = progress;
  o.label = "dem swim " + w.name;
  out.start_cm_m = o.start_cm_m;
  double top = 0;  // the body's largest half height
  for (const SwimmerSegment& m : scene.body.segments) top = std::max(top, 0.5 * m.height_m);
  if (w.depth_m < top)
    throw Error(scene.source + ": swimmer.depth_m = " + FormatNumber(w.depth_m) +
                " m puts the body's top above the bed surface (its half height is " + FormatNumber(top) + " m)");
  try {
    const Simulation start(sc, std::move(p), eo);
    out.run = RunSwimmer(start, scene.body, scene.Shape(), o);
  } catch (const Error& e) {
    if (std::string(e.what()).rfind("the swimmer does not fit", 0) == 0)
      throw Error(scene.source + ": " + e.what() + " (swimmer.depth_m, x_m, y_m, yaw_deg; bed.box_m)");
    throw;
  }
  return out;
}

}  // namespace grft::dem
