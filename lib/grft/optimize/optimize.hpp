// Global-then-local, derivative-free optimization of a small box-bounded
// problem with inequality constraints, on NLopt (docs/optimize.md).
//
// Strategy. The variables are mapped to the unit cube. A GLOBAL phase
// (default DIRECT-L, NLOPT_GN_DIRECT_L) explores the whole box on a
// penalized objective
//
//   φ(x) = s·f(x) + ρ |f₀| Σ_i max(0, (g_i(x) − c_i) / |c_i|),
//
// (s = ±1 for minimize/maximize, f₀ the objective at the first evaluated
// point, ρ = Options::penalty, g_i ≤ c_i the constraints), because DIRECT-L,
// CRS2 and MLSL take bounds only. A LOCAL phase then polishes the best
// feasible point the global phase saw: BOBYQA (NLOPT_LN_BOBYQA) without
// constraints, COBYLA (NLOPT_LN_COBYLA) with the true constraints
// (g_i − c_i)/|c_i| ≤ 0.
//
// Why DIRECT-L by default: the gait problems have 1-4 variables, an
// objective that costs milliseconds and is continuous but only piecewise
// smooth (kinks where an element's angle of attack changes sign), and
// several local optima in some sets (thrust-dominated vs. head-drag-dominated
// branches). DIRECT-L (Gablonsky & Kelley 2001) is deterministic (the
// same answer for every seed), needs no population size, and its
// trisection of the most promising boxes locates the basin of the global
// optimum in a few hundred evaluations in 2-3 dimensions; it is poor at
// fine convergence, which is what the local polish is for. CRS2 (controlled
// random search with local mutation) and MLSL (multi-level single linkage
// with low-discrepancy starts and BOBYQA descents) are available for higher
// dimensions; they are the ones that use the seed (nlopt_srand).
//
// Non-convergence is never an exception: it is Result::status. Invalid
// problems or options, and constraints that no evaluated point satisfied
// (infeasible), throw grft::Error.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"

namespace grft::optimize {

enum class GlobalAlgorithm {
  DIRECT_L,  ///< NLOPT_GN_DIRECT_L: deterministic box subdivision (default)
  CRS2,      ///< NLOPT_GN_CRS2_LM: controlled random search (seeded)
  MLSL,      ///< NLOPT_G_MLSL_LDS with BOBYQA descents (seeded)
  NONE,      ///< skip: local polish from Problem::start
};
inline constexpr EnumTable<GlobalAlgorithm, 4> kGlobalAlgorithmNames{
    {{{GlobalAlgorithm::DIRECT_L, "direct-l"},
      {GlobalAlgorithm::CRS2, "crs2"},
      {GlobalAlgorithm::MLSL, "mlsl"},
      {GlobalAlgorithm::NONE, "none"}}}};
constexpr const auto& EnumNames(GlobalAlgorithm) { return kGlobalAlgorithmNames; }

enum class LocalAlgorithm {
  AUTO,    ///< BOBYQA without constraints, COBYLA with
  BOBYQA,  ///< NLOPT_LN_BOBYQA (bounds only; rejected with constraints)
  COBYLA,  ///< NLOPT_LN_COBYLA
  NONE,    ///< no polish: the global phase's best feasible point
};
inline constexpr EnumTable<LocalAlgorithm, 4> kLocalAlgorithmNames{
    {{{LocalAlgorithm::AUTO, "auto"},
      {LocalAlgorithm::BOBYQA, "bobyqa"},
      {LocalAlgorithm::COBYLA, "cobyla"},
      {LocalAlgorithm::NONE, "none"}}}};
constexpr const auto& EnumNames(LocalAlgorithm) { return kLocalAlgorithmNames; }

struct Options {
  GlobalAlgorithm global_algorithm = GlobalAlgorithm::DIRECT_L;
  /// Evaluation budget of the global phase, in [1, 10⁷]. DIRECT-L nearly
  /// always stops on this budget; ~100 per dimension locates the basin of
  /// smooth low-dimensional problems.
  int global_max_evaluations = 200;
  /// Stop the global phase when the unit-cube step falls below this, in
  /// [0, 1] (0: budget only).
  double global_xtol = 0;
  LocalAlgorithm local_algorithm = LocalAlgorithm::AUTO;
  /// Evaluation budget of the local phase, in [1, 10⁷].
  int local_max_evaluations = 300;
  /// Local stopping tolerance on x, in unit-cube coordinates (a fraction of
  /// each bound range), in [0, 1].
  double local_xtol = 1e-7;
  /// Local stopping tolerance on the relative change of f, in [0, 1].
  double local_ftol_rel = 1e-12;
  /// Initial local step, unit-cube coordinates, in (0, 0.5].
  double local_initial_step = 0.02;
  /// Penalty weight ρ of the global phase, in [0, 10⁹] (see above).
  double penalty = 100;
  /// A point is feasible when every (g_i − c_i)/|c_i| <= feasibility_tol,
  /// in [0, 0.1].
  double feasibility_tol = 1e-6;
  /// A constraint is reported active when |g_i − c_i| <= active_tol |c_i|,
  /// in [0, 1].
  double active_tol = 1e-3;
  /// Seed of NLopt's generator (nlopt_srand) for CRS2 and MLSL; echoed in
  /// the result. DIRECT-L, BOBYQA and COBYLA are deterministic.
  std::uint64_t seed = 1;
  /// Called after each model evaluation with the number so far (progress).
  /// An exception it throws stops the optimization and propagates out of
  /// Optimize (the Python module stops a run on Ctrl-C this way).
  std::function<void(int)> on_evaluation;

