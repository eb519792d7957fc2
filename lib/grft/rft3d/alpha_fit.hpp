// Fitting Li's α maps (law.hpp) to measured or simulated stresses per unit
// depth, α_x(β, γ) and α_z(β, γ), with Ceres: the protocol of Li, Zhang &
// Goldman (2013) closed over grft's own DEM (grft dem table on a
// plate_intrusion scene, docs/dem-experiments.md).
//
// Two forms:
//  * SERIES: the dimensional coefficients ζ·c_k of the symmetric Fourier
//    series of order (M, N) (law.hpp); order (1, 1) is exactly Li's nine
//    terms. ζ is then α_z(0, π/2) of the fit and the set's dimensionless
//    coefficients are c_k = (ζ c_k)/ζ.
//  * GENERIC_SCALED: one parameter ζ times Li's generic shape, to ask
//    whether the generic functions describe the medium at all (compare the
//    reduced χ² of the two forms).
// Both are linear in their parameters; Ceres solves them as any other
// least-squares problem (and gives the covariance), and the tests check it
// against a direct QR solve.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/table.hpp"
#include "grft/rft3d/law.hpp"

namespace grft::rft3d {

struct AlphaSample {
  double beta_rad = 0.0, gamma_rad = 0.0;
  double alpha_x_N_m3 = 0.0, alpha_z_N_m3 = 0.0;
  double alpha_x_std_N_m3 = 0.0, alpha_z_std_N_m3 = 0.0;  ///< <= 0: unknown (unit weight)
  int source_line = 0;
};

/// Rows of a table with columns beta_deg, gamma_deg, alpha_x_N_m3,
/// alpha_z_N_m3 and optionally alpha_x_std_N_m3, alpha_z_std_N_m3. Throws
/// grft::Error naming the file and line of an angle outside [−90, 90] or a
/// non-positive standard error.
std::vector<AlphaSample> AlphaSamplesFromTable(const Table& table);

enum class AlphaFitForm { SERIES, GENERIC_SCALED };
inline constexpr EnumTable<AlphaFitForm, 2> kAlphaFitFormNames{
    {{{AlphaFitForm::SERIES, "series"}, {AlphaFitForm::GENERIC_SCALED, "generic-scaled"}}}};
constexpr const auto& EnumNames(AlphaFitForm) { return kAlphaFitFormNames; }

enum class CovarianceScaling { AUTO, ABSOLUTE, RESIDUAL };
inline constexpr EnumTable<CovarianceScaling, 3> kCovarianceScalingNames{
    {{{CovarianceScaling::AUTO, "auto"},
      {CovarianceScaling::ABSOLUTE, "absolute"},
      {CovarianceScaling::RESIDUAL, "residual"}}}};
constexpr const auto& EnumNames(CovarianceScaling) { return kCovarianceScalingNames; }

struct AlphaFitOptions {
  AlphaFitForm form = AlphaFitForm::SERIES;
  int order_beta = 1;   ///< M (SERIES)
  int order_gamma = 1;  ///< N (SERIES)
  /// AUTO: ABSOLUTE when every row has standard errors, else RESIDUAL
  /// (covariance × reduced χ²).
  CovarianceScaling covariance_scaling = CovarianceScaling::AUTO;

  /// The declared schema: `grft rft3d fit`'s flags and its record of options.
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("form", form, Doc("series (Li's 9 terms at order 1,1) or generic-scaled (zeta only)"));
    a.Visit("order_beta", order_beta, Doc("series order M in 2*beta").Range(0, 4));
    a.Visit("order_gamma", order_gamma, Doc("series order N in gamma").Range(0, 4));
    a.Visit("covariance_scaling", covariance_scaling,
            Doc("covariance from the std columns (absolute) or scaled by the reduced chi2 (residual); "
                "auto: absolute when every row has standard errors"));
  }
  bool IsValid(std::string* error) const;
};

struct AlphaFitResult {
  bool converged = false;
  std::string message = "FitAlpha was not called";
  AlphaFitForm form = AlphaFitForm::SERIES;
  std::vector<FourierTerm> terms;        ///< dimensional values ζ·c_k [N/m³] (SERIES)
  Eigen::VectorXd parameters;            ///< ζ·c_k (SERIES) or (ζ) (GENERIC_SCALED)
  Eigen::VectorXd standard_errors;
  Eigen::MatrixXd covariance;            ///< as scaled (see covariance_scaling)
  std::vector<std::string> parameter_names;
  CovarianceScaling covariance_scaling = CovarianceScaling::ABSOLUTE;
  double zeta_N_m3 = 0.0, zeta_std_N_m3 = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  double reduced_chi2 = 0.0;
  double rms_x_N_m3 = 0.0, rms_z_N_m3 = 0.0;  ///< unweighted residual RMS
  std::vector<double> residual_x_N_m3, residual_z_N_m3;  ///< observed − fitted, per sample
  LiSeries law;                          ///< the fitted law (ζ and dimensionless terms)
  std::string BriefReport() const;
};

/// Throws grft::Error for invalid options, fewer residuals than parameters,
/// non-finite samples, or a rank-deficient design (angles that cannot
/// separate the terms, naming the order).
AlphaFitResult FitAlpha(const std::vector<AlphaSample>& samples, const AlphaFitOptions& options);

/// The fitted set, with provenance (source table, form, order, χ²) and the
/// covariance of the dimensional coefficients (SERIES).
Rft3dSet FittedSet(const AlphaFitResult& fit, const std::string& name,
                   const std::vector<std::pair<std::string, std::string>>& provenance);

}  // namespace grft::rft3d
