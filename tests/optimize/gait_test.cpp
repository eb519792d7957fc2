// Gait optimization (gait.hpp) against independent searches of the models.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/core/roots.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/sinusoid.hpp"
#include "grft/optimize/gait.hpp"

namespace grft::optimize {
namespace {


forcelaw::ParameterSet Load(const std::string& name) {
  return forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
}

GaitProblem SpeedOverAmplitude(const forcelaw::ParameterSet& set, rft::HeadModel head) {
  GaitProblem p;
  p.model = Model::CYCLE_AVERAGED;
  p.objective = Objective::SPEED;
  p.variables = {{Variable::AMPLITUDE_RATIO, 0.05, 0.6}};
  p.head = head;
  p.body_length_m = set.body.length_m;
  p.body_height_m = set.body.height_m;
  return p;
}

// The independent reference: rft::Solve on a dense grid (step 0.0025),
// then golden-section search on the bracket around the best grid point,
// to 1e-9 in A/λ. Nothing here goes through optimize/.
double GridThenGolden(const forcelaw::ParameterSet& set, rft::HeadModel head) {
  rft::Options o;
  o.head = head;
  o.rel_tol = 1e-12;
  auto speed = [&](double q) {
    const rft::Waveform w{q, 1.0, set.body.length_m, set.body.height_m};
    return rft::Solve(set.law, w, o).speed_per_cycle;
  };
  const double h = 0.0025;
  double best_q = 0.05, best = -1e300;
  for (int i = 0; i <= 220; ++i) {
    const double q = 0.05 + h * i;
    const double v = speed(q);
    if (v > best) {
      best = v;
      best_q = q;
    }
  }
  double a = std::max(0.05, best_q - h), b = std::min(0.6, best_q + h);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a), fc = speed(c), fd = speed(d);
  while (b - a > 1e-9) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = speed(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = speed(d);
    }
  }
  return 0.5 * (a + b);
}

class ShippedSet : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedSet, SpeedOptimumInAmplitudeMatchesGridSearchRefinedByGoldenSection) {
  const auto set = Load(GetParam());
  for (rft::HeadModel head : {rft::HeadModel::NONE, rft::HeadModel::FLAT}) {
    const double ref = GridThenGolden(set, head);
    Options o;
    o.global_max_evaluations = 60;
    const GaitResult r = OptimizeGait(set.law, SpeedOverAmplitude(set, head), o);
    SCOPED_TRACE(std::string(GetParam()) + " head " + rft::HeadModelToString(head));
    ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
    EXPECT_NEAR(r.result.x[0], ref, 1e-4) << r.BriefReport();
    EXPECT_DOUBLE_EQ(r.optimum.amplitude_ratio, r.result.x[0]);
    EXPECT_DOUBLE_EQ(r.metrics.speed_per_cycle, r.result.objective);
    // Interior optimum in the thesis's neighbourhood (Fig. 16: A/λ ≈ 0.2).
    EXPECT_GT(r.result.x[0], 0.1);
    EXPECT_LT(r.result.x[0], 0.45);
  }
}

INSTANTIATE_TEST_SUITE_P(Fits, ShippedSet,
                         ::testing::Values("glass-3mm-lp", "glass-3mm-cp", "plastic-6mm",
                                           "glass-0.3mm-lp", "glass-0.3mm-cp"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           std::string s = param_info.param;
                           for (char& ch : s)
                             if (ch == '-' || ch == '.') ch = '_';
                           return s;
                         });

TEST(Gait, HeadScaleGoesToZeroAndTheAmplitudeToTheHeadlessOptimum) {
  // Two variables (BOBYQA polish): head drag only slows the body, so the
  // best head_scale is the lower bound 0, where the flat head exerts no
  // force and the optimum A/λ is the headless one (independent reference).
  const auto set = Load("glass-3mm-lp");
  GaitProblem p = SpeedOverAmplitude(set, rft::HeadModel::FLAT);
  p.variables.push_back({Variable::HEAD_SCALE, 0.0, 1.0});
  Options o;
  o.global_max_evaluations = 120;
  const GaitResult r = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
  EXPECT_EQ(r.result.local_algorithm, "BOBYQA");
  EXPECT_NEAR(r.optimum.head_scale, 0.0, 1e-6) << r.BriefReport();
  EXPECT_NEAR(r.optimum.amplitude_ratio, GridThenGolden(set, rft::HeadModel::NONE), 1e-4)
      << r.BriefReport();
}

