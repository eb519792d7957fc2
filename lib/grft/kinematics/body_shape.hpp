// Body shapes of a finite undulatory swimmer as chains of rigid links, in the
// body frame, at any time (thesis Eq. 1, 31, 32; Sec. 3.3).
//
// Three shapes:
//
//  * SINUSOID — the continuous body of Chapter II: every snapshot is a piece
//    of arc length L of the sinusoid y = A sin(2πx/λ) of Eq. 1, carrying ξ
//    periods; the wave travels from head to tail at one arc-wavelength Λ per
//    cycle. It is prescribed by the TANGENT ANGLE as a function of arc length:
//        θ(s, τ) = atan(a cos φ),   S(φ)/Λ = τ − ξ s/L,   a = 2πA/λ,
//    where S(φ) = (λ/2π)∫_0^φ √(1 + a² cos² u) du is the sinusoid's own arc
//    length and τ = f t the time in cycles. Why tangent angle, not curvature:
//    a free swimmer absorbs any rigid rotation, so prescribing κ = ∂θ/∂s is
//    the same shape up to the integration constant; prescribing θ through
//    the exact arc-length map keeps each snapshot exactly on the sinusoid of
//    Eq. 1 with the user's A/λ, keeps the body inextensible for every ξ
//    (a fixed x-extent would not, for non-integer ξ), and reduces, for
//    integer ξ and no recoil, to the cycle-averaged model's inextensible
//    kinematics. The body is discretised as `elements` equal straight links
//    whose angles are θ at the link midpoints (midpoint rule, O(ds²)).
//
//  * SEGMENTED_EQ31 — the animal model of Sec. 3.3: N rigid segments whose
//    relative angles follow Eq. 31, β_i = atan[a cos(2πx_{i+1}/λ + 2πft)] −
//    atan[a cos(2πx_i/λ + 2πft)], with x_i = −(i + ½)ξλ/N the segment
//    positions of a straight body of projected length ξλ (head at x = 0).
//    Equivalently, link i has tangent angle atan(a cos(2π(τ − ξ(i+½)/N))):
//    the sinusoid's slope sampled uniformly in arc length instead of in x,
//    so the shape is close to, but not exactly, a sinusoid.
//
//  * ROBOT_EQ32 — the robot of Sec. 3.3 / Fig. 23: `robot_elements` (49)
//    equal elements joined by M = 48 actuators, built as N segments: the
//    N − 1 actuators M k/(N − 1), k = 1..N − 1 (actuator 1 next to the head),
//    are driven with Eq. 32, β_k = β₀ ξ sin(2πξk/(N − 1) − 2πft), the others
//    held straight, so the head's N − 1 segments of M/(N − 1) elements carry
//    the wave and the last element trails as a stub. The thesis's "7-segment"
//    robot drives every 8th actuator (Fig. 23D): N = 7, six driven joints.
//    N − 1 must divide M (the segments are equal, Sec. 3.3: "straight
//    segment of length 48/N cm" for the N driven actuators of Eq. 32).
//    The wave spans the driven length L M/(M + 1), so Λ = L M/((M + 1) ξ).
//    β₀ is given, or chosen so that the tangent-angle amplitude
//    θ_m = β₀ξ / (2 sin(πξ/(N − 1))) of the discrete wave equals that of the
//    continuous serpenoid θ(s) = θ_m cos(2πs/Λ) with the requested A/λ:
//        A/λ = H₀(θ_m) / (4 J₀(θ_m)),  λ = Λ J₀(θ_m)
//    (H₀ Struve, J₀ Bessel; docs/swim.md derives both).
//
// Frames and conventions. Links are numbered from the head (0) to the tail;
// the unit tangent t̂ = (cos θ, sin θ) points toward the head (forward),
// n̂ = ẑ × t̂. The body frame B has its origin at the centroid of the links
// (all of equal length) and its x axis at the mean link angle, so the
// body's yaw in the lab is the orientation of B. Velocities are derivatives
// with respect to τ (per cycle); multiply by f for SI.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::kinematics {

