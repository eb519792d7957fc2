// The declared schema of a parameter set (fits/*.toml): every key of each
// model's tables is known, any other is refused with the file, its line and
// the closest known key, and a missing required key is named together with
// the likely misspelling. Shipped sets and sets written back still load.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::forcelaw {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseParameterSet(text, "set.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// One valid set per model of a parameter set (eq11 fits are written as
// eq12 sets: Eq. 11 is the totals of Eq. 12's law).
const char* kEq13 = R"(model = "eq13"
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
[body]
length_m = 0.12
)";
const char* kEq12 = R"(model = "eq12"
[parameters]
C_S_Pa = 5100
C_F_Pa = 2800
gamma0_deg = 13.84
[geometry]
cylinder_radius_m = 0.0079
[body]
length_m = 0.128
)";
const char* kEq10 = R"(model = "eq10"
[parameters]
C_N_Pa_s_per_m = 2
C_L_Pa_s_per_m = 1
[body]
length_m = 0.12
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(ParameterSetSchema, ModelNamesComeFromOneTable) {
  for (Model m : {Model::ROD_EQ13, Model::CYLINDER_EQ12, Model::VISCOUS_EQ10})
    EXPECT_EQ(ParseEnum<Model>(EnumName(m), "model"), m);
  EXPECT_EQ(EnumAllowed<Model>(), "eq13 | eq12 | eq10");
  EXPECT_EQ(ModelToString(Model::CYLINDER_EQ12), "eq12");
}

TEST(ParameterSetSchema, EveryModelsSetLoadsAsWritten) {
  for (const char* text : {kEq13, kEq12, kEq10}) EXPECT_EQ(ErrorOf(text), "no error") << text;
}

TEST(ParameterSetSchema, MisspelledBodyKeyIsRefusedWithTheSuggestion) {
  // The issue's case: it used to run with the default L = 0.12 m.
  EXPECT_EQ(ErrorOf(Replace(kEq13, "length_m = 0.12", "lenght_m = 0.30")),
            "set.toml:15: unknown key 'body.lenght_m'; did you mean 'length_m'? "
            "(known in [body]: height_m, length_m)");
  EXPECT_EQ(ErrorOf(Replace(kEq12, "length_m = 0.128", "lenght_m = 0.30")),
            "set.toml:9: unknown key 'body.lenght_m'; did you mean 'length_m'? "
            "(known in [body]: height_m, length_m)");
  EXPECT_EQ(ErrorOf(Replace(kEq10, "length_m = 0.12", "lenght_m = 0.30")),
            "set.toml:6: unknown key 'body.lenght_m'; did you mean 'length_m'? "
            "(known in [body]: height_m, length_m)");
}

TEST(ParameterSetSchema, UnknownKeysOfEachModelAreRefused) {
  // A misspelled optional key of the law's own table.
  EXPECT_EQ(ErrorOf(Replace(kEq13, "rod_length_m = 0.04", "rod_length_m = 0.04\nrod_widht_m = 0.016")),
            "set.toml:14: unknown key 'geometry.rod_widht_m'; did you mean 'rod_width_m'? "
            "(known in [geometry]: rod_height_m, rod_length_m, rod_width_m)");
  // A key of another model's geometry.
  EXPECT_EQ(ErrorOf(Replace(kEq12, "cylinder_radius_m = 0.0079", "cylinder_radius_m = 0.0079\nrod_length_m = 0.04")),
            "set.toml:8: unknown key 'geometry.rod_length_m' (known in [geometry]: cylinder_length_m, cylinder_radius_m)");
  // A table another model has.
  EXPECT_NE(ErrorOf(std::string(kEq10) + "[sidewall]\nC_S_N = 1\n").find("set.toml:7: unknown key 'sidewall'"),
            std::string::npos);
  // A misspelled top-level key.
  EXPECT_EQ(ErrorOf(std::string("descripton = \"x\"\n") + kEq10).rfind(
                "set.toml:1: unknown key 'descripton'; did you mean 'description'?", 0),
            0u)
      << ErrorOf(std::string("descripton = \"x\"\n") + kEq10);
  // A misspelled key in a rod table.
  EXPECT_EQ(ErrorOf(Replace(kEq13, "gamma = 0.14", "gamma = 0.14\nC_L_n = 1")).rfind(
                "set.toml:12: unknown key 'endcap.C_L_n'; did you mean 'C_L_N'?", 0),
            0u);
}

TEST(ParameterSetSchema, MisspelledRequiredKeyNamesWhatIsMissingAndTheTypo) {
  EXPECT_EQ(ErrorOf(Replace(kEq13, "rod_length_m = 0.04", "rod_lenght_m = 0.04")),
            "set.toml: key 'geometry.rod_length_m': missing (a number in [1e-05, 100] is required); "
            "is 'rod_lenght_m' (line 13) a misspelling of it?");
  EXPECT_EQ(ErrorOf(Replace(kEq12, "gamma0_deg = 13.84", "gama0_deg = 13.84")),
            "set.toml: key 'parameters.gamma0_deg': missing (a number in [0.01, 89.99] is required); "
            "is 'gama0_deg' (line 5) a misspelling of it?");
  EXPECT_EQ(ErrorOf(Replace(kEq10, "C_L_Pa_s_per_m = 1", "C_L_Pa_s_per_M = 1")),
            "set.toml: key 'parameters.C_L_Pa_s_per_m': missing (a number in [0, 1000000000] is required); "
            "is 'C_L_Pa_s_per_M' (line 4) a misspelling of it?");
  // A key not yet read is no false hint: C_F_N missing, C_L_N and gamma present.
  EXPECT_EQ(ErrorOf(Replace(kEq13, "C_F_N = 2.30\n", "")),
            "set.toml: key 'sidewall.C_F_N': missing (a number in [0, 100000] is required)");
  EXPECT_EQ(ErrorOf("name = \"x\"\n"), "set.toml: key 'model': missing (a string is required)");
}

TEST(ParameterSetSchema, ProvenanceIsFreeFormAndCovarianceDeclared) {
  const std::string text = std::string(kEq10) +
                           "[provenance]\nanything_at_all = \"kept\"\n"
                           "[covariance]\nparameters = [\"parameters.C_N_Pa_s_per_m\"]\nmatrix = [[0.01]]\n";
  const ParameterSet p = ParseParameterSet(text, "set.toml");
  ASSERT_EQ(p.provenance.size(), 1u);
  EXPECT_EQ(p.provenance[0].first, "anything_at_all");
  EXPECT_EQ(p.covariance(0, 0), 0.01);
}

TEST(ParameterSetSchema, EveryShippedSetLoadsAndReadsBackAsWritten) {
  int n = 0;
  for (const char* dir : {"/fits", "/data/dem"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(GRFT_SOURCE_DIR) + dir)) {
      if (e.path().extension() != ".toml") continue;
      const std::string text = ReadFile(e.path());
      if (text.find("model = \"li2013\"") != std::string::npos) continue;  // 3D RFT sets (tests/rft3d)
      SCOPED_TRACE(e.path().string());
      const ParameterSet p = LoadParameterSet(e.path());
      // What grft fit writes: ToToml, read back by the same declared schema.
      const ParameterSet q = ParseParameterSet(ToToml(p), "written.toml");
      const auto a = p.law.Parameters(), b = q.law.Parameters();
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].name;
      EXPECT_EQ(q.body.length_m, p.body.length_m);
      EXPECT_EQ(q.body.height_m, p.body.height_m);
      ++n;
    }
  EXPECT_GE(n, 7);
}

}  // namespace
}  // namespace grft::forcelaw