TEST(Gait, LateralExcursionConstraintIsActiveAtTheIndependentAmplitude) {
  // Cycle-averaged, no recoil: the band half-width is A = (A/λ) λ with
  // λ = L / (ξ Λ/λ). Cap it at 60% of the unconstrained optimum's A; the
  // optimum must sit on the cap, at the A/λ found here by root finding.
  const auto set = Load("glass-3mm-lp");
  GaitProblem p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  const GaitResult free = OptimizeGait(set.law, p, Options{});
  const double a_free = free.metrics.max_lateral_excursion_m;
  const double L = set.body.length_m;
  EXPECT_NEAR(a_free, free.optimum.amplitude_ratio * kinematics::WavelengthForBody(L, 1.0, free.optimum.amplitude_ratio), 1e-12);
  const double cap = 0.6 * a_free;
  p.constraints = {{ConstraintKind::MAX_LATERAL_EXCURSION, cap}};
  Options o;
  const GaitResult r = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
  ASSERT_EQ(r.result.constraints.size(), 1u);
  EXPECT_TRUE(r.result.constraints[0].active) << r.BriefReport();
  EXPECT_TRUE(r.result.constraints[0].satisfied);
  EXPECT_EQ(r.result.ActiveConstraints(), std::vector<std::string>{"max_lateral_excursion_m"});
  EXPECT_LE(r.metrics.max_lateral_excursion_m, cap * (1 + o.feasibility_tol));
  auto amp = [&](double q) { return q * kinematics::WavelengthForBody(L, 1.0, q) - cap; };
  const RootResult root = FindRootBracketed(amp, 0.01, free.optimum.amplitude_ratio, amp(0.01),
                                            amp(free.optimum.amplitude_ratio), 1e-12);
  ASSERT_TRUE(root.converged);
  EXPECT_NEAR(r.optimum.amplitude_ratio, root.root, 1e-4 * root.root);
  EXPECT_LT(r.result.objective, free.result.objective);
}

TEST(Gait, TimeResolvedJointAngleConstraintIsRespected) {
  // Segmented body (Eq. 31): the joint angle grows with A/λ and ξ; capping
  // it below its value at the unconstrained speed optimum makes it active.
  const auto set = Load("glass-3mm-lp");
  GaitProblem p;
  p.model = Model::TIME_RESOLVED;
  p.body = kinematics::BodyKind::SEGMENTED_EQ31;
  p.fixed.segments = 12;
  p.elements = 24;
  p.steps_per_cycle = 16;
  p.variables = {{Variable::AMPLITUDE_RATIO, 0.05, 0.5}, {Variable::PERIODS, 0.6, 1.6}};
  Options o;
  o.global_max_evaluations = 60;
  o.local_max_evaluations = 80;
  o.local_xtol = 1e-5;
  const GaitResult free = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(free.result.IsUsable()) << free.BriefReport();
  const double cap = 0.7 * free.metrics.max_joint_angle_rad;
  p.constraints = {{ConstraintKind::MAX_JOINT_ANGLE, cap}};
  const GaitResult r = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
  EXPECT_TRUE(r.result.constraints[0].active) << r.BriefReport();
  EXPECT_LE(r.metrics.max_joint_angle_rad, cap * (1 + o.feasibility_tol));
  EXPECT_LT(r.result.objective, free.result.objective);
  // The reported joint angle is the shape's own (an independent sampling).
  const kinematics::BodyShape shape([&] {
    kinematics::BodyShapeOptions so;
    so.kind = p.body;
    so.amplitude_ratio = r.optimum.amplitude_ratio;
    so.periods = r.optimum.periods;
    so.segments = 12;
    so.elements = 24;
    so.body_length_m = p.body_length_m;
    return so;
  }());
  EXPECT_DOUBLE_EQ(shape.MaxJointAngle(128), r.metrics.max_joint_angle_rad);
}

