// The generic global-then-local optimizer (optimize.hpp) on problems with
// known answers.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/optimize/optimize.hpp"

namespace grft::optimize {
namespace {


// Shifted 2-D Rastrigin on [-5.12, 5.12]²:
//   f(x) = 20 + Σ_i [z_i² − 10 cos(2π z_i)],  z = x − s,
// with s = (1.2345, −2.1357). Its unique global minimum is f = 0 at x = s;
// it has a local minimum near every integer lattice point z ∈ Z² in the
// box (about 100), with f ≈ |z|² there, so a descent method started in any
// other basin stops at f >= ~1.
constexpr double kS0 = 1.2345, kS1 = -2.1357;
Problem Rastrigin() {
  Problem p;
  p.variable_names = {"x0", "x1"};
  p.lower = {-5.12, -5.12};
  p.upper = {5.12, 5.12};
  p.objective_name = "rastrigin";
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    const double z0 = x[0] - kS0, z1 = x[1] - kS1;
    e->objective = 20 + z0 * z0 - 10 * std::cos(2 * kPi * z0) + z1 * z1 - 10 * std::cos(2 * kPi * z1);
  };
  return p;
}

TEST(Optimize, DirectLThenBobyqaFindsTheGlobalMinimumOfShiftedRastrigin) {
  Options o;
  o.global_max_evaluations = 600;
  const Result r = Optimize(Rastrigin(), o);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_NEAR(r.x[0], kS0, 1e-6) << r.BriefReport();
  EXPECT_NEAR(r.x[1], kS1, 1e-6) << r.BriefReport();
  EXPECT_LT(r.objective, 1e-10);
  EXPECT_EQ(r.global_algorithm, "DIRECT-L");
  EXPECT_EQ(r.local_algorithm, "BOBYQA");
  EXPECT_EQ(r.global_evaluations + r.local_evaluations, r.evaluations);
  EXPECT_LE(r.global_evaluations, 600);
  // The path of improvements decreases and ends at the optimum.
  ASSERT_FALSE(r.path.empty());
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_LT(r.path[i].objective, r.path[i - 1].objective);
    EXPECT_GT(r.path[i].evaluation, r.path[i - 1].evaluation);
  }
  EXPECT_DOUBLE_EQ(r.path.back().objective, r.objective);
  EXPECT_EQ(r.path.front().phase, Phase::GLOBAL);
  EXPECT_EQ(r.path.back().phase, Phase::LOCAL);
  EXPECT_NE(r.global_nlopt_status_string, "NOT_RUN");
}

TEST(Optimize, LocalOnlyIsTrappedByRastriginsLocalMinima) {
  // The same problem without the global phase, from a start three basins
  // away: the polish alone ends in a local minimum, which is what makes the
  // test above meaningful.
  Problem p = Rastrigin();
  p.start = {kS0 + 3.0, kS1 + 2.0};
  Options o;
  o.global_algorithm = GlobalAlgorithm::NONE;
  const Result r = Optimize(p, o);
  EXPECT_GT(r.objective, 0.9) << r.BriefReport();
  EXPECT_EQ(r.global_evaluations, 0);
}

TEST(Optimize, Crs2AndMlslAreSeededAndReproducible) {
  for (GlobalAlgorithm a : {GlobalAlgorithm::CRS2, GlobalAlgorithm::MLSL}) {
    Options o;
    o.global_algorithm = a;
    o.global_max_evaluations = 1500;
    o.seed = 7;
    const Result r1 = Optimize(Rastrigin(), o);
    const Result r2 = Optimize(Rastrigin(), o);
    EXPECT_EQ(r1.x, r2.x) << EnumName(a);
    EXPECT_EQ(r1.evaluations, r2.evaluations);
    EXPECT_EQ(r1.seed, 7u);
    EXPECT_NEAR(r1.x[0], kS0, 1e-5) << r1.BriefReport();
    EXPECT_NEAR(r1.x[1], kS1, 1e-5) << r1.BriefReport();
  }
}