  bool IsValid(std::string* error) const;
};

/// One model evaluation: the objective and every constraint quantity g_i.
struct Evaluation {
  double objective = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> constraints;  ///< g_i, same order as Problem::constraint_names
  bool ok = true;                   ///< false: the model failed at this point
};

enum class Sense { MINIMIZE, MAXIMIZE };
inline constexpr EnumTable<Sense, 2> kSenseNames{
    {{{Sense::MINIMIZE, "minimize"}, {Sense::MAXIMIZE, "maximize"}}}};
constexpr const auto& EnumNames(Sense) { return kSenseNames; }

/// A box-bounded problem: optimize f(x) subject to g_i(x) <= c_i.
struct Problem {
  std::vector<std::string> variable_names;
  std::vector<double> lower, upper;  ///< bounds, lower < upper, finite
  /// Start of the local phase when global_algorithm is NONE (empty: the
  /// centre of the box); must lie within the bounds.
  std::vector<double> start;
  Sense sense = Sense::MINIMIZE;
  std::string objective_name = "objective";
  std::vector<std::string> constraint_names;
  std::vector<double> constraint_limits;  ///< c_i, finite and nonzero
  /// Fills an Evaluation at x (x has variable_names.size() entries). Non-
  /// finite objectives or ok = false mark a failed point (penalized). May
  /// throw grft::Error, which aborts the run and propagates.
  std::function<void(const std::vector<double>& x, Evaluation* e)> evaluate;

  bool IsValid(std::string* error) const;
};

enum class Status {
  NOT_RUN,          ///< Optimize was not called
  CONVERGED,        ///< the last phase met its x or f tolerance
  MAX_EVALUATIONS,  ///< the last phase ran out of evaluations (result usable, maybe not converged)
  FAILURE,          ///< NLopt failed (see message and the raw statuses)
};
inline constexpr EnumTable<Status, 4> kStatusNames{{{{Status::NOT_RUN, "NOT_RUN"},
                                                     {Status::CONVERGED, "CONVERGED"},
                                                     {Status::MAX_EVALUATIONS, "MAX_EVALUATIONS"},
                                                     {Status::FAILURE, "FAILURE"}}}};
constexpr const auto& EnumNames(Status) { return kStatusNames; }

enum class Phase { GLOBAL, LOCAL, INTEGER };
inline constexpr EnumTable<Phase, 3> kPhaseNames{
    {{{Phase::GLOBAL, "global"}, {Phase::LOCAL, "local"}, {Phase::INTEGER, "integer"}}}};
constexpr const auto& EnumNames(Phase) { return kPhaseNames; }

/// A new best feasible point, in the order found.
struct Improvement {
  int evaluation = 0;  ///< 1-based index over the whole run
  Phase phase = Phase::GLOBAL;
  std::vector<double> x;
  double objective = 0;
};

struct ConstraintReport {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();  ///< g_i at the optimum
  double limit = std::numeric_limits<double>::quiet_NaN();  ///< c_i
  bool satisfied = false;  ///< within feasibility_tol
  bool active = false;     ///< within active_tol of the limit
};

struct Result {
  Status status = Status::NOT_RUN;
  std::string message = "Optimize was not called";
  std::vector<std::string> variable_names;
  std::vector<double> x;  ///< the optimum
  std::string objective_name;
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< f at x (natural sign)
  std::vector<ConstraintReport> constraints;
  // NLopt details: raw nlopt_result codes and their names (0 / "NOT_RUN"
  // for a skipped phase).
  std::string global_algorithm, local_algorithm;  ///< NLopt algorithm names
  int global_nlopt_status = 0, local_nlopt_status = 0;
  std::string global_nlopt_status_string = "NOT_RUN", local_nlopt_status_string = "NOT_RUN";
  int evaluations = 0, global_evaluations = 0, local_evaluations = 0;
  int failed_evaluations = 0;  ///< points where the model failed
  std::vector<Improvement> path;
  std::uint64_t seed = 0;

  bool IsUsable() const { return status == Status::CONVERGED || status == Status::MAX_EVALUATIONS; }
  /// Names of the active constraints.
  std::vector<std::string> ActiveConstraints() const;
  std::string BriefReport() const;
};

/// Runs the global phase, then the local polish.
/// @throws grft::Error for an invalid problem or options, when no evaluated
/// point satisfied the constraints (the message names each violated
/// constraint, its limit and the smallest value seen), or when evaluate
/// throws.
Result Optimize(const Problem& problem, const Options& options);

}  // namespace grft::optimize
