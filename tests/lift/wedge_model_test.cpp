#include "grft/lift/wedge_model.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/lift/shape_integral.hpp"
#include "grft/core/table.hpp"
#include "grft/lift/wedge_fit.hpp"

namespace grft::lift {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Eigen::Vector2d Dir(double angle) { return {std::cos(angle), std::sin(angle)}; }

// Second method: solve the force balances of Fig. 47B as 2x2 linear systems
// for the force magnitudes, instead of Lami's closed forms.
double SigmaByLinearBalance(const WedgeModel& m, double alpha) {
  const WedgeParameters& p = m.parameters();
  const double beta = m.friction().Beta(alpha);
  const double W = p.c_N * std::sin(alpha);
  const Eigen::Vector2d up_bottom = Dir(p.psi_bar_rad + kPi / 2 + p.gamma_rad);  // slip plane on band
  const Eigen::Vector2d weight_up(0, W);
  auto solve = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v, const Eigen::Vector2d& rhs) {
    Eigen::Matrix2d A;
    A.col(0) = u;
    A.col(1) = v;
    return Eigen::Vector2d(A.partialPivLu().solve(rhs));
  };
  if (alpha >= p.alpha_vp_rad) {
    // Band: plate force a·u_p + slip-plane force b·u_b + weight = 0.
    const Eigen::Vector2d ab = solve(Dir(alpha - kPi / 2 - beta), up_bottom, weight_up);
    EXPECT_GT(ab[0], 0);
    EXPECT_GT(ab[1], 0);
    return ab[0] * std::cos(beta) / p.plate_area_m2();
  }
  // Band on the virtual plane at α_vp with friction β′.
  const double beta_vp = m.friction().Beta(p.alpha_vp_rad);
  const Eigen::Vector2d u_vp = Dir(p.alpha_vp_rad - kPi / 2 - beta_vp);
  const Eigen::Vector2d band = solve(u_vp, up_bottom, weight_up);
  // Wedge: plate a·u_p + horizontal bottom c·u_bot = band force on the plane.
  const Eigen::Vector2d ac = solve(Dir(alpha - kPi / 2 - beta), Dir(kPi / 2 + p.gamma_rad), band[0] * u_vp);
  EXPECT_GT(ac[0], 0);
  EXPECT_GT(ac[1], 0);
  return ac[0] * std::cos(beta) / p.plate_area_m2();
}

TEST(WedgeModel, ClosedFormsMatchTheForceBalanceSolvedLinearly) {
  const WedgeModel m;
  for (double a = 2; a <= 178; a += 4) {
    const WedgeEvaluation e = m.Evaluate(a * kDeg);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_NEAR(e.sigma_Pa, SigmaByLinearBalance(m, a * kDeg), 1e-9 * e.sigma_Pa) << "alpha " << a;
  }
}

TEST(WedgeModel, RegimesJoinContinuouslyAtAlphaVp) {
  const WedgeModel m;
  const double avp = m.parameters().alpha_vp_rad;
  const double at = m.Evaluate(avp).sigma_Pa;
  EXPECT_EQ(m.Evaluate(avp).regime, WedgeRegime::PLATE);
  double prev_gap = 1e300;
  for (double eps : {1e-2, 1e-3, 1e-4, 1e-5}) {
    const WedgeEvaluation below = m.Evaluate(avp - eps);
    EXPECT_EQ(below.regime, WedgeRegime::VIRTUAL_PLANE);
    const double gap = std::fabs(below.sigma_Pa - at);
    EXPECT_LT(gap, prev_gap / 5);  // → 0 linearly with eps (no jump)
    prev_gap = gap;
  }
  EXPECT_LT(prev_gap, 1e-3 * at);
}

TEST(WedgeModel, ThesisDefaultsPeakBelowNinetyDegrees) {
  // Fig. 47E: "σ peaks at α smaller than 90°".
  const WedgeModel m;
  double best = 0, best_a = 0;
  for (double a = 0.5; a < 180; a += 0.5) {
    const double s = m.Evaluate(a * kDeg).sigma_Pa;
    if (s > best) best = s, best_a = a;
  }
  EXPECT_LT(best_a, 90.0);
  EXPECT_GT(best_a, 30.0);
  // σ → 0 at both ends with W = c sin α.
  EXPECT_LT(m.Evaluate(0.0).sigma_Pa, 1e-9);
  EXPECT_LT(m.Evaluate(kPi).sigma_Pa, 1e-9);
  const auto valid = m.ValidIntervals();
  ASSERT_EQ(valid.size(), 1u);
  EXPECT_EQ(valid[0].first, 0.0);
  EXPECT_EQ(valid[0].second, kPi);
}

