// Fitting a force law of Sec. 2.3 (Eq. 10-13) to a drag table with Ceres.
//
// The problem: find the parameter vector p (models.hpp) minimising
//
//   ½ Σ_i Σ_c ρ( [(F_c(ψ_i; p) − F_c,i) / σ_c,i]² ),   c ∈ {⊥, ∥},
//
// where F is the templated force law (forcelaw/laws.hpp, differentiated by
// ceres::Jet), σ the per-point standard deviations of the table (1 N when
// the table has none) and ρ the loss (identity, Huber, Cauchy, soft-L1; the
// loss scale is in units of the scaled residual). Parameters are bounded
// (γ > 0, C_S ≥ 0, ...; ModelParameters()).
//
// Trust: several seeded starts (the nonlinear parameter γ or γ₀ drawn at
// random, the linear ones from a linear least-squares solve at that value)
// with a report of whether they agree; the covariance from ceres::Covariance
// (dense SVD) at the best start, standard errors, the correlation matrix,
// RMS residual, reduced χ², R²; refusals for fits that cannot determine
// their parameters (too few points, a narrow band of angles, a singular
// covariance), as statuses, never as exceptions.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/fit/models.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {

enum class Loss { NONE, HUBER, CAUCHY, SOFT_L1 };
inline constexpr EnumTable<Loss, 4> kLossNames{{{{Loss::NONE, "none"},
                                                 {Loss::HUBER, "huber"},
                                                 {Loss::CAUCHY, "cauchy"},
                                                 {Loss::SOFT_L1, "soft_l1"}}}};
constexpr const auto& EnumNames(Loss) { return kLossNames; }

/// How the covariance (JᵀJ)⁻¹ of the scaled residuals is turned into the
/// parameter covariance.
enum class CovarianceScaling {
  /// ABSOLUTE when the table has per-point std, RESIDUAL otherwise.
  AUTO,
  /// The std are true 1σ: covariance = (JᵀJ)⁻¹ (reduced χ² then tests them).
  ABSOLUTE,
  /// Scale by the residual variance s² = Σr²/(m − n) (unknown noise level).
  RESIDUAL,
};
inline constexpr EnumTable<CovarianceScaling, 3> kCovarianceScalingNames{
    {{{CovarianceScaling::AUTO, "auto"},
      {CovarianceScaling::ABSOLUTE, "absolute"},
      {CovarianceScaling::RESIDUAL, "residual"}}}};
constexpr const auto& EnumNames(CovarianceScaling) { return kCovarianceScalingNames; }

struct Options {
  FitModel model = FitModel::EQ13;
  /// eq13 only: which surface the table measures.
  RodPart part = RodPart::SIDEWALL;

  /// eq11/eq12 geometry [m]; unset → the table's metadata
  /// `cylinder_length_m` / `cylinder_radius_m` (the fit is refused when
  /// neither gives them).
  std::optional<double> cylinder_length_m;
  std::optional<double> cylinder_radius_m;
  /// eq10: drag speed [m/s] and area [m²]; unset → metadata `speed_m_s`
  /// (required) / `area_m2` (default 1: the table holds stresses).
  std::optional<double> speed_m_s;
  std::optional<double> area_m2;

  /// Rows at the same angle: merged into their mean and standard error
  /// (AVERAGE), fitted as independent points (KEEP, the default: the least-
  /// squares estimate of independent measurements, no noise level estimated
  /// from a few repeats), or refused (REFUSE). docs/fit.md.
  RepeatedAngles repeated_angles = RepeatedAngles::KEEP;

  Loss loss = Loss::NONE;
  /// Scale of the robust loss, in units of the scaled residual (σ when the
  /// table has std, N otherwise); residuals beyond it are down-weighted.
  double loss_scale = 1.0;

  /// Number of starts (≥ 1). Start 0 uses γ = 1 (eq13) or γ₀ = 20° (eq11,
  /// eq12); the others draw γ log-uniformly in [0.05, 20] or γ₀ uniformly
  /// in [2°, 60°] from std::mt19937_64(seed). The linear parameters of every
  /// start come from a linear least-squares solve at that γ.
  int starts = 4;
  std::uint64_t seed = 1;
  /// Optional explicit start (size = number of parameters); replaces start 0.
  std::vector<double> initial;

  /// Two starts agree when every parameter differs by less than
  /// max(agreement_rel_tol·|p|, agreement_stderr_fraction·stderr).
  double agreement_rel_tol = 1e-5;
  double agreement_stderr_fraction = 0.01;

