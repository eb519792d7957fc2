// The declared schema of a 3D RFT set (fits/*-rft3d*.toml): the top-level
// keys, [coefficients] (term names), [provenance] (free-form) and
// [covariance]; any other key is refused with the file, its line and the
// closest known key, a missing required key is named with the likely
// misspelling. Shipped sets and what grft rft3d fit writes still load.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/rft3d/alpha_fit.hpp"
#include "grft/rft3d/law.hpp"
#include "grft/rft3d/rft3d.hpp"

namespace grft::rft3d {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseRft3dSet(text, "set.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const std::string kSet =
    "name = \"test\"\n"             // 1
    "model = \"li2013\"\n"          // 2
    "zeta_N_m3 = 2e5\n"             // 3
    "[coefficients]\n"              // 4
    "A00 = 0.2\n"                   // 5
    "B01 = 0.4\n"                   // 6
    "[provenance]\n"                // 7
    "source = \"a test\"\n";        // 8

TEST(Rft3dSetSchema, UnknownKeysAreRefusedWithTheSuggestion) {
  EXPECT_EQ(ErrorOf(kSet), "no error");
  EXPECT_EQ(ErrorOf("descripton = \"x\"\n" + kSet),
            "set.toml:1: unknown key 'descripton'; did you mean 'description'? (known at the top level: "
            "coefficients, covariance, description, model, name, provenance, zeta_N_m3)");
  EXPECT_EQ(ErrorOf("model = \"li2013\"\nzeta_N_m3 = 1\n[coeficients]\nA00 = 1\n").rfind(
                "set.toml:3: unknown key 'coeficients'; did you mean 'coefficients'?", 0),
            0u);
  // A key the old format never had, in a misspelled table.
  EXPECT_EQ(ErrorOf(kSet + "[covarience]\nparameters = [\"A00\"]\nmatrix = [[1.0]]\n").rfind(
                "set.toml:9: unknown key 'covarience'; did you mean 'covariance'?", 0),
            0u);
}

TEST(Rft3dSetSchema, MissingKeysAreNamedWithTheLikelyMisspelling) {
  EXPECT_EQ(ErrorOf("model = \"li2013\"\nzeta_N_m = 2e5\n"),
            "set.toml: key 'zeta_N_m3': missing (a number in [1e-300, 1e+15] is required); "
            "is 'zeta_N_m' (line 2) a misspelling of it?");
  EXPECT_EQ(ErrorOf("mdoel = \"li2013\"\nzeta_N_m3 = 2e5\n"),
            "set.toml: key 'model': missing (a string is required); is 'mdoel' (line 1) a misspelling of it?");
  EXPECT_EQ(ErrorOf("model = \"eq13\"\nzeta_N_m3 = 2e5\n"), "set.toml:1: key 'model': 'eq13': allowed: li2013");
  // Coefficient names are checked as terms of the series.
  EXPECT_NE(ErrorOf("model = \"li2013\"\nzeta_N_m3 = 1\n[coefficients]\nA0O = 0.2\n").find("set.toml:4"),
            std::string::npos);
}

TEST(Rft3dEnums, NamesRoundTripAndListInTableOrder) {
  EXPECT_EQ(EnumAllowed<BodyKind>(), "plate | box | cylinder | sphere | c-leg | wheel");
  EXPECT_EQ(ParseEnum<BodyKind>("c-leg", "--body"), BodyKind::C_LEG);
  EXPECT_EQ(EnumAllowed<OutOfPlane>(), "scale | ignore");
  EXPECT_EQ(EnumAllowed<AlphaFitForm>(), "series | generic-scaled");
  EXPECT_EQ(EnumName(CovarianceScaling::RESIDUAL), "residual");
  try {
    ParseEnum<AlphaFitForm>("fourier", "--form");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--form = 'fourier': allowed: series | generic-scaled");
  }
}

TEST(Rft3dSetSchema, ShippedSetsAndFittedSetsLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GRFT_SOURCE_DIR) + "/fits")) {
    if (e.path().extension() != ".toml") continue;
    if (ReadFile(e.path()).find("model = \"li2013\"") == std::string::npos) continue;
    SCOPED_TRACE(e.path().string());
    const Rft3dSet s = LoadRft3dSet(e.path());
    EXPECT_FALSE(s.covariance_parameters.empty());
    const Rft3dSet back = ParseRft3dSet(ToToml(s), "written.toml");
    EXPECT_EQ(back.law.terms.size(), s.law.terms.size());
    EXPECT_EQ(back.law.zeta_N_m3, s.law.zeta_N_m3);
    ++n;
  }
  EXPECT_EQ(n, 2);
  // What grft rft3d fit writes: FittedSet, with provenance and covariance.
  std::vector<AlphaSample> data;
  const LiSeries truth = LiSeries::Generic(2e5);
  for (double b = -60; b <= 90; b += 30)
    for (double g = -90; g <= 90; g += 45) {
      AlphaSample a;
      a.beta_rad = b * M_PI / 180;
      a.gamma_rad = g * M_PI / 180;
      const Alpha v = truth.EvaluateAngles(a.beta_rad, a.gamma_rad);
      a.alpha_x_N_m3 = v.x_N_m3 + 1e3 * std::sin(b + 3 * g);  // not exactly the law: a finite chi2
      a.alpha_z_N_m3 = v.z_N_m3 + 1e3 * std::cos(2 * b - g);
      data.push_back(a);
    }
  const AlphaFitResult fit = FitAlpha(data, AlphaFitOptions{});
  const Rft3dSet set = FittedSet(fit, "fitted", {{"source", "set_schema_test"}});
  const Rft3dSet back = ParseRft3dSet(ToToml(set), "fitted.toml");
  EXPECT_EQ(back.covariance_parameters, set.covariance_parameters);
  EXPECT_EQ(back.law.zeta_N_m3, set.law.zeta_N_m3);
}

}  // namespace
}  // namespace grft::rft3d
