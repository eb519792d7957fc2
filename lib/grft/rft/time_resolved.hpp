// Time-resolved, quasi-static resistive force theory of a finite swimmer
// with lateral and yaw recoil (thesis Ch. II force laws, Eq. 10-13, applied
// to the finite bodies of Ch. III, Eq. 31-32).
//
// Model. The body is a chain of rigid links whose shape in its own frame B
// is prescribed (kinematics/body_shape.hpp). At each instant the rigid-body
// velocity of B, (v_x, v_y, ω) in B's axes, is the one for which the net
// granular force and torque on body and head vanish — inertia is neglected,
// as the thesis justifies below about 4 Hz (Sec. 3.5.3) and as in the
// cycle-averaged model (Sec. 2.1). Each force point of weight ds feels
//
//   f = −h ds [P⊥(ψ) sgn(u·n̂) n̂ + P∥(ψ) sgn(u·t̂) t̂] · thrust factors,
//
// the element law of rft/cycle_averaged.hpp (Eq. 5 in vector form), at its
// own lab velocity u = v + ω ẑ×r + ṙ_shape and angle of attack ψ (Eq. 4);
// the head cap (HeadModel::FLAT) feels the end-cap forces of the law at the
// head tip, along and across the head link's axis (Eq. 7); HeadModel::CYLINDER
// puts the whole measured cylinder's Eq. 11 forces there instead. The 3 × 3
// system R(v_x, v_y, ω) = (F_x, F_y, M_z) = 0 is continuous but not smooth
// (kinks where ψ = 0 and where sgn changes); it is solved by Newton's method
// with an analytic Jacobian (the law is tabulated with its derivative, see
// ElementLaw), a trust region, a backtracking line search on ½|R|², a
// Levenberg-Marquardt fallback when a Newton step fails, restarts, and
// continuation in the rest speed and the head force (docs/swim.md). Half a
// cycle is solved and mirrored (SwimOptions::use_symmetry).
//
// Why the motion is periodic at once. The medium is homogeneous and
// isotropic and the forces depend only on velocities, so the solution
// (v_x, v_y, ω) in B depends only on the shape and its rate: it is periodic
// from the first step. The lab pose, the integral of B's velocity, is then a
// fixed rigid displacement per cycle; for the mirror-symmetric waves here
// the net rotation per cycle vanishes and the swimmer moves on a straight
// line. SwimOptions::cycles re-solves each cycle (warm-started from the
// previous one) and reports the largest change as `periodicity_error`.
//
// Outputs: speed per cycle and η, yaw and lateral amplitude, the trajectory
// of chosen body points (Fig. 30), joint torques (moment about the joint of
// all forces on the head side, Sec. 3.4.6), actuator power τ·(joint angular
// velocity) (Sec. 3.4.7), dissipated power −Σ f·u (Fig. 35B) and the
// mechanical cost of transport, mean power / mean speed (Sec. 3.4.8). For a
// chain of rigid links in force and torque balance the two powers are equal
// at every instant (virtual work), which the tests check.
//
// Approximations: quasi-static; forces from the steady-state drag laws with
// no history (the "transient weakening" of Sec. 3.5.2 is only available as
// the constant body-force scale, SwimOptions::body_force); no interaction between elements; the head
// is the reference cap of the law (or, `cylinder`, the whole Eq. 11
// cylinder) times head_scale.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "grft/forcelaw/force_law.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace grft::rft {

/// A force law tabulated with its derivative, for fast and allocation-free
/// evaluation with an exact Jacobian of the interpolant.
/// P(ψ, |u|) = |u|ⁿ p(ψ) with n = 1 for the viscous law (Eq. 10) and n = 0
/// for the granular laws (Eq. 12, 13). p is tabulated in the variable
/// x = |u_n| / (|u_n| + |u_t|) = tan ψ / (1 + tan ψ) ∈ [0, 1], which needs no
/// atan2 per evaluation, as a cubic Hermite interpolant on `intervals`
/// uniform intervals with node slopes from central differences of the law
/// (relative error ~1e-13 at 2048 intervals; tested).
class ElementLaw {
 public:
  /// @throws grft::Error if the law is not of the form |u|ⁿ p(ψ), or is
  /// not dissipative (forcelaw::NonDissipativeReason).
  explicit ElementLaw(const forcelaw::ForceLaw& law, int intervals = 2048);

