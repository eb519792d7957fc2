#include "grft/fit/fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::fit {

namespace {

// One scaled residual (F_c(ψ; p) − F_obs) / σ of one force component, for
// ceres::AutoDiffCostFunction<ComponentResidual, 1, N>.
struct ComponentResidual {
  ModelSetup setup;
  double psi_rad;
  double observed_N;
  double inv_sigma;
  bool perp;  // true: F⊥, false: F∥

  template <class T>
  bool operator()(const T* p, T* r) const {
    const forcelaw::Components<T> f = ModelForces(setup, p, T(psi_rad));
    r[0] = ((perp ? f.perp : f.par) - T(observed_N)) * T(inv_sigma);
    return true;
  }
};

template <int N>
ceres::CostFunction* MakeCost(const ComponentResidual& c) {
  return new ceres::AutoDiffCostFunction<ComponentResidual, 1, N>(new ComponentResidual(c));
}

ceres::CostFunction* MakeCost(const ComponentResidual& c, int n) {
  switch (n) {
    case 2: return MakeCost<2>(c);
    case 3: return MakeCost<3>(c);
    case 4: return MakeCost<4>(c);
  }
  return nullptr;
}

ceres::LossFunction* MakeLoss(Loss l, double scale) {
  switch (l) {
    case Loss::NONE: return nullptr;
    case Loss::HUBER: return new ceres::HuberLoss(scale);
    case Loss::CAUCHY: return new ceres::CauchyLoss(scale);
    case Loss::SOFT_L1: return new ceres::SoftLOneLoss(scale);
  }
  return nullptr;
}

// The residuals of the problem, as data for Ceres and for the statistics.
struct Data {
  ModelSetup setup;
  std::vector<double> psi_rad, obs_perp, obs_par, inv_perp, inv_par;
};

Data MakeData(const DragTable& t, const ModelSetup& setup) {
  Data d;
  d.setup = setup;
  for (std::size_t i = 0; i < t.size(); ++i) {
    d.psi_rad.push_back(t.psi_deg[i] * kPi / 180.0);
    d.obs_perp.push_back(t.F_perp_N[i]);
    d.obs_par.push_back(t.F_par_N[i]);
    d.inv_perp.push_back(t.has_std() ? 1.0 / t.F_perp_std_N[i] : 1.0);
    d.inv_par.push_back(t.has_std() ? 1.0 / t.F_par_std_N[i] : 1.0);
  }
  return d;
}

void BuildProblem(const Data& d, const Options& o, const std::vector<ParameterInfo>& info,
                  double* p, ceres::Problem* problem) {
  const int n = static_cast<int>(info.size());
  // One loss object shared by all blocks; the problem deletes it once.
  ceres::LossFunction* loss = MakeLoss(o.loss, o.loss_scale);
  for (std::size_t i = 0; i < d.psi_rad.size(); ++i) {
    problem->AddResidualBlock(
        MakeCost({d.setup, d.psi_rad[i], d.obs_perp[i], d.inv_perp[i], true}, n), loss, p);
    problem->AddResidualBlock(
        MakeCost({d.setup, d.psi_rad[i], d.obs_par[i], d.inv_par[i], false}, n), loss, p);
  }
  for (int k = 0; k < n; ++k) {
    problem->SetParameterLowerBound(p, k, info[static_cast<std::size_t>(k)].lower);
    problem->SetParameterUpperBound(p, k, info[static_cast<std::size_t>(k)].upper);
  }
}

// Scaled model − data residuals (no loss), 2 per point: ⊥ then ∥.
Eigen::VectorXd ScaledResiduals(const Data& d, const std::vector<double>& p, bool scaled) {
  const std::size_t m = d.psi_rad.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(2 * m));
  for (std::size_t i = 0; i < m; ++i) {
    const auto f = ModelForces(d.setup, p.data(), d.psi_rad[i]);
    const auto k = static_cast<Eigen::Index>(2 * i);
    r(k) = (f.perp - d.obs_perp[i]) * (scaled ? d.inv_perp[i] : 1.0);
    r(k + 1) = (f.par - d.obs_par[i]) * (scaled ? d.inv_par[i] : 1.0);
  }
  return r;
}

