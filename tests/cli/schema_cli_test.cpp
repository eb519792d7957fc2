// Flags derived from a declared schema (tools/grft/schema_cli.hpp).
#include <gtest/gtest.h>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "schema_cli.hpp"

namespace grft {
namespace {

enum class Mode { ELEMENT, NORMAL };
inline constexpr EnumTable<Mode, 2> kModeNames{{{{Mode::ELEMENT, "element"}, {Mode::NORMAL, "normal"}}}};
constexpr const auto& EnumNames(Mode) { return kModeNames; }

struct Opts {
  double body_length_m = 0.12;
  int elements = 60;
  Mode mode = Mode::ELEMENT;
  std::optional<double> speed_m_s;
  std::vector<double> track{0.16, 0.42};
  bool quiet = false;
  template <class A>
  void Describe(A& a) {
    a.Visit("body_length_m", body_length_m, schema::Doc("L in m").Range(1e-6, 100));
    a.Visit("elements", elements, schema::Doc("force points").Range(2, 10000));
    a.Visit("mode", mode, schema::Doc("what the scale multiplies"));
    a.Visit("speed_m_s", speed_m_s, schema::Doc("speed").Range(0, 10).DefaultDoc("the table's"));
    a.Visit("track", track, schema::Doc("fractions of L").Range(0, 1));
    a.Visit("quiet", quiet, schema::Doc("no progress line"));
  }
};

int Parse(Opts& o, std::vector<std::string> args, std::string* error = nullptr) {
  CLI::App app{"t"};
  cli::BindFlags(&app, o);
  std::vector<const char*> argv{"t"};
  for (auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    if (error) *error = e.what();
    return 2;
  } catch (const Error& e) {
    if (error) *error = e.what();
    return 2;
  }
  return 0;
}

TEST(SchemaFlags, NamesValuesAndEnumsComeFromTheDeclaration) {
  Opts o;
  ASSERT_EQ(Parse(o, {"--body-length-m", "0.3", "--elements", "40", "--mode", "normal", "--speed-m-s", "0.2",
                      "--track", "0.1,0.5,0.9", "--quiet"}),
            0);
  EXPECT_EQ(o.body_length_m, 0.3);
  EXPECT_EQ(o.elements, 40);
  EXPECT_EQ(o.mode, Mode::NORMAL);
  ASSERT_TRUE(o.speed_m_s.has_value());
  EXPECT_EQ(*o.speed_m_s, 0.2);
  EXPECT_EQ(o.track, (std::vector<double>{0.1, 0.5, 0.9}));
  EXPECT_TRUE(o.quiet);
}

TEST(SchemaFlags, DefaultsStayAndAreShownFromTheStruct) {
  Opts o;
  ASSERT_EQ(Parse(o, {}), 0);
  EXPECT_EQ(o.body_length_m, 0.12);
  EXPECT_FALSE(o.speed_m_s.has_value());
  CLI::App app{"t"};
  Opts shown;
  shown.elements = 77;  // the help shows the struct's value, not a typed string
  cli::BindFlags(&app, shown);
  const std::string help = app.help();
  EXPECT_NE(help.find("force points (default 77)"), std::string::npos) << help;
  EXPECT_NE(help.find("(default: the table's)"), std::string::npos) << help;
  EXPECT_NE(help.find("(default element)"), std::string::npos) << help;
}

TEST(SchemaFlags, BadValuesAreRefusedWithTheRangeOrTheAllowedNames) {
  Opts o;
  std::string e;
  EXPECT_EQ(Parse(o, {"--mode", "both"}, &e), 2);
  EXPECT_NE(e.find("'both': allowed: element | normal"), std::string::npos) << e;
  EXPECT_EQ(Parse(o, {"--body-length-m", "nan"}, &e), 2);
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
  EXPECT_EQ(Parse(o, {"--elements", "1"}, &e), 2);
  EXPECT_NE(e.find("1 is outside [2, 10000]"), std::string::npos) << e;
  EXPECT_EQ(Parse(o, {"--elements", "2.5"}, &e), 2);
  EXPECT_NE(e.find("not an integer"), std::string::npos) << e;
  EXPECT_EQ(Parse(o, {"--track", "0.1,2"}, &e), 2);
  EXPECT_NE(e.find("2 is outside [0, 1]"), std::string::npos) << e;
  EXPECT_EQ(Parse(o, {"--frobnicate", "1"}, &e), 2);
}

}  // namespace
}  // namespace grft
