// Fitting the Coulomb wedge model (Sec. 4.5) to a σ(α) table with Ceres:
// least squares in σ over c, ψ̄, γ and α_vp (any of them can be held), with
// μ_peff(α) fixed (from the table's τ/σ, or the default profile). The very
// template WedgeSigma() that evaluates the model is differentiated by
// ceres::AutoDiffCostFunction, β(α_vp) included (through the templated
// monotone cubic).
//
// Identifiability: in regime (P) c and ψ̄ + γ enter only as
// c sin(ψ̄+γ) / sin(α − β − ψ̄ − γ), so γ and ψ̄ are told apart only by rows
// with α < α_vp; the thesis fixed γ from a separate tilt test. Fit γ only
// when the table has rows on both sides of α_vp.
#pragma once

#include <string>
#include <vector>

#include "grft/lift/wedge_model.hpp"

namespace grft::lift {

struct WedgeFitOptions {
  /// Starting point (and the fixed values of held parameters, and l, w,
  /// reference depth, ρ_e, which are never fitted).
  WedgeParameters initial;
  bool fit_c = true;
  bool fit_psi_bar = true;
  bool fit_gamma = true;
  bool fit_alpha_vp = true;
  int max_iterations = 200;
  double function_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  /// Lower/upper bounds enforced by Ceres [rad]: ψ̄ ∈ [1°, 89°],
  /// γ ∈ [0.5°, 60°], α_vp ∈ [5°, 175°], c ∈ [1e-6, 1e6] N.
  bool IsValid(std::string* error) const;
};

enum class FitStatus { NOT_RUN, CONVERGED, NO_CONVERGENCE, FAILURE, INVALID_INPUT };
inline constexpr EnumTable<FitStatus, 5> kFitStatusNames{{{{FitStatus::NOT_RUN, "not_run"},
                                                           {FitStatus::CONVERGED, "converged"},
                                                           {FitStatus::NO_CONVERGENCE, "no_convergence"},
                                                           {FitStatus::FAILURE, "failure"},
                                                           {FitStatus::INVALID_INPUT, "invalid_input"}}}};
constexpr const auto& EnumNames(FitStatus) { return kFitStatusNames; }

struct WedgeFitResult {
  FitStatus status = FitStatus::NOT_RUN;
  std::string message = "Fit was not called";
  WedgeParameters parameters;    ///< fitted (held ones unchanged)
  double initial_cost = -1.0;    ///< ½ Σ r², r in Pa
  double final_cost = -1.0;
  double rms_residual_Pa = -1.0;
  int rows = 0;
  int iterations = 0;
  std::string ceres_brief;       ///< ceres::Solver::Summary::BriefReport()
  bool IsUsable() const { return status == FitStatus::CONVERGED; }
  std::string BriefReport() const;
};

/// Fits σ_model(α_i) to sigma_Pa[i]. Rows with α where the model is invalid
/// at the starting point make the fit INVALID_INPUT (named in the message).
WedgeFitResult FitWedgeModel(const std::vector<double>& alpha_rad,
                             const std::vector<double>& sigma_Pa, const FrictionProfile& mu,
                             const WedgeFitOptions& options);

}  // namespace grft::lift