TEST(Optimize, MaximizeReportsTheNaturalSign) {
  Problem p;
  p.variable_names = {"a", "b"};
  p.lower = {-1, -1};
  p.upper = {2, 2};
  p.sense = Sense::MAXIMIZE;
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    e->objective = 3 - (x[0] - 0.3) * (x[0] - 0.3) - 2 * (x[1] + 0.4) * (x[1] + 0.4);
  };
  const Result r = Optimize(p, Options{});
  EXPECT_NEAR(r.objective, 3, 1e-12);
  EXPECT_NEAR(r.x[0], 0.3, 1e-6);
  EXPECT_NEAR(r.x[1], -0.4, 1e-6);
  EXPECT_EQ(r.status, Status::CONVERGED) << r.BriefReport();
}

// min (x−2)² + (y−1)² subject to x + y <= 1 and x <= 5: the optimum is the
// projection (1, 0) onto the line, with x + y active and x <= 5 inactive
// (Lagrange: ∇f = −2(1, 1) ∥ ∇g).
TEST(Optimize, ActiveConstraintIsReportedAndRespected) {
  Problem p;
  p.variable_names = {"x", "y"};
  p.lower = {-3, -3};
  p.upper = {4, 4};
  p.constraint_names = {"x_plus_y", "x"};
  p.constraint_limits = {1.0, 5.0};
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    e->objective = (x[0] - 2) * (x[0] - 2) + (x[1] - 1) * (x[1] - 1);
    e->constraints = {x[0] + x[1], x[0]};
  };
  Options o;
  const Result r = Optimize(p, o);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_EQ(r.local_algorithm, "COBYLA");
  EXPECT_NEAR(r.x[0], 1, 1e-5) << r.BriefReport();
  EXPECT_NEAR(r.x[1], 0, 1e-5);
  EXPECT_NEAR(r.objective, 2, 1e-4);
  ASSERT_EQ(r.constraints.size(), 2u);
  EXPECT_TRUE(r.constraints[0].active);
  EXPECT_TRUE(r.constraints[0].satisfied);
  EXPECT_LE(r.constraints[0].value, 1 + o.feasibility_tol);
  EXPECT_FALSE(r.constraints[1].active);
  EXPECT_TRUE(r.constraints[1].satisfied);
  EXPECT_EQ(r.ActiveConstraints(), std::vector<std::string>{"x_plus_y"});
  EXPECT_NE(r.BriefReport().find("active: x_plus_y"), std::string::npos);
}

TEST(Optimize, BudgetExhaustionIsAStatusNotAnException) {
  Options o;
  o.global_max_evaluations = 20;
  o.local_max_evaluations = 5;
  const Result r = Optimize(Rastrigin(), o);
  EXPECT_EQ(r.status, Status::MAX_EVALUATIONS);
  EXPECT_EQ(r.local_nlopt_status_string, "MAXEVAL_REACHED");
  EXPECT_EQ(r.evaluations, 25);
  EXPECT_TRUE(r.IsUsable());
}

