#include "grft/rft3d/motion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/core/roots.hpp"

namespace grft::rft3d {

namespace {

Eigen::Matrix3d RotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

bool FiniteVec(const Vec3& v) { return v.allFinite(); }

void Require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}

constexpr int kMaxSteps = 10'000'000;

// The three prescribed motions share one shape: a constant twist, the body
// turning at ω about lab y while its reference point moves at V from p0.
// time_at(k) is the time of step k, rotation_at(angle) the orientation
// after turning by angle = ω t.
template <class TimeAt, class RotationAt>
Trajectory SampleConstantTwist(const Body& body, const ElementLaw& law, const EvaluateOptions& options,
                               std::string description, int steps, TimeAt time_at,
                               RotationAt rotation_at, const Vec3& p0, const Vec3& V, double omega) {
  Trajectory t;
  t.description = std::move(description);
  EvaluateOptions o = options;
  o.keep_elements = false;
  t.samples.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    TrajectorySample s;
    s.time_s = time_at(k);
    s.angle_rad = omega * s.time_s;
    s.pose.rotation = rotation_at(s.angle_rad);
    s.pose.position_m = p0 + V * s.time_s;
    s.twist.velocity_m_s = V;
    s.twist.angular_velocity_rad_s = Vec3(0.0, omega, 0.0);
    s.forces = EvaluateForces(body, law, s.pose, s.twist, o);
    t.samples.push_back(std::move(s));
  }
  return t;
}

}  // namespace

bool WheelRolling::IsValid(std::string* error) const {
  if (!(radius_m > 0) || !std::isfinite(radius_m))
    return ValidationFail(error, OutsideRange("wheel radius_m", radius_m, "(0, inf)"));
  if (!std::isfinite(axle_z_m)) return ValidationFail(error, "wheel axle_z_m is not finite");
  if (!(angular_speed_rad_s > 0) || !std::isfinite(angular_speed_rad_s))
    return ValidationFail(error, OutsideRange("wheel angular_speed_rad_s", angular_speed_rad_s, "(0, inf)"));
  if (!InRange(slip, -1.0, 1.0)) return ValidationFail(error, OutsideRange("wheel slip", slip, "[-1, 1]"));
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    return ValidationFail(error, OutsideRange("wheel duration_s", duration_s, "(0, inf)"));
  if (steps < 1 || steps > kMaxSteps)
    return ValidationFail(error, "wheel steps = " + std::to_string(steps) + " is outside [1, 1e7]");
  if (!std::isfinite(start_angle_rad)) return ValidationFail(error, "wheel start angle is not finite");
  return true;
}

bool LegRotation::IsValid(std::string* error) const {
  if (!FiniteVec(hip_m) || !FiniteVec(hip_velocity_m_s))
    return ValidationFail(error, "leg hip position or velocity is not finite");
  if (!(angular_speed_rad_s != 0) || !std::isfinite(angular_speed_rad_s))
    return ValidationFail(error, "leg angular_speed_rad_s must be finite and non-zero");
  if (!std::isfinite(start_angle_rad) || !std::isfinite(sweep_rad) || sweep_rad == 0 ||
      (sweep_rad > 0) != (angular_speed_rad_s > 0))
    return ValidationFail(error, "leg sweep must be finite, non-zero and of the angular speed's sign");
  if (steps < 2 || steps > kMaxSteps)
    return ValidationFail(error, "leg steps = " + std::to_string(steps) + " is outside [2, 1e7]");
  return true;
}

