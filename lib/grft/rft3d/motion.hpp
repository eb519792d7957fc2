// Prescribed trajectories and quasi-static equilibria for the 3D RFT.
//
// Rate independence (granular RFT forces do not depend on speed) makes
// every trajectory a sequence of independent force evaluations at the poses
// and twists the motion prescribes; time enters only as a parameter.
//
//  * WheelRolling: a wheel (axle along the body y axis, lab y) whose axle
//    moves along +x at height z_axle with angular speed Ω about +y (a
//    point at the bottom moves backward): forward speed V = (1 − s) Ω R,
//    slip s = 1 − V/(ΩR) (s = 0 rolling, s = 1 spinning in place).
//  * LegRotation: a body rotating about a lab-y axis through the hip at a
//    constant angular speed, the hip optionally translating (the C-leg of
//    Li 2013, Fig. 4).
//  * LinearIntrusion: a body translating along a fixed direction (a plate
//    intruding along a line at angle γ).
//  * Sinkage: the depth at which a body moving straight down (a foot) or a
//    wheel rolling at a given slip carries a vertical load (F_z = load),
//    by a bracketed root find on the axle/reference height.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "grft/core/schema.hpp"
#include "grft/core/units.hpp"
#include "grft/rft3d/rft3d.hpp"

namespace grft::rft3d {

/// One step of a trajectory.
struct TrajectorySample {
  double time_s = 0.0;
  double angle_rad = 0.0;  ///< body rotation about lab y since the start
  Pose pose;
  Twist twist;
  ForceResult forces;      ///< (no per-element detail)
};

struct Trajectory {
  std::string description;
  std::vector<TrajectorySample> samples;
};

struct WheelRolling {
  double radius_m = 0.1;        ///< R in the slip definition (rim radius)
  double axle_z_m = 0.05;       ///< axle height (surface at EvaluateOptions::surface_z_m)
  double angular_speed_rad_s = 1.0;  ///< Ω > 0
  double slip = 0.0;            ///< s ∈ [−1, 1]
  double duration_s = 1.0;
  int steps = 1000;             ///< samples at t = k·duration/steps, k = 0..steps−1
  double start_angle_rad = 0.0;

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("radius_m", radius_m, Doc("rim radius R of the slip definition [m]").Range(0, 1e6));
    a.Visit("axle_z_m", axle_z_m, Doc("axle height [m]").Range(-1e6, 1e6));
    a.Visit("angular_speed_rad_s", angular_speed_rad_s, Doc("Omega about +y (> 0) [rad/s]").Range(0, 1e6));
    a.Visit("slip", slip, Doc("s = 1 - V/(Omega R)").Range(-1, 1));
    a.Visit("duration_s", duration_s, Doc("trajectory length [s]").Range(0, 1e9));
    a.Visit("steps", steps, Doc("samples").Range(1, 1e7));
    a.Visit("start_angle_rad", start_angle_rad, Doc("wheel rotation at t = 0 [rad]"));
  }
  bool IsValid(std::string* error) const;
};

struct LegRotation {
  Vec3 hip_m = Vec3::Zero();    ///< hip position at t = 0
  Vec3 hip_velocity_m_s = Vec3::Zero();
  double angular_speed_rad_s = 1.0;  ///< about +y (≠ 0)
  double start_angle_rad = 0.0;      ///< body rotation about +y at t = 0
  double sweep_rad = kPi;            ///< total rotation (same sign as the speed)
  int steps = 100;

  /// The scalar fields (the hip's position and velocity are vectors).
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("angular_speed_rad_s", angular_speed_rad_s, Doc("about +y, non-zero [rad/s]").Range(-1e6, 1e6));
    a.Visit("start_angle_rad", start_angle_rad, Doc("body rotation about +y at the start [rad]"));
    a.Visit("sweep_rad", sweep_rad, Doc("total rotation, of the angular speed's sign [rad]"));
    a.Visit("steps", steps, Doc("samples").Range(2, 1e7));
  }
  bool IsValid(std::string* error) const;
};

struct LinearIntrusion {
  Pose start;                   ///< pose at t = 0
  Vec3 direction = -Vec3::UnitZ();  ///< unit direction of motion
  double speed_m_s = 0.01;
  double distance_m = 0.05;
  int steps = 100;

  /// The scalar fields (the start pose and direction are vectors).
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("speed_m_s", speed_m_s, Doc("speed (rate-independent; sets the time axis) [m/s]").Range(0, 1e6));
    a.Visit("distance_m", distance_m, Doc("distance travelled [m]").Range(0, 1e6));
    a.Visit("steps", steps, Doc("samples").Range(2, 1e7));
  }
  bool IsValid(std::string* error) const;
};

Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const WheelRolling& motion,
               const EvaluateOptions& options);
Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const LegRotation& motion,
               const EvaluateOptions& options);
Trajectory RunTrajectory(const Body& body, const ElementLaw& law, const LinearIntrusion& motion,
               const EvaluateOptions& options);

/// Mean force and torque over the trajectory's samples.
ForceResult MeanForces(const Trajectory& t);

struct SinkageResult {
  bool converged = false;
  std::string message;
  double reference_z_m = 0.0;   ///< the body's reference point (axle) height at equilibrium
  double sinkage_m = 0.0;       ///< depth of the body's lowest point below the surface
  ForceResult forces;           ///< at equilibrium (wheel: mean over one phase sweep)
  int evaluations = 0;
};

/// A body at orientation `orientation` pushed straight down (quasi-static,
/// velocity −z) until F_z = load_N. Throws grft::Error when the load cannot
/// be carried within a sinkage of 20 times the body's largest extent.
SinkageResult FootSinkage(const Body& body, const ElementLaw& law,
                          const Eigen::Matrix3d& orientation, double load_N,
                          const EvaluateOptions& options);

/// A wheel rolling at the slip and speed of `wheel` (its axle_z_m ignored)
/// carrying load_N: F_z averaged over `phases` rotation angles spanning
/// 2π / max(1, grousers) equals the load.
SinkageResult WheelSinkage(const Body& body, const ElementLaw& law, const WheelRolling& wheel,
                           int grousers, int phases, double load_N,
                           const EvaluateOptions& options);

}  // namespace grft::rft3d