  const forcelaw::ForceLaw& law() const { return law_; }
  bool has_head_cap() const { return law_.has_head_cap(); }
  int speed_exponent() const { return n_; }

  /// Body stresses {P⊥, P∥} [Pa] at unit speed and their ψ-derivatives.
  void Body(double psi, forcelaw::Components<double>* p, forcelaw::Components<double>* dp) const;
  /// Head-cap forces {across, along} [N] at unit speed and ψ-derivatives.
  void Cap(double psi, forcelaw::Components<double>* p, forcelaw::Components<double>* dp) const;
  /// eq12: whole-cylinder forces {F⊥ᵀ, F∥ᵀ} [N] of Eq. 11 (the `cylinder`
  /// head; ForceLaw::CylinderTotalForce) and ψ-derivatives; zero otherwise.
  void Cylinder(double psi, forcelaw::Components<double>* p, forcelaw::Components<double>* dp) const;

  /// Which table a lookup reads.
  enum class Part { BODY, CAP, CYLINDER };
  /// The same in the variable x (derivatives with respect to x).
  void LookupX(Part part, double x, forcelaw::Components<double>* p,
               forcelaw::Components<double>* dp) const {
    const Node* t = part == Part::BODY ? body_.data()
                    : part == Part::CAP ? cap_.data()
                                        : cylinder_.data();
    const double u = x * intervals_;
    int j = static_cast<int>(u);
    j = j < 0 ? 0 : (j >= intervals_ ? intervals_ - 1 : j);
    const double s = u - j, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = 3 * s2 - 2 * s3,
                 h11 = s3 - s2;
    const double d00 = 6 * (s2 - s), d10 = 3 * s2 - 4 * s + 1, d11 = 3 * s2 - 2 * s;
    const Node& a = t[j];
    const Node& b = t[j + 1];
    p->perp = h00 * a.perp + h10 * a.dperp + h01 * b.perp + h11 * b.dperp;
    p->par = h00 * a.par + h10 * a.dpar + h01 * b.par + h11 * b.dpar;
    dp->perp = (d00 * (a.perp - b.perp) + d10 * a.dperp + d11 * b.dperp) * intervals_;
    dp->par = (d00 * (a.par - b.par) + d10 * a.dpar + d11 * b.dpar) * intervals_;
  }

 private:
  struct Node {
    double perp, dperp, par, dpar;  // values and slopes × interval width
  };
  forcelaw::ForceLaw law_;
  int n_ = 0;
  int intervals_ = 0;
  std::vector<Node> body_, cap_, cylinder_;
};

/// What the body's rigid motion may do.
enum class Recoil {
  FREE,  ///< v_x, v_y, ω from force and torque balance (the physical swimmer)
  NONE,  ///< v_y = ω = 0 in B, only F_x balanced: the no-recoil assumption of
         ///< the cycle-averaged model (Sec. 2.1), for comparison
};
inline constexpr EnumTable<Recoil, 2> kRecoilNames{{{{Recoil::FREE, "free"}, {Recoil::NONE, "none"}}}};
constexpr const auto& EnumNames(Recoil) { return kRecoilNames; }