bool LinearIntrusion::IsValid(std::string* error) const {
  if (!start.rotation.allFinite() || !FiniteVec(start.position_m))
    return ValidationFail(error, "intrusion start pose is not finite");
  if (!FiniteVec(direction) || !(std::fabs(direction.norm() - 1.0) < 1e-9))
    return ValidationFail(error, "intrusion direction must be a finite unit vector");
  if (!(speed_m_s > 0) || !std::isfinite(speed_m_s))
    return ValidationFail(error, OutsideRange("intrusion speed_m_s", speed_m_s, "(0, inf)"));
  if (!(distance_m >= 0) || !std::isfinite(distance_m))
    return ValidationFail(error, OutsideRange("intrusion distance_m", distance_m, "[0, inf)"));
  if (steps < 2 || steps > kMaxSteps)
    return ValidationFail(error, "intrusion steps = " + std::to_string(steps) + " is outside [2, 1e7]");
  return true;
}

Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const WheelRolling& m,
                         const EvaluateOptions& options) {
  std::string err;
  Require(m.IsValid(&err), err);
  const double V = (1.0 - m.slip) * m.angular_speed_rad_s * m.radius_m;
  std::ostringstream d;
  d << "wheel rolling: R = " << m.radius_m << " m, Omega = " << m.angular_speed_rad_s
    << " rad/s, slip " << m.slip << " (V = " << V << " m/s), axle at z = " << m.axle_z_m << " m";
  return SampleConstantTwist(
      body, law, options, d.str(), m.steps, [&](int k) { return m.duration_s * k / m.steps; },
      [&](double a) { return RotY(m.start_angle_rad + a); }, Vec3(0.0, 0.0, m.axle_z_m), Vec3(V, 0.0, 0.0),
      m.angular_speed_rad_s);
}

Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const LegRotation& m,
                         const EvaluateOptions& options) {
  std::string err;
  Require(m.IsValid(&err), err);
  std::ostringstream d;
  d << "leg rotating about the hip (" << m.hip_m.x() << ", " << m.hip_m.y() << ", " << m.hip_m.z()
    << ") m at " << m.angular_speed_rad_s << " rad/s through " << RadToDeg(m.sweep_rad) << " deg";
  const double T = m.sweep_rad / m.angular_speed_rad_s;
  return SampleConstantTwist(
      body, law, options, d.str(), m.steps, [&](int k) { return T * k / (m.steps - 1); },
      [&](double a) { return RotY(m.start_angle_rad + a); }, m.hip_m, m.hip_velocity_m_s,
      m.angular_speed_rad_s);
}

Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const LinearIntrusion& m,
                         const EvaluateOptions& options) {
  std::string err;
  Require(m.IsValid(&err), err);
  std::ostringstream d;
  d << "linear intrusion along (" << m.direction.x() << ", " << m.direction.y() << ", "
    << m.direction.z() << ") over " << m.distance_m << " m";
  const double T = m.distance_m / m.speed_m_s;
  return SampleConstantTwist(
      body, law, options, d.str(), m.steps, [&](int k) { return T * k / (m.steps - 1); },
      [&](double) { return m.start.rotation; }, m.start.position_m, m.direction * m.speed_m_s, 0.0);
}

ForceResult MeanForces(const Trajectory& t) {
  ForceResult m;
  if (t.samples.empty()) return m;
  for (const auto& s : t.samples) {
    m.force_N += s.forces.force_N;
    m.torque_N_m += s.forces.torque_N_m;
    m.active_area_m2 += s.forces.active_area_m2;
    m.submerged_area_m2 += s.forces.submerged_area_m2;
    m.active_elements += s.forces.active_elements;
  }
  const double n = static_cast<double>(t.samples.size());
  m.force_N /= n;
  m.torque_N_m /= n;
  m.active_area_m2 /= n;
  m.submerged_area_m2 /= n;
  m.active_elements = static_cast<int>(std::lround(m.active_elements / n));
  return m;
}

namespace {

// Root of g(h) = Fz(h) − load for h >= 0 (g(0) <= 0), growing the bracket.
template <class Fz>
SinkageResult SolveSinkage(Fz&& fz, double load_N, double h0, double h_max,
                           const std::string& what) {
  if (!(load_N > 0) || !std::isfinite(load_N))
    throw Error(what + ": load_N = " + FormatNumber(load_N) + " must be a finite number > 0");
  SinkageResult res;
  int evals = 0;
  auto g = [&](double h) {
    ++evals;
    return fz(h) - load_N;
  };
  double lo = 0.0, glo = g(lo);
  if (glo > 0)
    throw Error(what + ": the body carries " + FormatNumber(glo + load_N) +
                " N upward before it touches the surface (check the surface height)");
  double hi = h0, ghi = g(hi);
  while (ghi < 0) {
    lo = hi;
    glo = ghi;
    hi *= 2.0;
    if (hi > h_max)
      throw Error(what + ": the medium cannot carry " + FormatNumber(load_N) + " N: at " +
                  FormatNumber(lo) + " m sinkage it carries " + FormatNumber(glo + load_N) +
                  " N (a larger zeta, a larger body or a smaller load)");
    ghi = g(hi);
  }
  const RootResult r = FindRootBracketed(g, lo, hi, glo, ghi, 1e-12);
  res.converged = r.converged;
  res.sinkage_m = r.root;
  res.evaluations = evals;
  res.message = r.converged ? "converged" : "root bracket not closed to 1e-12";
  return res;
}

}  // namespace

