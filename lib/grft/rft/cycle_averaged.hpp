// Cycle-averaged resistive force theory of an undulatory sand-swimmer
// (thesis Sec. 2.2, Eq. 5-9, 14).
//
// A body of arc length L carries ξ periods of the traveling sinusoid of
// Eq. 1 and moves at v_x = η v_w in +x. Each element feels the force of an
// empirical law (forcelaw/) at its angle of attack ψ (Eq. 4); the head, if
// any, feels the end-cap force or the whole Eq. 11 cylinder's axial force
// (Eq. 7-8; HeadModel). The mean forward force, Eq. 9
// summed over ξ wavelengths,
//
//   F̄_x(η) = ξ h ∫_0^λ f_x(ψ, θ) √(1 + tan²θ) dx + F̄_hx,
//
// vanishes at the swimming speed; η is its root in [0, 1] (a Newton
// iteration safeguarded by that bracket, with dF̄_x/dη from a dual-number
// pass of the same quadrature; TOMS 748 for a StressFunction; not a simplex;
// docs/models.md, "The solver"). The element force per unit arc length is, in vector
// form (docs/models.md),
//
//   f = −h [P⊥(ψ) sgn(u·n̂) n̂ + P∥(ψ) sgn(u·t̂) t̂],
//
// which is Eq. 5 with |sin θ| (as in Eq. 21); Eq. 5 read with a signed
// sin θ gives zero thrust over a cycle.
//
// Approximation: quasi-static, no lateral or yaw recoil of the body, no
// interaction between elements (Sec. 2.1).
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/forcelaw/force_law.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {

/// The head's drag (Eq. 7-8; docs/models.md, "Head models"). The thesis
/// bounds η by FH and NH (Sec. 2.4.1) without saying which surface its FH
/// head is; its F⊥ᵀ, F∥ᵀ in Eq. 7 carry the notation of the *total*
/// measured cylinder forces of Eq. 11. Two readings are offered:
///  * the cap (FLAT, FLAT_CONSTANT, the default FH): the end cap alone, the
///    surface Sec. 2.3.1 separates out for the head;
///  * the whole measured cylinder (CYLINDER, CYLINDER_CONSTANT; eq12 laws
///    only): the axial force F∥ᵀ of Eq. 11 on the 4 cm cylinder of Fig. 8 /
///    Fig. 20 (sidewall 2lr plus cap πr²), which reproduces the thesis's
///    0.4 ≤ η ≤ 0.65 for the sandfish in 0.3 mm glass (docs/validation.md §1).
///    Its F⊥ᵀ enters Eq. 7 as F⊥ᵀ sin θ, whose cycle mean (Eq. 8) is zero
///    with a signed sin θ; it is left out (as a resistive vector force the
///    sidewall's F⊥ᵀ would be 4 cm more body, making thrust, not drag).
/// BLOCK is the robot's square block head (Sec. 4.6, Fig. 48A: 5 cm high,
/// 27.5 cm² frontal area): the law's end-cap forces scaled from the
/// reference cap's area to 27.5 cm², following θ as FLAT does.
enum class HeadModel {
  NONE,               ///< NH: no head drag
  FLAT,               ///< FH: the end cap, normal along the body axis at the head,
                      ///< following θ, time-averaged as in Eq. 8
  FLAT_CONSTANT,      ///< the cap always face-on at its maximum drag
  CYLINDER,           ///< the whole Eq. 11 cylinder's axial force −F∥ᵀ(ψ) t̂, axis
                      ///< following θ, averaged as in Eq. 8
  CYLINDER_CONSTANT,  ///< the whole Eq. 11 cylinder always face-on: −F∥ᵀ(ψ = 0)
  BLOCK,              ///< the robot's block head: the cap scaled to 27.5 cm², following θ
};
inline constexpr EnumTable<HeadModel, 6> kHeadModelNames{
    {{{HeadModel::NONE, "none"},
      {HeadModel::FLAT, "flat"},
      {HeadModel::FLAT_CONSTANT, "flat-constant"},
      {HeadModel::CYLINDER, "cylinder"},
      {HeadModel::CYLINDER_CONSTANT, "cylinder-constant"},
      {HeadModel::BLOCK, "block"}}}};
constexpr const auto& EnumNames(HeadModel) { return kHeadModelNames; }
/// "none" | "flat" | "flat-constant" | "cylinder" | "cylinder-constant" |
/// "block" (EnumName; kept for its many callers).
inline std::string HeadModelToString(HeadModel h) { return std::string(EnumName(h)); }
/// Whether the head's drag is the whole Eq. 11 cylinder (needs an eq12 law).
constexpr bool IsCylinderHead(HeadModel h) {
  return h == HeadModel::CYLINDER || h == HeadModel::CYLINDER_CONSTANT;
}
/// Frontal area of the robot's block head (Sec. 4.6, Fig. 48A) [m²].
inline constexpr double kRobotBlockHeadAreaM2 = 27.5e-4;
/// Factor on the law's end-cap forces for a head model: the block head's
/// area over the reference cap's (ForceLaw::head_cap_area_m2) for BLOCK, 1
/// otherwise.
inline double HeadCapAreaFactor(HeadModel h, double cap_area_m2) {
  return h == HeadModel::BLOCK && cap_area_m2 > 0 ? kRobotBlockHeadAreaM2 / cap_area_m2 : 1.0;
}
/// Whether the head is always face-on (a constant backward force).
constexpr bool IsConstantHead(HeadModel h) {
  return h == HeadModel::FLAT_CONSTANT || h == HeadModel::CYLINDER_CONSTANT;
}

/// How a velocity field along the body is set.
enum class Kinematics {
  LATERAL,       ///< elements at fixed body x move only in y (the thesis, Eq. 2)
  INEXTENSIBLE,  ///< material points slide along the curve (arc length kept)
};
inline constexpr EnumTable<Kinematics, 2> kKinematicsNames{
    {{{Kinematics::LATERAL, "lateral"}, {Kinematics::INEXTENSIBLE, "inextensible"}}}};
constexpr const auto& EnumNames(Kinematics) { return kKinematicsNames; }

/// What the body-force scale multiplies (Sec. 2.4.1, 3.5.2; docs/models.md,
/// "Body-force scale"). ELEMENT_FORCE is the reading of Fig. 15's caption
/// ("the net force on each element scaled by 0.5").
enum class ThrustScaleMode {
  NORMAL_FORCE,   ///< P⊥ of body elements only
  ELEMENT_FORCE,  ///< the whole force on each body element, P⊥ and P∥ (head unscaled)
};
inline constexpr EnumTable<ThrustScaleMode, 2> kThrustScaleModeNames{
    {{{ThrustScaleMode::ELEMENT_FORCE, "element"}, {ThrustScaleMode::NORMAL_FORCE, "normal"}}}};
constexpr const auto& EnumNames(ThrustScaleMode) { return kThrustScaleModeNames; }

/// One body-force scale shared by the cycle-averaged model (Options), the
/// time-resolved model (SwimOptions) and the gait problems: the constant
/// "transient weakening" of Sec. 2.4.1 / 3.5.2 (0.5 in Fig. 15). The head
/// cap is never scaled by it (head_scale does that).
struct BodyForceScale {
  double scale = 1.0;
  ThrustScaleMode mode = ThrustScaleMode::ELEMENT_FORCE;

  /// Factor on P⊥ of a body element.
  double normal_factor() const { return scale; }
  /// Factor on P∥ of a body element.
  double parallel_factor() const { return mode == ThrustScaleMode::ELEMENT_FORCE ? scale : 1.0; }

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("thrust_scale", scale,
            schema::Doc("factor on the body force, 0.5 for the transient weakening of Sec. 2.4.1")
                .Range(0, 1000));
    a.Visit("thrust_scale_mode", mode,
            schema::Doc("what thrust_scale multiplies: element (P_perp and P_par of each body "
                        "element) | normal (P_perp only)"));
  }
};

