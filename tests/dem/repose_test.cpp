// Angle of repose by tilting (thesis Sec. 4.5): the surface fit, the
// post-avalanche rule, and a tilting run of the 3 mm glass medium.
#include "grft/dem/repose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;

constexpr double kDeg = M_PI / 180.0;

// Grains whose column tops lie exactly on z = z0 + b x (container frame),
// one top grain per fitted column at the column centre, filler below.
Simulation SlopedPile(double slope, double tilt_rad) {
  Medium m = LoadMedium(MediumPath("glass-3mm"));
  Scene sc = OneSpeciesScene(m);
  const double r = sc.species[0].radius_m, d = 2 * r;
  sc.box_m = {40 * d, 3 * d, 30 * d};
  sc.gravity = {-9.81 * std::sin(tilt_rad), 0, -9.81 * std::cos(tilt_rad)};
  const double lx = sc.box_m.x, frac = 0.8;
  const double x0 = 0.5 * (1 - frac) * lx;
  const int nb = static_cast<int>(frac * lx / d);
  const double w = frac * lx / nb;
  Particles p;
  for (int b = -2; b < nb + 2; ++b) {  // columns outside the fit too
    const double x = x0 + (b + 0.5) * w;
    const double top = 15 * d + slope * x;
    p.Add({x, 1.5 * d, top - r}, {0, 0, 0}, 0);
    for (double z = top - r - 1.5 * d; z > r; z -= 1.5 * d) p.Add({x, 1.5 * d, z}, {0, 0, 0}, 0);
  }
  EngineOptions eo;
  eo.dt_s = 1e-6;
  return Simulation(sc, p, eo);
}

// The lab-frame angle found by a second route: rotate the column tops into
// the lab frame (rotation by −tilt about y) and fit the line there.
double LabAngleByRotation(double slope, double tilt_rad, double lx) {
  double sx = 0, sz = 0, sxx = 0, sxz = 0;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    const double x = lx * k / (n - 1), z = 15e-3 + slope * x;
    // The container's x axis points up-slope at angle tilt above the horizontal.
    const double X = x * std::cos(tilt_rad) - z * std::sin(tilt_rad);
    const double Z = x * std::sin(tilt_rad) + z * std::cos(tilt_rad);
    sx += X;
    sz += Z;
    sxx += X * X;
    sxz += X * Z;
  }
  return std::atan((n * sxz - sx * sz) / (n * sxx - sx * sx)) / kDeg;
}

TEST(DemRepose, SurfaceAngleOfAnExactSlopeMatchesTheLabFrameRotation) {
  for (double tilt_deg : {0.0, 10.0, 30.0}) {
    for (double gamma_deg : {5.0, 13.0, 20.0}) {
      // The surface at γ to the lab horizontal, rising toward the container's
      // low end (−x): in the container frame its slope is −tan(tilt − γ).
      const double slope = -std::tan((tilt_deg - gamma_deg) * kDeg);
      const Simulation s = SlopedPile(slope, tilt_deg * kDeg);
      const double fitted = SurfaceAngleDeg(s, tilt_deg * kDeg);
      const double lab = LabAngleByRotation(slope, tilt_deg * kDeg, s.scene().box_m.x);
      EXPECT_NEAR(fitted, gamma_deg, 1e-9) << "tilt " << tilt_deg << ", gamma " << gamma_deg;
      EXPECT_NEAR(fitted, lab, 1e-9) << "tilt " << tilt_deg << ", gamma " << gamma_deg;
    }
  }
}

TEST(DemRepose, SurfaceAngleNeedsThreeColumns) {
  const Simulation s = SlopedPile(0.0, 0.0);
  EXPECT_THROW(SurfaceAngleDeg(s, 0.0, 0.05), Error);
}

// A synthetic series: KE above the avalanche level during the tilt, then
// decaying; the angle relaxes as 14 + 6 exp(−(t − 1.5)/τ) once the tilt is
// held (t ≥ 1.5 s). The rule (KE < ke_stop, angle moved < still_deg over
// the window W) first holds at the sample after t* where
// 6 e^{−(t*−1.5)/τ} (e^{W/τ} − 1) = still_deg, i.e.
// t* = 1.5 + τ ln(6 (e^{W/τ} − 1) / still_deg), when KE is low by then.
TEST(DemRepose, PostAvalancheRuleStopsWhereTheClosedFormSays) {
  ReposeOptions o;
  o.tilt_deg = 30;
  o.rate_deg_s = 20;
  const double tau = 0.4, dts = 0.05;
  ReposeResult r;
  for (int k = 1; k <= 120; ++k) {
    ReposeSample q;
    q.t_s = k * dts;
    q.tilt_deg = std::min(30.0, 20.0 * q.t_s);
    q.angle_deg = q.t_s < 1.5 ? q.tilt_deg * 0.7 : 14 + 6 * std::exp(-(q.t_s - 1.5) / tau);
    q.ke_mgd = q.t_s < 1.0 ? 1e-4 : 5e-3 * std::exp(-(q.t_s - 1.0) / 0.2);
    r.series.push_back(q);
  }
  ApplyPostAvalancheRule(o, &r);
  const double t_star = 1.5 + tau * std::log(6 * (std::exp(o.still_window_s / tau) - 1) / o.still_deg);
  const double t_expect = std::ceil(t_star / dts - 1e-9) * dts;
  ASSERT_TRUE(r.avalanche_seen);
  ASSERT_TRUE(r.stopped);
  EXPECT_NEAR(r.t_stop_s, t_expect, 1e-9) << "t* = " << t_star;
  EXPECT_NEAR(r.angle_deg, 14 + 6 * std::exp(-(t_expect - 1.5) / tau), 1e-12);

  // No avalanche (KE never above ke_avalanche): no reading.
  for (auto& q : r.series) q.ke_mgd = 5e-5;
  ApplyPostAvalancheRule(o, &r);
  EXPECT_FALSE(r.avalanche_seen);
  EXPECT_FALSE(r.stopped);
}

