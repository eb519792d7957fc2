#include "grft/rft3d/alpha_fit.hpp"

#include <cmath>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/QR>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft3d {

namespace {


// Basis function of a term at (β, γ): cos or sin of 2mβ + nγ.
double Basis(const FourierTerm& t, double beta, double gamma) {
  const double a = 2.0 * t.m * beta + t.n * gamma;
  return t.is_cos() ? std::cos(a) : std::sin(a);
}

// One sample's two weighted residuals, linear in the parameters:
//   r_x = (α_x − Σ_k p_k g_xk) / σ_x,  r_z likewise; J = −g/σ.
class LinearCost final : public ceres::CostFunction {
 public:
  LinearCost(Eigen::Vector2d obs, Eigen::Vector2d inv_sigma, Eigen::MatrixXd g)
      : obs_(std::move(obs)), w_(std::move(inv_sigma)), g_(std::move(g)) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(g_.cols()));
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const auto k = g_.cols();
    Eigen::Map<const Eigen::VectorXd> x(p[0], k);
    const Eigen::Vector2d model = g_ * x;
    r[0] = (obs_[0] - model[0]) * w_[0];
    r[1] = (obs_[1] - model[1]) * w_[1];
    if (J && J[0]) {
      for (Eigen::Index j = 0; j < k; ++j) {
        J[0][j] = -g_(0, j) * w_[0];
        J[0][k + j] = -g_(1, j) * w_[1];
      }
    }
    return true;
  }

 private:
  Eigen::Vector2d obs_, w_;
  Eigen::MatrixXd g_;  // 2 × k: rows α_x, α_z
};

}  // namespace

std::vector<AlphaSample> AlphaSamplesFromTable(const Table& t) {
  const auto& b = t.Column("beta_deg");
  const auto& g = t.Column("gamma_deg");
  const auto& ax = t.Column("alpha_x_N_m3");
  const auto& az = t.Column("alpha_z_N_m3");
  const bool has_std = t.HasColumn("alpha_x_std_N_m3") && t.HasColumn("alpha_z_std_N_m3");
  std::vector<AlphaSample> out;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string where = Located(t.source(), t.LineOfRow(i), "");
    if (!InRange(b[i], -90.0, 90.0))
      throw Error(where + "beta_deg = " + FormatNumber(b[i]) + " is outside [-90, 90]");
    if (!InRange(g[i], -90.0, 90.0))
      throw Error(where + "gamma_deg = " + FormatNumber(g[i]) + " is outside [-90, 90]");
    AlphaSample s;
    s.beta_rad = b[i] * kDeg;
    s.gamma_rad = g[i] * kDeg;
    s.alpha_x_N_m3 = ax[i];
    s.alpha_z_N_m3 = az[i];
    s.source_line = t.LineOfRow(i);
    if (has_std) {
      s.alpha_x_std_N_m3 = t.Column("alpha_x_std_N_m3")[i];
      s.alpha_z_std_N_m3 = t.Column("alpha_z_std_N_m3")[i];
      if (!(s.alpha_x_std_N_m3 > 0) || !(s.alpha_z_std_N_m3 > 0))
        throw Error(where + "alpha_x_std_N_m3 and alpha_z_std_N_m3 must be > 0");
    }
    out.push_back(s);
  }
  return out;
}

bool AlphaFitOptions::IsValid(std::string* error) const {
  if (form == AlphaFitForm::SERIES && (order_beta < 0 || order_beta > 4 || order_gamma < 0 ||
                                       order_gamma > 4 || order_beta + order_gamma == 0))
    return ValidationFail(error, "series order (" + std::to_string(order_beta) + ", " +
                                     std::to_string(order_gamma) +
                                     ") must be within [0, 4] each and not (0, 0)");
  return true;
}