/// The waveform and body.
struct Waveform {
  double amplitude_ratio = 0.2;  ///< A/λ, in [kMinAmplitudeRatio, kMaxAmplitudeRatio]
  double periods = 1.0;          ///< ξ, wavelengths along the body, > 0
  double body_length_m = 0.12;   ///< L, arc length
  double body_height_m = 0.016;  ///< h, height of the longitudinal section
};

struct Options {
  HeadModel head = HeadModel::NONE;
  /// Multiplies the head's forces (1 = the reference cap, or the whole
  /// cylinder for the cylinder readings).
  double head_scale = 1.0;
  /// Multiplies the body force (see BodyForceScale); 0.5 models the
  /// "transient weakening" of Sec. 2.4.1/3.5.2.
  BodyForceScale body_force;
  Kinematics kinematics = Kinematics::LATERAL;
  /// Wave speed v_w [m/s]; only the viscous law depends on it (forces ∝ v_w).
  double wave_speed_m_s = 1.0;
  /// Gauss-Legendre points per panel; the phase interval [0, π/2] is cut
  /// into panels graded geometrically toward θ = 0, where ψ changes over a
  /// phase width ~ η/a (see docs/models.md, "Quadrature").
  int points_per_panel = 14;
  /// Relative tolerance on η for the root finder.
  double rel_tol = 1e-9;
  int max_iterations = 100;

