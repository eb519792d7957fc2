#include "grft/optimize/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>

#include <nlopt.h>

#include "grft/core/error.hpp"

namespace grft::optimize {

namespace {



std::string Range(const std::string& field, double v, const std::string& range) {
  return "Options." + field + " = " + FormatNumber(v) + " is outside " + range;
}

}  // namespace

bool Options::IsValid(std::string* error) const {
  if (global_max_evaluations < 1 || global_max_evaluations > 10000000)
    return ValidationFail(error, Range("global_max_evaluations", global_max_evaluations, "[1, 10000000]"));
  if (local_max_evaluations < 1 || local_max_evaluations > 10000000)
    return ValidationFail(error, Range("local_max_evaluations", local_max_evaluations, "[1, 10000000]"));
  if (!InRange(global_xtol, 0, 1)) return ValidationFail(error, Range("global_xtol", global_xtol, "[0, 1]"));
  if (!InRange(local_xtol, 0, 1)) return ValidationFail(error, Range("local_xtol", local_xtol, "[0, 1]"));
  if (!InRange(local_ftol_rel, 0, 1))
    return ValidationFail(error, Range("local_ftol_rel", local_ftol_rel, "[0, 1]"));
  if (!(local_initial_step > 0 && local_initial_step <= 0.5))
    return ValidationFail(error, Range("local_initial_step", local_initial_step, "(0, 0.5]"));
  if (!InRange(penalty, 0, 1e9)) return ValidationFail(error, Range("penalty", penalty, "[0, 1e9]"));
  if (!InRange(feasibility_tol, 0, 0.1))
    return ValidationFail(error, Range("feasibility_tol", feasibility_tol, "[0, 0.1]"));
  if (!InRange(active_tol, 0, 1)) return ValidationFail(error, Range("active_tol", active_tol, "[0, 1]"));
  return true;
}

bool Problem::IsValid(std::string* error) const {
  const std::size_t n = variable_names.size();
  if (n == 0) return ValidationFail(error, "Problem.variable_names: no decision variables");
  if (lower.size() != n || upper.size() != n)
    return ValidationFail(error, "Problem bounds: " + std::to_string(n) + " variables but " +
                           std::to_string(lower.size()) + " lower and " +
                           std::to_string(upper.size()) + " upper bounds");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (variable_names[i] == variable_names[j])
        return ValidationFail(error, "Problem.variable_names: '" + variable_names[i] + "' appears twice");
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i]))
      return ValidationFail(error, "bounds of " + variable_names[i] + ": lower " + FormatNumber(lower[i]) +
                             " and upper " + FormatNumber(upper[i]) +
                             " must be finite with lower < upper");
  }
  if (!start.empty()) {
    if (start.size() != n)
      return ValidationFail(error, "Problem.start: " + std::to_string(start.size()) + " values for " +
                             std::to_string(n) + " variables");
    for (std::size_t i = 0; i < n; ++i)
      if (!InRange(start[i], lower[i], upper[i]))
        return ValidationFail(error, "Problem.start: " + variable_names[i] + " = " +
                               FormatNumber(start[i]) + " is outside its bounds [" +
                               FormatNumber(lower[i]) + ", " + FormatNumber(upper[i]) + "]");
  }
  if (constraint_limits.size() != constraint_names.size())
    return ValidationFail(error, "Problem: " + std::to_string(constraint_names.size()) +
                           " constraint names but " + std::to_string(constraint_limits.size()) +
                           " limits");
  for (std::size_t i = 0; i < constraint_limits.size(); ++i)
    if (!std::isfinite(constraint_limits[i]) || constraint_limits[i] == 0)
      return ValidationFail(error, "constraint " + constraint_names[i] + " <= " +
                             FormatNumber(constraint_limits[i]) +
                             ": the limit must be finite and nonzero");
  if (!evaluate) return ValidationFail(error, "Problem.evaluate is not set");
  return true;
}

std::vector<std::string> Result::ActiveConstraints() const {
  std::vector<std::string> out;
  for (const auto& c : constraints)
    if (c.active) out.push_back(c.name);
  return out;
}