SinkageResult FootSinkage(const Body& body, const ElementLaw& law,
                          const Eigen::Matrix3d& orientation, double load_N,
                          const EvaluateOptions& options) {
  double zmin = 1e300, zmax = -1e300;
  for (const Vec3& v : body.mesh.vertices) {
    const double z = (orientation * v).z();
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  if (body.mesh.vertices.empty()) throw Error("foot sinkage: the body has no vertices");
  const double height = std::max(zmax - zmin, 1e-9);
  const Vec3 extent = body.MaxCorner() - body.MinCorner();
  EvaluateOptions o = options;
  o.keep_elements = false;
  Twist down;
  down.velocity_m_s = -Vec3::UnitZ();
  auto pose_at = [&](double h) {
    Pose p;
    p.rotation = orientation;
    p.position_m = Vec3(0, 0, o.surface_z_m - h - zmin);  // lowest point h below the surface
    return p;
  };
  SinkageResult r = SolveSinkage(
      [&](double h) { return EvaluateForces(body, law, pose_at(h), down, o).force_N.z(); }, load_N,
      0.05 * height, 20.0 * std::max(height, extent.norm()), "foot sinkage");
  const Pose p = pose_at(r.sinkage_m);
  r.reference_z_m = p.position_m.z();
  r.forces = EvaluateForces(body, law, p, down, o);
  return r;
}

SinkageResult WheelSinkage(const Body& body, const ElementLaw& law, const WheelRolling& wheel,
                           int grousers, int phases, double load_N,
                           const EvaluateOptions& options) {
  std::string err;
  if (!wheel.IsValid(&err)) throw Error("wheel sinkage: " + err);
  if (phases < 1 || phases > 100000)
    throw Error("wheel sinkage: phases = " + std::to_string(phases) + " is outside [1, 100000]");
  if (grousers < 0) throw Error("wheel sinkage: grousers must be >= 0");
  EvaluateOptions o = options;
  o.keep_elements = false;
  const double R = wheel.radius_m;
  const double V = (1.0 - wheel.slip) * wheel.angular_speed_rad_s * R;
  const double pitch = 2.0 * kPi / std::max(1, grousers);
  auto mean_at = [&](double h) {
    ForceResult m;
    for (int k = 0; k < phases; ++k) {
      Pose p;
      p.rotation = RotY(wheel.start_angle_rad + pitch * k / phases);
      p.position_m = Vec3(0, 0, o.surface_z_m + R - h);  // rim bottom h below the surface
      Twist tw;
      tw.velocity_m_s = Vec3(V, 0, 0);
      tw.angular_velocity_rad_s = Vec3(0, wheel.angular_speed_rad_s, 0);
      const ForceResult f = EvaluateForces(body, law, p, tw, o);
      m.force_N += f.force_N / phases;
      m.torque_N_m += f.torque_N_m / phases;
      m.active_area_m2 += f.active_area_m2 / phases;
      m.submerged_area_m2 += f.submerged_area_m2 / phases;
      m.active_elements += f.active_elements;
    }
    m.active_elements /= phases;
    return m;
  };
  // The lowest point of a grousered wheel is below the rim: start the
  // bracket where nothing touches.
  double zmin = 0.0;
  for (const Vec3& v : body.mesh.vertices) zmin = std::min(zmin, -std::hypot(v.x(), v.z()));
  const double h_touch = R + zmin;  // <= 0: rim sinkage at which the lowest blade tip touches
  SinkageResult r = SolveSinkage(
      [&](double h) { return mean_at(h + h_touch).force_N.z(); }, load_N, 0.02 * R, 20.0 * R,
      "wheel sinkage");
  r.sinkage_m += h_touch;
  r.reference_z_m = o.surface_z_m + R - r.sinkage_m;
  r.forces = mean_at(r.sinkage_m);
  return r;
}

}  // namespace grft::rft3d
