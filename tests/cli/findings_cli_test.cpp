// The physics findings of issue 18 end to end: what grft predict and grft
// swim print (or refuse) for a non-dissipative law, a law with γ = 0, an
// under-resolved high-amplitude body, and a parameter set whose forces are
// in the wrong unit for the depth it states (docs/swim.md, "Physically
// impossible outputs").
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.hpp"

namespace {

using grft::testing::FreshDir;
using grft::testing::RunGrft;
using grft::testing::Slurp;

// fits/NAME.toml with one line replaced, written to dir/out.
std::string Variant(const std::filesystem::path& dir, const std::string& name, const std::string& from,
                    const std::string& to, const std::string& out) {
  std::string s = Slurp(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  const auto path = dir / out;
  std::ofstream(path) << s;
  return path.string();
}

int Lines(const std::string& s, const std::string& text) {
  int n = 0;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (line.find(text) != std::string::npos) ++n;
  return n;
}

TEST(FindingsCli, NonDissipativeLawIsRefusedByPredictAndSwim) {
  const auto dir = FreshDir("findings-zero");
  std::string law = Variant(dir, "glass-3mm-lp", "C_S_N = 5.57\nC_F_N = 2.30", "C_S_N = 0\nC_F_N = 0", "zero.toml");
  for (const char* cmd : {"swim --segments 60 --json", "predict --json"}) {
    const auto r = RunGrft(std::string(cmd) + " --law " + law, dir);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_EQ(r.out, "") << cmd;  // no partial output
    EXPECT_NE(r.err.find("key 'sidewall.C_L_N': the law is not dissipative"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("C_F + C_L >= 0"), std::string::npos) << r.err;
  }
}

TEST(FindingsCli, GammaZeroGivesNoForwardThrustInEitherModel) {
  const auto dir = FreshDir("findings-gamma0");
  const std::string law = Variant(dir, "glass-3mm-lp", "gamma = 1.93", "gamma = 0", "g0.toml");
  const auto p = RunGrft("predict --json --law " + law, dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)["status"], "NO_THRUST");
  const auto s = RunGrft("swim --json --cycles 1 --steps-per-cycle 40 --law " + law, dir);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_LT(j["wave_efficiency"].get<double>(), 0.0);
  EXPECT_LT(j["speed_per_cycle"].get<double>(), 0.0);
  EXPECT_TRUE(j["cost_of_transport"].is_null());  // infinite: no forward travel
  EXPECT_EQ(Lines(s.err, "grft: warning: the body travels tail first"), 1) << s.err;
  ASSERT_EQ(j["warnings"].size(), 1u);
}

TEST(FindingsCli, UnderResolvedBodyIsFlaggedWithTheElementsThatResolveIt) {
  const auto dir = FreshDir("findings-q2");
  const std::string law = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";
  const auto r = RunGrft("swim --amplitude-ratio 2 --json --law " + law, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["wave_efficiency"].get<double>(), 1.0);
  EXPECT_EQ(Lines(r.err, "grft: warning: the sinusoid body is under-resolved"), 1) << r.err;
  EXPECT_EQ(Lines(r.err, "> 1: the body outruns its wave"), 1) << r.err;
  EXPECT_EQ(Lines(r.err, "rerun with --elements 960"), 2) << r.err;
  const auto f = RunGrft("swim --amplitude-ratio 2 --elements 960 --cycles 1 --json --law " + law, dir);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(f.err, "");
  const double eta = nlohmann::json::parse(f.out)["wave_efficiency"].get<double>();
  const auto p = RunGrft("predict --amplitude-ratio 2 --json --law " + law, dir);
  EXPECT_NEAR(eta, nlohmann::json::parse(p.out)["wave_efficiency"].get<double>(), 0.01);
}

TEST(FindingsCli, TimeResolvedOptimumIsCheckedToo) {
  const auto dir = FreshDir("findings-opt");
  const std::string law = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";
  const auto r = RunGrft("optimize --model time-resolved --bounds amplitude_ratio=1.9:2 --max-evaluations 20 "
                         "--json --law " + law, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Lines(r.err, "grft: warning: optimum: the sinusoid body is under-resolved"), 1) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["warnings"].empty());
  const auto ok = RunGrft("optimize --model time-resolved --max-evaluations 20 --law " + law, dir);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.err, "");
}

TEST(FindingsCli, ReadSetsWithForcesInTheWrongUnitWarnOnceAndShippedSetsAreQuiet) {
  const auto dir = FreshDir("findings-units");
  const std::string big = Variant(dir, "glass-0.3mm-cp", "C_S_Pa = 7700.0\nC_F_Pa = 5900.0",
                                  "C_S_Pa = 7.7e6\nC_F_Pa = 5.9e6", "big.toml");
  for (const char* cmd : {"predict", "sweep --amplitude-ratio 0.1:0.3:0.1", "swim --cycles 1 --steps-per-cycle 20",
                          "optimize --objective speed"}) {
    const auto r = RunGrft(std::string(cmd) + " --law " + big, dir);
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
    EXPECT_EQ(Lines(r.err, "grft: warning: " + big + ": forces look ~1000x too large"), 1) << cmd << ": " << r.err;
  }
  // The swimmer's power then is also beyond any animal.
  const auto s = RunGrft("swim --cycles 1 --steps-per-cycle 20 --law " + big, dir);
  EXPECT_EQ(Lines(s.err, "W per kg of body"), 1) << s.err;
  for (const char* name : {"glass-0.3mm-cp", "glass-0.3mm-lp", "glass-3mm-lp", "glass-3mm-cp", "plastic-6mm"}) {
    const std::string law = std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml";
    for (const char* cmd : {"predict", "swim --cycles 1 --steps-per-cycle 20"}) {
      const auto r = RunGrft(std::string(cmd) + " --law " + law, dir);
      EXPECT_EQ(r.exit_code, 0) << name << " " << cmd;
      EXPECT_EQ(r.err, "") << name << " " << cmd;
    }
  }
}

// End to end: a drag table in mN under _N headers that states its depth;
// `grft fit` warns and writes the depth into the set's provenance, so every
// command that later reads the set warns too.
TEST(FindingsCli, AFittedSetCarriesItsDepthToTheCommandsThatReadIt) {
  const auto dir = FreshDir("findings-fit");
  std::istringstream in(Slurp(std::string(GRFT_SOURCE_DIR) + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv"));
  std::ostringstream mn;
  mn.precision(17);
  mn << "# depth_m: 0.05\n# medium: glass beads\npsi_deg,F_perp_N,F_par_N\n";
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    double psi = 0, fp = 0, fl = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &psi, &fp, &fl), 3) << line;
    mn << psi << "," << fp * 1000 << "," << fl * 1000 << "\n";
  }
  std::ofstream(dir / "mn.csv") << mn.str();
  const std::string base = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";
  const auto f = RunGrft("fit --model eq13 --data " + (dir / "mn.csv").string() + " --base " + base +
                         " --out " + (dir / "mn.toml").string(), dir);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(Lines(f.err, "forces look ~1000x too large"), 1) << f.err;
  EXPECT_NE(Slurp(dir / "mn.toml").find("data_depth_m = \"0.05\""), std::string::npos);
  const auto p = RunGrft("predict --law " + (dir / "mn.toml").string(), dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(Lines(p.err, "grft: warning: " + (dir / "mn.toml").string() + ": forces look ~1000x too large: mN entered as N?"), 1)
      << p.err;
}

}  // namespace
