#include "grft/forcelaw/parameter_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grft/core/error.hpp"

namespace grft::forcelaw {
namespace {

const std::string kFits = std::string(GRFT_SOURCE_DIR) + "/fits/";

std::string ErrorOf(const std::string& text) {
  try {
    ParseParameterSet(text, "my.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(model = "eq13"
[sidewall]
C_S_N = 5.57
C_F_N = 2.30
C_L_N = -1.74
gamma = 1.93
[endcap]
C_S_N = 19.52
C_F_N = 1.24
C_L_N = -0.99
gamma = 0.14
[geometry]
rod_length_m = 0.04
)";

TEST(ParameterSet, ShippedTable2SetsCarryTheTableValues) {
  const auto p = LoadParameterSet(kFits + "glass-3mm-lp.toml");
  EXPECT_EQ(p.law.model(), Model::ROD_EQ13);
  EXPECT_DOUBLE_EQ(p.law.rod_sidewall().C_S, 5.57);
  EXPECT_DOUBLE_EQ(p.law.rod_endcap().gamma, 0.14);
  EXPECT_DOUBLE_EQ(p.law.geometry().rod_length_m, 0.04);
  EXPECT_DOUBLE_EQ(p.body.length_m, 0.12);
  const auto q = LoadParameterSet(kFits + "plastic-6mm.toml");
  EXPECT_DOUBLE_EQ(q.law.geometry().rod_length_m, 0.07);
  EXPECT_DOUBLE_EQ(q.law.rod_sidewall().gamma, 2.79);
}

TEST(ParameterSet, ShippedTable1SetsAreInPascal) {
  // Table 1's "N/m² × 10⁻⁴" header: 0.51 means 0.51 × 10⁴ Pa.
  const auto p = LoadParameterSet(kFits + "glass-0.3mm-lp.toml");
  EXPECT_EQ(p.law.model(), Model::CYLINDER_EQ12);
  EXPECT_DOUBLE_EQ(p.law.cylinder().C_S, 5100.0);
  EXPECT_NEAR(p.law.cylinder().gamma0, 13.84 * std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(p.body.height_m, 0.0158);
  EXPECT_DOUBLE_EQ(p.body.length_m, 0.128);
  for (const char* f : {"glass-3mm-cp.toml", "glass-0.3mm-cp.toml", "viscous-ratio-2.toml"})
    EXPECT_NO_THROW(LoadParameterSet(kFits + f)) << f;
}

// The measured cylinder of Eq. 11 is 4 cm long (Fig. 8, Fig. 20): the
// shipped Table 1 sets say so, a set without the key defaults to it, and the
// length survives ToToml; CylinderTotalForce is Eq. 11 on that cylinder.
TEST(ParameterSet, Table1SetsCarryTheMeasuredCylindersLength) {
  const auto p = LoadParameterSet(kFits + "glass-0.3mm-lp.toml");
  EXPECT_DOUBLE_EQ(p.law.geometry().cylinder_length_m, 0.04);
  const auto q = ParseParameterSet(ToToml(p), "round-trip");
  EXPECT_DOUBLE_EQ(q.law.geometry().cylinder_length_m, 0.04);
  for (double psi : {0.0, 0.7, 1.5}) {
    const auto a = p.law.CylinderTotalForce(psi);
    const auto b = CylinderTotal(p.law.cylinder(), psi, 0.04, 0.0079);
    EXPECT_NEAR(a.perp, b.perp, 1e-12);
    EXPECT_NEAR(a.par, b.par, 1e-12);
  }
  EXPECT_NEAR(p.law.CylinderTotalForce(0.0).par, 2.7405, 5e-5);  // the audit's 2.74 N (issue 19)
  const auto g = LoadParameterSet(kFits + "glass-3mm-lp.toml");
  EXPECT_FALSE(g.law.has_cylinder_total());
  EXPECT_EQ(g.law.CylinderTotalForce(0.0).par, 0.0);
}

TEST(ParameterSet, RoundTripsThroughToml) {
  const auto p = LoadParameterSet(kFits + "glass-3mm-cp.toml");
  const auto q = ParseParameterSet(ToToml(p), "round-trip");
  const auto a = p.law.Parameters(), b = q.law.Parameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].name;
  EXPECT_EQ(q.provenance, p.provenance);
}

// Provenance keys are free-form: a quoted key ("measured by", "a.b") was
// written back bare, which TOML reads as two words or as a table.
TEST(ParameterSet, QuotedProvenanceKeysRoundTrip) {
  auto p = LoadParameterSet(kFits + "glass-3mm-cp.toml");
  p.provenance = {{"measured by", "lab 2"}, {"a.b", "dotted"}, {"ünï", "x"}, {"plain_key-1", "y"}};
  const std::string text = ToToml(p);
  EXPECT_NE(text.find("\"measured by\" = \"lab 2\""), std::string::npos) << text;
  EXPECT_NE(text.find("\nplain_key-1 = \"y\""), std::string::npos) << text;
  // (TOML tables are read back in key order.)
  auto read = ParseParameterSet(text, "round-trip").provenance, want = p.provenance;
  std::sort(read.begin(), read.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(read, want);
}

TEST(ParameterSet, OutOfRangeValueNamesFileLineKeyAndRange) {
  std::string bad = kGood;
  bad.replace(bad.find("gamma = 1.93"), 12, "gamma = -1.93");
  EXPECT_EQ(ErrorOf(bad), "my.toml:6: key 'sidewall.gamma': -1.93 is outside [0, 10000]");
}

TEST(ParameterSet, MissingKeyIsNamed) {
  std::string bad = kGood;
  bad.erase(bad.find("C_L_N = -0.99\n"), 14);
  EXPECT_EQ(ErrorOf(bad),
            "my.toml: key 'endcap.C_L_N': missing (a number in [-100000, 100000] is required)");
}

TEST(ParameterSet, UnknownModelListsAllowedValues) {
  EXPECT_EQ(ErrorOf("model = \"eq99\"\n"),
            "my.toml:1: key 'model': 'eq99': allowed: eq13 | eq12 | eq10");
}

TEST(ParameterSet, NanAndWrongTypesAreRejected) {
  std::string bad = kGood;
  bad.replace(bad.find("C_S_N = 5.57"), 12, "C_S_N = nan");
  EXPECT_EQ(ErrorOf(bad), "my.toml:3: key 'sidewall.C_S_N': nan is not finite");
  std::string bad2 = kGood;
  bad2.replace(bad2.find("rod_length_m = 0.04"), 19, "rod_length_m = \"4 cm\"");
  EXPECT_EQ(ErrorOf(bad2), "my.toml:13: key 'geometry.rod_length_m': must be a number");
}

TEST(ParameterSet, CovarianceMustBeSymmetricAndNamed) {
  std::string ok = std::string(kGood) +
                   "[covariance]\nparameters = [\"sidewall.C_S_N\", \"sidewall.gamma\"]\n"
                   "matrix = [[0.01, 0.002], [0.002, 0.04]]\n";
  const auto p = ParseParameterSet(ok, "my.toml");
  EXPECT_DOUBLE_EQ(p.covariance(1, 1), 0.04);
  std::string asym = ok;
  asym.replace(asym.find("[0.002, 0.04]"), 13, "[0.003, 0.04]");
  EXPECT_EQ(ErrorOf(asym), "my.toml:16: key 'covariance.matrix': matrix is not symmetric");
  std::string unknown = ok;
  unknown.replace(unknown.find("sidewall.gamma"), 14, "sidewall.zeta");
  EXPECT_EQ(ErrorOf(unknown),
            "my.toml:15: key 'covariance.parameters': unknown parameter 'sidewall.zeta'");
}

}  // namespace
}  // namespace grft::forcelaw
