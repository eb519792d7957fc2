// Analytic RFT: the three region solutions of thesis Sec. 2.5 (Eq. 15-28)
// for any speed-independent element law, and the exact asymptotes of the
// numerical model (Eq. 9) for A/λ → 0 and A/λ → ∞ (derived in
// docs/analytic.md).
//
// Each region approximates the body stresses by a linear form in ψ:
//   region 1 (small A/λ, ψ near π/2), Eq. 15:
//       P⊥ = C¹_S⊥,              P∥ = C¹_∥ (π/2 − ψ)
//   region 2 (intermediate),         Eq. 19:
//       P⊥ = C²_S⊥ + C²_⊥ ψ,     P∥ = C²_S∥
//   region 3 (large A/λ, ψ near 0),  Eq. 23:
//       P⊥ = C³_⊥ ψ,             P∥ = C³_S∥ + C³_∥ ψ
// and gives η in closed form (as printed; q = A/λ):
//   Eq. 18: η = 2π² (C¹_S⊥/C¹_∥ − 1) q²
//   Eq. 22: η = 1 / [ (C²_S∥ − 4 C²_S⊥ q) / (16 C²_⊥ q²) + 1 ]
//   Eq. 28: η = 1 − 4 C³_S∥ / (4 C³_⊥ − C³_∥ / q)
//
// The coefficients are continuous least-squares fits of the law over ψ
// sub-ranges. The sub-ranges come from the law itself: the numerical model
// is solved at the A/λ boundaries of the text (0.05 and 0.15, Sec.
// 2.5.2-2.5.3) and the arc-length mean of |ψ| there (Fig. 15 inset) splits
// [0, π/2] into the three ψ ranges (RegionSplit::MEAN_PSI); or the ψ split
// is fixed and the A/λ boundaries are where the mean |ψ| crosses it
// (RegionSplit::FIXED_PSI).
//
// Exact asymptotes (docs/analytic.md, "Small amplitude", "Large amplitude"):
//   A/λ → 0 (needs P∥(π/2) = 0): η = a² k, a = 2πA/λ, k the root of
//       k [ln(2/(a k)) + J/D] = P⊥(π/2)/D − 1,
//     D = −dP∥/dψ at π/2, J = ∫_0^{π/2} [P∥ sec²ψ − D tan ψ] dψ, plus an
//     O(a) correction (SmallAmplitudeAsymptote::Eta) that makes the error
//     O(a²). η/(A/λ)² is NOT a constant: it falls like 1/ln(1/(A/λ)), so
//     Eq. 18 is not the limit (it is for the viscous law, Eq. 10).
//   A/λ → ∞ (needs P⊥(0) = 0): η → η∞ = 1 − P∥(0)/P⊥'(0), with the
//     first correction (2/(π P⊥'(0))) [B asinh(a)/√(1+a²) + M/a].
//
// Approximations: those of the thesis (no head, lateral kinematics,
// speed-independent law); the printed closed forms add the replacements of
// I, I² by averages flagged in the text.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/units.hpp"
#include "grft/rft/stress_solve.hpp"

