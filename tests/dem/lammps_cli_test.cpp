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