  /// Refusal: the angles must span at least this much [deg].
  double min_angle_span_deg = 20.0;
  /// Refusal: the column-scaled Jacobian's σ_min/σ_max below this is a
  /// singular covariance.
  double min_reciprocal_condition = 1e-9;
  CovarianceScaling covariance_scaling = CovarianceScaling::AUTO;

  /// Ceres Levenberg-Marquardt controls.
  int max_iterations = 200;
  double function_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  double gradient_tolerance = 1e-16;

  /// The declared schema (name, default, range, doc) of every field: `grft
  /// fit`'s flags and the record of the options a result used.
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("model", model, Doc("the law fitted (Eq. 10-13, docs/fit.md)").Required());
    a.Visit("part", part, Doc("eq13: which surface of the rod the table measures"));
    a.Visit("cylinder_length_m", cylinder_length_m,
            Doc("eq11/eq12: cylinder length l [m]").Range(1e-9, 1e6).DefaultDoc("the table's metadata cylinder_length_m"));
    a.Visit("cylinder_radius_m", cylinder_radius_m,
            Doc("eq11/eq12: cylinder radius r [m]").Range(1e-9, 1e6).DefaultDoc("the table's metadata cylinder_radius_m"));
    a.Visit("speed_m_s", speed_m_s,
            Doc("eq10: drag speed [m/s]").Range(1e-9, 1e6).DefaultDoc("the table's metadata speed_m_s"));
    a.Visit("area_m2", area_m2, Doc("eq10: area the stresses act on [m^2]")
                                    .Range(1e-9, 1e6)
                                    .DefaultDoc("the table's metadata area_m2, else 1"));
    a.Visit("repeated_angles", repeated_angles,
            Doc("rows at the same angle: average (mean and standard error), keep (independent "
                "points) or refuse (docs/fit.md)"));
    a.Visit("loss", loss, Doc("robust loss"));
    a.Visit("loss_scale", loss_scale,
            Doc("robust loss scale, in std units (or N without std columns), > 0").Range(0, 1e12));
    a.Visit("starts", starts, Doc("number of starts").Range(1, 10000));
    a.Visit("seed", seed, Doc("seed of the random starts"));
    a.Visit("initial", initial, Doc("explicit start, one value per parameter (replaces start 0)"));
    a.Visit("agreement_rel_tol", agreement_rel_tol, Doc("starts agree within this relative difference").Range(0, 1));
    a.Visit("agreement_stderr_fraction", agreement_stderr_fraction,
            Doc("... or within this fraction of the standard error").Range(0, 10));
    a.Visit("min_angle_span_deg", min_angle_span_deg,
            Doc("refuse tables whose angles span less [deg]").Range(0, 90));
    a.Visit("min_reciprocal_condition", min_reciprocal_condition,
            Doc("refuse a column-scaled Jacobian with sigma_min/sigma_max below this").Range(0, 1));
    a.Visit("covariance_scaling", covariance_scaling,
            Doc("covariance from the std columns (absolute) or the residuals (residual); "
                "auto: absolute with std columns"));
    a.Visit("max_iterations", max_iterations, Doc("Ceres iterations per start").Range(1, 1e9));
    a.Visit("function_tolerance", function_tolerance, Doc("Ceres function tolerance").Range(0, 1));
    a.Visit("parameter_tolerance", parameter_tolerance, Doc("Ceres parameter tolerance").Range(0, 1));
    a.Visit("gradient_tolerance", gradient_tolerance, Doc("Ceres gradient tolerance").Range(0, 1));
  }

  bool IsValid(std::string* error) const;
};

enum class Status {
  NOT_RUN,                 ///< Fit was not called
  CONVERGED,               ///< best start converged; covariance computed
  NOT_CONVERGED,           ///< no start converged within max_iterations
  TOO_FEW_POINTS,          ///< refused: fewer angles than parameters
  NARROW_ANGLES,           ///< refused: angle span < min_angle_span_deg
  MISSING_GEOMETRY,        ///< refused: eq10/11/12 need geometry (options or metadata)
  SINGULAR_COVARIANCE,     ///< refused: the data do not determine the parameters
};
inline constexpr EnumTable<Status, 7> kStatusNames{{{{Status::NOT_RUN, "NOT_RUN"},
                                                     {Status::CONVERGED, "CONVERGED"},
                                                     {Status::NOT_CONVERGED, "NOT_CONVERGED"},
                                                     {Status::TOO_FEW_POINTS, "TOO_FEW_POINTS"},
                                                     {Status::NARROW_ANGLES, "NARROW_ANGLES"},
                                                     {Status::MISSING_GEOMETRY, "MISSING_GEOMETRY"},
                                                     {Status::SINGULAR_COVARIANCE, "SINGULAR_COVARIANCE"}}}};