TEST(DemRepose, OptionsAreChecked) {
  ReposeOptions o;
  o.bed.medium = LoadMedium(MediumPath("glass-3mm"));
  o.bed.lx_m = 0.05;
  o.bed.ly_m = 0.02;
  o.bed.height_m = 0.02;
  std::string err;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  o.tilt_deg = 95;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "tilt_deg = 95 must be in (0, 90) degrees");
  o.tilt_deg = 30;
  o.rate_deg_s = std::nan("");
  EXPECT_FALSE(o.IsValid(&err));
  o.rate_deg_s = 20;
  o.ke_stop = 1e-2;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_THROW(MeasureAngleOfRepose(o), Error);
}

// The thesis's protocol on a CI-size container of the 3 mm glass medium
// (0.06 x 0.014 x 0.02 m, 571 grains, seed 1): tilted at 20°/s to 30° and
// held 2 s, once with Eq. 29's literal friction F_s = μ F_n (the x_t → ∞
// limit of the regularisation, x_t = 2000) and once with the medium's
// default x_t = 20, on the same bed. The full-size runs (docs/validation.md,
// "Angle of repose") give 17-19° for the literal law, creeping slowly, and a
// slope that never comes to rest with x_t = 20 (through 13° about 1.5 s into
// the hold, 10-11° after 5 s); the thesis reports 13° ± 1° simulated and
// 20° ± 2° measured. Checked here: the surface follows the container past
// the angle of repose while tilting (a granular solid up to its maximum
// angle of stability), the literal law ends within 16-22°, and the soft
// regularisation creeps at least 2° further in the same time.
TEST(DemRepose, TiltedGlassBedLiteralCoulombLawAgainstTheRegularisedOne) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "~10^9 particle-steps: run in the Release suite only";
#endif
  ReposeOptions o;
  o.bed.medium = LoadMedium(MediumPath("glass-3mm"));
  o.bed.lx_m = 0.06;
  o.bed.ly_m = 0.014;
  o.bed.height_m = 0.02;
  o.bed.seed = 1;
  o.bed.threads = 1;  // 571 grains: a second thread costs more at the barriers than it saves
  o.tilt_deg = 30;
  o.rate_deg_s = 20;
  o.hold_s = 2.0;
  double end_angle[2];
  for (int k = 0; k < 2; ++k) {
    o.tilt_tangential_damping_ratio = k == 0 ? 2000.0 : -1.0;
    const ReposeResult r = MeasureAngleOfRepose(o);
    double max_angle = -90;
    for (const auto& q : r.series) max_angle = std::max(max_angle, q.angle_deg);
    std::printf("x_t = %s: grains %zu, phi %.3f; initial %.2f deg, largest %.2f deg, end of "
                "hold %.2f deg (KE %.2g m g d); thesis 13 +- 1 deg simulated, 20 +- 2 measured\n",
                k == 0 ? "2000" : "20 (medium)", r.grains, r.bed.info.volume_fraction,
                r.initial_angle_deg, max_angle, r.final_angle_deg, r.series.back().ke_mgd);
    EXPECT_GT(r.grains, 500u);
    EXPECT_LT(std::fabs(r.initial_angle_deg), 3.0);  // a level bed before tilting
    EXPECT_GT(max_angle, 20.0);                      // held static past γ while tilting
    EXPECT_TRUE(r.avalanche_seen);
    EXPECT_LT(r.series.back().ke_mgd, 1e-3);         // the avalanche is over
    end_angle[k] = r.final_angle_deg;
  }
  EXPECT_GT(end_angle[0], 16.0);
  EXPECT_LT(end_angle[0], 22.0);
  EXPECT_GT(end_angle[0] - end_angle[1], 2.0);
}

}  // namespace
}  // namespace grft::dem