TEST(WedgeModel, ReportsWhereTheWedgeDenominatorVanishes) {
  // μ_pi = 0.1: β(0) = −5.7°, so α − β − γ < 0 for small α.
  const WedgeModel m(WedgeParameters{}, FrictionProfile::Default(0.1));
  const WedgeEvaluation e = m.Evaluate(2 * kDeg);
  EXPECT_EQ(e.status, WedgeStatus::WEDGE_SINGULAR);
  EXPECT_TRUE(std::isnan(e.sigma_Pa));
  EXPECT_NE(e.message.find("wedge model has no solution at alpha = 2 deg (wedge_singular: alpha - beta - gamma = "),
            std::string::npos)
      << e.message;
  const auto valid = m.ValidIntervals();
  ASSERT_EQ(valid.size(), 1u);
  // Edge where α − β(α) − γ = 0.
  const double a0 = valid[0].first;
  EXPECT_NEAR(a0 - m.friction().Beta(a0) - m.parameters().gamma_rad, 0.0, 1e-8);
}

TEST(WedgeModel, ReportsASingularVirtualPlaneAndBand) {
  WedgeParameters p;
  p.alpha_vp_rad = 55 * kDeg;  // α_vp − β′ − ψ̄ − γ < 0
  const WedgeModel m(p);
  EXPECT_EQ(m.Evaluate(30 * kDeg).status, WedgeStatus::VIRTUAL_PLANE_SINGULAR);
  EXPECT_EQ(m.Evaluate(56 * kDeg).status, WedgeStatus::BAND_SINGULAR);
  EXPECT_TRUE(m.Evaluate(90 * kDeg).ok());
  // Inside a shape integral the failure is a status, not a number.
  const WedgePlateLaw law(m);
  IntegrationOptions o;
  o.depth_m = 0.04;
  const ShapeForces f = IntegrateShape(Shape::Cylinder(0.0254), law, o);
  EXPECT_EQ(f.status, IntegralStatus::LAW_INVALID);
  EXPECT_NE(f.message.find("virtual_plane_singular"), std::string::npos) << f.message;
}

TEST(WedgeModel, RejectsInvalidParameters) {
  WedgeParameters p;
  p.gamma_rad = -1 * kDeg;
  std::string err;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_EQ(err, "wedge gamma = -1 deg is outside (0, 90) deg");
  EXPECT_THROW(WedgeModel{p}, Error);
}

TEST(WedgeModel, TabulatedModelAndItsFrictionRoundTrip) {
  const WedgeModel m;
  std::vector<double> deg;
  for (double d = 0; d <= 180; d += 15) deg.push_back(d);
  const Table t = MakePlateTable(WedgePlateLaw(m), deg, 0.04, {{"source", "test"}});
  const PlateTable pt = PlateTableFrom(t);
  const FrictionProfile mu = FrictionProfile::FromTable(pt);  // rows with σ > 0
  for (std::size_t i = 1; i + 1 < pt.alpha_rad.size(); ++i) {
    const WedgeEvaluation e = m.Evaluate(pt.alpha_rad[i]);
    EXPECT_NEAR(pt.sigma_Pa[i], e.sigma_Pa, 1e-9 * e.sigma_Pa);
    EXPECT_NEAR(mu.Mu(pt.alpha_rad[i]), m.friction().Mu(pt.alpha_rad[i]), 1e-12);
  }
  EXPECT_EQ(t.Meta("depth_m"), "0.04");
  // At twice the depth the law doubles (Sec. 4.5: A grows with depth).
  const WedgePlateLaw law(m);
  EXPECT_NEAR(law.Evaluate(1.0, 0.08).sigma_Pa, 2 * m.Evaluate(1.0).sigma_Pa, 1e-9);
}

TEST(WedgeFit, RecoversKnownParametersFromASyntheticTable) {
  WedgeParameters truth;  // thesis defaults
  const WedgeModel model(truth);
  std::vector<double> a, s;
  for (double d = 5; d <= 175; d += 5) {
    a.push_back(d * kDeg);
    s.push_back(model.Evaluate(d * kDeg).sigma_Pa);
  }
  WedgeFitOptions o;
  o.initial.c_N = 4.0;
  o.initial.psi_bar_rad = 38 * kDeg;
  o.initial.gamma_rad = 9 * kDeg;
  o.initial.alpha_vp_rad = 92 * kDeg;
  const WedgeFitResult r = FitWedgeModel(a, s, model.friction(), o);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport() << "\n" << r.ceres_brief;
  EXPECT_NEAR(r.parameters.c_N, truth.c_N, 1e-6 * truth.c_N) << r.BriefReport();
  EXPECT_NEAR(r.parameters.psi_bar_rad, truth.psi_bar_rad, 1e-6) << r.BriefReport();
  EXPECT_NEAR(r.parameters.gamma_rad, truth.gamma_rad, 1e-6) << r.BriefReport();
  EXPECT_NEAR(r.parameters.alpha_vp_rad, truth.alpha_vp_rad, 1e-6) << r.BriefReport();
  EXPECT_LT(r.rms_residual_Pa, 1e-6);
}