std::string Result::BriefReport() const {
  std::ostringstream os;
  os.precision(8);
  os << EnumName(status) << ": " << objective_name << " = " << objective << " at";
  for (std::size_t i = 0; i < x.size(); ++i)
    os << (i ? ", " : " ") << variable_names[i] << " = " << x[i];
  os << " after " << evaluations << " evaluations (" << global_algorithm << " "
     << global_evaluations << ", " << local_algorithm << " " << local_evaluations << ")";
  const auto active = ActiveConstraints();
  if (!active.empty()) {
    os << "; active:";
    for (const auto& a : active) os << " " << a;
  }
  return os.str();
}

namespace {

// The state of one run, shared with NLopt's C callbacks through void*.
struct Runner {
  const Problem& p;
  const Options& o;
  std::size_t n, m;
  double sign;  // +1 minimize, −1 maximize
  Phase phase = Phase::GLOBAL;
  int evals = 0, failed = 0;
  double scale = std::numeric_limits<double>::quiet_NaN();  // |f₀|
  double worst = -std::numeric_limits<double>::infinity();  // worst φ seen
  bool have_feasible = false;
  std::vector<double> best_x;
  double best_s = std::numeric_limits<double>::infinity();  // s·f of the best feasible
  Evaluation best_eval;
  std::vector<double> min_g;                 // smallest g_i seen
  std::vector<std::vector<double>> min_g_x;  // and where
  // The least-violating point seen (smallest Σ relative violation): where
  // constraints that are only infeasible together are named.
  double least_v = std::numeric_limits<double>::infinity();
  std::vector<double> least_x;
  std::vector<double> least_g;
  std::vector<Improvement> path;
  // The last evaluated point (COBYLA asks for f and g at the same x).
  std::vector<double> cache_u;
  Evaluation cache_e;
  bool cache_ok = false;
  std::vector<double> x_buf;
  std::exception_ptr error;
  nlopt_opt current = nullptr;

  Runner(const Problem& prob, const Options& opt)
      : p(prob),
        o(opt),
        n(prob.variable_names.size()),
        m(prob.constraint_names.size()),
        sign(prob.sense == Sense::MINIMIZE ? 1.0 : -1.0),
        min_g(m, std::numeric_limits<double>::infinity()),
        min_g_x(m),
        x_buf(n) {}

  void ToX(const double* u) {
    for (std::size_t i = 0; i < n; ++i) {
      const double w = p.upper[i] - p.lower[i];
      x_buf[i] = std::clamp(p.lower[i] + u[i] * w, p.lower[i], p.upper[i]);
    }
  }

  static bool Usable(const Evaluation& e) { return e.ok && std::isfinite(e.objective); }

  // Σ of relative violations, and whether all are within feasibility_tol.
  double Violation(const Evaluation& e, bool* feasible) const {
    double v = 0;
    bool ok = true;
    for (std::size_t i = 0; i < m; ++i) {
      const double c = p.constraint_limits[i];
      const double r = (e.constraints[i] - c) / std::fabs(c);
      if (!(r <= o.feasibility_tol)) ok = false;  // NaN is infeasible
      if (r > 0) v += r;
      if (std::isnan(r)) v += 1;
    }
    *feasible = ok;
    return v;
  }

  const Evaluation& Eval(const double* u) {
    if (cache_ok && std::equal(u, u + n, cache_u.begin())) return cache_e;
    ToX(u);
    cache_e = Evaluation{};
    cache_e.constraints.assign(m, std::numeric_limits<double>::quiet_NaN());
    p.evaluate(x_buf, &cache_e);
    if (cache_e.constraints.size() != m) {
      cache_e.ok = false;
      cache_e.constraints.assign(m, std::numeric_limits<double>::quiet_NaN());
    }
    cache_u.assign(u, u + n);
    cache_ok = true;
    ++evals;
    if (o.on_evaluation) o.on_evaluation(evals);
    if (!Usable(cache_e)) {
      ++failed;
      return cache_e;
    }
    if (std::isnan(scale)) scale = std::max(std::fabs(cache_e.objective), 1e-300);
    for (std::size_t i = 0; i < m; ++i)
      if (cache_e.constraints[i] < min_g[i]) {
        min_g[i] = cache_e.constraints[i];
        min_g_x[i] = x_buf;
      }
    bool feasible = false;
    const double v = Violation(cache_e, &feasible);
    if (v < least_v) {
      least_v = v;
      least_x = x_buf;
      least_g = cache_e.constraints;
    }
    const double s = sign * cache_e.objective;
    if (feasible && s < best_s) {
      have_feasible = true;
      best_s = s;
      best_x = x_buf;
      best_eval = cache_e;
      path.push_back({evals, phase, x_buf, cache_e.objective});
    }
    return cache_e;
  }

