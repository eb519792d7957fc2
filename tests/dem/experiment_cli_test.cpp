// End-to-end: grft dem run SCENE.toml and grft dem table (resume after an
// interruption at row granularity; the table is what grft fit reads).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include <nlohmann/json.hpp>

#include "grft/core/table.hpp"
#include "grft/fit/drag_table.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;

using Out = grft::dem::testing::CommandOutput;
Out Sh(const std::string& args) { return grft::dem::testing::RunGrft(args); }

std::string Scene(const std::string& n) {
  return std::string(GRFT_SOURCE_DIR) + "/data/scenes/" + n + ".toml";
}
const std::string kCache = std::string(" --bed-cache ") + GRFT_TEST_CACHE_DIR;

TEST(DemExperimentCli, RunSceneJson) {
  const fs::path series = fs::temp_directory_path() / "grft_exp_cli_series.csv";
  const Out o = Sh("dem run " + Scene("broadside-square-6mm-ci") + kCache +
                   " --quiet --json --series " + series.string());
  ASSERT_EQ(o.rc, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["kind"], "broadside");
  EXPECT_EQ(j["status"], "COMPLETED");
  EXPECT_GT(j["quantities"]["drag_N"]["mean"].get<double>(), 0.0);
  EXPECT_GT(j["quantities"]["drag_N"]["standard_error"].get<double>(), 0.0);
  EXPECT_GT(j["removed_particles"].get<long>(), 0);
  const grft::Table t = grft::ReadCsv(series);
  EXPECT_GT(t.rows(), 20u);
  EXPECT_TRUE(t.HasColumn("F_side_x_N"));
  // The series' total is the sum of its groups (a box has "side" and "cap").
  for (std::size_t r = 0; r < t.rows(); ++r)
    EXPECT_NEAR(t.Column("F_x_N")[r], t.Column("F_side_x_N")[r] + t.Column("F_cap_x_N")[r],
                1e-9 + 1e-9 * std::fabs(t.Column("F_x_N")[r]));
  fs::remove(series);
}

TEST(DemExperimentCli, BadInput) {
  Out o = Sh("dem table --scene " + Scene("rod-drag-6mm-ci") + " --sweep alpha_deg=0:90:10 --out /tmp/x.csv");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("only a plate_drag scene has alpha_deg"), std::string::npos) << o.text;
  o = Sh("dem table --scene " + Scene("rod-drag-6mm-ci") + " --sweep psi_deg=0:100:10 --out /tmp/x.csv");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("sweep psi_deg = 100 is outside [0, 90] deg"), std::string::npos) << o.text;
  o = Sh("dem table --scene " + Scene("rod-drag-6mm-ci") + " --sweep psi_deg=0:90:10 --out /tmp/x.txt");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("the table must end in .csv"), std::string::npos) << o.text;
  o = Sh("dem run " + Scene("rod-drag-6mm-ci") + " --steps 10");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("a scene runs its own motion"), std::string::npos) << o.text;
  o = Sh("dem run " + Scene("rod-drag-6mm-ci") + " --set depth=0.02");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("'depth' is not one of psi_deg, alpha_deg, depth_m, speed_m_s"),
            std::string::npos) << o.text;
}

TEST(DemExperimentCli, TableResumesAfterInterruptAndFitReadsIt) {
  const fs::path dir = fs::temp_directory_path() / "grft_exp_cli_table";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "rod.csv";
  const fs::path sidecar = dir / "rod.csv.partial.csv";
  // Warm the bed cache first so that the interrupted run spends its time on rows.
  ASSERT_EQ(Sh("dem run " + Scene("rod-drag-6mm-ci") + kCache + " --quiet --set psi_deg=90").rc, 0);
  std::vector<std::string> args = {GRFT_EXE, "dem", "table", "--scene", Scene("rod-drag-6mm-ci"),
                                   "--sweep", "psi_deg=60:90:30", "--out", out.string(),
                                   "--bed-cache", GRFT_TEST_CACHE_DIR, "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, GRFT_EXE, nullptr, nullptr, argv.data(), environ), 0);
  // Wait for the first row to be kept, then interrupt the second.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(sidecar) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(sidecar));
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  if (WEXITSTATUS(st) == 130) {
    EXPECT_FALSE(fs::exists(out));  // no partial output table
    EXPECT_EQ(grft::ReadCsv(sidecar).rows(), 1u);
    const Out r = Sh("dem table --scene " + Scene("rod-drag-6mm-ci") +
                     " --sweep psi_deg=60:90:30 --out " + out.string() + kCache + " --quiet --json");
    ASSERT_EQ(r.rc, 0) << r.text;
    const auto j = nlohmann::json::parse(r.text);
    EXPECT_EQ(j["rows"].get<int>(), 2);
    EXPECT_EQ(j["resumed_rows"].get<int>(), 1);
    EXPECT_EQ(j["computed_rows"].get<int>(), 1);
  } else {
    // The second row finished before the signal arrived: still a full table.
    EXPECT_EQ(WEXITSTATUS(st), 0);
  }
  EXPECT_FALSE(fs::exists(sidecar));
  // grft fit's reader accepts both parts unchanged, with the provenance.
  const grft::fit::DragTable side = grft::fit::ReadDragTable(out);
  ASSERT_EQ(side.size(), 2u);
  EXPECT_DOUBLE_EQ(side.psi_deg[0], 60.0);
  EXPECT_TRUE(side.has_std());
  EXPECT_EQ(side.Meta("part"), "sidewall");
  EXPECT_EQ(side.Meta("medium"), "plastic-6mm");
  for (const char* k : {"packing", "volume_fraction", "depth_m", "speed_m_s", "rod_width_m",
                        "rod_length_m", "bed_seed", "grft_version", "scene_hash"})
    EXPECT_TRUE(side.HasMeta(k)) << k;
  EXPECT_GT(side.F_perp_N[1], 0.0);
  const grft::fit::DragTable cap = grft::fit::ReadDragTable(dir / "rod-endcap.csv");
  EXPECT_EQ(cap.Meta("part"), "endcap");
  ASSERT_EQ(cap.size(), 2u);
  fs::remove_all(dir);
}

}  // namespace