enum class BodyKind {
  SINUSOID,        ///< continuous sinusoid by arc length (Eq. 1)
  SEGMENTED_EQ31,  ///< N rigid segments, Eq. 31
  ROBOT_EQ32,      ///< robot: 49 elements, N segments (N − 1 driven actuators), Eq. 32
};
inline constexpr EnumTable<BodyKind, 3> kBodyKindNames{{{{BodyKind::SINUSOID, "sinusoid"},
                                                        {BodyKind::SEGMENTED_EQ31, "segmented"},
                                                        {BodyKind::ROBOT_EQ32, "robot"}}}};
constexpr const auto& EnumNames(BodyKind) { return kBodyKindNames; }

struct BodyShapeOptions {
  BodyKind kind = BodyKind::SINUSOID;
  /// A/λ, in [kMinAmplitudeRatio, kMaxAmplitudeRatio] (sinusoid.hpp);
  /// ROBOT: A/λ of the equivalent continuous serpenoid, at most
  /// SerpenoidMaxAmplitudeRatio(); ignored when joint_amplitude_rad is set.
  double amplitude_ratio = 0.2;
  /// ξ, wavelengths along the body, in [0.05, 20].
  double periods = 1.0;
  /// L, arc length [m].
  double body_length_m = 0.12;
  /// Force points along the body (approximate total): SINUSOID: number of
  /// links; SEGMENTED: each segment gets ceil(elements/N) points; ROBOT:
  /// each element gets max(1, round(elements/robot_elements)). In [2, 5000].
  int elements = 60;
  /// N: SEGMENTED: number of segments, in [2, 1000]; ROBOT: number of
  /// segments, N − 1 driven actuators, with N − 1 dividing robot_elements − 1
  /// (49 elements: N = 2, 3, 4, 5, 7, 9, 13, 17, 25, 49).
  int segments = 7;
  /// ROBOT: elements of the robot (actuators = robot_elements − 1), in [3, 1000].
  int robot_elements = 49;
  /// ROBOT: β₀ of Eq. 32 [rad]; NaN = from amplitude_ratio (see above).
  double joint_amplitude_rad = std::numeric_limits<double>::quiet_NaN();

  bool IsValid(std::string* error) const;
};

/// One point of force quadrature (a link or part of one), in frame B.
struct ShapePoint {
  double x, y;    ///< position [m]
  double tx, ty;  ///< unit tangent (toward the head)
  double vx, vy;  ///< velocity in B [m/cycle]
};

/// The shape at one instant in frame B. Sized by BodyShape::Prepare; reused
/// without allocation by BodyShape::Evaluate.
struct ShapeState {
  double tau = 0;                   ///< time [cycles]
  std::vector<double> link_angle;   ///< θ_m in B [rad], m = 0..links-1
  std::vector<double> link_rate;    ///< dθ_m/dτ [rad/cycle]
  std::vector<double> joint_x, joint_y;    ///< link ends p_m in B [m], m = 0..links (0 = head tip)
  std::vector<double> joint_vx, joint_vy;  ///< dp_m/dτ in B [m/cycle]
  std::vector<ShapePoint> points;   ///< force points, from head to tail
  ShapePoint head;                  ///< the head tip (cap centre) and its tangent
  double frame_angle = 0;           ///< orientation of B relative to the wave's axis [rad]
  double frame_rate = 0;            ///< its rate [rad/cycle]
};

class BodyShape {
 public:
  /// @throws grft::Error for invalid options (message from IsValid).
  explicit BodyShape(const BodyShapeOptions& options);

