// The committed DEM α map of 6 mm plastic (data/dem/plastic-6mm-plate-
// intrusion.csv, grft dem table on a plate_intrusion scene) and the 3D RFT
// sets fitted to it (fits/plastic-6mm-dem-rft3d*.toml): the sets are what
// the fit gives today, the fitted ζ agrees with the map's own push-down row
// (a measurement the series must reproduce, not a fitted number), and the
// numbers docs/rft3d.md quotes about how well each form describes the
// medium hold.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "grft/core/table.hpp"
#include "grft/rft3d/alpha_fit.hpp"
#include "grft/rft3d/body.hpp"
#include "grft/rft3d/law.hpp"
#include "grft/rft3d/rft3d.hpp"

namespace grft::rft3d {
namespace {

const std::string kSrc = GRFT_SOURCE_DIR;

std::vector<AlphaSample> Map() {
  return AlphaSamplesFromTable(ReadCsv(kSrc + "/data/dem/plastic-6mm-plate-intrusion.csv"));
}

AlphaFitResult Fit(int order_gamma, AlphaFitForm form = AlphaFitForm::SERIES) {
  AlphaFitOptions o;
  o.form = form;
  o.order_gamma = order_gamma;
  o.covariance_scaling = CovarianceScaling::RESIDUAL;
  return FitAlpha(Map(), o);
}

void ExpectSetIs(const std::string& file, const AlphaFitResult& fit) {
  const Rft3dSet s = LoadRft3dSet(kSrc + "/fits/" + file);
  EXPECT_NEAR(s.law.zeta_N_m3, fit.zeta_N_m3, 1e-9 * fit.zeta_N_m3) << file;
  ASSERT_EQ(s.law.terms.size(), fit.law.terms.size()) << file;
  LiSeries sorted = fit.law;
  SortTerms(&sorted.terms);
  for (std::size_t i = 0; i < sorted.terms.size(); ++i) {
    EXPECT_EQ(s.law.terms[i].Name(), sorted.terms[i].Name()) << file;
    EXPECT_NEAR(s.law.terms[i].value, sorted.terms[i].value, 1e-9) << file << " " << sorted.terms[i].Name();
  }
}

TEST(DemAlphaMap, CommittedSetsAreTheFitsOfTheCommittedMap) {
  ExpectSetIs("plastic-6mm-dem-rft3d.toml", Fit(1));
  ExpectSetIs("plastic-6mm-dem-rft3d-order12.toml", Fit(2));
}

TEST(DemAlphaMap, SecondGammaHarmonicsGiveBackThePushDownStressTheMapMeasured) {
  // The row (β, γ) = (0, 90°) is ζ measured directly; the order-(1, 2) fit
  // reproduces it within the errors, Li's first-order form does not (it
  // cannot make pushing down 4 times as hard as dragging sideways and 4
  // times as hard as pulling up at once).
  double measured = 0, measured_std = 0;
  for (const auto& s : Map())
    if (s.beta_rad == 0 && std::fabs(s.gamma_rad - M_PI / 2) < 1e-12) {
      measured = s.alpha_z_N_m3;
      measured_std = s.alpha_z_std_N_m3;
    }
  ASSERT_GT(measured, 0);
  const AlphaFitResult f12 = Fit(2), f11 = Fit(1);
  EXPECT_LT(std::fabs(f12.zeta_N_m3 - measured), 3 * std::hypot(f12.zeta_std_N_m3, measured_std));
  EXPECT_GT(std::fabs(f11.zeta_N_m3 - measured), 0.3 * measured);
}

TEST(DemAlphaMap, TheGenericShapeDoesNotDescribeTheSimulatedMedium) {
  // χ² (same block errors for all three): the generic shape scaled by one
  // ζ is several times worse than Li's nine free terms, which are several
  // times worse than the order-(1, 2) series (docs/rft3d.md quotes these).
  const AlphaFitResult g = Fit(1, AlphaFitForm::GENERIC_SCALED), f11 = Fit(1), f12 = Fit(2);
  EXPECT_GT(g.chi2, 3 * f11.chi2);
  EXPECT_GT(f11.chi2, 2.5 * f12.chi2);
  // The order-(1, 2) residuals are at the level of the map's run-to-run
  // scatter (mirror pairs agree to about 10 %, docs/dem-experiments.md):
  // below 8 % of ζ.
  EXPECT_LT(f12.rms_x_N_m3, 0.08 * f12.zeta_N_m3);
  EXPECT_LT(f12.rms_z_N_m3, 0.08 * f12.zeta_N_m3);
}

TEST(DemAlphaMap, SmallPlateMapsPredictTheDemDragOfABroadsideCylinder) {
  // Closing the loop on an experiment the fit never saw: the broadside
  // cylinder (r = 8 mm, 7 cm long) dragged at 10 cm/s in another bed of the
  // same medium (data/dem/plastic-6mm-broadside-cylinder.csv). The 3D RFT
  // with the order-(1, 2) set predicts the drag within 15 % at every depth
  // (12 % at 2 cm, where the DEM drag has a surface offset RFT lacks, to
  // 0.3 % at 4 cm); the lift is under-predicted (the DEM lift hardly grows
  // with depth) and is checked only for its sign. Li's generic shape with
  // the generic-scaled ζ is more than 2 times too low.
  const Table t = ReadCsv(kSrc + "/data/dem/plastic-6mm-broadside-cylinder.csv");
  const Rft3dSet set = LoadRft3dSet(kSrc + "/fits/plastic-6mm-dem-rft3d-order12.toml");
  const LiElementLaw law(set.law), generic(LiSeries::Generic(Fit(1, AlphaFitForm::GENERIC_SCALED).zeta_N_m3));
  const Body cyl = MakeCylinder(0.008, 0.07, 0.001);
  Twist tw;
  tw.velocity_m_s = Vec3(0.1, 0, 0);
  ASSERT_EQ(t.rows(), 4u);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    Pose p;
    p.position_m = Vec3(0, 0, -t.Column("depth_m")[i]);
    const ForceResult r = EvaluateForces(cyl, law, p, tw), g = EvaluateForces(cyl, generic, p, tw);
    const double dem_fx = t.Column("F_x_N")[i];
    EXPECT_NEAR(r.force_N.x(), dem_fx, 0.15 * std::fabs(dem_fx)) << "depth " << t.Column("depth_m")[i];
    EXPECT_GT(r.force_N.z(), 0.0);
    EXPECT_GT(g.force_N.x(), 0.5 * dem_fx);  // F_x < 0: the generic drag is under half
  }
}

}  // namespace
}  // namespace grft::rft3d
