// End-to-end: grft dem swim SCENE.toml (issue 15 item 3) on the CI-size
// sandfish scene: the JSON summary, the series, refusals.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include <nlohmann/json.hpp>

#include "grft/core/table.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;

using Out = grft::dem::testing::CommandOutput;
Out Sh(const std::string& args) { return grft::dem::testing::RunGrft(args); }

const std::string kScene = std::string(GRFT_SOURCE_DIR) + "/data/swimmers/swimmer-sandfish-6mm-ci.toml";
const std::string kCache = std::string(" --bed-cache ") + GRFT_TEST_CACHE_DIR;

TEST(DemSwimCli, SandfishSwimsForwardAndWritesItsSeries) {
  const fs::path series = fs::temp_directory_path() / "grft_swim_cli_series.csv";
  const Out o = Sh("dem swim " + kScene + kCache + " --quiet --json --series " + series.string());
  ASSERT_EQ(o.rc, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["status"], "COMPLETED");
  EXPECT_EQ(j["segments"].get<int>(), 50);
  const double eta = j["wave_efficiency"].get<double>();
  std::printf("CI sandfish: eta %g, %g bl/cycle, yaw %g deg, power %g W\n", eta,
              j["speed_per_cycle"].get<double>(), j["yaw_amplitude_deg"].get<double>(),
              j["mean_power_W"].get<double>());
  // Forward (head first) in a frictional bed, and slower than the wave.
  EXPECT_GT(eta, 0.0);
  EXPECT_LT(eta, 1.0);
  EXPECT_GT(j["yaw_amplitude_deg"].get<double>(), 0.0);
  EXPECT_GT(j["mean_power_W"].get<double>(), 0.0);
  EXPECT_GT(j["cost_of_transport"].get<double>(), 0.0);
  EXPECT_EQ(j["lateral_rms_m"].size(), 50u);
  ASSERT_EQ(j["joint_torque_rms_Nm"].size(), 49u);
  EXPECT_GT(j["joint_torque_rms_Nm"][24].get<double>(), 0.0);
  EXPECT_GT(j["removed_particles"].get<long>(), 0);
  EXPECT_EQ(j["options"]["scene"]["swimmer"]["frequency_Hz"].get<double>(), 3.0);
  const grft::Table t = grft::ReadCsv(series);
  ASSERT_GT(t.rows(), 100u);
  ASSERT_TRUE(t.HasColumn("F49_x_N"));
  ASSERT_TRUE(t.HasColumn("tau48_Nm"));
  // The series' centre of mass gives the JSON's displacement.
  EXPECT_NEAR(t.Column("x_m")[t.rows() - 1] - t.Column("x_m")[0], j["displacement_m"][0].get<double>(), 1e-9);
  fs::remove(series);
}

TEST(DemSwimCli, RefusesUnknownKeysAndBadValues) {
  const fs::path bad = fs::temp_directory_path() / "grft_swim_cli_bad.toml";
  std::ifstream in(kScene);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Relative paths resolve against the scene's folder: write next to it.
  const fs::path here = fs::path(kScene).parent_path() / "grft_swim_cli_bad.toml";
  auto run_with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(here) << t;
    return Sh("dem swim " + here.string() + kCache + " --quiet --json");
  };
  Out o = run_with("cycles = 1.0", "cycels = 1.0");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("unknown key 'swimmer.cycels'"), std::string::npos) << o.text;
  o = run_with("frequency_Hz = 3.0", "frequency_Hz = -3.0");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("frequency_Hz"), std::string::npos) << o.text;
  o = run_with("preset = \"sandfish-tapered\"", "preset = \"eel\"");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("body.preset"), std::string::npos) << o.text;
  o = run_with("[run]", "[run]\nblocks = 10");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("run.blocks"), std::string::npos) << o.text;
  // A body that does not fit: its top above the surface, its tail past the x- wall.
  o = run_with("depth_m = 0.025", "depth_m = 0.004");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("swimmer.depth_m = 0.004 m puts the body's top above the bed surface"), std::string::npos)
      << o.text;
  o = run_with("depth_m = 0.025", "depth_m = 0.025\nx_m = 0.03");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("the swimmer does not fit in the bed"), std::string::npos) << o.text;
  fs::remove(here);
  fs::remove(bad);
}

// Ctrl-C: exit status 130 and nothing written (the run, or the set-up).
TEST(DemSwimCli, InterruptWritesNothing) {
  const fs::path series = fs::temp_directory_path() / "grft_swim_cli_interrupted.csv";
  fs::remove(series);
  std::vector<std::string> args{GRFT_EXE, "dem", "swim", kScene, "--bed-cache", GRFT_TEST_CACHE_DIR,
                                "--quiet", "--series", series.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, GRFT_EXE, nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the whole run takes seconds
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  EXPECT_FALSE(fs::exists(series));
}

}  // namespace
