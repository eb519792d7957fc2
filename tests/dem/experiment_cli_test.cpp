// End-to-end: grft dem run SCENE.toml and grft dem table (resume after an
// interruption at row granularity; the table is what grft fit reads).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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
  EXPECT_NE(o.text.find("'depth' is not one of psi_deg | alpha_deg | depth_m | speed_m_s | beta_deg | gamma_deg"),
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

// grft dem table with two --sweep: the Cartesian product (the first --sweep
// varies slowest), a key column per swept parameter first, and a resume from
// a partial table that gives the same file.
std::string Slurp(const fs::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "rb");
  if (!f) return "";
  std::string s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

TEST(DemExperimentCli, TwoSweepTableCartesianOrderAndResume) {
  const fs::path dir = fs::temp_directory_path() / "grft_exp_cli_two_sweeps";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "map.csv";
  const fs::path sidecar = dir / "map.csv.partial.csv";
  const std::string cmd = "dem table --scene " + Scene("plate-intrusion-6mm-ci") +
                          " --sweep beta_deg=0,90 --sweep gamma_deg=0,90 --out " + out.string() +
                          kCache + " --quiet --json";
  Out o = Sh(cmd);
  ASSERT_EQ(o.rc, 0) << o.text;
  auto j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["rows"].get<int>(), 4);
  EXPECT_EQ(j["computed_rows"].get<int>(), 4);
  const grft::Table a = grft::ReadCsv(out);
  ASSERT_EQ(a.rows(), 4u);
  ASSERT_GE(a.columns().size(), 8u);
  EXPECT_EQ(a.columns()[0], "beta_deg");
  EXPECT_EQ(a.columns()[1], "gamma_deg");
  EXPECT_EQ(a.columns()[2], "alpha_x_N_m3");
  EXPECT_EQ(a.columns()[3], "alpha_z_N_m3");
  for (const char* c : {"alpha_x_std_N_m3", "alpha_z_std_N_m3", "F_x_N", "F_z_N", "F_x_std_N",
                        "F_z_std_N", "depth_mean_m", "drift_rel", "wall_s"})
    EXPECT_TRUE(a.HasColumn(c)) << c;
  const double want[4][2] = {{0, 0}, {0, 90}, {90, 0}, {90, 90}};  // first sweep slowest
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_EQ(a.At(r, 0), want[r][0]) << r;
    EXPECT_EQ(a.At(r, 1), want[r][1]) << r;
  }
  EXPECT_EQ(a.Meta("kind"), "plate_intrusion");
  EXPECT_EQ(a.Meta("sweep"), "beta_deg=0,90 gamma_deg=0,90");
  EXPECT_NE(a.Meta("command").find("--sweep beta_deg=0,90 --sweep gamma_deg=0,90"), std::string::npos);
  for (const char* k : {"plate_area_m2", "depth_m", "dt_s", "bed_particles", "volume_fraction",
                        "plate_length_m", "plate_width_m", "scene_hash"})
    EXPECT_TRUE(a.HasMeta(k)) << k;
  // (β, γ) = (0, 90) pushes down: α_z > 0; (90, 0) drags a vertical plate: α_x > 0.
  EXPECT_GT(a.Column("alpha_z_N_m3")[1], 0.0);
  EXPECT_GT(a.Column("alpha_x_N_m3")[2], 0.0);
  EXPECT_FALSE(fs::exists(sidecar));
  const std::string a_text = Slurp(out);

  // A partial table (rows 1 and 4 done, in the wrong order): the rerun
  // computes the other two and gives the same table (the DEM is
  // deterministic; only the wall times of the recomputed rows differ).
  auto write_sidecar = [&](const std::vector<std::size_t>& rows) {
    grft::Table t(a.columns());
    for (const char* k : {"scene_hash", "sweep", "set", "volume_fraction", "dt_s", "bed_particles"})
      t.SetMeta(k, a.Meta(k));
    for (std::size_t r : rows) {
      std::vector<double> v;
      for (std::size_t c = 0; c < a.columns().size(); ++c) v.push_back(a.At(r, c));
      t.AddRow(v);
    }
    grft::WriteCsv(t, sidecar);
  };
  write_sidecar({3, 0});
  o = Sh(cmd);
  ASSERT_EQ(o.rc, 0) << o.text;
  j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["resumed_rows"].get<int>(), 2);
  EXPECT_EQ(j["computed_rows"].get<int>(), 2);
  EXPECT_FALSE(fs::exists(sidecar));
  const grft::Table b = grft::ReadCsv(out);
  ASSERT_EQ(b.rows(), 4u);
  EXPECT_EQ(b.columns(), a.columns());
  EXPECT_EQ(b.metadata(), a.metadata());
  const std::size_t wall = a.ColumnIndex("wall_s");
  for (std::size_t r = 0; r < 4; ++r)
    for (std::size_t c = 0; c < a.columns().size(); ++c)
      if (c != wall) {
        EXPECT_EQ(b.At(r, c), a.At(r, c)) << "row " << r << " " << a.columns()[c];
      }
  // Every row in the partial table: nothing is computed and the file is
  // byte for byte the first one.
  write_sidecar({2, 0, 3, 1});
  o = Sh(cmd);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_EQ(nlohmann::json::parse(o.text)["computed_rows"].get<int>(), 0);
  EXPECT_EQ(Slurp(out), a_text);
  fs::remove_all(dir);
}

