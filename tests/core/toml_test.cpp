#include "grft/core/toml_util.hpp"

#include <gtest/gtest.h>

#include "grft/core/error.hpp"

namespace grft {
namespace {

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TomlDoc, ReadsNumbersAndStrings) {
  const auto d = TomlDoc::FromString("name = \"x\"\n[a]\nb = 2\nc = 2.5\n", "set.toml");
  EXPECT_EQ(d.String("name"), "x");
  EXPECT_DOUBLE_EQ(d.Number("a.b", 0, 10), 2.0);  // integers are numbers
  EXPECT_DOUBLE_EQ(d.NumberOr("a.missing", 7.0, 0, 10), 7.0);
}

TEST(TomlDoc, OutOfRangeNamesFileLineKeyAndRange) {
  const auto d = TomlDoc::FromString("[a]\nb = 1\nc = -3.5\n", "set.toml");
  EXPECT_EQ(ErrorOf([&] { d.Number("a.c", 0, 10); }),
            "set.toml:3: key 'a.c': -3.5 is outside [0, 10]");
}

TEST(TomlDoc, MissingAndWrongTypeAreNamed) {
  const auto d = TomlDoc::FromString("[a]\nb = \"text\"\n", "set.toml");
  EXPECT_EQ(ErrorOf([&] { d.Number("a.z", 0, 1); }),
            "set.toml: key 'a.z': missing (a number in [0, 1] is required)");
  EXPECT_EQ(ErrorOf([&] { d.Number("a.b", 0, 1); }), "set.toml:2: key 'a.b': must be a number");
}

TEST(TomlDoc, NanIsRejected) {
  const auto d = TomlDoc::FromString("x = nan\n", "set.toml");
  EXPECT_EQ(ErrorOf([&] { d.Number("x", 0, 1); }), "set.toml:1: key 'x': nan is not finite");
}

TEST(TomlDoc, SyntaxErrorHasLine) {
  const std::string e = ErrorOf([] { TomlDoc::FromString("a = 1\nb = = 2\n", "bad.toml"); });
  EXPECT_EQ(e.rfind("bad.toml:2: TOML syntax error", 0), 0u) << e;
}

}  // namespace
}  // namespace grft

namespace {
TEST(TomlDoc, ByteOrderMarkAndCrlfLineEndsAreRead) {
  const grft::TomlDoc d =
      grft::TomlDoc::FromString("\xEF\xBB\xBFname = \"x\"\r\n[body]\r\nlength_m = 0.3\r\n", "set.toml");
  EXPECT_EQ(d.String("name"), "x");
  EXPECT_EQ(d.Number("body.length_m", 0, 1), 0.3);
}
}  // namespace

namespace {
TEST(TomlQuote, EveryControlCharacterRoundTrips) {
  std::string all;
  for (int c = 1; c < 0x20; ++c) all += static_cast<char>(c);
  all += "\x7f \" \\ caf\xC3\xA9";
  const grft::TomlDoc d = grft::TomlDoc::FromString("v = " + grft::TomlQuote(all) + "\n", "q.toml");
  EXPECT_EQ(d.String("v"), all);
}
}  // namespace
