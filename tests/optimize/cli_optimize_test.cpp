// End-to-end tests of `grft optimize`.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.hpp"

namespace {

using grft::testing::FreshDir;
using grft::testing::RunGrft;

TEST(CliOptimize, JsonReportsTheOptimumUnderTheVariableNames) {
  const auto dir = FreshDir("optimize-json");
  const auto r = RunGrft("optimize --law fits/glass-3mm-lp.toml --objective speed "
                         "--vars amplitude_ratio --bounds amplitude_ratio=0.05:0.6 --json",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "CONVERGED") << r.out;
  const double q = j["amplitude_ratio"];
  EXPECT_GT(q, 0.1);
  EXPECT_LT(q, 0.45);
  EXPECT_DOUBLE_EQ(j["variables"]["amplitude_ratio"].get<double>(), q);
  EXPECT_DOUBLE_EQ(j["speed_per_cycle"].get<double>(), j["objective_value"].get<double>());
  EXPECT_EQ(j["nlopt"]["global_algorithm"], "DIRECT-L");
  EXPECT_EQ(j["nlopt"]["local_algorithm"], "COBYLA");  // BOBYQA needs >= 2 variables
  EXPECT_GT(j["evaluations"].get<int>(), 10);
  EXPECT_FALSE(j["path"].empty());
}

TEST(CliOptimize, ActiveConstraintAndLandscapePlot) {
  const auto dir = FreshDir("optimize-plot");
  const auto png = (dir / "landscape.png").string();
  const auto r = RunGrft("optimize --law fits/glass-3mm-lp.toml --vars amplitude_ratio "
                         "--constraint max_lateral_excursion_m=0.01 --json --plot-grid 12x6 --plot " +
                             png,
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["constraints"].size(), 1u);
  EXPECT_TRUE(j["constraints"][0]["active"].get<bool>()) << r.out;
  EXPECT_LE(j["metrics"]["max_lateral_excursion_m"].get<double>(), 0.01 * (1 + 1e-6));
  EXPECT_EQ(j["active_constraints"][0], "max_lateral_excursion_m");
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(CliOptimize, EvaluationBudgetsAndSegmentCountsMustBePositive) {
  const auto dir = FreshDir("optimize-budget");
  for (const char* bad : {"--max-evaluations 0", "--max-evaluations -1", "--local-max-evaluations 0",
                          "--segments 0"}) {
    const auto r = RunGrft(std::string("optimize --law fits/glass-3mm-lp.toml ") + bad, dir);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << bad;
  }
}

TEST(CliOptimize, BadInputIsRejectedBeforeComputing) {
  const auto dir = FreshDir("optimize-bad");
  auto r = RunGrft("optimize --law fits/glass-3mm-lp.toml --vars amplitude_ratio,periods", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("grft: error: variable periods needs model time-resolved"), std::string::npos)
      << r.err;
  r = RunGrft("optimize --law fits/glass-3mm-lp.toml --vars amplitude,periods", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--vars = 'amplitude': allowed: amplitude_ratio | periods"), std::string::npos)
      << r.err;
  r = RunGrft("optimize --law fits/glass-3mm-lp.toml --bounds amplitude_ratio=0.5:0.1", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bounds amplitude_ratio=0.5:0.1 are empty (need lower < upper)"),
            std::string::npos)
      << r.err;
  r = RunGrft("optimize --law fits/glass-3mm-lp.toml --constraint max_joint_angle_deg=0", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--constraint max_joint_angle_deg=0 is infeasible: the limit must be > 0"),
            std::string::npos)
      << r.err;
  r = RunGrft("optimize --law fits/glass-3mm-lp.toml --objective fast", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--objective: 'fast': allowed: speed | efficiency"), std::string::npos) << r.err;
  r = RunGrft("optimize --law fits/glass-3mm-lp.toml --plot out.jpg", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("must end in .png or .svg"), std::string::npos) << r.err;
}

}  // namespace
