// The declared option schema (core/schema.hpp), enum tables
// (core/enum_table.hpp) and TomlDoc's refusal of undeclared keys.
#include <gtest/gtest.h>

#include <string>

#include "grft/core/enum_table.hpp"
#include "grft/core/error.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"

namespace grft {
namespace {

enum class Colour { RED, GREEN, BLUE };
inline constexpr EnumTable<Colour, 4> kColourNames{{{
    {Colour::RED, "red"}, {Colour::GREEN, "green"}, {Colour::BLUE, "blue"}, {Colour::BLUE, "azure"}}}};
constexpr const auto& EnumNames(Colour) { return kColourNames; }

struct Body {
  double length_m = 0.12;
  double height_m = 0.016;
  template <class A>
  void Describe(A& a) {
    a.Visit("length_m", length_m, schema::Doc("arc length L").Range(1e-6, 100));
    a.Visit("height_m", height_m, schema::Doc("height h").Range(1e-6, 100));
  }
};

struct Opts {
  double periods = 1.0;
  int elements = 60;
  bool json = false;
  std::string name = "x";
  Colour colour = Colour::GREEN;
  std::optional<double> speed_m_s;
  std::vector<double> track{0.16, 0.42};
  Body body;
  template <class A>
  void Describe(A& a) {
    a.Visit("periods", periods, schema::Doc("xi").Range(0.05, 20));
    a.Visit("elements", elements, schema::Doc("points").Range(2, 10000));
    a.Visit("json", json, schema::Doc("print JSON"));
    a.Visit("name", name, schema::Doc("name"));
    a.Visit("colour", colour, schema::Doc("colour"));
    a.Visit("speed_m_s", speed_m_s, schema::Doc("speed").Range(0, 10).DefaultDoc("the set's"));
    a.Visit("track", track, schema::Doc("fractions of L").Range(0, 1));
    a.Section("body", body);
  }
};

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EnumTable, BothConversionsAndTheAllowedListComeFromOneTable) {
  EXPECT_EQ(EnumName(Colour::BLUE), "blue");  // the first row of a value is canonical
  EXPECT_EQ(ParseEnum<Colour>("azure", "--colour"), Colour::BLUE);
  EXPECT_EQ(EnumAllowed<Colour>(), "red | green | blue");
  EXPECT_EQ(ErrorOf([] { ParseEnum<Colour>("mauve", "--colour"); }),
            "--colour = 'mauve': allowed: red | green | blue");
  for (const auto& row : kColourNames.rows) EXPECT_EQ(ParseEnum<Colour>(row.name, "x"), row.value);
}

TEST(Units, DegreesRoundTripAndPi) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2), 90.0);
  EXPECT_EQ(30.0 * kDeg, 30.0 * std::numbers::pi / 180.0);
}

TEST(Schema, TomlReadsPresentKeysAndKeepsDefaults) {
  const auto doc = TomlDoc::FromString(
      "periods = 1.5\ncolour = \"azure\"\ntrack = [0.1, 0.9]\n[body]\nlength_m = 0.3\n", "t.toml");
  Opts o;
  schema::ReadToml(doc, "", o);
  doc.RefuseUnknownKeys();
  EXPECT_EQ(o.periods, 1.5);
  EXPECT_EQ(o.elements, 60);
  EXPECT_EQ(o.colour, Colour::BLUE);
  EXPECT_EQ(o.track, (std::vector<double>{0.1, 0.9}));
  EXPECT_EQ(o.body.length_m, 0.3);
  EXPECT_EQ(o.body.height_m, 0.016);
  EXPECT_FALSE(o.speed_m_s.has_value());
}

TEST(Schema, AMisspelledKeyIsRefusedWithTheClosestKnownKey) {
  const auto doc = TomlDoc::FromString("periods = 1\n[body]\nheight_m = 0.01\nlenght_m = 0.30\n", "set.toml");
  Opts o;
  schema::ReadToml(doc, "", o);
  const std::string e = ErrorOf([&] { doc.RefuseUnknownKeys(); });
  EXPECT_NE(e.find("set.toml:4: unknown key 'body.lenght_m'; did you mean 'length_m'?"), std::string::npos) << e;
  EXPECT_NE(e.find("known in [body]: height_m, length_m"), std::string::npos) << e;
}

TEST(Schema, AnUnknownSectionIsRefusedWithTheClosestSection) {
  const auto doc = TomlDoc::FromString("[bodyy]\nlength_m = 0.3\n", "s.toml");
  Opts o;
  schema::ReadToml(doc, "", o);
  const std::string e = ErrorOf([&] { doc.RefuseUnknownKeys(); });
  EXPECT_NE(e.find("unknown key 'bodyy'; did you mean 'body'?"), std::string::npos) << e;
}