TEST(Gait, TorqueConstraintsAreActiveAndRespected) {
  // Continuous body, speed over A/λ at ξ = 1; cap the RMS (then the peak)
  // joint torque at 70% of its value at the free optimum.
  const auto set = Load("glass-3mm-lp");
  GaitProblem p;
  p.model = Model::TIME_RESOLVED;
  p.elements = 24;
  p.steps_per_cycle = 16;
  p.variables = {{Variable::AMPLITUDE_RATIO, 0.05, 0.5}};
  Options o;
  o.global_max_evaluations = 30;
  o.local_max_evaluations = 60;
  const GaitResult free = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(free.result.IsUsable()) << free.BriefReport();
  for (ConstraintKind kind : {ConstraintKind::MAX_RMS_TORQUE, ConstraintKind::MAX_PEAK_TORQUE}) {
    const double cap = 0.7 * free.metrics.Constraint(kind);
    p.constraints = {{kind, cap}};
    const GaitResult r = OptimizeGait(set.law, p, o);
    SCOPED_TRACE(std::string(EnumName(kind)));
    ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
    EXPECT_TRUE(r.result.constraints[0].active) << r.BriefReport();
    EXPECT_LE(r.metrics.Constraint(kind), cap * (1 + o.feasibility_tol));
    EXPECT_LT(r.result.objective, free.result.objective);
  }
}

TEST(Gait, SpeedPerPowerAndCostOfTransportShareTheirOptimum) {
  // Reciprocal objectives, one maximized and one minimized: the same A/λ
  // (to the polish's tolerance on a flat optimum) and reciprocal values.
  const auto set = Load("glass-3mm-lp");
  GaitProblem p;
  p.model = Model::TIME_RESOLVED;
  p.head = rft::HeadModel::FLAT;
  p.elements = 24;
  p.steps_per_cycle = 16;
  p.variables = {{Variable::AMPLITUDE_RATIO, 0.05, 0.6}};
  Options o;
  o.global_max_evaluations = 40;
  p.objective = Objective::COST_OF_TRANSPORT;
  const GaitResult cot = OptimizeGait(set.law, p, o);
  p.objective = Objective::SPEED_PER_POWER;
  const GaitResult spp = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(cot.result.IsUsable() && spp.result.IsUsable());
  EXPECT_NEAR(cot.optimum.amplitude_ratio, spp.optimum.amplitude_ratio, 2e-3);
  EXPECT_NEAR(cot.result.objective * spp.result.objective, 1.0, 1e-6);
  // An interior minimum, within the thesis's A/λ ≈ 0.2-0.3 (Fig. 37).
  EXPECT_GT(cot.optimum.amplitude_ratio, 0.15);
  EXPECT_LT(cot.optimum.amplitude_ratio, 0.35);
}

TEST(Gait, RobotBeta0UnderAServoLimitSitsAtTheClosedFormBound) {
  // Eq. 32: β_k = β₀ ξ sin(2πξk/N − 2πft), so the largest joint angle over
  // a cycle is β₀ξ. With |β| <= 0.3 rad at ξ = 1 and speed still rising
  // with amplitude there, the optimum is β₀ = 0.3 (to the 128-instant
  // sampling of the cycle, relative error <= 1 − cos(π/128) ≈ 3e-4).
  const auto set = Load("glass-3mm-lp");
  GaitProblem p;
  p.model = Model::TIME_RESOLVED;
  p.body = kinematics::BodyKind::ROBOT_EQ32;
  p.fixed.segments = 7;
  p.elements = 49;
  p.steps_per_cycle = 16;
  p.variables = {{Variable::BETA0, 0.05, 0.8}};
  p.constraints = {{ConstraintKind::MAX_JOINT_ANGLE, 0.3}};
  Options o;
  o.global_max_evaluations = 30;
  o.local_max_evaluations = 60;
  const GaitResult r = OptimizeGait(set.law, p, o);
  ASSERT_TRUE(r.result.IsUsable()) << r.BriefReport();
  EXPECT_TRUE(r.result.constraints[0].active) << r.BriefReport();
  EXPECT_NEAR(r.optimum.beta0_rad, 0.3, 1e-3) << r.BriefReport();
  EXPECT_LE(r.metrics.max_joint_angle_rad, 0.3 * (1 + o.feasibility_tol));
}

TEST(Gait, SegmentsAreEnumeratedAroundTheContinuousOptimum) {
  const auto set = Load("glass-3mm-lp");
  GaitProblem p;
  p.model = Model::TIME_RESOLVED;
  p.body = kinematics::BodyKind::SEGMENTED_EQ31;
  p.elements = 16;
  p.steps_per_cycle = 12;
  p.variables = {{Variable::SEGMENTS, 2, 8}};
  p.fixed.amplitude_ratio = 0.2;
  Options o;
  o.global_max_evaluations = 20;
  o.local_max_evaluations = 20;
  const GaitResult r = OptimizeGait(set.law, p, o);
  ASSERT_FALSE(r.segment_trials.empty());
  EXPECT_EQ(r.optimum.segments, std::round(r.optimum.segments));
  // The chosen N is the best trial, and no integer in [2, 8] is better
  // (checked by evaluating them all).
  GaitEvaluator ev(set.law, p);
  for (int n = 2; n <= 8; ++n) {
    GaitPoint g = p.fixed;
    g.segments = n;
    EXPECT_LE(ev.Evaluate(g).speed_per_cycle, r.result.objective + 1e-12) << "N = " << n;
  }
  EXPECT_EQ(r.result.path.back().phase, Phase::INTEGER);
}