TEST(WedgeFit, RecoversParametersFromANoisyTableToTheNoiseLevel) {
  // 2% multiplicative Gaussian noise, seeded; c, ψ̄ and α_vp come back to a
  // few per cent (γ held, as the CLI does by default).
  const WedgeModel model;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<double> a, s;
  for (double d = 5; d <= 175; d += 2.5) {
    a.push_back(d * kDeg);
    s.push_back(model.Evaluate(d * kDeg).sigma_Pa * (1 + noise(rng)));
  }
  WedgeFitOptions o;
  o.fit_gamma = false;
  o.initial.c_N = 4.5;
  o.initial.psi_bar_rad = 40 * kDeg;
  o.initial.alpha_vp_rad = 92 * kDeg;
  const WedgeFitResult r = FitWedgeModel(a, s, model.friction(), o);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  RecordProperty("fit", r.BriefReport());
  EXPECT_NEAR(r.parameters.c_N, 5.7, 0.03 * 5.7) << r.BriefReport();
  EXPECT_NEAR(r.parameters.psi_bar_rad / kDeg, 44, 1.5) << r.BriefReport();
  EXPECT_NEAR(r.parameters.alpha_vp_rad / kDeg, 97, 3) << r.BriefReport();
  EXPECT_GT(r.rms_residual_Pa, 10);  // the noise is there (~2% of ~3 kPa)
  EXPECT_LT(r.rms_residual_Pa, 100);
}

TEST(WedgeFit, HoldsFixedParametersAndRejectsAnInvalidStart) {
  const WedgeModel model;
  std::vector<double> a, s;
  for (double d = 10; d <= 170; d += 10) {
    a.push_back(d * kDeg);
    s.push_back(1.2 * model.Evaluate(d * kDeg).sigma_Pa);  // c scaled by 1.2
  }
  WedgeFitOptions o;
  o.fit_psi_bar = o.fit_gamma = o.fit_alpha_vp = false;
  const WedgeFitResult r = FitWedgeModel(a, s, model.friction(), o);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_NEAR(r.parameters.c_N, 1.2 * 5.7, 1e-8);
  EXPECT_EQ(r.parameters.gamma_rad, o.initial.gamma_rad);

  WedgeFitOptions bad;
  bad.initial.alpha_vp_rad = 55 * kDeg;
  const WedgeFitResult rb = FitWedgeModel(a, s, model.friction(), bad);
  EXPECT_EQ(rb.status, FitStatus::INVALID_INPUT);
  EXPECT_NE(rb.message.find("row 0 at the starting point: wedge model has no solution"), std::string::npos)
      << rb.message;
}

// The wedge model at the edges: degrees and μ_pi, the thesis's values as
// defaults, converted to the model's own parameters.
TEST(WedgeModelOptions, DefaultsAreTheThesisValuesInDegrees) {
  const WedgeModelOptions o;
  const WedgeParameters p = o.Parameters(), d;
  EXPECT_EQ(p.c_N, d.c_N);
  EXPECT_NEAR(p.psi_bar_rad, d.psi_bar_rad, 1e-15);
  EXPECT_NEAR(p.gamma_rad, d.gamma_rad, 1e-15);
  EXPECT_NEAR(p.alpha_vp_rad, d.alpha_vp_rad, 1e-15);
  EXPECT_EQ(p.plate_length_m, d.plate_length_m);
  EXPECT_NEAR(p.reference_depth_m, d.reference_depth_m, 1e-15);
  std::string err;
  EXPECT_TRUE(schema::CheckRanges(o, &err)) << err;
  WedgeModelOptions bad;
  bad.mu_pi = 3;
  EXPECT_FALSE(schema::CheckRanges(bad, &err));
  EXPECT_EQ(err, "mu_pi = 3 is outside [0, 2]");
  EXPECT_EQ(EnumAllowed<PlateModel>(), "wedge | li2013");
  EXPECT_EQ(EnumName(WedgeRegime::VIRTUAL_PLANE), "VP");
  EXPECT_EQ(EnumAllowed<QuadratureMethod>(), "adaptive | gauss-legendre");
  EXPECT_EQ(EnumName(Segment::Kind::ARC), "arc");
}

}  // namespace
}  // namespace grft::lift