namespace grft::rft {

/// The eight region coefficients [Pa; Pa/rad for slopes] (Eq. 15, 19, 23).
struct RegionCoefficients {
  double C1_S_perp = 0;  ///< Eq. 15: P⊥ = C¹_S⊥
  double C1_par = 0;     ///< Eq. 15: P∥ = C¹_∥ (π/2 − ψ)   [Pa/rad]
  double C2_S_perp = 0;  ///< Eq. 19: P⊥ = C²_S⊥ + C²_⊥ ψ
  double C2_perp = 0;    ///<                               [Pa/rad]
  double C2_S_par = 0;   ///< Eq. 19: P∥ = C²_S∥
  double C3_perp = 0;    ///< Eq. 23: P⊥ = C³_⊥ ψ          [Pa/rad]
  double C3_S_par = 0;   ///< Eq. 23: P∥ = C³_S∥ + C³_∥ ψ
  double C3_par = 0;     ///<                               [Pa/rad]
};

/// RMS residual of a fit over its ψ range [Pa], per component.
struct FitResidual {
  double rms_perp_Pa = std::numeric_limits<double>::quiet_NaN();
  double rms_par_Pa = std::numeric_limits<double>::quiet_NaN();
};

/// Continuous least-squares fits (∫ over ψ ∈ [lo, hi], uniform weight) of
/// the forms of Eq. 15, 19, 23. Each sets its region's coefficients in
/// `c` and returns the residual. @throws grft::Error unless
/// 0 <= lo < hi <= π/2.
FitResidual FitRegion1(const StressFunction& law, double psi_lo, double psi_hi,
                       RegionCoefficients* c);
FitResidual FitRegion2(const StressFunction& law, double psi_lo, double psi_hi,
                       RegionCoefficients* c);
FitResidual FitRegion3(const StressFunction& law, double psi_lo, double psi_hi,
                       RegionCoefficients* c);

/// The printed closed forms; q = A/λ > 0.
double EtaEq18(const RegionCoefficients& c, double q);
double EtaEq22(const RegionCoefficients& c, double q);
double EtaEq28(const RegionCoefficients& c, double q);

/// Stresses of the piecewise-linear law: region 3 form on [0, ψ₂₃), region 2
/// on [ψ₂₃, ψ₁₂), region 1 on [ψ₁₂, π/2] (Fig. 17). With ψ₂₃ = 0 and
/// ψ₁₂ = π/2 (or 0) a single form holds everywhere.
forcelaw::Components<double> PiecewiseLinearStress(const RegionCoefficients& c, double psi_12,
                                                   double psi_23, double psi);
StressFunction PiecewiseLinearLaw(const RegionCoefficients& c, double psi_12, double psi_23);

/// A/λ → 0 asymptote of the numerical model (docs/analytic.md).
struct SmallAmplitudeAsymptote {
  bool applicable = false;        ///< P∥(π/2) ≈ 0, D > 0 and P⊥(π/2) > D
  std::string reason;             ///< why not, when not applicable
  double perp_at_90_Pa = 0;       ///< P⊥(π/2)
  double par_slope_at_90_Pa = 0;  ///< D = −dP∥/dψ at ψ = π/2 [Pa/rad]
  double inner_integral_Pa = 0;   ///< J
  double perp_slope_at_90_Pa = 0;     ///< dP⊥/dψ at π/2 [Pa/rad] (0 for Eq. 11-13)
  double par_curvature_at_90_Pa = 0;  ///< d²P∥/dψ² at π/2 [Pa/rad²]
  /// η at A/λ = q: root of the leading-order equation
  ///   k [ln(2/(ak)) + J/D] = P⊥(π/2)/D − 1;  NaN when not applicable or
  /// when q is beyond the range where the equation has a root.
  double EtaLeading(double q) const;
  /// η at A/λ = q with the O(a) correction (docs/analytic.md):
  ///   k [ln(2/(ak)) + J/D] + (π a/(2D)) [P⊥'(k + ½) + P∥''(k + ¼)] = P⊥(π/2)/D − 1.
  double Eta(double q) const;
};
SmallAmplitudeAsymptote ComputeSmallAmplitudeAsymptote(const StressFunction& law);

/// A/λ → ∞ asymptote of the numerical model (docs/analytic.md).
struct LargeAmplitudeAsymptote {
  bool applicable = false;     ///< P⊥(0) ≈ 0, P⊥'(0) > P∥(0) >= 0
  std::string reason;
  double perp_slope_at_0_Pa = 0;  ///< P⊥'(0) [Pa/rad]
  double par_at_0_Pa = 0;         ///< P∥(0)
  double eta_limit = std::numeric_limits<double>::quiet_NaN();  ///< η∞ = 1 − P∥(0)/P⊥'(0)
  double b_Pa = 0;  ///< B = ½P⊥''(0)(1−η∞)² − P∥'(0)(1−η∞)
  double m_Pa = 0;  ///< M (inner integral at η∞)
  /// Two-term asymptote η∞ + (2/(π P⊥'(0)))[B asinh(a)/√(1+a²) + M/a].
  double Eta(double q) const;
};
LargeAmplitudeAsymptote ComputeLargeAmplitudeAsymptote(const StressFunction& law);

enum class RegionSplit {
  MEAN_PSI,   ///< A/λ boundaries given; ψ split = mean |ψ| of the solution there
  FIXED_PSI,  ///< ψ split given; A/λ boundaries = where mean |ψ| crosses it
  /// ψ split and A/λ boundaries both given, unrelated (the sensitivity
  /// case: with 20°/60° and 0.05/0.15 Eq. 22 exceeds 1 for the 3 mm sets).
  FIXED_BOTH,
};
inline constexpr EnumTable<RegionSplit, 3> kRegionSplitNames{{{{RegionSplit::MEAN_PSI, "mean-psi"},
                                                               {RegionSplit::FIXED_PSI, "fixed-psi"},
                                                               {RegionSplit::FIXED_BOTH, "fixed-both"}}}};
constexpr const auto& EnumNames(RegionSplit) { return kRegionSplitNames; }

struct RegionOptions {
  RegionSplit split = RegionSplit::MEAN_PSI;
  /// Region 1|2 and 2|3 boundaries in A/λ (Sec. 2.5.2: 0.05 < A/λ < 0.15).
  double boundary_12_amplitude_ratio = 0.05;
  double boundary_23_amplitude_ratio = 0.15;
  /// Region 1|2 and 2|3 boundaries in ψ [rad] for FIXED_PSI.
  double boundary_12_psi = 60.0 * kPi / 180.0;
  double boundary_23_psi = 20.0 * kPi / 180.0;
  StressSolveOptions solve;
  /// Field, value, allowed range in the message.
  bool IsValid(std::string* error) const;
};

/// The region split as a user gives it (grft regions' flags, grft.regions'
/// keywords): ψ boundaries in degrees; ToOptions converts.
struct RegionRequest {
  RegionSplit split = RegionSplit::MEAN_PSI;
  double boundary_12 = 0.05;
  double boundary_23 = 0.15;
  double psi_12_deg = 60;
  double psi_23_deg = 20;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("split", split,
            schema::Doc("region split: mean-psi (A/lambda boundaries -> psi by the mean |psi| of "
                        "the solution) | fixed-psi (psi boundaries -> A/lambda) | fixed-both"));
    a.Visit("boundary_12", boundary_12, schema::Doc("region 1|2 boundary in A/lambda"));
    a.Visit("boundary_23", boundary_23, schema::Doc("region 2|3 boundary in A/lambda"));
    a.Visit("psi_12_deg", psi_12_deg, schema::Doc("region 1|2 boundary in psi, deg"));
    a.Visit("psi_23_deg", psi_23_deg, schema::Doc("region 2|3 boundary in psi, deg"));
  }
  /// The solver options (ψ in rad, as ψ_deg / (180/π)).
  RegionOptions ToOptions() const {
    constexpr double kDegPerRad = 180.0 / kPi;
    RegionOptions o;
    o.split = split;
    o.boundary_12_amplitude_ratio = boundary_12;
    o.boundary_23_amplitude_ratio = boundary_23;
    o.boundary_12_psi = psi_12_deg / kDegPerRad;
    o.boundary_23_psi = psi_23_deg / kDegPerRad;
    return o;
  }
};

