// End-to-end: grft dem bed / grft dem info.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include <nlohmann/json.hpp>

namespace {

using Out = grft::dem::testing::CommandOutput;
Out Sh(const std::string& args) { return grft::dem::testing::RunGrft(args); }

std::string Medium() { return std::string(GRFT_SOURCE_DIR) + "/data/media/plastic-6mm.toml"; }

TEST(DemCli, BedThenInfoJson) {
  const auto bed = std::filesystem::temp_directory_path() / "grft_dem_cli_test.grftbed";
  std::filesystem::remove(bed);
  const Out a = Sh("dem bed --medium " + Medium() + " --box 0.036x0.036x0.02 --packing close "
                   "--seed 3 --threads 2 --out " + bed.string());
  ASSERT_EQ(a.rc, 0) << a.text;
  const Out b = Sh("dem info " + bed.string() + " --json");
  ASSERT_EQ(b.rc, 0) << b.text;
  const auto j = nlohmann::json::parse(b.text);
  EXPECT_GT(j["n"].get<long>(), 50);
  // A bed only ~3 grains deep: the shrunken window reaches into the surface
  // layer, so φ is low; the plumbing is what is tested here.
  EXPECT_GT(j["volume_fraction"].get<double>(), 0.4);
  EXPECT_LT(j["volume_fraction"].get<double>(), 0.7);
  EXPECT_GT(j["height_m"].get<double>(), 0.01);
  EXPECT_EQ(j["medium"].get<std::string>(), "plastic-6mm");
  EXPECT_GE(j["kinetic_energy_J"].get<double>(), 0.0);
  std::filesystem::remove(bed);
}

// --relax adds the relaxation in the medium's own Eq. 29 law after the
// static-friction settling (bed.hpp, stage 4): at least 0.02 s more
// simulated time, and the loose bed does not get looser.
// Progress into a log file (stderr not a terminal): whole lines, no carriage
// returns, one per update (GRFT_PROGRESS_INTERVAL_S=0 makes every update due).
TEST(DemCli, ProgressInALogFileIsOneLinePerUpdate) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto bed = dir / "grft_dem_cli_progress.grftbed", log = dir / "grft_dem_cli_progress.log";
  std::filesystem::remove(bed);
  const std::string cmd = "GRFT_PROGRESS_INTERVAL_S=0 " + std::string(GRFT_EXE) + " dem bed --medium " + Medium() +
                          " --box 0.036x0.036x0.02 --seed 3 --threads 1 --out " + bed.string() + " 2> " +
                          log.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  int lines = 0, progress = 0;
  std::istringstream ls(text);
  for (std::string l; std::getline(ls, l);) {
    ++lines;
    progress += l.rfind("[dem bed", 0) == 0;
  }
  EXPECT_GT(progress, 2) << text.substr(0, 400);
  EXPECT_EQ(lines, progress) << text.substr(0, 400);
  std::filesystem::remove(bed);
  std::filesystem::remove(log);
}

TEST(DemCli, RelaxFlagRelaxesInTheMediumLaw) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto plain = dir / "grft_dem_cli_plain.grftbed", relaxed = dir / "grft_dem_cli_relaxed.grftbed";
  const std::string common = "dem bed --medium " + Medium() +
                             " --box 0.05x0.05x0.03 --packing loose --seed 5 --quiet --json --out ";
  const Out a = Sh(common + plain.string());
  ASSERT_EQ(a.rc, 0) << a.text;
  const Out b = Sh(common + relaxed.string() + " --relax");
  ASSERT_EQ(b.rc, 0) << b.text;
  const auto ia = nlohmann::json::parse(Sh("dem info " + plain.string() + " --json").text);
  const auto ib = nlohmann::json::parse(Sh("dem info " + relaxed.string() + " --json").text);
  EXPECT_GT(ib["time_s"].get<double>(), ia["time_s"].get<double>() + 0.0199);
  EXPECT_GT(ib["volume_fraction"].get<double>(), ia["volume_fraction"].get<double>() - 0.005);
  EXPECT_EQ(ia["n"].get<long>(), ib["n"].get<long>());
  std::filesystem::remove(plain);
  std::filesystem::remove(relaxed);
}

TEST(DemCli, BadInputGivesClearErrors) {
  Out o = Sh("dem bed --medium " + Medium() + " --box 0.3x0.15 --out /tmp/x.grftbed");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--box = '0.3x0.15' must be LXxLYxLZ in metres"), std::string::npos)
      << o.text;
  o = Sh("dem bed --medium " + Medium() + " --box 0.1x0.1x0.1 --packing dense --out /tmp/x.grftbed");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--packing: 'dense': allowed: loose | close"), std::string::npos) << o.text;
  o = Sh("dem bed --medium /nonexistent.toml --box 0.1x0.1x0.1 --out /tmp/x.grftbed");
  EXPECT_EQ(o.rc, 2);
  o = Sh("dem info /etc/hostname");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("not a grft DEM state file"), std::string::npos) << o.text;
}

}  // namespace