TEST(DemExperimentCli, TwoSweepBadInputWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "grft_exp_cli_two_sweeps_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "t.csv";
  auto check = [&](const std::string& args, const std::string& want) {
    const Out o = Sh("dem table " + args + " --out " + out.string() + kCache + " --quiet");
    EXPECT_EQ(o.rc, 2) << args << "\n" << o.text;
    EXPECT_NE(o.text.find(want), std::string::npos) << o.text;
    // One line, naming the key.
    EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".partial.csv"));
  };
  const std::string pi = "--scene " + Scene("plate-intrusion-6mm-ci");
  check(pi + " --sweep beta_deg=-100:90:30 --sweep gamma_deg=0,90",
        "sweep beta_deg = -100 is outside [-90, 90] deg");
  check(pi + " --sweep beta_deg=0,90 --sweep gamma_deg=0,95",
        "sweep gamma_deg = 95 is outside [-90, 90] deg");
  check("--scene " + Scene("rod-drag-6mm-ci") + " --sweep psi_deg=0,90 --sweep gamma_deg=0,90",
        "only a plate_intrusion scene has gamma_deg (this is rod_drag)");
  check(pi + " --sweep beta_deg=0,90 --sweep beta_deg=30", "--sweep beta_deg is given twice");
  // The travel would leave the bed: pushed down 2 cm with its centre at
  // 1 cm depth in the middle of the window, the plate starts above the surface.
  check(pi + " --sweep beta_deg=0,90 --sweep depth_m=0.01,0.025",
        "--sweep beta_deg=0, depth_m=0.01: plate_intrusion (beta_deg = 0, gamma_deg = 90): the "
        "plate's top rises to 0.0043 m above the bed surface");
  // A scene whose path runs into the end walls.
  std::string text = Slurp(Scene("plate-intrusion-6mm-ci"));
  text.replace(text.find("../media/"), 9, std::string(GRFT_SOURCE_DIR) + "/data/media/");
  text.replace(text.find("travel_m = 0.02"), 15, "travel_m = 0.09");
  const fs::path long_scene = dir / "long.toml";
  {
    std::FILE* f = std::fopen(long_scene.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  check("--scene " + long_scene.string() + " --sweep beta_deg=0 --sweep gamma_deg=0,45",
        "motion.travel_m");
  fs::remove_all(dir);
}

}  // namespace

// A long run says how to resume before it starts (after a SIGKILL it can
// print nothing), and a stopped table run says it again (issue 18).
TEST(DemExperimentCli, TableRunsSayHowToResumeBeforeAndAfterAStop) {
  const fs::path out = fs::temp_directory_path() / "grft_resume_hint.csv";
  fs::remove(out);
  fs::remove(out.string() + ".partial.csv");
  // Stopped by SIGTERM after 2 s, as a batch system would.
  const std::string cmd = "timeout -s TERM 2 " + std::string(GRFT_EXE) + " dem table --scene " +
                          Scene("rod-drag-6mm-ci") + " --sweep psi_deg=10,20,30,40,50,60,70,80,90 --out " +
                          out.string() + kCache + " 2>&1";
  Out o{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) o.text += buf;
  const int st = pclose(p);
  o.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  EXPECT_NE(o.text.find("finished rows are kept in " + out.string() +
                        ".partial.csv; if this run stops (even killed), rerun the same command to resume"),
            std::string::npos)
      << o.text;
  if (o.rc != 0) {
    EXPECT_NE(o.text.find("rerun the same command to resume"), std::string::npos) << o.text;
  }
  fs::remove(out);
  fs::remove(out.string() + ".partial.csv");
}

TEST(DemExperimentCli, BedRunsSayHowToResumeBeforeTheyStart) {
  const fs::path bed = fs::temp_directory_path() / "grft_resume_hint.grftbed";
  const fs::path out = fs::temp_directory_path() / "grft_resume_hint_out.grftbed";
  ASSERT_EQ(Sh("dem bed --medium " + std::string(GRFT_SOURCE_DIR) +
               "/data/media/plastic-6mm.toml --box 0.036x0.036x0.02 --quiet --out " + bed.string())
                .rc,
            0);
  const Out o = Sh("dem run " + bed.string() + " --steps 20 --out " + out.string());
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("after a stop, resume with: grft dem run " + out.string() + ".ckpt --steps <steps left> --out " +
                        out.string()),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("--checkpoint-every N keeps one as it runs"), std::string::npos) << o.text;
  fs::remove(bed);
  fs::remove(out);
  fs::remove(out.string() + ".ckpt");
}