/// Region boundaries, in both A/λ and ψ (ψ₁₂ > ψ₂₃ since they are
/// inversely related, Sec. 2.5).
struct RegionBounds {
  double amplitude_12 = std::numeric_limits<double>::quiet_NaN();
  double amplitude_23 = std::numeric_limits<double>::quiet_NaN();
  double psi_12 = std::numeric_limits<double>::quiet_NaN();  ///< rad
  double psi_23 = std::numeric_limits<double>::quiet_NaN();  ///< rad
};

/// Region (1, 2, 3) of A/λ = q: 1 below amplitude_12, 3 at or above
/// amplitude_23.
int RegionOf(const RegionBounds& b, double q);

enum class RegionStatus {
  NOT_BUILT,  ///< BuildRegionModel was not called
  OK,
  FAILED,     ///< a numerical solve at a boundary failed
};
inline constexpr EnumTable<RegionStatus, 3> kRegionStatusNames{
    {{{RegionStatus::NOT_BUILT, "NOT_BUILT"}, {RegionStatus::OK, "OK"}, {RegionStatus::FAILED, "FAILED"}}}};
constexpr const auto& EnumNames(RegionStatus) { return kRegionStatusNames; }

/// Everything the analytic prediction needs, built once per law.
struct RegionModel {
  RegionStatus status = RegionStatus::NOT_BUILT;
  std::string message = "BuildRegionModel was not called";
  RegionSplit split = RegionSplit::MEAN_PSI;
  RegionBounds bounds;
  RegionCoefficients coefficients;
  std::array<FitResidual, 3> residuals;  ///< regions 1, 2, 3
  SmallAmplitudeAsymptote small;
  LargeAmplitudeAsymptote large;