TEST(Gait, CycleAveragedEtaDoesNotDependOnPeriodsWhichIsWhyPeriodsIsRejected) {
  // With L fixed, ξ∫_0^λ(...)dx = (L/(Λ/λ))·(an integral over one phase), and
  // the head force depends on A/λ and η only: η(ξ) is flat, speed ∝ 1/ξ.
  const auto set = Load("glass-3mm-lp");
  rft::Options o;
  o.head = rft::HeadModel::FLAT;
  o.rel_tol = 1e-12;
  const rft::Result r1 = rft::Solve(set.law, {0.2, 1.0, 0.12, 0.016}, o);
  for (double xi : {0.5, 1.7}) {
    const rft::Result r = rft::Solve(set.law, {0.2, xi, 0.12, 0.016}, o);
    EXPECT_NEAR(r.wave_efficiency, r1.wave_efficiency, 1e-9);
    EXPECT_NEAR(r.speed_per_cycle * xi, r1.speed_per_cycle, 1e-9);
  }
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

TEST(Gait, BadProblemsGetClearErrors) {
  const auto set = Load("glass-3mm-lp");
  GaitProblem p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.variables[0] = {Variable::AMPLITUDE_RATIO, 0.6, 0.05};
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "bounds amplitude_ratio=0.6:0.05 are empty (need lower < upper)");
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.variables.push_back({Variable::PERIODS, 0.5, 2});
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }).rfind(
                "variable periods needs model time-resolved: in the cycle-averaged model", 0),
            0u);
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.objective = Objective::COST_OF_TRANSPORT;
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "objective cost-of-transport needs actuator power, which only the time-resolved "
            "model computes (model time-resolved)");
  EXPECT_EQ(ErrorOf([] { ParseEnum<Variable>("wavelength", "variable"); }),
            "variable = 'wavelength': allowed: amplitude_ratio | periods | beta0 | segments | "
            "head_scale");
  EXPECT_EQ(ErrorOf([] { ParseEnum<Objective>("fastest", "objective"); }),
            "objective = 'fastest': allowed: speed | efficiency | speed-per-power | "
            "cost-of-transport");
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.constraints = {{ConstraintKind::MAX_LATERAL_EXCURSION, -0.01}};
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "constraint max_lateral_excursion_m = -0.01 is infeasible: the limit must be finite "
            "and > 0");
  // A positive limit below anything the bounds allow: A >= A(0.05) ≈ 5.5 mm.
  p.constraints = {{ConstraintKind::MAX_LATERAL_EXCURSION, 1e-4}};
  const std::string msg = ErrorOf([&] { OptimizeGait(set.law, p, Options{}); });
  EXPECT_EQ(msg.rfind("infeasible constraints: none of the ", 0), 0u) << msg;
  EXPECT_NE(msg.find("max_lateral_excursion_m <= 0.0001 (smallest value found 0.005"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("at amplitude_ratio = 0.05"), std::string::npos) << msg;
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.constraints = {{ConstraintKind::MAX_JOINT_ANGLE, 1.0}};
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "constraint max_joint_angle_rad needs model time-resolved with a segmented or robot "
            "body (a continuous body has no joints)");
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.variables[0].upper = 12;
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "bounds amplitude_ratio=0.05:12 are outside the allowed range [1e-06, 10] for the "
            "cycle-averaged model");
  p = SpeedOverAmplitude(set, rft::HeadModel::NONE);
  p.variables.push_back({Variable::HEAD_SCALE, 0, 1});
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(set.law, p, Options{}); }),
            "variable head_scale needs a head model (head flat)");
  const auto viscous = Load("viscous-ratio-2");
  p = SpeedOverAmplitude(viscous, rft::HeadModel::FLAT);
  EXPECT_EQ(ErrorOf([&] { OptimizeGait(viscous.law, p, Options{}); }),
            "head flat: the law (eq10) has no head-cap forces; use head none");
}

}  // namespace
}  // namespace grft::optimize