// The linear parameters at a fixed value of the nonlinear ones, by weighted
// linear least squares (the model is linear, without offset, in them).
void SolveLinear(const Data& d, const std::vector<ParameterInfo>& info, std::vector<double>* p) {
  std::vector<int> lin;
  for (std::size_t k = 0; k < info.size(); ++k)
    if (info[k].linear) lin.push_back(static_cast<int>(k));
  const std::size_t m = d.psi_rad.size();
  Eigen::MatrixXd A(static_cast<Eigen::Index>(2 * m), static_cast<Eigen::Index>(lin.size()));
  Eigen::VectorXd y(static_cast<Eigen::Index>(2 * m));
  for (std::size_t j = 0; j < lin.size(); ++j) {
    std::vector<double> q = *p;
    for (int k : lin) q[static_cast<std::size_t>(k)] = 0.0;
    q[static_cast<std::size_t>(lin[j])] = 1.0;
    for (std::size_t i = 0; i < m; ++i) {
      const auto f = ModelForces(d.setup, q.data(), d.psi_rad[i]);
      A(static_cast<Eigen::Index>(2 * i), static_cast<Eigen::Index>(j)) = f.perp * d.inv_perp[i];
      A(static_cast<Eigen::Index>(2 * i + 1), static_cast<Eigen::Index>(j)) = f.par * d.inv_par[i];
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    y(static_cast<Eigen::Index>(2 * i)) = d.obs_perp[i] * d.inv_perp[i];
    y(static_cast<Eigen::Index>(2 * i + 1)) = d.obs_par[i] * d.inv_par[i];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  for (std::size_t j = 0; j < lin.size(); ++j) {
    const auto& pi = info[static_cast<std::size_t>(lin[j])];
    double v = x(static_cast<Eigen::Index>(j));
    if (!std::isfinite(v)) v = 0.0;
    (*p)[static_cast<std::size_t>(lin[j])] = std::clamp(v, pi.lower, pi.upper);
  }
}

std::vector<double> MakeStart(const Data& d, const Options& o,
                              const std::vector<ParameterInfo>& info, int k,
                              std::mt19937_64& rng) {
  const std::size_t n = info.size();
  std::vector<double> p(n, 0.0);
  if (k == 0 && !o.initial.empty()) {
    p = o.initial;
    for (std::size_t j = 0; j < n; ++j) p[j] = std::clamp(p[j], info[j].lower, info[j].upper);
    return p;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  bool has_nonlinear = false;
  for (std::size_t j = 0; j < n; ++j) {
    if (info[j].linear) continue;
    has_nonlinear = true;
    if (o.model == FitModel::EQ13) {
      p[j] = k == 0 ? 1.0 : std::exp(std::log(0.05) + u(rng) * std::log(20.0 / 0.05));  // γ
    } else {
      p[j] = k == 0 ? 20.0 : 2.0 + 58.0 * u(rng);  // γ₀ [deg]
    }
  }
  SolveLinear(d, info, &p);
  if (!has_nonlinear && k > 0) {
    // A linear model has one minimum; perturb to exercise the solver.
    for (std::size_t j = 0; j < n; ++j) {
      const double f = std::exp(std::log(0.2) + u(rng) * std::log(25.0));
      p[j] = std::clamp(p[j] * f, info[j].lower, info[j].upper);
    }
  }
  return p;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

bool Options::IsValid(std::string* error) const {
  // What the inclusive declared ranges cannot say (strict bounds, sizes),
  // around the declared ranges themselves.
  if (!(loss_scale > 0 && loss_scale <= 1e12))
    return ValidationFail(error, "loss_scale = " + FormatNumber(loss_scale) + " is outside (0, 1e12]");
  if (!schema::CheckRanges(*this, error)) return false;
  const std::size_t n = ModelParameters(model).size();
  if (!initial.empty() && initial.size() != n)
    return ValidationFail(error, "initial has " + std::to_string(initial.size()) + " values; model " +
                           std::string(EnumName(model)) + " has " + std::to_string(n) + " parameters");
  for (double v : initial)
    if (!std::isfinite(v)) return ValidationFail(error, "initial values must be finite");
  if (!(agreement_rel_tol < 1) || !(agreement_stderr_fraction < 10))
    return ValidationFail(error, "agreement_rel_tol must be in [0, 1), agreement_stderr_fraction in [0, 10)");
  if (!(min_reciprocal_condition > 0 && min_reciprocal_condition < 1))
    return ValidationFail(error, "min_reciprocal_condition must be in (0, 1)");
  return true;
}

std::vector<double> Result::Values() const {
  std::vector<double> v;
  for (const auto& p : parameters) v.push_back(p.value);
  return v;
}

std::string Result::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << EnumName(status) << ": ";
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    os << (i ? ", " : "") << parameters[i].name << " = " << parameters[i].value << " ± "
       << parameters[i].standard_error;
  }
  os << "; rms = " << rms_residual_N << " N, reduced chi2 = " << reduced_chi2
     << ", R2 = " << r_squared << ", starts agreeing " << starts_agreeing << "/" << starts.size()
     << " (" << message << ")";
  return os.str();
}

std::string ResolveSetup(const DragTable& t, const Options& o, ModelSetup* s) {
  s->model = o.model;
  s->part = o.part;
  auto pick = [&](const std::optional<double>& opt, const char* key, double fallback) {
    if (opt) return *opt;
    return t.MetaNumberOr(key, fallback, 1e-9, 1e6);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (o.model == FitModel::EQ11 || o.model == FitModel::EQ12) {
    s->cylinder_length_m = pick(o.cylinder_length_m, "cylinder_length_m", nan);
    s->cylinder_radius_m = pick(o.cylinder_radius_m, "cylinder_radius_m", nan);
    if (std::isnan(s->cylinder_length_m) || std::isnan(s->cylinder_radius_m))
      return "model " + std::string(EnumName(o.model)) +
             " needs the cylinder's length l and radius r: give --cylinder-length-m and "
             "--cylinder-radius-m, or metadata '# cylinder_length_m: ...' and "
             "'# cylinder_radius_m: ...' in " + (t.source.empty() ? "the table" : t.source);
  }
  if (o.model == FitModel::EQ10) {
    s->speed_m_s = pick(o.speed_m_s, "speed_m_s", nan);
    s->area_m2 = pick(o.area_m2, "area_m2", 1.0);
    if (std::isnan(s->speed_m_s))
      return "model eq10 needs the drag speed: give --speed-m-s or metadata '# speed_m_s: ...' in " +
             (t.source.empty() ? std::string("the table") : t.source);
  }
  return "";
}

Result Fit(const DragTable& raw_table, const Options& options) {
  std::string err;
  if (!options.IsValid(&err)) throw Error("fit options: " + err);
  Result res;
  res.options = options;
  const DragTable table = ApplyRepeatedAngles(raw_table, options.repeated_angles, &res.merged_angles);
  const std::vector<ParameterInfo> info = ModelParameters(options.model);
  const int n = static_cast<int>(info.size());
  const int m = static_cast<int>(table.size());
  res.points = m;
  res.residuals = 2 * m;
  res.dof = 2 * m - n;
  for (const auto& pi : info) res.parameters.push_back({pi.name, std::nan(""), std::nan(""),
                                                        pi.lower, pi.upper, false});
  const std::string where = table.source.empty() ? "the table" : table.source;

  // Refusals that need no solve.
  if (m < n) {
    res.status = Status::TOO_FEW_POINTS;
    res.message = where + " has " + std::to_string(m) + " angle(s); model " +
                  std::string(EnumName(options.model)) + " has " + std::to_string(n) +
                  " parameters and needs at least " + std::to_string(n) + " angles";
    return res;
  }
  const auto [lo, hi] = std::minmax_element(table.psi_deg.begin(), table.psi_deg.end());
  if (*hi - *lo < options.min_angle_span_deg) {
    res.status = Status::NARROW_ANGLES;
    res.message = "the angles in " + where + " span only " + FormatNumber(*hi - *lo) +
                  " deg (" + FormatNumber(*lo) + " to " + FormatNumber(*hi) +
                  "); at least " + FormatNumber(options.min_angle_span_deg) +
                  " deg are needed to determine the shape of the law";
    return res;
  }
  ModelSetup setup;
  err = ResolveSetup(table, options, &setup);
  if (!err.empty()) {
    res.status = Status::MISSING_GEOMETRY;
    res.message = err;
    return res;
  }
  if (options.model == FitModel::EQ11 || options.model == FitModel::EQ12) {
    res.options.cylinder_length_m = setup.cylinder_length_m;
    res.options.cylinder_radius_m = setup.cylinder_radius_m;
  }
  if (options.model == FitModel::EQ10) {
    res.options.speed_m_s = setup.speed_m_s;
    res.options.area_m2 = setup.area_m2;
  }
  const Data d = MakeData(table, setup);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.num_threads = 1;

  std::mt19937_64 rng(options.seed);
  int best = -1;
  std::string best_report;
  for (int k = 0; k < options.starts; ++k) {
    StartReport sr;
    sr.initial = MakeStart(d, options, info, k, rng);
    std::vector<double> p = sr.initial;
    ceres::Problem problem;
    BuildProblem(d, options, info, p.data(), &problem);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    sr.final = p;
    sr.cost = summary.final_cost;
    sr.converged = summary.termination_type == ceres::CONVERGENCE && std::isfinite(sr.cost);
    sr.iterations = static_cast<int>(summary.iterations.size());
    if (sr.converged) {
      ++res.starts_converged;
      if (best < 0 || sr.cost < res.starts[static_cast<std::size_t>(best)].cost) {
        best = k;
        best_report = summary.BriefReport();
      }
    }
    res.starts.push_back(sr);
  }
  if (best < 0) {
    res.status = Status::NOT_CONVERGED;
    res.message = "none of " + std::to_string(options.starts) + " starts converged within " +
                  std::to_string(options.max_iterations) +
                  " iterations; the parameters may run off along a valley of the cost (e.g. "
                  "eq13 with gamma << 1 fixes only C_S*gamma): try more angles, less noise or "
                  "--starts";
    return res;
  }
  std::vector<double> p = res.starts[static_cast<std::size_t>(best)].final;
  res.ceres_report = best_report;
  res.cost = res.starts[static_cast<std::size_t>(best)].cost;
  for (int k = 0; k < n; ++k) {
    auto& fp = res.parameters[static_cast<std::size_t>(k)];
    fp.value = p[static_cast<std::size_t>(k)];
    const double tol = 1e-9 * (1.0 + std::fabs(fp.value));
    fp.at_bound = std::fabs(fp.value - fp.lower) <= tol || std::fabs(fp.value - fp.upper) <= tol;
  }

  // Statistics of the best fit.
  const Eigen::VectorXd raw = ScaledResiduals(d, p, false);
  const Eigen::VectorXd scaled = ScaledResiduals(d, p, true);
  res.rms_residual_N = std::sqrt(raw.squaredNorm() / static_cast<double>(raw.size()));
  const double chi2 = scaled.squaredNorm();
  if (table.has_std() && res.dof > 0) res.reduced_chi2 = chi2 / res.dof;
  {
    double mean_perp = 0, mean_par = 0;
    for (int i = 0; i < m; ++i) {
      mean_perp += d.obs_perp[static_cast<std::size_t>(i)] / m;
      mean_par += d.obs_par[static_cast<std::size_t>(i)] / m;
    }
    double ss_tot = 0;
    for (int i = 0; i < m; ++i) {
      ss_tot += std::pow(d.obs_perp[static_cast<std::size_t>(i)] - mean_perp, 2) +
                std::pow(d.obs_par[static_cast<std::size_t>(i)] - mean_par, 2);
    }
    res.r_squared = ss_tot > 0 ? 1.0 - raw.squaredNorm() / ss_tot : std::nan("");
  }
  for (int i = 0; i < m; ++i) {
    res.residuals_perp_N.push_back(raw(2 * i));
    res.residuals_par_N.push_back(raw(2 * i + 1));
  }

  // Covariance at the best start.
  ceres::Problem problem;
  BuildProblem(d, options, info, p.data(), &problem);
  {
    // Scale-free singularity check on the column-normalised Jacobian, so the
    // refusal names the parameters the data do not determine.
    ceres::CRSMatrix crs;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int q = crs.rows[static_cast<std::size_t>(r)];
           q < crs.rows[static_cast<std::size_t>(r) + 1]; ++q)
        J(r, crs.cols[static_cast<std::size_t>(q)]) = crs.values[static_cast<std::size_t>(q)];
    const Eigen::VectorXd norms = J.colwise().norm();
    std::vector<std::string> zero;
    for (int k = 0; k < n; ++k)
      if (!(norms(k) > 0) || !std::isfinite(norms(k)))
        zero.push_back(info[static_cast<std::size_t>(k)].name);
    if (!zero.empty()) {
      res.status = Status::SINGULAR_COVARIANCE;
      res.message = "singular covariance: the data in " + where +
                    " do not constrain " + Join(zero) + " (zero sensitivity at the fit)";
      return res;
    }
    Eigen::MatrixXd Jn = J;
    for (int k = 0; k < n; ++k) Jn.col(k) /= norms(k);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jn, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    const double rcond = sv(n - 1) / sv(0);
    if (!(rcond >= options.min_reciprocal_condition)) {
      const Eigen::VectorXd v = svd.matrixV().col(n - 1);
      std::vector<std::string> involved;
      for (int k = 0; k < n; ++k)
        if (std::fabs(v(k)) > 0.2) involved.push_back(info[static_cast<std::size_t>(k)].name);
      res.status = Status::SINGULAR_COVARIANCE;
      res.message = "singular covariance: the data in " + where +
                    " cannot separate " + Join(involved) + " (reciprocal condition number " +
                    FormatNumber(rcond) + " < " + FormatNumber(options.min_reciprocal_condition) +
                    ")";
      return res;
    }
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-30;  // checked above, scale-free
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p.data(), p.data()}};
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(n, n);
  if (!cov.Compute(blocks, &problem) || !cov.GetCovarianceBlock(p.data(), p.data(), C.data())) {
    res.status = Status::SINGULAR_COVARIANCE;
    res.message = "singular covariance: ceres::Covariance could not invert JᵀJ for " + where;
    return res;
  }
  CovarianceScaling scaling = options.covariance_scaling;
  if (scaling == CovarianceScaling::AUTO)
    scaling = table.has_std() ? CovarianceScaling::ABSOLUTE : CovarianceScaling::RESIDUAL;
  res.covariance_scaling_used = scaling;
  res.covariance = 0.5 * (C + C.transpose());  // exactly symmetric
  if (scaling == CovarianceScaling::RESIDUAL && res.dof > 0) res.covariance *= chi2 / res.dof;
  res.correlation.resize(n, n);
  for (int i = 0; i < n; ++i) {
    res.parameters[static_cast<std::size_t>(i)].standard_error = std::sqrt(res.covariance(i, i));
    for (int j = 0; j < n; ++j) {
      const double den = std::sqrt(res.covariance(i, i) * res.covariance(j, j));
      res.correlation(i, j) = den > 0 ? res.covariance(i, j) / den : (i == j ? 1.0 : 0.0);
    }
  }

  // Agreement of the starts with the best.
  for (auto& sr : res.starts) {
    if (!sr.converged) continue;
    bool agree = true;
    for (int k = 0; k < n; ++k) {
      const auto& fp = res.parameters[static_cast<std::size_t>(k)];
      const double tol = std::max(options.agreement_rel_tol * std::fabs(fp.value),
                                  options.agreement_stderr_fraction * fp.standard_error);
      agree = agree && std::fabs(sr.final[static_cast<std::size_t>(k)] - fp.value) <= tol;
    }
    sr.agrees_with_best = agree;
    if (agree) ++res.starts_agreeing;
  }
  res.starts_agree = res.starts_agreeing == res.starts_converged;

  res.status = Status::CONVERGED;
  std::ostringstream msg;
  msg << res.starts_agreeing << " of " << res.starts.size() << " starts agree";
  if (res.starts_converged < static_cast<int>(res.starts.size()))
    msg << ", " << (res.starts.size() - static_cast<std::size_t>(res.starts_converged))
        << " did not converge";
  if (!res.starts_agree) msg << "; WARNING: converged starts disagree (local minima), best kept";
  std::vector<std::string> bound;
  for (const auto& fp : res.parameters)
    if (fp.at_bound) bound.push_back(fp.name);
  if (!bound.empty())
    msg << "; WARNING: " << Join(bound)
        << " at a bound, its standard error is not meaningful";
  if (res.dof == 0) msg << "; WARNING: no degrees of freedom left";
  res.message = msg.str();
  return res;
}

std::vector<double> ParametersFromSet(const forcelaw::ParameterSet& set, FitModel model,
                                      RodPart part) {
  const auto& law = set.law;
  auto need = [&](forcelaw::Model want) {
    if (law.model() != want)
      throw Error("parameter set " + (set.source_file.empty() ? set.name : set.source_file) +
                  " has model " + forcelaw::ModelToString(law.model()) + "; fit model " +
                  std::string(EnumName(model)) + " needs a " + forcelaw::ModelToString(want) + " set");
  };
  switch (model) {
    case FitModel::EQ13: {
      need(forcelaw::Model::ROD_EQ13);
      const auto& r = part == RodPart::SIDEWALL ? law.rod_sidewall() : law.rod_endcap();
      return {r.C_S, r.C_F, r.C_L, r.gamma};
    }
    case FitModel::EQ11:
    case FitModel::EQ12: {
      need(forcelaw::Model::CYLINDER_EQ12);
      const auto& c = law.cylinder();
      return {c.C_S, c.C_F, RadToDeg(c.gamma0)};
    }
    case FitModel::EQ10: {
      need(forcelaw::Model::VISCOUS_EQ10);
      return {law.viscous().C_N, law.viscous().C_L};
    }
  }
  return {};
}

}  // namespace grft::fit