  /// The printed closed form of region r (1: Eq. 18, 2: Eq. 22, 3: Eq. 28).
  double EtaPrinted(int region, double q) const;
  std::string BriefReport() const;
};

/// @throws grft::Error for invalid options.
RegionModel BuildRegionModel(const StressFunction& law, const RegionOptions& options = {});

/// Exact η of Eq. 9 for the low-Re viscous law (Eq. 10, P⊥ = C_N u⊥,
/// P∥ = C_L u∥), lateral kinematics, no head (docs/analytic.md, Sec. 5):
///   η = (C_N − C_L) S / (C_N S + C_L C),
///   C = ⟨1/√(1+T²)⟩ = (2/π) K(m)/√(1+a²),  S = ⟨√(1+T²)⟩ − C = Λ/λ − C,
/// m = a²/(1+a²). Its A/λ → 0 limit is Eq. 18 with C_S⊥/C_∥ → C_N/C_L.
/// Negative when C_N < C_L (the body would swim backwards).
/// @throws grft::Error unless C_N, C_L > 0 and A/λ ∈ [0, 10].
double ViscousWaveEfficiency(double C_N, double C_L, double amplitude_ratio);

// ---------------------------------------------------------------------------
// One-waveform analytic prediction (for `grft predict --method analytic`).

enum class AnalyticBranch {
  PRINTED,  ///< the region's printed closed form (Eq. 18, 22, 28)
  BEST,     ///< region 1: the small-amplitude asymptote with its O(a)
            ///< correction; 2: Eq. 22;
            ///< region 3: the two-term large-amplitude asymptote
};
inline constexpr EnumTable<AnalyticBranch, 2> kAnalyticBranchNames{
    {{{AnalyticBranch::PRINTED, "printed"}, {AnalyticBranch::BEST, "best"}}}};
constexpr const auto& EnumNames(AnalyticBranch) { return kAnalyticBranchNames; }

struct AnalyticOptions {
  RegionOptions regions;
  AnalyticBranch branch = AnalyticBranch::BEST;
  bool IsValid(std::string* error) const { return regions.IsValid(error); }
};

struct AnalyticResult {
  RegionStatus status = RegionStatus::NOT_BUILT;
  std::string message = "PredictAnalytic was not called";
  double amplitude_ratio = std::numeric_limits<double>::quiet_NaN();
  int region = 0;  ///< 1, 2, 3 (0: the exact viscous solution, no regions)
  std::string formula;  ///< e.g. "Eq. 22"
  double wave_efficiency = std::numeric_limits<double>::quiet_NaN();  ///< η (analytic)
  /// Expected |η_analytic − η_numerical| for this region and branch: the
  /// largest error measured over the shipped granular sets inside each
  /// region (docs/validation.md (section 2); enforced by
  /// AnalyticRegions.ShippedSetsStayWithinTheirErrorBands). NaN unless the
  /// model was built with the default RegionOptions (mean-psi, 0.05/0.15).
  double expected_abs_error = std::numeric_limits<double>::quiet_NaN();
  double speed_per_cycle = std::numeric_limits<double>::quiet_NaN();  ///< ηλ/L (Eq. 14)
  RegionModel model;
  std::string BriefReport() const;
};

/// The documented error bands: max |η_analytic − η_numerical| inside region
/// r (1..3) over the shipped granular sets, plus a margin.
double ExpectedAbsError(AnalyticBranch branch, int region);

/// η from the region formula for one waveform (ξ periods on a body of arc
/// length L, for Eq. 14). For the viscous law (eq10) it returns the exact
/// ViscousWaveEfficiency (region 0, band 1e-9). @throws grft::Error for bad
/// input.
AnalyticResult PredictAnalytic(const forcelaw::ForceLaw& law, const Waveform& wave,
                               const AnalyticOptions& options = {});
/// The same with a model already built (no numerical solve).
AnalyticResult PredictAnalytic(const RegionModel& model, const Waveform& wave,
                               AnalyticBranch branch = AnalyticBranch::BEST);

}  // namespace grft::rft