constexpr const auto& EnumNames(Status) { return kStatusNames; }

struct FittedParameter {
  std::string name;  ///< unit-suffixed: "C_S_N", "gamma0_deg", ...
  double value = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();  ///< 1σ
  double lower = 0, upper = 0;  ///< bounds
  bool at_bound = false;        ///< value within 1e-9 (relative) of a bound
};

struct StartReport {
  std::vector<double> initial;
  std::vector<double> final;
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< ½Σρ(r²) at the end
  bool converged = false;
  bool agrees_with_best = false;
  int iterations = 0;
};

struct Result {
  Status status = Status::NOT_RUN;
  std::string message = "Fit was not called";
  Options options;         ///< as used (the model's geometry resolved from metadata)
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd covariance;   ///< n × n, in the parameters' units
  Eigen::MatrixXd correlation;  ///< n × n
  CovarianceScaling covariance_scaling_used = CovarianceScaling::AUTO;

  /// AVERAGE: the angles whose rows were merged (the residuals and points
  /// are then those of the merged table).
  std::vector<MergedAngle> merged_angles;
  int points = 0;     ///< rows fitted (angles, or rows with KEEP)
  int residuals = 0;  ///< 2 × points
  int dof = 0;        ///< residuals − parameters
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< Ceres final cost (with loss)
  double rms_residual_N = std::numeric_limits<double>::quiet_NaN();  ///< unscaled, over all residuals
  /// χ² / dof of the σ-scaled residuals (no loss); NaN without per-point std.
  double reduced_chi2 = std::numeric_limits<double>::quiet_NaN();
  double r_squared = std::numeric_limits<double>::quiet_NaN();  ///< 1 − SS_res/SS_tot (per component)
  std::vector<double> residuals_perp_N, residuals_par_N;  ///< model − data

  std::vector<StartReport> starts;
  int starts_converged = 0;
  int starts_agreeing = 0;  ///< converged starts that agree with the best (incl. itself)
  bool starts_agree = false;  ///< all converged starts agree with the best
  std::string ceres_report;   ///< Ceres BriefReport of the best start

  bool IsUsable() const { return status == Status::CONVERGED; }
  /// Values as a vector (NaN-filled when not run).
  std::vector<double> Values() const;
  std::string BriefReport() const;
};

/// Fits. Options are checked first. @throws grft::Error for invalid options
/// (call Options::IsValid to avoid it) and for a repeated angle under
/// RepeatedAngles::REFUSE; other data problems are statuses. Repeated angles
/// are merged first under AVERAGE (ApplyRepeatedAngles).
Result Fit(const DragTable& table, const Options& options);

/// Fills NaN geometry fields from the table's metadata; returns "" or the
/// reason it cannot (used by Fit; exposed for the CLI and GSL check).
/// @throws grft::Error for a malformed metadata number.
std::string ResolveSetup(const DragTable& table, const Options& options, ModelSetup* setup);

/// The model's parameter vector from a parameter set (in the fit's units):
/// eq13 → the set's sidewall or endcap; eq11/eq12 → its cylinder law; eq10 →
/// its viscous law. @throws grft::Error when the set's model does not match.
std::vector<double> ParametersFromSet(const forcelaw::ParameterSet& set, FitModel model,
                                      RodPart part);

/// What to record when writing a fit as a parameter set.
struct SetInfo {
  std::string name;
  std::string description;
  std::string data_file;  ///< path as given
  std::string data_hash;  ///< e.g. "fnv1a64:0123..."
  std::string command;    ///< the command line or a description of the options
  /// eq13: the set the other part comes from (required for eq13), its path.
  const forcelaw::ParameterSet* base = nullptr;
  std::string base_file;
  forcelaw::BodyDefaults body{};  ///< eq10/11/12 (eq13: the base's body)
  bool body_given = false;
};

/// The fit as a complete parameter set that LoadParameterSet and RFT accept:
/// eq11/eq12 → model "eq12" with cylinder_radius_m; eq10 → "eq10"; eq13 →
/// "eq13" with the fitted part and the other part (and its covariance, if
/// any, as an independent block) from `info.base`. The rod geometry comes
/// from the table's metadata (rod_width_m, rod_height_m, rod_length_m) when
/// fitting the sidewall, else from the base; an end-cap table whose rod
/// geometry differs from the base's is refused. Provenance records the data
/// file, its hash, the model, the options and the goodness of fit; the
/// [covariance] table holds the fit's covariance.
/// @throws grft::Error for an unusable result or a missing/mismatched base.
forcelaw::ParameterSet MakeParameterSet(const Result& result, const DragTable& table,
                                        const SetInfo& info);

}  // namespace grft::fit