struct SwimOptions {
  /// NONE, FLAT (the cap at the head tip, normal along the head link),
  /// BLOCK (the cap scaled to the robot's block head) or CYLINDER (the
  /// whole Eq. 11 cylinder's axial force there; eq12 laws). FLAT_CONSTANT
  /// and CYLINDER_CONSTANT are cycle-averaged constructs and are rejected.
  HeadModel head = HeadModel::NONE;
  /// Multiplies the head's forces, in [0, 1000].
  double head_scale = 1.0;
  /// Scales the force on the body points (0.5: the transient weakening of
  /// Sec. 2.4.1 / 3.5.2): P⊥ and P∥ (ELEMENT_FORCE, the default) or P⊥ only
  /// (NORMAL_FORCE); the head cap is not scaled. Scale in [0, 1000].
  BodyForceScale body_force;
  /// h, height of the body's longitudinal section [m], in (0, 100].
  double body_height_m = 0.016;
  /// f [Hz], in (0, 1000]. Granular forces do not depend on it; velocities,
  /// powers (∝ f) and the viscous forces (∝ f) do.
  double frequency_hz = 1.0;
  /// Time steps per cycle, in [4, 100000].
  int steps_per_cycle = 100;
  /// Cycles to integrate, in [1, 1000]; results are from the last one.
  int cycles = 1;
  Recoil recoil = Recoil::FREE;
  /// Solve half a cycle and mirror it: every BodyShape wave at τ + ½ is the
  /// mirror image of itself at τ, so the solution is (v_x, −v_y, −ω) there.
  /// Exact (tested against the full solve); used when steps_per_cycle is even.
  bool use_symmetry = true;
  /// Newton stops when max(|F_x|, |F_y|, |M_z|/(L/2)) <= residual_tol × Σ|f|,
  /// in [1e-15, 1e-3]. When no step reduces the residual any more (the
  /// rounding floor, reached at a point at rest), an instant within
  /// 100 × residual_tol still counts as converged.
  double residual_tol = 1e-12;
  int max_newton_iterations = 60;  ///< per instant, in [1, 10000]
  /// Rest speed of the speed-independent (granular) laws, as a fraction of
  /// f L, in [0, 0.01]. Their force jumps at u = 0, so an instant may need a
  /// point at rest carrying part of its full force (as static friction
  /// does); below this speed the force is ramped linearly from zero, which
  /// makes the balance continuous so a root always exists. Only such
  /// "stuck" points see the ramp.
  double rest_speed = 1e-4;
  /// Initial pose of B in the lab: position [m] and heading [rad].
  double initial_x_m = 0, initial_y_m = 0, initial_heading_rad = 0;
  /// Keep per-step history, trajectories and the lateral RMS along the body
  /// (off for optimizers: then the solve allocates nothing per step).
  bool record_history = true;
  /// Body points whose lab trajectories are recorded, as fractions of L from
  /// the head (Fig. 30 uses 16%, 42%, 75%), each in [0, 1].
  std::vector<double> tracked_points = {0.16, 0.42, 0.75};

  bool IsValid(std::string* error) const;
};

enum class SwimStatus {
  NOT_SOLVED,     ///< Swim was not called
  CONVERGED,      ///< every instant met residual_tol
  NOT_CONVERGED,  ///< some instant did not (see max_residual, message)
};
inline constexpr EnumTable<SwimStatus, 3> kSwimStatusNames{
    {{{SwimStatus::NOT_SOLVED, "NOT_SOLVED"},
      {SwimStatus::CONVERGED, "CONVERGED"},
      {SwimStatus::NOT_CONVERGED, "NOT_CONVERGED"}}}};
constexpr const auto& EnumNames(SwimStatus) { return kSwimStatusNames; }

/// One time step of the solution (last cycle and earlier, in order).
struct SwimStep {
  double time_s = 0;
  double x_m = 0, y_m = 0, heading_rad = 0;  ///< pose of B in the lab
  double vx_m_s = 0, vy_m_s = 0;             ///< velocity of B's origin, in B's axes
  double omega_rad_s = 0;
  double actuator_power_W = 0;   ///< Σ τ_j (θ̇_j − θ̇_{j+1})
  double dissipated_power_W = 0; ///< −Σ f·u, body and head
  double head_force_x_N = 0, head_force_y_N = 0;  ///< head-cap force, in B's axes
  double residual = 0;           ///< relative, see SwimOptions::residual_tol
  int iterations = 0;
};

