#include "grft/core/table.hpp"

#include <gtest/gtest.h>

#include "grft/core/error.hpp"

namespace grft {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseCsv(text, "drag.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Table, ParsesMetadataHeaderAndRows) {
  const Table t = ParseCsv(
      "# medium: 3 mm glass\n# depth_m: 0.076\npsi_deg,F_perp_N\n0,0.5\n45, 1.25\n", "x.csv");
  EXPECT_EQ(t.Meta("medium"), "3 mm glass");
  EXPECT_EQ(t.Meta("depth_m"), "0.076");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.Column("F_perp_N")[1], 1.25);
  EXPECT_EQ(t.LineOfRow(1), 5);
}

TEST(Table, RoundTripsThroughCsvExactly) {
  Table t({"a_m", "b_N"});
  t.SetMeta("source", "unit test");
  t.AddRow({0.1, 1.0 / 3.0});
  t.AddRow({-2e-17, 6.02e23});
  const Table u = ParseCsv(t.ToCsv(), "mem");
  EXPECT_EQ(u.Meta("source"), "unit test");
  EXPECT_EQ(u.At(0, 1), 1.0 / 3.0);  // 17 significant digits round-trip
  EXPECT_EQ(u.At(1, 0), -2e-17);
  EXPECT_EQ(u.At(1, 1), 6.02e23);
}

TEST(Table, MalformedCellNamesFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("psi_deg,F_N\n0,1\n10,abc\n"),
            "drag.csv:3: column 'F_N': 'abc' is not a number");
}

TEST(Table, NanCellIsRejected) {
  EXPECT_EQ(ErrorOf("psi_deg,F_N\n10,nan\n"), "drag.csv:2: column 'F_N': 'nan' is not finite");
}

TEST(Table, WrongCellCountIsRejected) {
  EXPECT_EQ(ErrorOf("psi_deg,F_N\n10\n"), "drag.csv:2: row has 1 cells, header has 2");
}

TEST(Table, DuplicateAndEmptyColumnsAreRejected) {
  EXPECT_EQ(ErrorOf("a,a\n1,2\n"), "drag.csv:1: duplicate column 'a' in header");
  EXPECT_EQ(ErrorOf("a,,b\n"), "drag.csv:1: empty column name in header");
  EXPECT_EQ(ErrorOf("# only: metadata\n"), "drag.csv: no header row (empty table)");
}

// Fuzz finding (kind csv; tests/fuzz/corpus/csv/finding-bom-in-column-name.csv):
// a byte-order mark that is not the file's first bytes stayed in the first
// column's name; written back, it was the first bytes and was dropped, so
// the table read back with another column name. NUL and other controls in a
// name are refused for the same reason.
TEST(Table, ControlCharactersAndByteOrderMarksInColumnNamesAreRejected) {
  EXPECT_EQ(ErrorOf(" \xEF\xBB\xBFpsi_deg,F_N\n1,2\n"),
            "drag.csv:1: column name '\\uFEFFpsi_deg' holds a control character or a "
            "byte-order mark");
  // The NUL is written out (what() would end at it).
  EXPECT_EQ(ErrorOf(std::string("psi\0deg,F_N\n1,2\n", 16)),
            "drag.csv:1: column name 'psi\\x00deg' holds a control character or a "
            "byte-order mark");
  // A mark at the start of the file is still dropped (spreadsheets write one).
  EXPECT_EQ(grft::ParseCsv("\xEF\xBB\xBFpsi_deg,F_N\n1,2\n", "drag.csv").columns()[0], "psi_deg");
}

TEST(Table, MissingColumnNamesWhatExists) {
  const Table t = ParseCsv("psi_deg,F_N\n1,2\n", "drag.csv");
  try {
    t.Column("F_par_N");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "drag.csv: missing column 'F_par_N' (have: psi_deg,F_N)");
  }
}

}  // namespace
}  // namespace grft

namespace {
TEST(Table, ByteOrderMarkAndCrlfLineEndsAreRead) {
  // As a spreadsheet saves a CSV: a UTF-8 BOM before the header, CRLF ends.
  const grft::Table t = grft::ParseCsv("\xEF\xBB\xBF# source: lab\r\npsi_deg,F_N\r\n0,1.5\r\n90,2\r\n", "lab.csv");
  ASSERT_EQ(t.columns().size(), 2u);
  EXPECT_EQ(t.columns()[0], "psi_deg");
  EXPECT_EQ(t.Meta("source"), "lab");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.Column("F_N")[1], 2.0);
  // Without the metadata line the BOM sits right before the first column.
  const grft::Table u = grft::ParseCsv("\xEF\xBB\xBFpsi_deg,F_N\r\n0,1\r\n", "lab2.csv");
  EXPECT_TRUE(u.HasColumn("psi_deg"));
}
}  // namespace
