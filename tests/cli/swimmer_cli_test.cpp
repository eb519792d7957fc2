// The swimmer flags of grft predict, sweep, swim and optimize: one
// declaration (rft::SwimmerOptions, rft::TimeResolvedSettings), one set of
// defaults, one meaning of --thrust-scale, and the "options" record.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.hpp"

namespace {

using grft::testing::FreshDir;
using grft::testing::RunGrft;

nlohmann::json Json(const std::string& args, const std::filesystem::path& dir) {
  const auto r = RunGrft(args + " --json", dir);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

double Eta(const std::string& args, const std::filesystem::path& dir) {
  const auto j = Json(args, dir);
  return j.contains("wave_efficiency") ? j["wave_efficiency"].get<double>() : std::nan("");
}

// The case: glass-3mm-lp, flat head, A/λ = 0.25, ξ = 1, at
// --thrust-scale 0.5 in both modes. Before the one body-force scale, swim
// scaled P⊥ only and predict the whole element force: η 0.342 against
// 0.519. Now the mode means the same in both. Two model differences remain,
// measured and documented in docs/models.md ("Body-force scale"), and both
// are already there at scale 1: predict's default lateral kinematics
// against the time-resolved body's arc-length kinematics (use
// --kinematics inextensible to compare like with like), and the surge of
// `swim --recoil none`, which balances F_x at every instant while the
// cycle-averaged model balances the cycle mean at one speed: with a head
// whose drag changes over the cycle the two differ (0.0026 at scale 1,
// 0.011 element and 0.018 normal at 0.5, where the head weighs more). Held
// at one speed, the time-resolved body agrees with predict to 1e-3 at every
// scale (tests/rft/swimmer_test.cpp, BodyForceScale).
TEST(SwimmerCli, SwimWithoutRecoilAndPredictAgreeAtHalfThrustScaleInBothModes) {
  const auto d = FreshDir("swimmer-scale");
  const std::string law = "--law fits/glass-3mm-lp.toml --amplitude-ratio 0.25";
  for (const char* head : {"none", "flat"}) {
    double gap_at_1 = 0;
    for (const char* scale : {"1", "0.5"}) {
      for (const char* mode : {"element", "normal"}) {
        SCOPED_TRACE(std::string(head) + " head, scale " + scale + " " + mode);
        const std::string common =
            law + " --head " + head + " --thrust-scale " + scale + " --thrust-scale-mode " + mode;
        const double predict = Eta("predict " + common + " --kinematics inextensible", d);
        const double swim = Eta("swim " + common + " --recoil none", d);
        const double gap = std::fabs(swim - predict);
        if (std::string(scale) == "1") gap_at_1 = gap;
        if (std::string(head) == "none") {
          // No head: no surge; the time-resolved discretisation alone.
          EXPECT_LT(gap, 3e-3);
        } else if (std::string(scale) == "1") {
          EXPECT_LT(gap, 4e-3);
        } else {
          // The surge grows with the head's share; bounded as measured.
          EXPECT_LT(gap, std::string(mode) == "element" ? 0.015 : 0.025);
          EXPECT_GT(gap, gap_at_1);
        }
        // The default (lateral) kinematics of predict, as the issue compared.
        const double lateral = Eta("predict " + common, d);
        EXPECT_LT(std::fabs(swim - lateral), std::string(mode) == "element" ? 0.06 : 0.07);
      }
    }
  }
  // The defaults are one: element, in both commands.
  EXPECT_EQ(Eta("swim " + law + " --head flat --recoil none --thrust-scale 0.5", d),
            Eta("swim " + law + " --head flat --recoil none --thrust-scale 0.5 --thrust-scale-mode element", d));
  EXPECT_EQ(Eta("predict " + law + " --head flat --thrust-scale 0.5", d),
            Eta("predict " + law + " --head flat --thrust-scale 0.5 --thrust-scale-mode element", d));
}

TEST(SwimmerCli, OneDeclarationOfTheSwimmerFlagsWithDefaultsFromTheStruct) {
  const auto d = FreshDir("swimmer-help");
  for (const char* cmd : {"predict", "sweep", "swim", "optimize"}) {
    const auto r = RunGrft(std::string(cmd) + " --help", d);
    ASSERT_EQ(r.exit_code, 0) << cmd;
    for (const char* flag : {"--periods", "--head ", "--head-scale", "--thrust-scale ", "--thrust-scale-mode",
                             "--body-length-m", "--body-height-m", "--law"})
      EXPECT_NE(r.out.find(flag), std::string::npos) << cmd << " " << flag;
    EXPECT_NE(r.out.find("P_perp and P_par of each body element) | normal (P_perp only) (default element)"),
              std::string::npos)
        << cmd;
    EXPECT_NE(r.out.find("body arc length L in m (default: the parameter set's body)"), std::string::npos) << cmd;
  }
  // The time-resolved group: swim's defaults, and optimize's documented
  // exception (fewer points and steps: it runs the model hundreds of times).
  const auto swim = RunGrft("swim --help", d), opt = RunGrft("optimize --help", d);
  EXPECT_NE(swim.out.find("force points along the body (default 60)"), std::string::npos);
  EXPECT_NE(swim.out.find("time steps per cycle (default 100)"), std::string::npos);
  EXPECT_NE(opt.out.find("force points along the body (default 40)"), std::string::npos);
  EXPECT_NE(opt.out.find("time steps per cycle (default 40)"), std::string::npos);
  EXPECT_NE(swim.out.find("(default: segmented 60, robot 7)"), std::string::npos);
  EXPECT_NE(opt.out.find("(default: segmented 60, robot 7)"), std::string::npos);
  // One A/λ range everywhere.
  for (const auto* r : {&swim, &opt})
    EXPECT_NE(r->out.find("--amplitude-ratio FLOAT:in [0, 10]"), std::string::npos) << r->out;
}

TEST(SwimmerCli, EveryJsonResultRecordsTheOptionsUsed) {
  const auto d = FreshDir("swimmer-options");
  const std::string law = "--law fits/glass-3mm-lp.toml";
  auto p = Json("predict " + law + " --thrust-scale 0.5 --thrust-scale-mode normal", d);
  EXPECT_EQ(p["options"]["thrust_scale"], 0.5);
  EXPECT_EQ(p["options"]["thrust_scale_mode"], "normal");
  EXPECT_EQ(p["options"]["body_length_m"], p["body_length_m"]);  // the set's, filled in
  EXPECT_EQ(p["options"]["kinematics"], "lateral");
  auto s = Json("sweep " + law + " --amplitude-ratio 0.1:0.3:0.1", d);
  EXPECT_EQ(s["options"]["amplitude_ratio"], "0.1:0.3:0.1");
  EXPECT_EQ(s["options"]["thrust_scale_mode"], "element");
  auto w = Json("swim " + law + " --segments 8 --steps-per-cycle 20 --cycles 1 --thrust-scale 0.5", d);
  EXPECT_EQ(w["options"]["body"], "segmented");  // --segments alone selects it
  EXPECT_EQ(w["options"]["segments"], 8);
  EXPECT_EQ(w["options"]["thrust_scale_mode"], "element");
  EXPECT_EQ(w["options"]["recoil"], "free");
  EXPECT_EQ(w["options"]["track"].size(), 3u);
  auto o = Json("optimize " + law + " --max-evaluations 8 --local-max-evaluations 8 --thrust-scale-mode normal", d);
  EXPECT_EQ(o["options"]["thrust_scale_mode"], "normal");
  EXPECT_EQ(o["options"]["max_evaluations"], 8);
  EXPECT_EQ(o["options"]["model"], "cycle-averaged");
  EXPECT_FALSE(o["options"].contains("joint_amplitude_deg"));
  auto g = Json("regions " + law + " --amplitude-ratio 0.1:0.3:0.1 --split fixed-psi", d);
  EXPECT_EQ(g["options"]["split"], "fixed-psi");
}

TEST(SwimmerCli, OptimizeTakesTheThrustScaleModeToBothModels) {
  // Without a head, element mode scales the whole balance: the cycle-averaged
  // optimum does not move; normal mode lowers it.
  const auto d = FreshDir("swimmer-optimize");
  const std::string base = "optimize --law fits/glass-3mm-lp.toml --max-evaluations 20 --local-max-evaluations 20";
  const double e1 = Json(base, d)["objective_value"].get<double>();
  const double el = Json(base + " --thrust-scale 0.5", d)["objective_value"].get<double>();
  const double nm = Json(base + " --thrust-scale 0.5 --thrust-scale-mode normal", d)["objective_value"].get<double>();
  EXPECT_NEAR(el, e1, 1e-6 * e1);
  EXPECT_LT(nm, 0.9 * e1);
  const std::string tr = "optimize --law fits/glass-3mm-lp.toml --model time-resolved --max-evaluations 6 "
                         "--local-max-evaluations 6 --steps-per-cycle 20 --elements 20 --thrust-scale 0.5";
  const double t_el = Json(tr, d)["objective_value"].get<double>();
  const double t_nm = Json(tr + " --thrust-scale-mode normal", d)["objective_value"].get<double>();
  EXPECT_GT(t_el, t_nm);
}

TEST(SwimmerCli, BadSwimmerValuesNameTheFlagAndRange) {
  const auto d = FreshDir("swimmer-bad");
  struct Case {
    const char* args;
    const char* message;
  } cases[] = {
      {"swim --law fits/glass-3mm-lp.toml --thrust-scale-mode both",
       "--thrust-scale-mode: 'both': allowed: element | normal"},
      {"optimize --law fits/glass-3mm-lp.toml --thrust-scale -1", "--thrust-scale: -1 is outside [0, 1000]"},
      {"swim --law fits/glass-3mm-lp.toml --elements 1", "--elements: 1 is outside [2, 5000]"},
      {"swim --law fits/glass-3mm-lp.toml --segments 6.5", "segments = 6.5 must be an integer"},
      {"optimize --law fits/glass-3mm-lp.toml --body robot --segments 7.5", "segments = 7.5 must be an integer"},
      {"optimize --law fits/glass-3mm-lp.toml --constraint max_angle=3",
       "--constraint = 'max_angle': allowed: max_joint_angle_deg | max_rms_torque_Nm"},
      {"sweep --law fits/glass-3mm-lp.toml --amplitude-ratio 9:12:1", "--amplitude-ratio = 11 is outside [0, 10]"},
      {"swim --law fits/glass-3mm-lp.toml --head flat-constant", "head = flat-constant is a cycle-averaged model"},
      {"swim --law fits/plastic-6mm.toml --body robot --segments 8",
       "segments = 8 (robot): the N - 1 = 7 driven actuators must divide the 48 actuators"},
      {"swim --law fits/glass-0.3mm-lp.toml --head cylinder-constant",
       "head = cylinder-constant is a cycle-averaged model"},
      {"predict --law fits/plastic-6mm.toml --head cylinder",
       "--head cylinder is the whole measured cylinder of Eq. 11: the law in fits/plastic-6mm.toml (eq13) is not eq12"},
      {"optimize --law fits/plastic-6mm.toml --model time-resolved --body robot --vars segments",
       "variable segments with body robot"},
  };
  for (const auto& c : cases) {
    const auto r = RunGrft(c.args, d);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c.args;  // one line
  }
}

}  // namespace