struct SwimResult {
  SwimStatus status = SwimStatus::NOT_SOLVED;
  std::string message = "Swim was not called";
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // Motion over the last cycle.
  // Signed: > 0 head first, < 0 when the body travels tail first (the
  // displacement against its mean heading).
  double speed_per_cycle = kNaN;    ///< ± displacement per cycle / L (Eq. 14)
  double wave_efficiency = kNaN;    ///< η = ± displacement per cycle / λ
  double mean_speed_m_s = kNaN;     ///< ± displacement per cycle × f
  double wavelength_m = kNaN;       ///< λ of the shape (BodyShape::wavelength_m)
  double yaw_amplitude_deg = kNaN;  ///< (max − min)/2 of B's heading (mean link angle)
  /// (max − min)/2 of the heading of the wave's axis (the construction
  /// frame of the shape, in which the prescribed wave is symmetric): the
  /// body's mean angle relative to that axis oscillates for non-integer ξ.
  double wave_axis_yaw_amplitude_deg = kNaN;
  double lateral_amplitude = kNaN;  ///< (max − min)/2 of B's origin across the travel direction, / L
  double lateral_amplitude_m = kNaN;
  double rotation_per_cycle_deg = kNaN;  ///< net heading change per cycle (0 for symmetric gaits)
  double travel_direction_deg = kNaN;    ///< travel direction − mean heading
  // Power (cycle means) and cost of transport.
  double actuator_power_W = kNaN;
  double dissipated_power_W = kNaN;
  double head_power_W = kNaN;            ///< dissipated at the head cap
  double cost_of_transport_J_per_m = kNaN;  ///< actuator power / mean speed; +inf unless speed > 0
  double peak_joint_torque_Nm = kNaN;
  double max_joint_angle_deg = kNaN;
  // Solver diagnostics.
  double max_residual = kNaN;        ///< largest relative residual over all instants
  double periodicity_error = kNaN;   ///< max change of (v, ωL/2) between the last two cycles / max|v| (NaN for 1 cycle)
  int newton_iterations = 0;         ///< total
  int max_step_iterations = 0;
  int fallback_steps = 0;            ///< instants that needed a fallback (LM, restarts)
  /// Instants balanced only with a rest speed 10-1000 × rest_speed (a point
  /// nearly at rest; see SwimOptions::rest_speed).
  int widened_rest_steps = 0;

  // Along the body (last cycle).
  std::vector<double> joint_position;      ///< fraction of L from the head
  std::vector<char> joint_driven;
  std::vector<double> joint_torque_rms_Nm; ///< τ_RMS (Fig. 34B)
  std::vector<double> joint_power_W;       ///< mean actuator power per joint (Fig. 35A)
  std::vector<double> point_position;      ///< force points, fraction of L
  std::vector<double> point_power_W;       ///< mean dissipated power per point (Fig. 35B)
  std::vector<double> lateral_rms;         ///< RMS lateral excursion of each point / L (Fig. 31); history only

  // History (record_history): every step of every cycle, plus tracked points.
  std::vector<SwimStep> history;
  /// Force on every force point [N], in B's axes, [step][point] (the head
  /// cap is in SwimStep).
  std::vector<std::vector<double>> point_force_x_N, point_force_y_N;
  std::vector<double> tracked_points;
  std::vector<std::vector<double>> tracked_x_m, tracked_y_m;  ///< [point][step]

  bool IsUsable() const { return status == SwimStatus::CONVERGED; }
  std::string BriefReport() const;
};

/// Reusable buffers; one per thread. Swim resizes it on first use for a
/// shape and then does not allocate for shapes of the same size.
struct SwimWorkspace {
  kinematics::ShapeState shape;
  std::vector<double> fx, fy, ux, uy;        // per point
  std::vector<double> torque_sum2, power_sum, point_power_sum;
  std::vector<double> vx, vy, om, frame;     // per step of the previous cycle
  std::vector<double> pose_x, pose_y, pose_heading;  // lab pose at each step of the cycle
};

/// Runs the swimmer. Never throws for non-convergence (see status).
/// @throws grft::Error for invalid options, or a head model the law lacks.
SwimResult Swim(const ElementLaw& law, const kinematics::BodyShape& shape,
                const SwimOptions& options, SwimWorkspace* workspace = nullptr);
/// Convenience: tabulates the law and builds the shape.
SwimResult Swim(const forcelaw::ForceLaw& law, const kinematics::BodyShapeOptions& shape,
                const SwimOptions& options);

/// The net force and torque on the body at one instant for a given rigid
/// velocity (v_x, v_y [m/s], ω [rad/s] in B), evaluated with the exact law
/// (ForceLaw::BodyStress, no table) — an independent check of a solution.
struct BalanceCheck {
  double fx_N = 0, fy_N = 0, mz_Nm = 0;
  double force_scale_N = 0;  ///< Σ |f| over points and head
};
BalanceCheck CheckBalance(const forcelaw::ForceLaw& law, const kinematics::BodyShape& shape,
                          const SwimOptions& options, double tau, double vx, double vy,
                          double omega);

}  // namespace grft::rft
