// End-to-end tests of `grft predict` and `grft sweep`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "grft/core/table.hpp"
#include "run_cli.hpp"

namespace grft {
namespace {
using testing::FreshDir;
using testing::RunGrft;
using testing::Slurp;

TEST(CliPredict, JsonHasTheResultFieldNames) {
  const auto d = FreshDir("predict-json");
  const auto r = RunGrft(
      "predict --law fits/glass-3mm-lp.toml --amplitude-ratio 0.2 --head flat --json", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"wave_efficiency", "speed_per_cycle", "wavelength_over_length",
                        "thrust_N", "body_drag_N", "head_force_N", "status"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "CONVERGED");
  const double eta = j["wave_efficiency"];
  EXPECT_GT(eta, 0.0);
  EXPECT_LT(eta, 1.0);
  EXPECT_NEAR(j["speed_per_cycle"].get<double>(),
              eta * j["wavelength_over_length"].get<double>(), 1e-12);
}

TEST(CliPredict, TablePrintsEtaAndWritesPlot) {
  const auto d = FreshDir("predict-plot");
  const auto png = d / "sandfish.png";
  const auto r = RunGrft("predict --law fits/glass-0.3mm-lp.toml --amplitude-ratio 0.25 --plot '" +
                             png.string() + "'",
                         d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wave efficiency eta"), std::string::npos);
  EXPECT_NE(r.out.find("speed per cycle"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_EQ(Slurp(png).substr(1, 3), "PNG");
}

TEST(CliPredict, BadInputExitsTwoWithOneLine) {
  const auto d = FreshDir("predict-bad");
  struct Case {
    const char* args;
    const char* message;
  } cases[] = {
      {"predict --law fits/glass-3mm-lp.toml --amplitude-ratio 11",
       "grft: error: --amplitude-ratio: 11 is outside [0, 10] (see --help)\n"},
      {"predict --law fits/glass-3mm-lp.toml --amplitude-ratio nan",
       "grft: error: --amplitude-ratio: 'nan' is not a finite number (see --help)\n"},
      {"predict --law fits/glass-3mm-lp.toml --head round",
       "grft: error: --head: 'round': allowed: none | flat | flat-constant | cylinder | cylinder-constant | block (see --help)\n"},
      {"predict --law fits/viscous-ratio-2.toml --head flat",
       "grft: error: --head flat: the law in fits/viscous-ratio-2.toml (eq10) has no head-cap "
       "forces; use --head none\n"},
      {"predict --law fits/missing.toml",
       "grft: error: cannot read fits/missing.toml: No such file or directory\n"},
      {"predict --law fits/glass-3mm-lp.toml --plot out.gif",
       "grft: error: --plot out.gif: the file must end in .png or .svg\n"},
  };
  for (const auto& c : cases) {
    const auto r = RunGrft(c.args, d);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err, c.message) << c.args;
    EXPECT_EQ(r.out, "") << c.args;
  }
  const auto r = RunGrft("predict --amplitude-ratio 0.2", d);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--law is required"), std::string::npos) << r.err;
}

TEST(CliPredict, MalformedLawNamesFileAndKey) {
  const auto d = FreshDir("predict-badlaw");
  {
    std::ofstream f(d / "bad.toml");
    f << "model = \"eq12\"\n[parameters]\nC_S_Pa = 5100\nC_F_Pa = 2800\ngamma0_deg = 95\n"
         "[geometry]\ncylinder_radius_m = 0.0079\n";
  }
  const auto r = RunGrft("predict --law '" + (d / "bad.toml").string() + "'", d);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "grft: error: " + (d / "bad.toml").string() +
                       ":5: key 'parameters.gamma0_deg': 95 is outside [0.01, 89.99]\n");
}

TEST(CliPredict, AnalyticMethodReportsRegionFormulaAndBand) {
  const auto d = FreshDir("predict-analytic");
  const auto a = RunGrft(
      "predict --law fits/glass-3mm-lp.toml --amplitude-ratio 0.3 --method analytic --json", d);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["region"], 3);
  EXPECT_EQ(ja["method"], "analytic");
  const auto n = RunGrft("predict --law fits/glass-3mm-lp.toml --amplitude-ratio 0.3 --json", d);
  const auto jn = nlohmann::json::parse(n.out);
  // The analytic branch lies within its stated band of the numerical solve.
  EXPECT_LE(std::fabs(ja["wave_efficiency"].get<double>() - jn["wave_efficiency"].get<double>()),
            ja["expected_abs_error"].get<double>());
  const auto bad = RunGrft(
      "predict --law fits/glass-3mm-lp.toml --method analytic --head flat", d);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err,
            "grft: error: --method analytic supports --head none, --kinematics lateral and "
            "--thrust-scale 1 only (the setting of Sec. 2.5)\n");
  const auto unknown = RunGrft("predict --law fits/glass-3mm-lp.toml --method guess", d);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err,
            "grft: error: --method: 'guess': allowed: numerical | analytic (see --help)\n");
}

