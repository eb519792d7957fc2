#include "grft/fit/drag_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "grft/core/error.hpp"

namespace grft::fit {
namespace {

std::string ErrorOf(const std::string& csv) {
  try {
    ParseDragTable(csv, "t.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DragTable, ParsesColumnsStdAndMetadata) {
  const DragTable t = ParseDragTable(
      "# source: bench test\n# rod_length_m: 0.04\npsi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n"
      "0,0,1.5,0.1,0.2\n45,2.5,1.0,0.1,0.2\n90,3,0,0.1,0.2\n",
      "t.csv");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_TRUE(t.has_std());
  EXPECT_EQ(t.Meta("source"), "bench test");
  EXPECT_DOUBLE_EQ(t.MetaNumberOr("rod_length_m", 0, 0, 1), 0.04);
  EXPECT_DOUBLE_EQ(t.psi_deg[1], 45);
  EXPECT_DOUBLE_EQ(t.F_par_std_N[2], 0.2);
  EXPECT_EQ(t.lines[0], 4);
}

TEST(DragTable, StdColumnsAreOptional) {
  const DragTable t = ParseDragTable("psi_deg,F_perp_N,F_par_N\n0,0,1\n90,1,0\n", "t.csv");
  EXPECT_FALSE(t.has_std());
  EXPECT_EQ(t.size(), 2u);
}

TEST(DragTable, RejectsMissingColumn) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N\n0,1\n"),
            "t.csv: missing column 'F_par_N' (have: psi_deg,F_perp_N)");
}

TEST(DragTable, RejectsOnlyOneStdColumn) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N,F_perp_std_N\n0,1,1,0.1\n"),
            "t.csv: column 'F_par_std_N' is missing: give both std columns or neither");
}

TEST(DragTable, RejectsNaNWithFileAndLine) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N\n0,1,1\n10,nan,1\n"),
            "t.csv:3: column 'F_perp_N': 'nan' is not finite");
}

TEST(DragTable, RejectsMalformedCellWithFileAndLine) {
  EXPECT_EQ(ErrorOf("# a: b\npsi_deg,F_perp_N,F_par_N\n0,1,1\n10,1,1.2.3\n"),
            "t.csv:4: column 'F_par_N': '1.2.3' is not a number");
}

TEST(DragTable, RejectsAngleOutsideZeroToNinety) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N\n0,1,1\n95,1,1\n"),
            "t.csv:3: column 'psi_deg': 95 is outside [0, 90] (degrees between the axis and "
            "the velocity)");
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N\n-1,1,1\n"),
            "t.csv:2: column 'psi_deg': -1 is outside [0, 90] (degrees between the axis and "
            "the velocity)");
}

TEST(DragTable, RejectsDuplicateAngle) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N\n0,1,1\n30,1,1\n\n30,2,2\n"),
            "t.csv:5: column 'psi_deg': duplicate angle 30 (first at line 3); average repeated "
            "measurements into one row with a std");
}

TEST(DragTable, RejectsNonPositiveStd) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n0,1,1,0.1,0\n"),
            "t.csv:2: column 'F_par_std_N': 0 must be > 0 (a standard deviation)");
}

TEST(DragTable, RejectsEmptyTable) {
  EXPECT_EQ(ErrorOf("psi_deg,F_perp_N,F_par_N\n"), "t.csv: drag table has no rows");
}

TEST(DragTable, RejectsMalformedMetadataNumber) {
  const DragTable t = ParseDragTable("# speed_m_s: fast\npsi_deg,F_perp_N,F_par_N\n0,1,1\n", "t.csv");
  EXPECT_THROW(
      {
        try {
          t.MetaNumberOr("speed_m_s", 1, 0, 10);
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(), "t.csv: metadata 'speed_m_s': 'fast' is not a number");
          throw;
        }
      },
      Error);
}

TEST(DragTable, RoundTripsThroughCsv) {
  const std::string csv =
      "# synthetic: true\npsi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n"
      "0,0.125,1.5,0.1,0.2\n90,3.0000000000000004,-0.25,0.1,0.2\n";
  const DragTable a = ParseDragTable(csv, "a.csv");
  const DragTable b = ParseDragTable(ToTable(a).ToCsv(), "b.csv");
  EXPECT_EQ(b.metadata, a.metadata);
  EXPECT_EQ(b.F_perp_N, a.F_perp_N);
  EXPECT_EQ(b.F_par_N, a.F_par_N);
  EXPECT_EQ(b.F_par_std_N, a.F_par_std_N);
}

TEST(DragTable, ShippedTablesParseAndSaySynthetic) {
  const std::filesystem::path dir = std::filesystem::path(GRFT_SOURCE_DIR) / "data" / "synthetic";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    const DragTable t = ReadDragTable(e.path());
    EXPECT_EQ(t.Meta("synthetic"), "true") << e.path();
    EXPECT_NE(e.path().filename().string().find("noise"), std::string::npos) << e.path();
    EXPECT_GE(t.size(), 10u) << e.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

}  // namespace
}  // namespace grft::fit
