// The Ceres fit of Li's α maps (alpha_fit.hpp) against a direct QR solve,
// recovery of known coefficients, and its refusals.
#include "grft/rft3d/alpha_fit.hpp"

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "grft/core/error.hpp"

namespace grft::rft3d {
namespace {

// A (β, γ) grid like the DEM map's: β = −60..90 by 30, γ = −90..90 by 45.
std::vector<AlphaSample> Grid(const LiSeries& law, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<AlphaSample> out;
  for (double b = -60; b <= 90; b += 30)
    for (double g = -90; g <= 90; g += 45) {
      AlphaSample s;
      s.beta_rad = b * M_PI / 180;
      s.gamma_rad = g * M_PI / 180;
      const Alpha a = law.EvaluateAngles(s.beta_rad, s.gamma_rad);
      s.alpha_x_std_N_m3 = noise > 0 ? noise : 0.0;
      s.alpha_z_std_N_m3 = noise > 0 ? noise : 0.0;
      s.alpha_x_N_m3 = a.x_N_m3 + noise * n(rng);
      s.alpha_z_N_m3 = a.z_N_m3 + noise * n(rng);
      out.push_back(s);
    }
  return out;
}

TEST(AlphaFit, NoiseFreeGenericDataGiveBackZetaAndLisCoefficients) {
  const LiSeries truth = LiSeries::Generic(2.0e5);
  const auto data = Grid(truth, 0.0, 1);
  AlphaFitOptions o;
  const AlphaFitResult f = FitAlpha(data, o);
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_NEAR(f.zeta_N_m3, 2.0e5, 1e-6);
  for (const auto& t : truth.terms) {
    bool found = false;
    for (const auto& u : f.law.terms)
      if (u.Name() == t.Name()) {
        found = true;
        EXPECT_NEAR(u.value, t.value, 1e-10) << t.Name();
      }
    EXPECT_TRUE(found) << t.Name();
  }
  AlphaFitOptions g;
  g.form = AlphaFitForm::GENERIC_SCALED;
  const AlphaFitResult s = FitAlpha(data, g);
  EXPECT_NEAR(s.zeta_N_m3, 2.0e5, 1e-6);
  EXPECT_LT(s.chi2, 1e-12);
}

TEST(AlphaFit, CeresAgreesWithADirectQrSolveAndItsCovariance) {
  LiSeries truth = LiSeries::Generic(1.0e5);
  const double sigma = 3000.0;
  const auto data = Grid(truth, sigma, 7);
  AlphaFitOptions o;
  o.covariance_scaling = CovarianceScaling::ABSOLUTE;
  const AlphaFitResult f = FitAlpha(data, o);
  // Independent: weighted design matrix, Householder QR, (AᵀA)⁻¹.
  const auto basis = SeriesBasis(1, 1);
  const int k = static_cast<int>(basis.size());
  Eigen::MatrixXd A(2 * data.size(), k);
  Eigen::VectorXd y(2 * data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    for (int j = 0; j < k; ++j) {
      const double arg = 2.0 * basis[j].m * data[i].beta_rad + basis[j].n * data[i].gamma_rad;
      const double v = basis[j].is_cos() ? std::cos(arg) : std::sin(arg);
      A(2 * i, j) = basis[j].for_z() ? 0.0 : v / sigma;
      A(2 * i + 1, j) = basis[j].for_z() ? v / sigma : 0.0;
    }
    y[2 * i] = data[i].alpha_x_N_m3 / sigma;
    y[2 * i + 1] = data[i].alpha_z_N_m3 / sigma;
  }
  const Eigen::VectorXd p = A.householderQr().solve(y);
  const Eigen::MatrixXd C = (A.transpose() * A).inverse();
  for (int j = 0; j < k; ++j) {
    EXPECT_NEAR(f.parameters[j], p[j], 1e-8 * (1.0 + std::fabs(p[j]))) << basis[j].Name();
    EXPECT_NEAR(f.standard_errors[j], std::sqrt(C(j, j)), 1e-8 * std::sqrt(C(j, j)));
  }
  // The recovered coefficients scatter around the truth by their errors.
  int within3 = 0;
  for (int j = 0; j < k; ++j) {
    double t = 0;
    for (const auto& u : truth.terms)
      if (u.Name() == basis[j].Name()) t = u.value * truth.zeta_N_m3;
    within3 += std::fabs(f.parameters[j] - t) < 3 * f.standard_errors[j];
  }
  EXPECT_GE(within3, k - 1);
  // χ²/dof near 1 for correctly stated errors (30 samples, 51 dof).
  EXPECT_GT(f.reduced_chi2, 0.5);
  EXPECT_LT(f.reduced_chi2, 1.6);
}

TEST(AlphaFit, HigherOrderDataAreFitByTheHigherOrderSeriesAndNotByTheGenericShape) {
  LiSeries truth = LiSeries::Generic(1.0e5);
  truth.terms.push_back({'A', 2, 0, 0.15});  // a cos 4β term Li's first order lacks
  const auto data = Grid(truth, 500.0, 3);
  AlphaFitOptions first, second, generic;
  second.order_beta = 2;
  generic.form = AlphaFitForm::GENERIC_SCALED;
  const AlphaFitResult f1 = FitAlpha(data, first), f2 = FitAlpha(data, second),
                       fg = FitAlpha(data, generic);
  EXPECT_GT(f1.reduced_chi2, 10.0);
  EXPECT_LT(f2.reduced_chi2, 2.0);
  EXPECT_GE(fg.chi2, f1.chi2);  // the generic shape is a special case of the series
}

TEST(AlphaFit, TooFewAnglesOrABadTableAreRefused) {
  std::vector<AlphaSample> few;
  for (double b : {0.0, 0.5}) {
    AlphaSample s;
    s.beta_rad = b;
    s.alpha_z_N_m3 = 1.0;
    few.push_back(s);
  }
  EXPECT_THROW(FitAlpha(few, {}), Error);
  // Only γ = 0: the B and C terms of n = 1 are not separable from others.
  std::vector<AlphaSample> flat;
  for (double b = -1.2; b <= 1.5; b += 0.3) {
    AlphaSample s;
    s.beta_rad = b;
    s.alpha_z_N_m3 = 1.0;
    flat.push_back(s);
  }
  try {
    FitAlpha(flat, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot separate"), std::string::npos) << e.what();
  }
  Table t({"beta_deg", "gamma_deg", "alpha_x_N_m3", "alpha_z_N_m3"});
  t.set_source("map.csv");
  t.AddRow({95, 0, 1, 1}, 4);
  try {
    AlphaSamplesFromTable(t);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("map.csv:4"), std::string::npos) << e.what();
  }
}

TEST(AlphaFit, FittedSetRoundTripsAndCarriesTheCovariance) {
  const auto data = Grid(LiSeries::Generic(1.5e5), 1000.0, 11);
  const AlphaFitResult f = FitAlpha(data, {});
  const Rft3dSet s = FittedSet(f, "dem fit", {{"table", "map.csv"}});
  const Rft3dSet r = ParseRft3dSet(ToToml(s), "mem");
  EXPECT_NEAR(r.law.zeta_N_m3, f.zeta_N_m3, 1e-9 * f.zeta_N_m3);
  EXPECT_EQ(r.covariance_parameters.size(), 9u);
  EXPECT_TRUE(r.covariance.isApprox(f.covariance, 1e-12));
  const Alpha a = r.law.EvaluateAngles(0.4, -0.3), b = f.law.EvaluateAngles(0.4, -0.3);
  EXPECT_NEAR(a.x_N_m3, b.x_N_m3, 1e-9 * f.zeta_N_m3);
  EXPECT_NEAR(a.z_N_m3, b.z_N_m3, 1e-9 * f.zeta_N_m3);
}

}  // namespace
}  // namespace grft::rft3d
