// Li's α series (law.hpp): the symmetries the form is built on, the generic
// normalisation, term names and parameter sets.
#include "grft/rft3d/law.hpp"

#include <cmath>
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/lift/li2013.hpp"

namespace grft::rft3d {
namespace {

// A random series of order (3, 3) with the symmetric basis (seeded).
LiSeries RandomSeries(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LiSeries s;
  s.zeta_N_m3 = 3.7e5;
  s.terms = SeriesBasis(3, 3);
  for (auto& t : s.terms) t.value = u(rng);
  return s;
}

TEST(LiSeries, GenericEqualsTheTwoDimensionalLawOfLift) {
  // A second, independently written evaluation: lift::Li2013Generic uses
  // the closed trigonometric form of Li's Eq. 2; LiSeries the complex powers.
  const LiSeries g = LiSeries::Generic(1.0);
  for (double b = -90; b <= 90; b += 7.5)
    for (double c = -90; c <= 90; c += 7.5) {
      const double br = b * M_PI / 180, cr = c * M_PI / 180;
      const lift::Li2013Alpha ref = lift::Li2013Generic(br, cr);
      const Alpha a = g.EvaluateAngles(br, cr);
      EXPECT_NEAR(a.x_N_m3, ref.alpha_x, 1e-14) << b << " " << c;
      EXPECT_NEAR(a.z_N_m3, ref.alpha_z, 1e-14) << b << " " << c;
    }
}

TEST(LiSeries, GenericIsNormalisedSoThatZetaIsThePushDownStress) {
  const LiSeries g = LiSeries::Generic(2.5e5);
  const Alpha a = g.EvaluateAngles(0.0, M_PI / 2);
  EXPECT_NEAR(a.z_N_m3, 2.5e5, 1e-9);
  EXPECT_NEAR(a.x_N_m3, 0.0, 1e-9);
}

TEST(LiSeries, MirrorSymmetryHoldsForEveryAllowedTerm) {
  // x → −x maps (β, γ) → (−β, π − γ); α_z even, α_x odd.
  for (unsigned seed : {1u, 2u, 3u}) {
    const LiSeries s = RandomSeries(seed);
    for (double b = -1.5; b <= 1.5; b += 0.37)
      for (double c = -1.5; c <= 1.5; c += 0.41) {
        const Alpha a = s.EvaluateAngles(b, c), m = s.EvaluateAngles(-b, M_PI - c);
        EXPECT_NEAR(m.z_N_m3, a.z_N_m3, 1e-9 * s.zeta_N_m3);
        EXPECT_NEAR(m.x_N_m3, -a.x_N_m3, 1e-9 * s.zeta_N_m3);
      }
  }
}

TEST(LiSeries, VerticalMotionMakesAlphaXOddAndAlphaZEvenInBeta) {
  for (unsigned seed : {4u, 5u}) {
    const LiSeries s = RandomSeries(seed);
    for (double g : {M_PI / 2, -M_PI / 2})
      for (double b = 0.05; b < 1.5; b += 0.2) {
        const Alpha p = s.EvaluateAngles(b, g), n = s.EvaluateAngles(-b, g);
        EXPECT_NEAR(n.x_N_m3, -p.x_N_m3, 1e-9 * s.zeta_N_m3);
        EXPECT_NEAR(n.z_N_m3, p.z_N_m3, 1e-9 * s.zeta_N_m3);
      }
  }
}

TEST(LiSeries, IsPeriodicInBetaWithPeriodPi) {
  // β = ±π/2 is the same (vertical) plate.
  const LiSeries s = RandomSeries(6);
  for (double c = -1.5; c <= 1.5; c += 0.3) {
    const Alpha p = s.EvaluateAngles(M_PI / 2, c), n = s.EvaluateAngles(-M_PI / 2, c);
    EXPECT_NEAR(p.x_N_m3, n.x_N_m3, 1e-9 * s.zeta_N_m3);
    EXPECT_NEAR(p.z_N_m3, n.z_N_m3, 1e-9 * s.zeta_N_m3);
  }
}

TEST(FourierTerm, NamesRoundTripAndForbiddenTermsAreRefused) {
  for (const auto& t : SeriesBasis(2, 3)) {
    const FourierTerm p = ParseTermName(t.Name(), "test");
    EXPECT_EQ(p.letter, t.letter);
    EXPECT_EQ(p.m, t.m);
    EXPECT_EQ(p.n, t.n);
  }
  EXPECT_EQ(ParseTermName("Bm11", "x").m, -1);
  EXPECT_THROW(ParseTermName("A01", "x"), Error);   // cos with odd n in α_z breaks the mirror
  EXPECT_THROW(ParseTermName("D00", "x"), Error);   // sin 0
  EXPECT_THROW(ParseTermName("Am10", "x"), Error);  // repeats A10
  EXPECT_THROW(ParseTermName("E10", "x"), Error);
  EXPECT_THROW(ParseTermName("A1", "x"), Error);
  try {
    ParseTermName("A01", "set.toml:3: key 'coefficients.A01'");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("set.toml:3"), std::string::npos);
  }
}

TEST(SeriesBasis, FirstOrderIsExactlyLisNineTerms) {
  std::vector<std::string> names;
  for (const auto& t : SeriesBasis(1, 1)) names.push_back(t.Name());
  std::vector<std::string> li{"A00", "A10", "B11", "B01", "Bm11", "C11", "C01", "Cm11", "D10"};
  std::sort(names.begin(), names.end());
  std::sort(li.begin(), li.end());
  EXPECT_EQ(names, li);
}

TEST(Rft3dSet, RoundTripsThroughToml) {
  Rft3dSet s;
  s.name = "test set";
  s.law = RandomSeries(7);
  std::reverse(s.law.terms.begin(), s.law.terms.end());  // stored in canonical order
  s.provenance = {{"source", "a \"quoted\" test"}};
  s.covariance_parameters = {"A00", "B01"};
  s.covariance = Eigen::Matrix2d{{4.0, 0.5}, {0.5, 9.0}};
  const Rft3dSet r = ParseRft3dSet(ToToml(s), "mem");
  SortTerms(&s.law.terms);
  EXPECT_EQ(r.name, s.name);
  EXPECT_EQ(r.law.zeta_N_m3, s.law.zeta_N_m3);
  ASSERT_EQ(r.law.terms.size(), s.law.terms.size());
  for (std::size_t i = 0; i < s.law.terms.size(); ++i) {
    EXPECT_EQ(r.law.terms[i].Name(), s.law.terms[i].Name());
    EXPECT_EQ(r.law.terms[i].value, s.law.terms[i].value);
  }
  EXPECT_EQ(r.provenance, s.provenance);
  EXPECT_EQ(r.covariance, s.covariance);
}

TEST(Rft3dSet, WithoutCoefficientsIsTheGenericLaw) {
  const Rft3dSet r = ParseRft3dSet("model = \"li2013\"\nzeta_N_m3 = 2e5\n", "mem");
  const Alpha a = r.law.EvaluateAngles(0.3, 0.2);
  const Alpha g = LiSeries::Generic(2e5).EvaluateAngles(0.3, 0.2);
  EXPECT_EQ(a.x_N_m3, g.x_N_m3);
  EXPECT_EQ(a.z_N_m3, g.z_N_m3);
}

TEST(Rft3dSet, BadFilesAreRefusedWithFileLineAndKey) {
  auto msg = [](const std::string& text) {
    try {
      ParseRft3dSet(text, "set.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("model = \"li2013\"\n").find("zeta_N_m3"), std::string::npos);
  EXPECT_NE(msg("model = \"eq13\"\nzeta_N_m3 = 1\n").find("li2013"), std::string::npos);
  EXPECT_NE(msg("model = \"li2013\"\nzeta_N_m3 = -1\n").find("set.toml:2"), std::string::npos);
  // A misspelled required key: the missing key and the likely misspelling.
  EXPECT_NE(msg("model = \"li2013\"\nzeta = 1\n").find("key 'zeta_N_m3': missing"), std::string::npos);
  EXPECT_NE(msg("model = \"li2013\"\nzeta = 1\n").find("is 'zeta' (line 2) a misspelling of it?"),
            std::string::npos);
  EXPECT_NE(msg("model = \"li2013\"\nzeta_N_m3 = 1\nnmae = \"x\"\n").find("unknown key 'nmae'"),
            std::string::npos);
  EXPECT_NE(msg("model = \"li2013\"\nzeta_N_m3 = 1\n[coefficients]\nA01 = 0.2\n").find("set.toml:4"),
            std::string::npos);
  EXPECT_NE(msg("model = \"li2013\"\nzeta_N_m3 = 1\n[coefficients]\nA00 = nan\n").find("A00"),
            std::string::npos);
}

}  // namespace
}  // namespace grft::rft3d