TEST(Schema, AFarOffKeyGetsNoSuggestionButTheKnownList) {
  const auto doc = TomlDoc::FromString("zzzzzzzz = 3\n", "s.toml");
  Opts o;
  schema::ReadToml(doc, "", o);
  const std::string e = ErrorOf([&] { doc.RefuseUnknownKeys(); });
  EXPECT_NE(e.find("unknown key 'zzzzzzzz' (known at the top level:"), std::string::npos) << e;
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
}

TEST(Schema, AMissingRequiredKeyNamesItAndTheLikelyMisspelling) {
  const auto doc = TomlDoc::FromString("[body]\nlenght_m = 0.3\n", "set.toml");
  const std::string e = ErrorOf([&] { doc.Number("body.length_m", 0, 1); });
  EXPECT_NE(e.find("key 'body.length_m': missing"), std::string::npos) << e;
  EXPECT_NE(e.find("is 'lenght_m' (line 2) a misspelling of it?"), std::string::npos) << e;
}

TEST(Schema, DeclaredTablesAcceptAnythingBelowThem) {
  const auto doc = TomlDoc::FromString("[provenance]\nsource = \"x\"\nanything = 3\n", "s.toml");
  doc.Declare("provenance");
  EXPECT_NO_THROW(doc.RefuseUnknownKeys());
}

TEST(Schema, OutOfRangeAndWrongTypesAreRefusedWithFileLineAndRange) {
  Opts o;
  auto bad = [&](const std::string& text) {
    const auto doc = TomlDoc::FromString(text, "b.toml");
    return ErrorOf([&] { schema::ReadToml(doc, "", o); });
  };
  EXPECT_NE(bad("periods = 30\n").find("b.toml:1: key 'periods': 30 is outside [0.05, 20]"), std::string::npos);
  EXPECT_NE(bad("elements = 2.5\n").find("must be an integer"), std::string::npos);
  EXPECT_NE(bad("colour = \"mauve\"\n").find("'mauve': allowed: red | green | blue"), std::string::npos);
  EXPECT_NE(bad("json = 1\n").find("must be true or false"), std::string::npos);
  EXPECT_NE(bad("track = [0.5, 2]\n").find("2 is outside [0, 1]"), std::string::npos);
}

TEST(Schema, RangeCheckerFindsTheFirstBadFieldIncludingSections) {
  Opts o;
  std::string err;
  EXPECT_TRUE(schema::CheckRanges(o, &err));
  o.body.height_m = -1;
  EXPECT_FALSE(schema::CheckRanges(o, &err));
  EXPECT_NE(err.find("body.height_m"), std::string::npos) << err;
  o.body.height_m = 0.01;
  o.periods = std::nan("");
  EXPECT_FALSE(schema::CheckRanges(o, &err));
  EXPECT_NE(err.find("periods"), std::string::npos) << err;
}

TEST(Schema, JsonRecordsEveryFieldWithEnumNames) {
  Opts o;
  o.colour = Colour::RED;
  const nlohmann::json j = schema::ToJson(o);
  EXPECT_EQ(j.at("periods"), 1.0);
  EXPECT_EQ(j.at("colour"), "red");
  EXPECT_TRUE(j.at("speed_m_s").is_null());
  EXPECT_EQ(j.at("body").at("length_m"), 0.12);
  EXPECT_EQ(j.at("track").size(), 2u);
}

TEST(Schema, ListFieldsGivesEveryDottedKeyWithItsDefault) {
  const auto fields = schema::ListFields<Opts>();
  ASSERT_EQ(fields.size(), 9u);
  EXPECT_EQ(fields.back().key, "body.height_m");
  EXPECT_EQ(fields[4].type, "enum");
  EXPECT_EQ(fields[4].default_text, "green");
  EXPECT_EQ(fields[4].allowed, "red | green | blue");
  EXPECT_EQ(fields[5].default_text, "the set's");
}

TEST(Schema, ClosestNameIsCaseInsensitiveAndBounded) {
  EXPECT_EQ(EditDistance("lenght_m", "length_m"), 1u);  // a swap is one edit
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(ClosestName("LENGTH_M", {"length_m", "height_m"}), "length_m");
  EXPECT_EQ(ClosestName("q", {"length_m"}), "");
}

}  // namespace
}  // namespace grft

namespace grft {
namespace {

struct Two {
  double a_long_name = 1;
  double a_long_nama = 2;  // a correct key close to the other one
  template <class A>
  void Describe(A& a) {
    a.Visit("a_long_name", a_long_name, schema::Doc("first").Required());
    a.Visit("a_long_nama", a_long_nama, schema::Doc("second"));
  }
};

TEST(Schema, TheMisspellingHintNeverPointsAtACorrectKeyReadLater) {
  // a_long_name is missing; a_long_nama is present and correct (read after
  // it): the hint must not call it a misspelling.
  const auto doc = TomlDoc::FromString("a_long_nama = 3\n", "h.toml");
  Two t;
  try {
    schema::ReadToml(doc, "", t);
    FAIL() << "missing key not reported";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'a_long_name': missing"), std::string::npos) << m;
    EXPECT_EQ(m.find("misspelling"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace grft