  const BodyShapeOptions& options() const { return opt_; }
  int links() const { return links_; }
  int points() const { return links_ * points_per_link_; }
  int points_per_link() const { return points_per_link_; }
  double link_length_m() const { return link_length_; }
  /// Internal joints are j = 0..links-2, between link j and link j+1.
  int joints() const { return links_ - 1; }
  /// Whether joint j is actuated (SINUSOID, SEGMENTED: all; ROBOT: driven ones).
  bool joint_driven(int j) const { return driven_[j] != 0; }
  /// Arc position of joint j from the head, as a fraction of L.
  double joint_position(int j) const { return (j + 1.0) / links_; }
  /// Arc position of force point i from the head, as a fraction of L.
  double point_position(int i) const { return (i + 0.5) / points(); }
  /// Wavelength λ [m] that defines η = v/(fλ): the sinusoid's λ (SINUSOID,
  /// SEGMENTED) or the equivalent serpenoid's over the driven span (ROBOT).
  double wavelength_m() const { return wavelength_; }
  double amplitude_m() const { return opt_.amplitude_ratio * wavelength_; }
  /// ROBOT: β₀ [rad] (given or derived); NaN otherwise.
  double joint_amplitude_rad() const { return beta0_; }
  /// ROBOT: the arc length that carries the wave, L M/(M + 1) [m] (the
  /// head's N − 1 segments); L otherwise.
  double wave_span_m() const { return wave_span_; }
  /// Largest |β_j| over all joints at `samples` instants of one cycle [rad]
  /// (costs samples × links evaluations; the solver reports it for free).
  double MaxJointAngle(int samples = 256) const;

  /// Sizes a state for this shape (allocates).
  void Prepare(ShapeState* state) const;
  /// The shape at time τ [cycles]; `state` must have been prepared.
  void Evaluate(double tau, ShapeState* state) const;
  /// Position and B-frame velocity of the body point at arc fraction u ∈ [0, 1]
  /// from the head, from an evaluated state.
  ShapePoint PointAt(const ShapeState& state, double u) const;

  /// Link angles θ_m(τ) and rates in the construction frame, whose x axis
  /// is the axis of the prescribed wave (before the rotation to B),
  /// m = 0..links-1; `angle` and `rate` must hold links().
  void LinkAngles(double tau, double* angle, double* rate) const;

 private:
  double InversePhase(double sigma, double* dphi_dsigma) const;

  BodyShapeOptions opt_;
  int links_ = 0;
  int points_per_link_ = 1;
  double link_length_ = 0;
  double slope_ = 0;       // a = 2πA/λ
  double q_ = 1;           // Λ/λ
  double wavelength_ = 0;
  double wave_span_ = 0;
  double beta0_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<char> driven_;
  std::vector<int> robot_wave_index_;  // ROBOT: k for driven joint j, else 0
  int robot_joints_ = 0;               // ROBOT: N − 1 driven actuators
  // SINUSOID arc-phase table: σ̂_j = S(φ_j)/Λ at φ_j = 2πj/K, and a uniform
  // index into it for O(1) lookup.
  std::vector<double> table_sigma_, table_slope_;
  std::vector<int> table_index_;
};

/// A/λ of the continuous serpenoid θ(s) = θ_m cos(2πs/Λ): H₀(θ_m)/(4 J₀(θ_m)).
double SerpenoidAmplitudeRatio(double theta_m);
/// Its Λ/λ = 1/J₀(θ_m).
double SerpenoidArcLengthPerWavelength(double theta_m);
/// The largest tangent-angle amplitude θ_m of the robot's serpenoid [rad]:
/// J₀ vanishes at 2.405, where the wave has no wavelength left.
inline constexpr double kSerpenoidMaxAngleAmplitude = 2.35;
/// A/λ of the serpenoid at kSerpenoidMaxAngleAmplitude (≈ 6.6): the
/// robot body's largest amplitude ratio.
double SerpenoidMaxAmplitudeRatio();
/// θ_m ∈ [0, kSerpenoidMaxAngleAmplitude) for a given A/λ ∈ [0,
/// SerpenoidMaxAmplitudeRatio()] (inverse of the above).
double SerpenoidAngleAmplitude(double amplitude_ratio);

/// The robot segment counts N for `robot_elements` elements: those with
/// N − 1 dividing robot_elements − 1, ascending (49: 2, 3, 4, 5, 7, 9, 13,
/// 17, 25, 49).
std::vector<int> RobotSegmentCounts(int robot_elements);

}  // namespace grft::kinematics
