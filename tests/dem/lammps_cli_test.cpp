// End-to-end: grft dem export-lammps / import-lammps / compare (issue 9).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"

#include "grft/core/files.hpp"
#include "grft/core/table.hpp"
#include "grft/dem/lammps.hpp"

namespace fs = std::filesystem;

namespace {

using Out = grft::dem::testing::CommandOutput;
Out Sh(const std::string& args) { return grft::dem::testing::RunGrft(args); }

std::string Scene() { return std::string(GRFT_SOURCE_DIR) + "/data/scenes/rod-drag-6mm-ci.toml"; }

}  // namespace

TEST(DemLammpsCli, BadInputIsOneLineAndStatus2) {
  const fs::path d = fs::temp_directory_path() / "grft_lammps_cli_empty";
  fs::remove_all(d);
  fs::create_directories(d);
  Out o = Sh("dem import-lammps " + d.string() + " --out " + (d / "x.csv").string());
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(o.text, "grft: error: " + d.string() +
                        ": neither it nor a subdirectory holds grft-export.toml (write one with "
                        "grft dem export-lammps)\n");
  o = Sh("dem compare " + Scene() + " --lmp /nonexistent/lmp");
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(o.text, "grft: error: LAMMPS executable not found: --lmp = '/nonexistent/lmp' does "
                    "not exist or is not executable\n");
  o = Sh("dem export-lammps " + Scene() + " --out " + d.string() + " --set psi_deg=120");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("psi_deg"), std::string::npos) << o.text;
}

TEST(DemLammpsCli, ExportRunImportGivesTheFitTable) {
  const std::string lmp = grft::dem::FindLmpOrEmpty("");
  if (lmp.empty()) GTEST_SKIP() << "lmp not found (set GRFT_LMP or install lammps)";
  const fs::path d = fs::temp_directory_path() / "grft_lammps_cli_run";
  fs::remove_all(d);
  const std::string cache = std::string("--bed-cache ") + GRFT_TEST_CACHE_DIR;
  Out o = Sh("dem export-lammps " + Scene() + " --out " + (d / "psi90").string() + " " + cache +
             " --quiet");
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_TRUE(fs::exists(d / "psi90" / "in.grft"));
  EXPECT_TRUE(fs::exists(d / "psi90" / "grft.data"));
  // A truncated output file is reported with its file and line.
  grft::WriteFileAtomic(d / "psi90" / "intruder-force.txt",
                        "# Time-averaged data for fix gout\n# TimeStep v_gt\n");
  o = Sh("dem import-lammps " + d.string() + " --out " + (d / "t.csv").string());
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("intruder-force.txt:2: column header 'TimeStep v_gt' differs"),
            std::string::npos)
      << o.text;
  grft::dem::RunLammps(lmp, d / "psi90");
  o = Sh("dem import-lammps " + d.string() + " --out " + (d / "t.csv").string());
  ASSERT_EQ(o.rc, 0) << o.text;
  const grft::Table t = grft::ReadCsv(d / "t.csv");
  ASSERT_EQ(t.rows(), 1u);
  EXPECT_EQ(t.At(0, t.ColumnIndex("psi_deg")), 90.0);
  EXPECT_GT(t.At(0, t.ColumnIndex("F_perp_N")), 0.1);
  EXPECT_EQ(t.Meta("medium"), "plastic-6mm");
  EXPECT_EQ(t.Meta("engine"), "lammps");
}

// grft dem validate reads --box with the parser of grft dem bed and repose
// (dem_cli_util.hpp: LXxLYxLZ, each side in [1e-4, 100] m), and --set with
// the one NAME=VALUE parser of grft dem run and table.
TEST(DemLammpsCli, OneBoxParserAndOneSetParser) {
  const fs::path d = fs::temp_directory_path() / "grft_lammps_cli_box";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string out =
      " --medium " + grft::dem::testing::MediumPath("plastic-6mm") + " --out " + (d / "s.csv").string();
  Out o = Sh("dem validate impact --box 0.1x0.1" + out);
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(o.text, "grft: error: --box = '0.1x0.1' must be LXxLYxLZ in metres, e.g. 0.30x0.15x0.12\n");
  o = Sh("dem validate osc-rod --box 0.1x0.1x0.1m" + out);  // trailing text: refused too
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("must be LXxLYxLZ in metres"), std::string::npos) << o.text;
  o = Sh("dem validate impact --box 0.1x0.1x200" + out);
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(o.text, "grft: error: --box side (m) = 200 is outside [0.0001, 100]\n");
  o = Sh("dem bed --medium " + grft::dem::testing::MediumPath("plastic-6mm") +
         " --box 0.1x0.1x200 --out " + (d / "b.grftbed").string());
  EXPECT_EQ(o.text, "grft: error: --box side (m) = 200 is outside [0.0001, 100]\n");
  o = Sh("dem export-lammps " + Scene() + " --out " + d.string() + " --set depth=0.02");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--set 'depth=0.02': 'depth' is not one of psi_deg | alpha_deg | depth_m"),
            std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(d / "s.csv"));
  fs::remove_all(d);
}

// --bed-cache of grft dem validate is the content-keyed folder of the other
// dem commands: another bed option (here the seed) makes another bed file,
// and the same options reuse theirs (the same result, bit for bit).
TEST(DemLammpsCli, ValidateCachesBedsByContent) {
  const fs::path d = fs::temp_directory_path() / "grft_lammps_cli_cache";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string common = "dem validate impact --medium " +
                             grft::dem::testing::MediumPath("plastic-6mm") +
                             " --box 0.07x0.07x0.03 --duration-s 0.004 --sample-every 5 --quiet "
                             "--bed-cache " + (d / "beds").string();
  auto run = [&](int seed, const std::string& name) {
    const Out o = Sh(common + " --seed " + std::to_string(seed) + " --out " + (d / name).string());
    EXPECT_EQ(o.rc, 0) << o.text;
    return grft::ReadFile(d / name);
  };
  auto beds = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(d / "beds")) n += e.path().extension() == ".grftbed";
    return n;
  };
  const std::string a = run(1, "a.csv");
  EXPECT_EQ(beds(), 1u);
  const std::string b = run(2, "b.csv");
  EXPECT_EQ(beds(), 2u);
  EXPECT_NE(a, b);
  const std::string a2 = run(1, "a2.csv");
  EXPECT_EQ(beds(), 2u);
  EXPECT_EQ(a2, a);
  fs::remove_all(d);
}
