// End-to-end: grft dem repose (angle of repose by tilting, thesis Sec. 4.5).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dem_test_util.hpp"

namespace {

using Out = grft::dem::testing::CommandOutput;
Out Sh(const std::string& args) { return grft::dem::testing::RunGrft(args); }

std::string Glass() { return std::string(GRFT_SOURCE_DIR) + "/data/media/glass-3mm.toml"; }

// A tiny container (tens of grains, a fraction of a second): the plumbing,
// not the physics (tests/dem/repose_test.cpp has that).
TEST(DemReposeCli, WritesSeriesPlotAndJson) {
  const auto dir = std::filesystem::temp_directory_path() / "grft_dem_repose_cli";
  std::filesystem::create_directories(dir);
  const auto series = dir / "series.csv", plot = dir / "repose.png";
  std::filesystem::remove(series);
  std::filesystem::remove(plot);
  const Out o = Sh("dem repose --medium " + Glass() +
                   " --box 0.03x0.014x0.01 --seeds 1,2 --tilt-deg 30 --rate-deg-s 100 --hold-s 0.2 "
                   "--sample-every-s 0.05 --still-window-s 0.1 --threads 1 --quiet --json --series " +
                   series.string() + " --plot " + plot.string());
  ASSERT_EQ(o.rc, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["seed"].get<int>(), 1);
  EXPECT_GT(j["runs"][0]["grains"].get<int>(), 20);
  EXPECT_DOUBLE_EQ(j["thesis_simulated_deg"]["value"].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ(j["tangential_damping_ratio"].get<double>(), 20.0);  // the medium's own
  std::ifstream in(series);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# grft dem repose --medium ", 0), 0u) << line;
  std::getline(in, line);
  EXPECT_EQ(line, "seed,t_s,tilt_deg,angle_deg,ke_mgd");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 2 * 10);  // (0.3 s tilt + 0.2 s hold) / 0.05 s, two seeds
  EXPECT_GT(std::filesystem::file_size(plot), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(DemReposeCli, BadInputIsOneLineAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "grft_dem_repose_cli_bad";
  std::filesystem::create_directories(dir);
  const std::string series = (dir / "s.csv").string();
  std::filesystem::remove(series);
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--box 0.03x0.014x0.01 --tilt-deg 95", "--tilt-deg: 95 is outside [0, 90]"},
      {"--box 0.03x0.014x0.01 --tilt-deg 90", "tilt_deg = 90 must be in (0, 90) degrees"},
      {"--box 0.03x0.014x0.01 --seeds 1,x", "--seeds = '1,x': 'x' is not a non-negative integer"},
      {"--box 0.03x0.014", "--box = '0.03x0.014' must be LXxLYxLZ in metres"},
      {"--box 0.03x0.014x0.01 --rate-deg-s nan", "--rate-deg-s: 'nan' is not a finite number"},
      {"--box 0.03x0.014x0.01 --rate-deg-s 0", "rate_deg_s = 0 must be > 0"},
      {"--box 0.03x0.014x0.01 --threads 0", "--threads: 0 is outside [1, 256]"},
      {"--box 0.03x0.014x0.01 --tangential-damping-ratio -1", "--tangential-damping-ratio"},
      {"--box 0.03x0.014x0.01 --plot " + (dir / "p.txt").string(), ".png or .svg"},
  };
  for (const Case& c : cases) {
    const Out o = Sh("dem repose --medium " + Glass() + " " + c.args + " --series " + series);
    EXPECT_EQ(o.rc, 2) << c.args << ": " << o.text;
    EXPECT_NE(o.text.find(c.message), std::string::npos) << c.args << ": " << o.text;
    EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
    EXPECT_FALSE(std::filesystem::exists(series)) << c.args;
  }
  const Out o = Sh("dem repose --medium " + Glass() + " --box 0.03x0.014x0.01 --series /nonexistent/dir/s.csv");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("--series = '/nonexistent/dir/s.csv': directory /nonexistent/dir does not exist"),
            std::string::npos) << o.text;
  std::filesystem::remove_all(dir);
}

}  // namespace
