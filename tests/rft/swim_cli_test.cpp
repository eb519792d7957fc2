// End-to-end checks of `grft swim`: JSON fields, files, and error messages.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct ExecResult {
  int status;
  std::string out;
};

ExecResult Exec(const std::string& args) {
  const std::string cmd = std::string(GRFT_EXE) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = ::pclose(p);
  return {WEXITSTATUS(st), out};
}

std::string Law(const char* name) { return std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml"; }

TEST(SwimCli, JsonHasTheDocumentedFields) {
  const ExecResult r = Exec("swim --law " + Law("glass-3mm-lp") +
                     " --amplitude-ratio 0.2 --periods 0.5 --head flat --segments 30 --cycles 1 "
                     "--steps-per-cycle 40 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"speed_per_cycle", "wave_efficiency", "yaw_amplitude_deg",
                        "wave_axis_yaw_amplitude_deg", "lateral_amplitude", "cost_of_transport",
                        "actuator_power_W", "dissipated_power_W", "max_residual"})
    EXPECT_TRUE(j.contains(k) && j[k].is_number()) << k;
  EXPECT_EQ(j["status"], "CONVERGED");
  EXPECT_EQ(j["body"], "segmented");
  EXPECT_EQ(j["joints"].size(), 29u);
  EXPECT_GT(j["wave_axis_yaw_amplitude_deg"].get<double>(), 30.0);  // ξ = 0.5 (Sec. 3.4.3)
}

TEST(SwimCli, WritesCsvFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "grft_swim_cli_test";
  std::filesystem::create_directories(dir);
  const auto csv = (dir / "h.csv").string(), body = (dir / "b.csv").string();
  const ExecResult r = Exec("swim --law " + Law("plastic-6mm") + " --body robot --segments 7 --cycles 1 " +
                     "--steps-per-cycle 20 --csv " + csv + " --body-csv " + body);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream h(csv), b(body);
  std::string line;
  int rows = 0;
  while (std::getline(h, line))
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 21);  // header + 20 steps
  rows = 0;
  while (std::getline(b, line))
    if (line.rfind("joint,", 0) == 0) ++rows;
  EXPECT_EQ(rows, 48);
  std::filesystem::remove_all(dir);
}

TEST(SwimCli, BadInputIsRejectedBeforeComputing) {
  ExecResult r = Exec("swim --law " + Law("viscous-ratio-2") + " --head flat");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("grft: error: --head flat: the law in"), std::string::npos) << r.out;
  r = Exec("swim --law " + Law("glass-3mm-lp") + " --periods 50");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("periods = 50 is outside [0.05, 20]"), std::string::npos) << r.out;
  r = Exec("swim --law " + Law("glass-3mm-lp") + " --body sinusoid --segments 5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("segments applies to body segmented or robot, not sinusoid"), std::string::npos)
      << r.out;
  r = Exec("swim --law " + Law("glass-3mm-lp") + " --plot out.txt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("must end in .png or .svg"), std::string::npos) << r.out;
  // Values the defaults' sentinels used to swallow (a test that they no longer pass silently).
  for (const char* bad : {" --segments 0", " --segments -1", " --body robot --joint-amplitude-deg nan",
                          " --body robot --joint-amplitude-deg 91"}) {
    r = Exec("swim --law " + Law("glass-3mm-lp") + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.out.find(std::string(bad).substr(std::string(bad).rfind("--"), 10)), std::string::npos) << r.out;
  }
}

}  // namespace
