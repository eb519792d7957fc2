// End-to-end tests of `grft fit`: the binary is run as a user would.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "grft/core/files.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/fit/fit.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/core/error.hpp"
#include "uncertainty.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kSrc = GRFT_SOURCE_DIR;

struct RunOut {
  int code;
  std::string out;  // stdout and stderr
};

RunOut Exec(const std::string& args) {
  const std::string cmd = std::string(GRFT_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() / ("grft_fit_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(FitCli, FitsShippedTableWritesASetPredictAccepts) {
  const fs::path dir = TempDir();
  const std::string data = kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv";
  const fs::path out = dir / "refit.toml";
  const RunOut r = Exec("fit --model eq13 --part sidewall --data " + data + " --base " + kSrc +
                     "/fits/glass-3mm-lp.toml --out " + out.string() + " --starts 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "CONVERGED");
  for (const char* k : {"C_S_N", "C_F_N", "C_L_N", "gamma"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    ASSERT_TRUE(j.contains(std::string(k) + "_stderr")) << k;
    EXPECT_GT(j[std::string(k) + "_stderr"].get<double>(), 0.0);
  }
  // Within 4 standard errors of the table's true parameters (Table 2 row).
  EXPECT_NEAR(j["C_S_N"].get<double>(), 5.57, 4 * j["C_S_N_stderr"].get<double>());
  EXPECT_NEAR(j["gamma"].get<double>(), 1.93, 4 * j["gamma_stderr"].get<double>());
  EXPECT_TRUE(j.contains("reduced_chi2"));
  EXPECT_TRUE(j.contains("r_squared"));
  EXPECT_EQ(j["starts_agreeing"], 3);
  ASSERT_EQ(j["start_results"].size(), 3u);
  EXPECT_EQ(j["start_results"][2]["final"].size(), 4u);
  EXPECT_EQ(j["correlation"].size(), 4u);

  const auto set = grft::forcelaw::LoadParameterSet(out);
  EXPECT_EQ(set.law.rod_sidewall().C_S, j["C_S_N"].get<double>());
  EXPECT_EQ(set.covariance_parameters.size(), 4u);
  std::string hash;
  for (const auto& [k, v] : set.provenance)
    if (k == "data_hash") hash = v;
  EXPECT_EQ(hash, "fnv1a64:" + grft::Fnv1a64Hex(grft::ReadFile(data)));

  // --plot writes a PNG (data, fit, residuals) atomically.
  const fs::path png = dir / "fit.png";
  const RunOut pl = Exec("fit --model eq13 --data " + data + " --plot " + png.string());
  ASSERT_EQ(pl.code, 0) << pl.out;
  EXPECT_GT(fs::file_size(png), 1000u);
  const RunOut badplot = Exec("fit --model eq13 --data " + data + " --plot " + (dir / "x.gif").string());
  EXPECT_EQ(badplot.code, 2);
  EXPECT_NE(badplot.out.find("the file must end in .png or .svg"), std::string::npos) << badplot.out;

  const RunOut p = Exec("predict --law " + out.string() + " --json");
  ASSERT_EQ(p.code, 0) << p.out;
  const double eta = nlohmann::json::parse(p.out)["wave_efficiency"].get<double>();
  EXPECT_GT(eta, 0.1);

  // The helpers grft predict --uncertainty will call, on the written set.
  grft::cli::RftFlags flags;
  flags.law = out.string();
  const grft::cli::RftSetup s = grft::cli::MakeRftSetup(flags, 0.2);
  const grft::cli::Uncertainty u = grft::cli::ComputeUncertainty(s, 200, 5);
  EXPECT_DOUBLE_EQ(u.linear.wave_efficiency, eta);
  EXPECT_GT(u.linear.wave_efficiency_stderr, 0.0);
  EXPECT_NEAR(u.monte_carlo.stddev / u.linear.wave_efficiency_stderr, 1.0, 0.3);
  nlohmann::json uj;
  grft::cli::AddUncertaintyJson(u, &uj);
  EXPECT_EQ(uj["uncertainty_parameters"].size(), 4u);
  EXPECT_EQ(uj["mc_samples"], 200);
  EXPECT_NE(grft::cli::UncertaintyText(u).find("stderr of eta"), std::string::npos);
  flags.law = kSrc + "/fits/glass-3mm-lp.toml";
  try {
    grft::cli::ComputeUncertainty(grft::cli::MakeRftSetup(flags, 0.2));
    ADD_FAILURE() << "no exception for a set without covariance";
  } catch (const grft::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--uncertainty: parameter set"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("has no [covariance] table"), std::string::npos);
  }
  fs::remove_all(dir);
}

// Absolute covariance scaling trusts the std columns; when the scatter says
// otherwise (reduced chi2 far from 1) the user is told, with the factor the
// residual scaling would apply. The std columns of a shipped table divided by
// 5 make chi2/dof about 25 (warning); the table as shipped (0.93) does not.
TEST(FitCli, ReducedChiSquareFarFromOneWarnsWithAbsoluteScaling) {
  const fs::path d = TempDir();
  const std::string shipped = kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv";
  const grft::fit::DragTable t = grft::fit::ReadDragTable(shipped);
  std::ostringstream csv;
  csv.precision(17);
  csv << "psi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n";
  for (std::size_t i = 0; i < t.psi_deg.size(); ++i)
    csv << t.psi_deg[i] << "," << t.F_perp_N[i] << "," << t.F_par_N[i] << "," << t.F_perp_std_N[i] / 5 << ","
        << t.F_par_std_N[i] / 5 << "\n";
  const fs::path small = d / "std-too-small.csv";
  grft::WriteFileAtomic(small, csv.str());
  const RunOut bad = Exec("fit --model eq13 --data " + small.string() + " --json");
  ASSERT_EQ(bad.code, 0) << bad.out;
  EXPECT_NE(bad.out.find("grft: warning: reduced chi2 = 2"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("--covariance-scaling residual would give standard errors 4.8"), std::string::npos)
      << bad.out;
  const RunOut good = Exec("fit --model eq13 --data " + shipped + " --json");
  ASSERT_EQ(good.code, 0) << good.out;
  EXPECT_EQ(good.out.find("grft: warning"), std::string::npos) << good.out;
  const auto j = nlohmann::json::parse(good.out);
  EXPECT_TRUE(j["warnings"].empty());
  // Residual scaling: no warning (the scatter sets the errors).
  const RunOut res = Exec("fit --model eq13 --data " + small.string() + " --covariance-scaling residual --json");
  EXPECT_EQ(res.out.find("grft: warning"), std::string::npos) << res.out;
}

// One absurd cell (a typing or unit error): the message names its line and
// Ceres's own glog lines (about 110 of them) stay out of the terminal.
TEST(FitCli, AnExtremeCellIsNamedAndCeresLoggingStaysQuiet) {
  const fs::path d = TempDir();
  const grft::fit::DragTable t =
      grft::fit::ReadDragTable(kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv");
  for (const char* value : {"1e300", "1e150"}) {
    std::ostringstream csv;
    csv.precision(17);
    csv << "psi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n";
    for (std::size_t i = 0; i < t.psi_deg.size(); ++i)
      csv << t.psi_deg[i] << "," << (i == 3 ? std::string(value) : std::to_string(t.F_perp_N[i])) << ","
          << t.F_par_N[i] << "," << t.F_perp_std_N[i] << "," << t.F_par_std_N[i] << "\n";
    const fs::path p = d / (std::string("extreme-") + value + ".csv");
    grft::WriteFileAtomic(p, csv.str());
    const RunOut r = Exec("fit --model eq13 --data " + p.string());
    EXPECT_NE(r.out.find(p.string() + ":5: F_perp_N = 1e+"), std::string::npos) << r.out;  // header is line 1
    EXPECT_EQ(r.out.find(".cc:"), std::string::npos) << r.out;  // no glog lines
    EXPECT_EQ(r.out.find("InitGoogleLogging"), std::string::npos) << r.out;
  }
}

// A control character in a CSV comment is copied into the written set's
// provenance escaped, so the set loads back (it used to be refused, naming
// the file that was then never written).
TEST(FitCli, ControlCharactersInTableMetadataGiveALoadableSet) {
  const fs::path d = TempDir();
  std::string text = grft::ReadFile(kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv");
  text = "# medium: bench 3\x01notes\ttabbed\r\n" + text;  // (medium is copied into the provenance)
  const fs::path table = d / "ctrl.csv", out = d / "ctrl.toml";
  grft::WriteFileAtomic(table, text);
  const RunOut r = Exec("fit --model eq13 --data " + table.string() + " --base " + kSrc +
                        "/fits/glass-3mm-lp.toml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const grft::forcelaw::ParameterSet set = grft::forcelaw::LoadParameterSet(out);
  bool found = false;
  for (const auto& [k, v] : set.provenance) found = found || v.find("bench 3\x01notes\ttabbed") != std::string::npos;
  EXPECT_TRUE(found);
  const RunOut p = Exec("predict --law " + out.string() + " --amplitude-ratio 0.2 --json");
  EXPECT_EQ(p.code, 0) << p.out;
}

TEST(FitCli, ReportSaysWhichParametersCameFromBase) {
  const fs::path d = TempDir();
  const std::string table = kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv";
  const fs::path out = d / "sidewall-with-base.toml";
  const RunOut r = Exec("fit --model eq13 --part sidewall --data " + table + " --base " + kSrc +
                        "/fits/glass-3mm-lp.toml --out " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& fb = j["from_base"];
  EXPECT_NE(std::find(fb.begin(), fb.end(), "endcap.C_S_N"), fb.end()) << r.out;
  EXPECT_EQ(std::find(fb.begin(), fb.end(), "sidewall.C_S_N"), fb.end()) << r.out;
  const RunOut text = Exec("fit --model eq13 --part sidewall --data " + table + " --base " + kSrc +
                           "/fits/glass-3mm-lp.toml --out " + out.string());
  EXPECT_NE(text.out.find("from --base"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("endcap.gamma"), std::string::npos) << text.out;
}

TEST(FitCli, SynthesizeThenFitEq11) {
  const fs::path dir = TempDir();
  const fs::path csv = dir / "cyl.csv", toml = dir / "cyl.toml";
  RunOut r = Exec("fit --synthesize " + kSrc + "/fits/glass-0.3mm-lp.toml --model eq11 --angles 0:90:10 "
               "--noise 0 --out " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto t = grft::fit::ReadDragTable(csv);
  EXPECT_EQ(t.Meta("synthetic"), "true");
  EXPECT_EQ(t.size(), 10u);
  r = Exec("fit --model eq11 --data " + csv.string() + " --out " + toml.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["C_S_Pa"].get<double>(), 5100, 1e-5);
  EXPECT_NEAR(j["gamma0_deg"].get<double>(), 13.84, 1e-8);
  EXPECT_EQ(grft::forcelaw::LoadParameterSet(toml).law.model(),
            grft::forcelaw::Model::CYLINDER_EQ12);
  fs::remove_all(dir);
}

// The flags, their defaults in --help and the "options" record come from
// fit::Options's declared schema; the record holds the options as used
// (geometry resolved from the table's metadata, null where not used).
TEST(FitCli, OptionsRecordAndHelpComeFromTheDeclaredSchema) {
  const std::string data = kSrc + "/data/synthetic/glass-0.3mm-cp-eq11-total-noise3pct-seed7.csv";
  const RunOut r = Exec("fit --model eq11 --data " + data + " --starts 2 --loss cauchy --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto o = nlohmann::json::parse(r.out)["options"];
  EXPECT_EQ(o["model"], "eq11");
  EXPECT_EQ(o["starts"], 2);
  EXPECT_EQ(o["loss"], "cauchy");
  EXPECT_EQ(o["cylinder_length_m"], 0.04);  // from '# cylinder_length_m: 0.04'
  EXPECT_EQ(o["cylinder_radius_m"], 0.0079);
  EXPECT_TRUE(o["speed_m_s"].is_null());  // eq10 only
  EXPECT_EQ(o["max_iterations"], grft::fit::Options{}.max_iterations);
  const RunOut h = Exec("fit --help");
  ASSERT_EQ(h.code, 0) << h.out;
  const std::size_t at = h.out.find("--starts");
  ASSERT_NE(at, std::string::npos) << h.out;
  EXPECT_NE(h.out.find("(default " + std::to_string(grft::fit::Options{}.starts) + ")", at), std::string::npos)
      << h.out;
  EXPECT_NE(h.out.find("(default: the table's metadata cylinder_length_m)"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("none | huber | cauchy | soft_l1"), std::string::npos) << h.out;
}

TEST(FitCli, ErrorsNameTheProblemAndWriteNothing) {
  const fs::path dir = TempDir();
  const fs::path out = dir / "x.toml";
  const std::string data = kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv";
  RunOut r = Exec("fit --model eq13 --data " + data + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("grft: error: --model eq13: fitting one part (sidewall) needs --base"),
            std::string::npos)
      << r.out;
  r = Exec("fit --model eq14 --data " + data + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--model: 'eq14': allowed: eq10 | eq11 | eq12 | eq13"), std::string::npos) << r.out;
  r = Exec("fit --model eq13 --data " + data + " --starts 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--starts: 0 is outside [1, 10000]"), std::string::npos) << r.out;
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "psi_deg,F_perp_N,F_par_N\n0,0,1\n100,1,0\n";
  }
  r = Exec("fit --model eq10 --speed-m-s 1 --data " + (dir / "bad.csv").string() + " --out " +
           out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.csv:3: column 'psi_deg': 100 is outside [0, 90]"), std::string::npos)
      << r.out;
  {
    std::ofstream few(dir / "few.csv");
    few << "psi_deg,F_perp_N,F_par_N\n0,0,1\n50,1,0.5\n90,1,0\n";
  }
  r = Exec("fit --model eq13 --base " + kSrc + "/fits/glass-3mm-lp.toml --data " +
           (dir / "few.csv").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("fit refused (TOO_FEW_POINTS)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace

namespace {
// Repeated angles (issue 18): --repeated-angles average|keep|refuse, and
// the report says what was merged.
TEST(FitCli, RepeatedAnglesAreAveragedKeptOrRefusedAndReported) {
  const fs::path d = TempDir();
  const grft::fit::DragTable t =
      grft::fit::ReadDragTable(kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv");
  std::ostringstream csv;
  csv.precision(17);
  csv << "psi_deg,F_perp_N,F_par_N\n";
  for (std::size_t i = 0; i < t.psi_deg.size(); ++i) {
    csv << t.psi_deg[i] << "," << t.F_perp_N[i] << "," << t.F_par_N[i] << "\n";
    if (i == 2 || i == 5) csv << t.psi_deg[i] << "," << t.F_perp_N[i] * 1.05 << "," << t.F_par_N[i] * 0.95 << "\n";
  }
  const fs::path p = d / "repeats.csv";
  grft::WriteFileAtomic(p, csv.str());
  const RunOut avg = Exec("fit --model eq13 --data " + p.string() + " --repeated-angles average --json");
  ASSERT_EQ(avg.code, 0) << avg.out;
  const auto j = nlohmann::json::parse(avg.out.substr(avg.out.find('{')));
  EXPECT_EQ(j["repeated_angles"], "average");
  EXPECT_EQ(j["rows_merged"], 4);
  ASSERT_EQ(j["merged_angles"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["merged_angles"][0]["psi_deg"].get<double>(), t.psi_deg[2]);
  EXPECT_EQ(j["merged_angles"][0]["rows"], 2);
  EXPECT_EQ(j["points"], static_cast<int>(t.psi_deg.size()));
  EXPECT_TRUE(j["weighted"].get<bool>());  // std of the mean from the scatter
  const RunOut text = Exec("fit --model eq13 --data " + p.string() + " --repeated-angles average");
  EXPECT_NE(text.out.find("repeated angles   averaged 4 rows into 2: 10 deg (2 rows), 25 deg (2 rows)"),
            std::string::npos)
      << text.out;
  const RunOut keep = Exec("fit --model eq13 --data " + p.string() + " --json");  // default: keep
  ASSERT_EQ(keep.code, 0) << keep.out;
  const auto k = nlohmann::json::parse(keep.out.substr(keep.out.find('{')));
  EXPECT_EQ(k["repeated_angles"], "keep");
  EXPECT_EQ(k["points"], static_cast<int>(t.psi_deg.size()) + 2);
  EXPECT_TRUE(k["merged_angles"].empty());
  const RunOut refuse = Exec("fit --model eq13 --data " + p.string() + " --repeated-angles refuse");
  EXPECT_EQ(refuse.code, 2) << refuse.out;
  EXPECT_NE(refuse.out.find(p.string() + ":5: column 'psi_deg': duplicate angle 10 (first at line 4)"),
            std::string::npos)
      << refuse.out;
}
}  // namespace

namespace {
// Forces in mN under _N headers (issue 18): one warning line on stderr that
// names the slip; none for the shipped tables.
TEST(FitCli, UnitSlipWarningFiresOnMilliNewtonsOnly) {
  const fs::path d = TempDir();
  const grft::fit::DragTable t =
      grft::fit::ReadDragTable(kSrc + "/data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv");
  std::ostringstream csv;
  csv.precision(17);
  csv << "# depth_m: 0.05\n# medium: glass beads\npsi_deg,F_perp_N,F_par_N\n";
  for (std::size_t i = 0; i < t.psi_deg.size(); ++i)
    csv << t.psi_deg[i] << "," << t.F_perp_N[i] * 1000 << "," << t.F_par_N[i] * 1000 << "\n";
  const fs::path p = d / "millinewtons.csv";
  grft::WriteFileAtomic(p, csv.str());
  const RunOut r = Exec("fit --model eq13 --data " + p.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("grft: warning: " + p.string() + ": forces look ~1000x too large: mN entered as N?"),
            std::string::npos)
      << r.out;
  for (const char* shipped : {"/data/dem/plastic-6mm-rod-drag.csv", "/data/synthetic/plastic-6mm-sidewall-noise5pct-seed4.csv"}) {
    const RunOut q = Exec(std::string("fit --model eq13 --data ") + kSrc + shipped);
    ASSERT_EQ(q.code, 0) << q.out;
    EXPECT_EQ(q.out.find("forces look"), std::string::npos) << q.out;
  }
}
}  // namespace
