#include "grft/lift/wedge_fit.hpp"

#include <cmath>
#include <sstream>

#include <ceres/ceres.h>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

namespace {

struct WedgeResidual {
  double alpha, sigma;
  const FrictionProfile* mu;
  double area;
  template <class T>
  bool operator()(const T* c, const T* psi, const T* gam, const T* avp, T* r) const {
    T s;
    if (WedgeSigma(T(alpha), c[0], psi[0], gam[0], avp[0], *mu, area, &s) != WedgeStatus::OK)
      return false;  // outside the model's validity: Ceres rejects the step
    r[0] = s - sigma;
    return true;
  }
};
}  // namespace

bool WedgeFitOptions::IsValid(std::string* error) const {
  if (!initial.IsValid(error)) return false;
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 1 || max_iterations > 100000)
    return fail("max_iterations = " + std::to_string(max_iterations) + " is outside [1, 100000]");
  if (!(function_tolerance > 0) || !(parameter_tolerance > 0))
    return fail("tolerances must be > 0");
  return true;
}

std::string WedgeFitResult::BriefReport() const {
  std::ostringstream os;
  os << EnumName(status) << ": c = " << parameters.c_N << " N, psi_bar = "
     << parameters.psi_bar_rad / kDeg << " deg, gamma = " << parameters.gamma_rad / kDeg
     << " deg, alpha_vp = " << parameters.alpha_vp_rad / kDeg << " deg, rms residual "
     << rms_residual_Pa << " Pa over " << rows << " rows, " << iterations << " iterations";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

WedgeFitResult FitWedgeModel(const std::vector<double>& alpha_rad,
                             const std::vector<double>& sigma_Pa, const FrictionProfile& mu,
                             const WedgeFitOptions& options) {
  WedgeFitResult result;
  result.parameters = options.initial;
  std::string err;
  if (!options.IsValid(&err)) {
    result.status = FitStatus::INVALID_INPUT;
    result.message = err;
    return result;
  }
  if (alpha_rad.size() != sigma_Pa.size() || alpha_rad.size() < 2) {
    result.status = FitStatus::INVALID_INPUT;
    result.message = "need at least 2 rows of (alpha, sigma) of equal length";
    return result;
  }
  const WedgeModel start(options.initial, mu);
  for (std::size_t i = 0; i < alpha_rad.size(); ++i) {
    const WedgeEvaluation e = start.Evaluate(alpha_rad[i]);
    if (!e.ok()) {
      result.status = FitStatus::INVALID_INPUT;
      result.message = "row " + std::to_string(i) + " at the starting point: " + e.message;
      return result;
    }
  }
  WedgeParameters p = options.initial;
  double c = p.c_N, psi = p.psi_bar_rad, gam = p.gamma_rad, avp = p.alpha_vp_rad;
  ceres::Problem problem;
  for (std::size_t i = 0; i < alpha_rad.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<WedgeResidual, 1, 1, 1, 1, 1>(
        new WedgeResidual{alpha_rad[i], sigma_Pa[i], &mu, p.plate_area_m2()});
    problem.AddResidualBlock(cost, nullptr, &c, &psi, &gam, &avp);
  }
  problem.SetParameterLowerBound(&c, 0, 1e-6);
  problem.SetParameterUpperBound(&c, 0, 1e6);
  problem.SetParameterLowerBound(&psi, 0, 1.0 * kDeg);
  problem.SetParameterUpperBound(&psi, 0, 89.0 * kDeg);
  problem.SetParameterLowerBound(&gam, 0, 0.5 * kDeg);
  problem.SetParameterUpperBound(&gam, 0, 60.0 * kDeg);
  problem.SetParameterLowerBound(&avp, 0, 5.0 * kDeg);
  problem.SetParameterUpperBound(&avp, 0, 175.0 * kDeg);
  if (!options.fit_c) problem.SetParameterBlockConstant(&c);
  if (!options.fit_psi_bar) problem.SetParameterBlockConstant(&psi);
  if (!options.fit_gamma) problem.SetParameterBlockConstant(&gam);
  if (!options.fit_alpha_vp) problem.SetParameterBlockConstant(&avp);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  p.c_N = c;
  p.psi_bar_rad = psi;
  p.gamma_rad = gam;
  p.alpha_vp_rad = avp;
  result.parameters = p;
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.rows = static_cast<int>(alpha_rad.size());
  result.rms_residual_Pa = std::sqrt(2.0 * summary.final_cost / result.rows);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.ceres_brief = summary.BriefReport();
  if (summary.termination_type == ceres::CONVERGENCE) {
    result.status = FitStatus::CONVERGED;
    result.message.clear();
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    result.status = FitStatus::NO_CONVERGENCE;
    result.message = summary.message;
  } else {
    result.status = FitStatus::FAILURE;
    result.message = summary.message;
  }
  return result;
}

}  // namespace grft::lift