TEST(CliPredict, UncertaintyFromAFittedSetsCovariance) {
  const auto d = FreshDir("predict-uncertainty");
  const auto set = (d / "fitted.toml").string();
  const auto fit = RunGrft("fit --model eq13 --part sidewall --data "
                           "data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv "
                           "--base fits/glass-3mm-lp.toml --out '" + set + "'", d);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const auto r = RunGrft("predict --law '" + set + "' --amplitude-ratio 0.2 --uncertainty "
                         "--uncertainty-mc 400 --seed 3 --json", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double se = j["wave_efficiency_stderr"];
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.1);
  // The linearised error agrees with the Monte Carlo spread (400 draws: the
  // sample stddev itself is uncertain by ~1/sqrt(2*400) = 3.5 %).
  EXPECT_NEAR(j["wave_efficiency_mc_stddev"].get<double>() / se, 1.0, 0.2);
  // A set without covariance is refused, naming the file.
  const auto bare = RunGrft("predict --law fits/glass-3mm-lp.toml --uncertainty", d);
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_NE(bare.err.find("fits/glass-3mm-lp.toml"), std::string::npos) << bare.err;
  EXPECT_EQ(bare.out, "");
}

TEST(CliSweep, WritesCsvWithUnitSuffixedHeader) {
  const auto d = FreshDir("sweep");
  const auto csv = d / "sweep.csv";
  const auto r = RunGrft("sweep --law fits/plastic-6mm.toml --amplitude-ratio 0.05:0.5:0.05 "
                         "--head flat --out '" + csv.string() + "'", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(csv);
  ASSERT_EQ(t.rows(), 10u);
  EXPECT_EQ(t.columns()[0], "amplitude_ratio");
  EXPECT_EQ(t.Meta("head"), "flat (scale 1)");
  const auto& eta = t.Column("wave_efficiency");
  for (std::size_t i = 1; i < eta.size(); ++i) EXPECT_GT(eta[i], eta[i - 1]);
  // The speed per cycle has an interior maximum (Fig. 16).
  const auto& v = t.Column("speed_per_cycle");
  const auto imax = std::max_element(v.begin(), v.end()) - v.begin();
  EXPECT_GT(imax, 0);
  EXPECT_LT(imax, 9);
}

TEST(CliSweep, FailureLeavesExistingOutputUntouched) {
  const auto d = FreshDir("sweep-keep");
  const auto csv = d / "keep.csv";
  { std::ofstream(csv) << "precious\n"; }
  const auto r = RunGrft("sweep --law fits/plastic-6mm.toml --amplitude-ratio 0.5:0.1:0.05 --out '" +
                             csv.string() + "'",
                         d);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "grft: error: --amplitude-ratio 0.5:0.1:0.05: FROM must be <= TO\n");
  EXPECT_EQ(Slurp(csv), "precious\n");
}

TEST(CliSweep, JsonListsPoints) {
  const auto d = FreshDir("sweep-json");
  const auto r = RunGrft("sweep --law fits/glass-3mm-cp.toml --amplitude-ratio 0.1:0.3:0.1 --json", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 3u);
  EXPECT_NEAR(j["points"][2]["amplitude_ratio"].get<double>(), 0.3, 1e-12);
}