  double Fallback() const { return std::isfinite(worst) ? worst + (std::isnan(scale) ? 1 : scale) : 1e300; }

  double Penalized(const double* u) {
    const Evaluation& e = Eval(u);
    if (!Usable(e)) return Fallback();
    bool feasible = false;
    const double v = Violation(e, &feasible);
    const double phi = sign * e.objective + o.penalty * scale * v;
    worst = std::max(worst, phi);
    return phi;
  }

  double Plain(const double* u) {
    const Evaluation& e = Eval(u);
    if (!Usable(e)) return Fallback();
    const double phi = sign * e.objective;
    worst = std::max(worst, phi);
    return phi;
  }

  void Constraints(double* out, const double* u) {
    const Evaluation& e = Eval(u);
    for (std::size_t i = 0; i < m; ++i) {
      const double c = p.constraint_limits[i];
      const double r = (e.constraints[i] - c) / std::fabs(c);
      out[i] = (Usable(e) && std::isfinite(r)) ? r : 1.0;
    }
  }
};

// ": at the least-violating point found (x = ..., y = ...) NAME = v > limit c;
// ...; NAME <= c (smallest value found v at x = ...; never met alone);" or
// "each is met somewhere alone, not together;", so
// that constraints infeasible only together are each named, with their
// values and limits.
std::string InfeasibleDetail(const Problem& problem, const Options& options, const Runner& run) {
  std::ostringstream os;
  os.precision(6);
  const std::size_t n = problem.variable_names.size();
  auto where = [&](const std::vector<double>& x) {
    for (std::size_t k = 0; k < n && k < x.size(); ++k)
      os << (k ? ", " : "") << problem.variable_names[k] << " = " << x[k];
  };
  if (!run.least_g.empty()) {
    os << ": at the least-violating point found (";
    where(run.least_x);
    os << ")";
    int named = 0;
    for (std::size_t i = 0; i < run.m; ++i) {
      const double c = problem.constraint_limits[i], g = run.least_g[i];
      if ((g - c) / std::fabs(c) <= options.feasibility_tol) continue;
      os << (named++ ? ";" : "") << " " << problem.constraint_names[i] << " = " << g << " > limit " << c;
    }
    os << ";";
  } else {
    os << ":";
  }
  // Each constraint's smallest value: which are infeasible alone, which
  // only together.
  bool any_alone = false;
  for (std::size_t i = 0; i < run.m; ++i) {
    if (run.min_g[i] <= problem.constraint_limits[i]) continue;
    any_alone = true;
    os << " " << problem.constraint_names[i] << " <= " << problem.constraint_limits[i]
       << " (smallest value found " << run.min_g[i];
    if (!run.min_g_x[i].empty()) {
      os << " at ";
      where(run.min_g_x[i]);
    }
    os << "; never met alone);";
  }
  if (!any_alone && run.m > 1) os << " each is met somewhere alone, not together;";
  return os.str();
}

double PenalizedCallback(unsigned, const double* u, double*, void* data) {
  auto* r = static_cast<Runner*>(data);
  try {
    return r->Penalized(u);
  } catch (...) {
    r->error = std::current_exception();
    nlopt_force_stop(r->current);
    return 0;
  }
}

double PlainCallback(unsigned, const double* u, double*, void* data) {
  auto* r = static_cast<Runner*>(data);
  try {
    return r->Plain(u);
  } catch (...) {
    r->error = std::current_exception();
    nlopt_force_stop(r->current);
    return 0;
  }
}

void ConstraintCallback(unsigned, double* result, unsigned, const double* u, double*, void* data) {
  auto* r = static_cast<Runner*>(data);
  try {
    r->Constraints(result, u);
  } catch (...) {
    r->error = std::current_exception();
    nlopt_force_stop(r->current);
  }
}

std::string NloptStatusName(nlopt_result s) {
  const char* name = nlopt_result_to_string(s);
  return name ? std::string(name) : "UNKNOWN(" + std::to_string(static_cast<int>(s)) + ")";
}

// Owns an nlopt_opt.
struct Opt {
  nlopt_opt h;
  Opt(nlopt_algorithm a, unsigned n) : h(nlopt_create(a, n)) {
    if (!h) throw Error("NLopt could not create algorithm " + std::string(nlopt_algorithm_name(a)));
  }
  ~Opt() { nlopt_destroy(h); }
  Opt(const Opt&) = delete;
  Opt& operator=(const Opt&) = delete;
};

void SetUnitBounds(nlopt_opt h, std::size_t n) {
  const std::vector<double> zero(n, 0.0), one(n, 1.0);
  nlopt_set_lower_bounds(h, zero.data());
  nlopt_set_upper_bounds(h, one.data());
}

std::string AlgorithmName(nlopt_algorithm a) {
  // nlopt_algorithm_name gives a description; keep the short identifier.
  switch (a) {
    case NLOPT_GN_DIRECT_L: return "DIRECT-L";
    case NLOPT_GN_CRS2_LM: return "CRS2-LM";
    case NLOPT_G_MLSL_LDS: return "MLSL-LDS";
    case NLOPT_LN_BOBYQA: return "BOBYQA";
    case NLOPT_LN_COBYLA: return "COBYLA";
    default: return nlopt_algorithm_name(a);
  }
}

}  // namespace