AlphaFitResult FitAlpha(const std::vector<AlphaSample>& samples, const AlphaFitOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error("alpha fit: " + err);
  AlphaFitResult res;
  res.form = o.form;
  bool all_std = !samples.empty();
  for (const auto& s : samples) {
    if (!std::isfinite(s.beta_rad) || !std::isfinite(s.gamma_rad) || !std::isfinite(s.alpha_x_N_m3) ||
        !std::isfinite(s.alpha_z_N_m3))
      throw Error("alpha fit: line " + std::to_string(s.source_line) + ": a value is not finite");
    all_std = all_std && s.alpha_x_std_N_m3 > 0 && s.alpha_z_std_N_m3 > 0;
  }
  const LiSeries generic = LiSeries::Generic(1.0);
  std::vector<FourierTerm> basis;
  if (o.form == AlphaFitForm::SERIES) {
    basis = SeriesBasis(o.order_beta, o.order_gamma);
    for (const auto& t : basis) res.parameter_names.push_back(t.Name());
  } else {
    res.parameter_names = {"zeta_N_m3"};
  }
  const int k = static_cast<int>(res.parameter_names.size());
  const int nres = 2 * static_cast<int>(samples.size());
  if (nres <= k)
    throw Error("alpha fit: " + std::to_string(samples.size()) + " samples give " +
                std::to_string(nres) + " residuals for " + std::to_string(k) +
                " parameters; need more (beta, gamma) points");
  // Design rows per sample: g(0, ·) for α_x, g(1, ·) for α_z.
  auto design = [&](const AlphaSample& s) {
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2, k);
    if (o.form == AlphaFitForm::SERIES) {
      for (int j = 0; j < k; ++j)
        g(basis[j].for_z() ? 1 : 0, j) = Basis(basis[j], s.beta_rad, s.gamma_rad);
    } else {
      const Alpha a = generic.EvaluateAngles(s.beta_rad, s.gamma_rad);
      g(0, 0) = a.x_N_m3;
      g(1, 0) = a.z_N_m3;
    }
    return g;
  };
  // Rank check (QR of the weighted design) before Ceres, to name the cause.
  Eigen::MatrixXd A(nres, k);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const double wx = all_std ? 1.0 / s.alpha_x_std_N_m3 : 1.0, wz = all_std ? 1.0 / s.alpha_z_std_N_m3 : 1.0;
    const Eigen::MatrixXd g = design(s);
    A.row(2 * static_cast<Eigen::Index>(i)) = g.row(0) * wx;
    A.row(2 * static_cast<Eigen::Index>(i) + 1) = g.row(1) * wz;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(1e-10);
  if (qr.rank() < k)
    throw Error("alpha fit: the (beta, gamma) points cannot separate the " + std::to_string(k) +
                " terms of order (" + std::to_string(o.order_beta) + ", " +
                std::to_string(o.order_gamma) + ") (design rank " + std::to_string(qr.rank()) +
                "); add angles or lower the order");

  Eigen::VectorXd p = Eigen::VectorXd::Zero(k);
  if (o.form == AlphaFitForm::GENERIC_SCALED) p[0] = 1.0;
  ceres::Problem problem;
  for (const auto& s : samples) {
    const double wx = all_std ? 1.0 / s.alpha_x_std_N_m3 : 1.0, wz = all_std ? 1.0 / s.alpha_z_std_N_m3 : 1.0;
    problem.AddResidualBlock(new LinearCost(Eigen::Vector2d(s.alpha_x_N_m3, s.alpha_z_N_m3),
                                            Eigen::Vector2d(wx, wz), design(s)),
                             nullptr, p.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-15;
  so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.message = summary.BriefReport();
  res.parameters = p;

  // Covariance (J^T J)^{-1} of the weighted problem.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p.data(), p.data()}};
  Eigen::MatrixXd C(k, k);
  if (!cov.Compute(blocks, &problem) || !cov.GetCovarianceBlock(p.data(), p.data(), C.data()))
    throw Error("alpha fit: the covariance could not be computed (rank-deficient design)");

  res.chi2 = 2.0 * summary.final_cost;
  res.dof = nres - k;
  res.reduced_chi2 = res.chi2 / res.dof;
  res.covariance_scaling = o.covariance_scaling == CovarianceScaling::AUTO
                               ? (all_std ? CovarianceScaling::ABSOLUTE : CovarianceScaling::RESIDUAL)
                               : o.covariance_scaling;
  if (res.covariance_scaling == CovarianceScaling::RESIDUAL) C *= res.reduced_chi2;
  res.covariance = C;
  res.standard_errors = C.diagonal().cwiseSqrt();

  // Residuals (unweighted).
  double sx = 0, sz = 0;
  for (const auto& s : samples) {
    const Eigen::Vector2d m = design(s) * p;
    res.residual_x_N_m3.push_back(s.alpha_x_N_m3 - m[0]);
    res.residual_z_N_m3.push_back(s.alpha_z_N_m3 - m[1]);
    sx += std::pow(s.alpha_x_N_m3 - m[0], 2);
    sz += std::pow(s.alpha_z_N_m3 - m[1], 2);
  }
  res.rms_x_N_m3 = std::sqrt(sx / samples.size());
  res.rms_z_N_m3 = std::sqrt(sz / samples.size());

  // ζ = α_z(0, π/2) and the dimensionless law.
  if (o.form == AlphaFitForm::SERIES) {
    Eigen::VectorXd gz = Eigen::VectorXd::Zero(k);
    for (int j = 0; j < k; ++j)
      if (basis[j].for_z()) gz[j] = Basis(basis[j], 0.0, kPi / 2);
    res.zeta_N_m3 = gz.dot(p);
    res.zeta_std_N_m3 = std::sqrt(gz.dot(C * gz));
    res.terms = basis;
    for (int j = 0; j < k; ++j) res.terms[j].value = p[j];
    if (!(res.zeta_N_m3 > 0))
      throw Error("alpha fit: the fitted alpha_z(0, 90 deg) = " + FormatNumber(res.zeta_N_m3) +
                  " N/m^3 is not positive (a plate pushed down must be resisted); check the table's signs");
    res.law.zeta_N_m3 = res.zeta_N_m3;
    res.law.terms = basis;
    for (int j = 0; j < k; ++j) res.law.terms[j].value = p[j] / res.zeta_N_m3;
  } else {
    res.zeta_N_m3 = p[0];
    res.zeta_std_N_m3 = res.standard_errors[0];
    if (!(res.zeta_N_m3 > 0))
      throw Error("alpha fit: the fitted zeta = " + FormatNumber(res.zeta_N_m3) +
                  " N/m^3 is not positive; check the table's signs");
    res.law = LiSeries::Generic(res.zeta_N_m3);
  }
  return res;
}

std::string AlphaFitResult::BriefReport() const {
  std::ostringstream os;
  os << "alpha fit (" << EnumName(form) << "): " << (converged ? "converged" : "NOT converged")
     << ", zeta = " << FormatNumber(zeta_N_m3) << " +- " << FormatNumber(zeta_std_N_m3)
     << " N/m^3, chi2/dof = " << FormatNumber(reduced_chi2) << " (dof " << dof << ", "
     << EnumName(covariance_scaling) << " covariance)";
  return os.str();
}

Rft3dSet FittedSet(const AlphaFitResult& fit, const std::string& name,
                   const std::vector<std::pair<std::string, std::string>>& provenance) {
  Rft3dSet s;
  s.name = name;
  s.description = "Li 2013 alpha maps fitted (" + std::string(EnumName(fit.form)) + ")";
  s.law = fit.law;
  s.provenance = provenance;
  std::ostringstream q;
  q << fit.reduced_chi2;
  s.provenance.emplace_back("fit_form", std::string(EnumName(fit.form)));
  s.provenance.emplace_back("fit_reduced_chi2", q.str());
  s.provenance.emplace_back("fit_covariance_scaling", std::string(EnumName(fit.covariance_scaling)));
  if (fit.form == AlphaFitForm::SERIES) {
    for (const auto& t : fit.terms) s.covariance_parameters.push_back(t.Name());
    s.covariance = fit.covariance;
  }
  return s;
}

}  // namespace grft::rft3d