// --heads: every head model side by side, each column the same numbers as a
// run with that --head alone (issue 19).
TEST(CliSweep, HeadsSideBySideEqualOneRunPerHead) {
  const auto d = FreshDir("sweep-heads");
  const auto csv = d / "heads.csv";
  const std::string base = "sweep --law fits/glass-0.3mm-cp.toml --amplitude-ratio 0.2:0.3:0.05";
  const auto r = RunGrft(base + " --heads none,flat,cylinder,cylinder-constant --out '" + csv.string() + "'", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(csv);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.Meta("heads"), "none,flat,cylinder,cylinder-constant (scale 1)");
  for (const char* h : {"none", "flat", "cylinder", "cylinder-constant"}) {
    const auto one = RunGrft(base + " --head " + h + " --json", d);
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const auto j = nlohmann::json::parse(one.out);
    std::string col = h;
    std::replace(col.begin(), col.end(), '-', '_');
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(t.Column("wave_efficiency_" + col)[i], j["points"][i]["wave_efficiency"].get<double>()) << h;
      EXPECT_EQ(t.Column("head_force_N_" + col)[i], j["points"][i]["head_force_N"].get<double>()) << h;
    }
  }
  const auto js = RunGrft(base + " --heads flat,cylinder --json", d);
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const auto j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["by_head"]["cylinder"].size(), 3u);
  // Refusals, before any output.
  for (const auto& [args, msg] : std::vector<std::pair<std::string, std::string>>{
           {" --heads flat --head none", "grft: error: --heads replaces --head; give one of them\n"},
           {" --heads flat,flat", "grft: error: --heads: flat appears twice\n"},
           {" --heads flat,round", "grft: error: --heads = 'round': allowed: none | flat | flat-constant | "
                                   "cylinder | cylinder-constant | block\n"}}) {
    const auto bad = RunGrft(base + args, d);
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_EQ(bad.err, msg) << args;
    EXPECT_EQ(bad.out, "") << args;
  }
  const auto eq13 = RunGrft("sweep --law fits/glass-3mm-lp.toml --heads flat,cylinder", d);
  EXPECT_EQ(eq13.exit_code, 2);
  EXPECT_NE(eq13.err.find("is the whole measured cylinder of Eq. 11"), std::string::npos) << eq13.err;
}

TEST(CliHelp, EverySubcommandHasHelp) {
  const auto d = FreshDir("help");
  for (const char* sub : {"", "predict", "sweep"}) {
    const auto r = RunGrft(std::string(sub) + " --help", d);
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

}  // namespace
}  // namespace grft

namespace grft {
namespace {

TEST(CliMain, UnknownSubcommandIsNamedWithTheAllowedOnesEvenWithHelp) {
  const auto d = testing::FreshDir("unknown-subcommand");
  for (const std::string args : {"frobnicate", "frobnicate --help", "frobnicate --json x"}) {
    const testing::CliRun r = testing::RunGrft(args, d);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("predict"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
  // A known subcommand's help still works.
  EXPECT_EQ(testing::RunGrft("predict --help", d).exit_code, 0);
}

TEST(CliMain, InputEchoedIntoAnErrorStaysOnOneLine) {
  const auto d = testing::FreshDir("one-line");
  // (sh's printf: a newline, a carriage return, U+2028 in octal UTF-8)
  for (const std::string bad : {"\"$(printf 'a\\nb')\"", "\"$(printf 'a\\rb')\"",
                                "\"$(printf 'a\\342\\200\\250b')\""}) {
    const testing::CliRun r = testing::RunGrft("predict --law " + bad + " --amplitude-ratio 0.2", d);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  }
  // A 100 kB value (one argument may hold 128 kB) is not echoed whole.
  const testing::CliRun r = testing::RunGrft("predict --law " + std::string(100000, 'q') + " --amplitude-ratio 0.2", d);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_LT(r.err.size(), 3000u);
}

TEST(CliMain, AFailedWriteToStandardOutputIsAFailure) {
  // /dev/full accepts the open and fails every write (ENOSPC).
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string law = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";
  for (const std::string json : {"", " --json"}) {
    const std::string cmd = std::string("'") + GRFT_EXE + "' predict --law " + law + " --amplitude-ratio 0.2" +
                            json + " > /dev/full 2> /dev/null";
    const int st = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 1) << json;
  }
}

}  // namespace
}  // namespace grft