TEST(Optimize, FailedModelPointsArePenalizedNotFatal) {
  Problem p;
  p.variable_names = {"a", "b"};
  p.lower = {0, 0};
  p.upper = {1, 1};
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    e->ok = x[0] < 0.9;  // the model "fails" on a strip
    e->objective = (x[0] - 0.4) * (x[0] - 0.4) + (x[1] - 0.6) * (x[1] - 0.6);
  };
  const Result r = Optimize(p, Options{});
  EXPECT_NEAR(r.x[0], 0.4, 1e-6);
  EXPECT_NEAR(r.x[1], 0.6, 1e-6);
  EXPECT_GT(r.failed_evaluations, 0);
  EXPECT_NE(r.message.find("the model failed at"), std::string::npos);
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Optimize, BadInputGetsClearErrors) {
  Problem p = Rastrigin();
  p.lower[1] = 6;
  EXPECT_EQ(ErrorOf([&] { Optimize(p, Options{}); }),
            "bounds of x1: lower 6 and upper 5.12 must be finite with lower < upper");
  p = Rastrigin();
  p.variable_names.clear();
  EXPECT_EQ(ErrorOf([&] { Optimize(p, Options{}); }),
            "Problem.variable_names: no decision variables");
  Options o;
  o.global_max_evaluations = 0;
  EXPECT_EQ(ErrorOf([&] { Optimize(Rastrigin(), o); }),
            "Options.global_max_evaluations = 0 is outside [1, 10000000]");
  o = Options{};
  o.local_initial_step = 0.7;
  EXPECT_EQ(ErrorOf([&] { Optimize(Rastrigin(), o); }),
            "Options.local_initial_step = 0.7 is outside (0, 0.5]");
  EXPECT_EQ(ErrorOf([] { ParseEnum<GlobalAlgorithm>("simplex", "global"); }),
            "global = 'simplex': allowed: direct-l | crs2 | mlsl | none");
  EXPECT_EQ(ParseEnum<LocalAlgorithm>("cobyla", "local"), LocalAlgorithm::COBYLA);
  // Infeasible: x0² + x1² <= −… cannot be met; a limit that no point meets.
  p = Rastrigin();
  p.constraint_names = {"radius2"};
  p.constraint_limits = {0.01};
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    e->objective = x[0];
    e->constraints = {1 + x[0] * x[0] + x[1] * x[1]};
  };
  const std::string msg = ErrorOf([&] { Optimize(p, Options{}); });
  EXPECT_EQ(msg.rfind("infeasible constraints: none of the 200 points evaluated within the bounds "
                      "satisfies them: at the least-violating point found (x0 = ",
                      0),
            0u)
      << msg;
  EXPECT_NE(msg.find(") radius2 = 1 > limit 0.01; radius2 <= 0.01 (smallest value found 1 at x0 = "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("relax the limits or widen the bounds"), std::string::npos);
  o = Options{};
  o.local_algorithm = LocalAlgorithm::BOBYQA;
  EXPECT_EQ(ErrorOf([&] { Optimize(p, o); }),
            "Options.local_algorithm = bobyqa takes bounds only; the problem has 1 constraints "
            "(use auto or cobyla)");
}

// Two constraints each met somewhere but never together (issue 18): the
// message names both, with their values and limits at the least-violating
// point, and says that each alone can be met.
TEST(Optimize, ConstraintsInfeasibleOnlyTogetherAreEachNamed) {
  Problem p = Rastrigin();
  p.constraint_names = {"near_plus_one", "near_minus_one"};
  p.constraint_limits = {1.5, 1.5};
  p.evaluate = [](const std::vector<double>& x, Evaluation* e) {
    e->objective = x[0] + x[1];
    e->constraints = {1 + (x[0] - 1) * (x[0] - 1), 1 + (x[0] + 1) * (x[0] + 1)};
  };
  const std::string msg = ErrorOf([&] { Optimize(p, Options{}); });
  EXPECT_EQ(msg.rfind("infeasible constraints: none of the ", 0), 0u) << msg;
  EXPECT_NE(msg.find("at the least-violating point found (x0 = "), std::string::npos) << msg;
  EXPECT_NE(msg.find(") near_plus_one = 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" > limit 1.5; near_minus_one = 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("each is met somewhere alone, not together; relax the limits"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("never met alone"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  // Local only (no global phase): the same detail.
  Options o;
  o.global_algorithm = GlobalAlgorithm::NONE;
  const std::string local = ErrorOf([&] { Optimize(p, o); });
  EXPECT_NE(local.find("near_plus_one = "), std::string::npos) << local;
  EXPECT_NE(local.find("near_minus_one = "), std::string::npos) << local;
}

TEST(Optimize, ExceptionsFromTheModelPropagate) {
  Problem p = Rastrigin();
  p.evaluate = [](const std::vector<double>&, Evaluation*) { throw Error("model broke"); };
  EXPECT_EQ(ErrorOf([&] { Optimize(p, Options{}); }), "model broke");
}

}  // namespace
}  // namespace grft::optimize