  /// Ceres-style check; false with a message naming the field and range.
  bool IsValid(std::string* error) const;
};

enum class Status {
  NOT_SOLVED,     ///< Solve was not called
  CONVERGED,      ///< root in the bracket [0, 1] found to rel_tol
  NO_THRUST,      ///< F̄_x(0) <= 0: the waveform cannot swim forward (η = 0)
  NOT_CONVERGED,  ///< iteration limit
  INVALID_INPUT,
};
inline constexpr EnumTable<Status, 5> kStatusNames{{{{Status::NOT_SOLVED, "NOT_SOLVED"},
                                                     {Status::CONVERGED, "CONVERGED"},
                                                     {Status::NO_THRUST, "NO_THRUST"},
                                                     {Status::NOT_CONVERGED, "NOT_CONVERGED"},
                                                     {Status::INVALID_INPUT, "INVALID_INPUT"}}}};
constexpr const auto& EnumNames(Status) { return kStatusNames; }

struct Result {
  Status status = Status::NOT_SOLVED;
  std::string message = "Solve was not called";
  double wave_efficiency = std::numeric_limits<double>::quiet_NaN();         ///< η = v_x/v_w
  double speed_per_cycle = std::numeric_limits<double>::quiet_NaN();         ///< ηλ/L (Eq. 14)
  double wavelength_over_length = std::numeric_limits<double>::quiet_NaN();  ///< λ/L
  double wavelength_m = std::numeric_limits<double>::quiet_NaN();
  double amplitude_m = std::numeric_limits<double>::quiet_NaN();
  /// Mean forward force components at the solution [N]: the forward part of
  /// the body's normal forces (thrust, > 0), the body's parallel-force drag
  /// (> 0 when resisting), the head's mean x force (<= 0 for drag), and the
  /// residual F̄_x = thrust − body_drag + head_force.
  double thrust_N = std::numeric_limits<double>::quiet_NaN();
  double body_drag_N = std::numeric_limits<double>::quiet_NaN();
  double head_force_N = std::numeric_limits<double>::quiet_NaN();
  double net_force_N = std::numeric_limits<double>::quiet_NaN();
  /// Root-finder iterations (Newton, or TOMS 748 for a StressFunction).
  int iterations = 0;
  /// Quadrature passes of Eq. 9, plain or dual (F̄_x and dF̄_x/dη in one).
  int force_evaluations = 0;

  bool IsUsable() const { return status == Status::CONVERGED || status == Status::NO_THRUST; }
  std::string BriefReport() const;
};

/// The mean forward force of Eq. 9 (summed over ξ wavelengths) at wave
/// efficiency η, split into its parts.
struct ForceBreakdown {
  double thrust_N = 0;     ///< Σ forward x-force of the body normal forces
  double body_drag_N = 0;  ///< −Σ x-force of the body parallel forces
  double head_N = 0;       ///< mean head x-force
  double net() const { return thrust_N - body_drag_N + head_N; }
};
ForceBreakdown MeanForwardForce(const forcelaw::ForceLaw& law, const Waveform& wave,
                                const Options& options, double wave_efficiency);

/// Solves F̄_x(η) = 0 for η ∈ [0, 1].
/// @throws grft::Error for invalid waveform or options (use IsValid first to
/// avoid the exception).
Result Solve(const forcelaw::ForceLaw& law, const Waveform& wave, const Options& options);

/// A speed-independent body-stress law given as a callable: {P⊥, P∥} [Pa]
/// at ψ ∈ [0, π/2] [rad], magnitudes as in forcelaw/laws.hpp; it has no head
/// cap. For laws that are not a forcelaw::ForceLaw, e.g. the piecewise-linear
/// region laws of Eq. 15, 19, 23 (analytic_regions.hpp). The same solver as
/// the ForceLaw overloads (one implementation of Eq. 9).
using StressFunction = std::function<forcelaw::Components<double>(double psi)>;
ForceBreakdown MeanForwardForce(const StressFunction& law, const Waveform& wave,
                                const Options& options, double wave_efficiency);
/// @throws grft::Error as Solve above, and for a head model other than NONE.
/// (A cylinder head on a law other than eq12 is refused by Solve too.)
Result Solve(const StressFunction& law, const Waveform& wave, const Options& options);

/// Checks a waveform: A/λ ∈ [kMinAmplitudeRatio, kMaxAmplitudeRatio]
/// ([0, 10]), ξ ∈ (0, 1000], L and h in (0, 100] m.
bool IsValid(const Waveform& wave, std::string* error);

}  // namespace grft::rft