Result Optimize(const Problem& problem, const Options& options) {
  std::string err;
  if (!problem.IsValid(&err)) throw Error(err);
  if (!options.IsValid(&err)) throw Error(err);
  if (options.local_algorithm == LocalAlgorithm::BOBYQA && !problem.constraint_names.empty())
    throw Error("Options.local_algorithm = bobyqa takes bounds only; the problem has " +
                std::to_string(problem.constraint_names.size()) +
                " constraints (use auto or cobyla)");

  Runner run(problem, options);
  const std::size_t n = run.n;
  Result res;
  res.variable_names = problem.variable_names;
  res.objective_name = problem.objective_name;
  res.seed = options.seed;
  nlopt_srand(static_cast<unsigned long>(options.seed));

  std::vector<double> u(n, 0.5);
  if (!problem.start.empty())
    for (std::size_t i = 0; i < n; ++i)
      u[i] = (problem.start[i] - problem.lower[i]) / (problem.upper[i] - problem.lower[i]);

  nlopt_result last_status = NLOPT_SUCCESS;
  // ---- Global phase.
  if (options.global_algorithm != GlobalAlgorithm::NONE) {
    nlopt_algorithm a = NLOPT_GN_DIRECT_L;
    if (options.global_algorithm == GlobalAlgorithm::CRS2) a = NLOPT_GN_CRS2_LM;
    if (options.global_algorithm == GlobalAlgorithm::MLSL) a = NLOPT_G_MLSL_LDS;
    Opt g(a, static_cast<unsigned>(n));
    SetUnitBounds(g.h, n);
    nlopt_set_min_objective(g.h, &PenalizedCallback, &run);
    nlopt_set_maxeval(g.h, options.global_max_evaluations);
    if (options.global_xtol > 0) nlopt_set_xtol_abs1(g.h, options.global_xtol);
    std::unique_ptr<Opt> local;
    if (a == NLOPT_G_MLSL_LDS) {
      local = std::make_unique<Opt>(NLOPT_LN_BOBYQA, static_cast<unsigned>(n));
      nlopt_set_xtol_abs1(local->h, 1e-4);
      nlopt_set_ftol_rel(local->h, 1e-8);
      nlopt_set_local_optimizer(g.h, local->h);
    }
    run.current = g.h;
    run.phase = Phase::GLOBAL;
    double f = 0;
    last_status = nlopt_optimize(g.h, u.data(), &f);
    if (run.error) std::rethrow_exception(run.error);
    res.global_algorithm = AlgorithmName(a);
    res.global_nlopt_status = static_cast<int>(last_status);
    res.global_nlopt_status_string = NloptStatusName(last_status);
    res.global_evaluations = run.evals;
    if (!run.have_feasible) {
      std::ostringstream os;
      os.precision(6);
      if (run.m == 0 || run.evals == run.failed) {
        os << "the model failed at all " << run.evals << " points of the global phase";
        throw Error(os.str());
      }
      os << "infeasible constraints: none of the " << run.evals
         << " points evaluated within the bounds satisfies them";
      os << InfeasibleDetail(problem, options, run);
      os << " relax the limits or widen the bounds";
      throw Error(os.str());
    }
    for (std::size_t i = 0; i < n; ++i)
      u[i] = (run.best_x[i] - problem.lower[i]) / (problem.upper[i] - problem.lower[i]);
  } else {
    res.global_algorithm = "none";
  }

  // ---- Local polish.
  LocalAlgorithm la = options.local_algorithm;
  if (la == LocalAlgorithm::AUTO)
    la = problem.constraint_names.empty() ? LocalAlgorithm::BOBYQA : LocalAlgorithm::COBYLA;
  // Powell's BOBYQA needs at least two variables; COBYLA is its stand-in.
  if (la == LocalAlgorithm::BOBYQA && n < 2) la = LocalAlgorithm::COBYLA;
  if (la != LocalAlgorithm::NONE) {
    const nlopt_algorithm a = la == LocalAlgorithm::BOBYQA ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA;
    Opt l(a, static_cast<unsigned>(n));
    SetUnitBounds(l.h, n);
    nlopt_set_min_objective(l.h, &PlainCallback, &run);
    if (!problem.constraint_names.empty()) {
      const std::vector<double> tol(run.m, options.feasibility_tol * 0.1);
      nlopt_add_inequality_mconstraint(l.h, static_cast<unsigned>(run.m), &ConstraintCallback, &run,
                                       tol.data());
    }
    nlopt_set_maxeval(l.h, options.local_max_evaluations);
    if (options.local_xtol > 0) nlopt_set_xtol_abs1(l.h, options.local_xtol);
    if (options.local_ftol_rel > 0) nlopt_set_ftol_rel(l.h, options.local_ftol_rel);
    nlopt_set_initial_step1(l.h, options.local_initial_step);
    run.current = l.h;
    run.phase = Phase::LOCAL;
    const int before = run.evals;
    double f = 0;
    last_status = nlopt_optimize(l.h, u.data(), &f);
    if (run.error) std::rethrow_exception(run.error);
    res.local_algorithm = AlgorithmName(a);
    res.local_nlopt_status = static_cast<int>(last_status);
    res.local_nlopt_status_string = NloptStatusName(last_status);
    res.local_evaluations = run.evals - before;
  } else {
    res.local_algorithm = "none";
  }
  res.evaluations = run.evals;
  res.failed_evaluations = run.failed;
  if (!run.have_feasible)
    throw Error("infeasible constraints: none of the " + std::to_string(run.evals) +
                " points evaluated from the start satisfies them" + InfeasibleDetail(problem, options, run) +
                " relax the limits, widen the bounds or use a global algorithm");

  res.x = run.best_x;
  res.objective = run.best_eval.objective;
  res.path = run.path;
  for (std::size_t i = 0; i < run.m; ++i) {
    ConstraintReport c;
    c.name = problem.constraint_names[i];
    c.limit = problem.constraint_limits[i];
    c.value = run.best_eval.constraints[i];
    const double r = (c.value - c.limit) / std::fabs(c.limit);
    c.satisfied = r <= options.feasibility_tol;
    c.active = std::fabs(r) <= options.active_tol;
    res.constraints.push_back(c);
  }
  switch (last_status) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      res.status = Status::CONVERGED;
      res.message = "converged (" + NloptStatusName(last_status) + ")";
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      res.status = Status::CONVERGED;
      res.message = "converged to round-off (NLopt ROUNDOFF_LIMITED)";
      break;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      res.status = Status::MAX_EVALUATIONS;
      res.message = "evaluation budget spent before the tolerances were met (" +
                    NloptStatusName(last_status) + "); the best point is reported";
      break;
    default:
      res.status = Status::FAILURE;
      res.message = "NLopt failed: " + NloptStatusName(last_status) + " (" +
                    std::to_string(static_cast<int>(last_status)) + ")";
      break;
  }
  if (run.failed > 0)
    res.message += "; the model failed at " + std::to_string(run.failed) + " points";
  return res;
}

}  // namespace grft::optimize
