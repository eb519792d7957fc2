// Tests of the analytic region solutions (thesis Sec. 2.5, Eq. 15-28) and
// of the exact asymptotes derived in docs/analytic.md, each against the
// numerical solve of Eq. 9.
#include "grft/rft/analytic_regions.hpp"
#include "grft/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "grft/core/error.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {
namespace {


const std::vector<std::string> kGranularSets = {"glass-3mm-lp", "glass-3mm-cp", "glass-0.3mm-lp",
                                                "glass-0.3mm-cp", "plastic-6mm"};

forcelaw::ParameterSet Load(const std::string& name) {
  return forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
}

// Coefficients of a law with the shapes of Fig. 17 (Pa, Pa/rad).
RegionCoefficients Known() {
  RegionCoefficients c;
  c.C1_S_perp = 7600;
  c.C1_par = 2800;
  c.C2_S_perp = 2200;
  c.C2_perp = 6300;
  c.C2_S_par = 1600;
  c.C3_perp = 16000;
  c.C3_S_par = 900;
  c.C3_par = 2500;
  return c;
}

TEST(StressSolve, AgreesWithRftSolveForShippedLaws) {
  // Two implementations of Eq. 9 (rft::Solve on the ForceLaw, SolveStress
  // on the callable) must give the same η.
  for (const auto& name : kGranularSets) {
    const auto set = Load(name);
    Options o;
    o.rel_tol = 1e-12;
    o.points_per_panel = 24;
    for (double q : {0.01, 0.1, 0.3, 2.0}) {
      Waveform w;
      w.amplitude_ratio = q;
      const Result r = Solve(set.law, w, o);
      const StressSolveResult s = SolveStress(BodyStressOf(set.law), q);
      ASSERT_EQ(s.status, Status::CONVERGED) << name << " " << q;
      EXPECT_NEAR(s.wave_efficiency / r.wave_efficiency, 1.0, 1e-8) << name << " A/lambda " << q;
    }
  }
}

TEST(StressSolve, MeanAbsPsiFallsWithAmplitudeAsInFig15Inset) {
  const auto law = BodyStressOf(Load("glass-3mm-lp").law);
  double prev = kPi / 2;
  for (double q : {1e-4, 0.01, 0.05, 0.1, 0.2, 0.4, 1.0}) {
    const double m = SolveStress(law, q).mean_abs_psi;
    EXPECT_LT(m, prev) << q;
    prev = m;
  }
  EXPECT_GT(SolveStress(law, 1e-4).mean_abs_psi, 89.9 * kPi / 180);
}

TEST(AnalyticRegions, FitsRecoverTheCoefficientsOfAPiecewiseLinearLaw) {
  const RegionCoefficients c = Known();
  const double psi12 = 50 * kPi / 180, psi23 = 15 * kPi / 180;
  RegionOptions o;
  o.split = RegionSplit::FIXED_BOTH;
  o.boundary_12_psi = psi12;
  o.boundary_23_psi = psi23;
  const RegionModel m = BuildRegionModel(PiecewiseLinearLaw(c, psi12, psi23), o);
  ASSERT_EQ(m.status, RegionStatus::OK) << m.message;
  const RegionCoefficients& f = m.coefficients;
  const double tol = 1e-10;
  EXPECT_NEAR(f.C1_S_perp / c.C1_S_perp, 1, tol);
  EXPECT_NEAR(f.C1_par / c.C1_par, 1, tol);
  EXPECT_NEAR(f.C2_S_perp / c.C2_S_perp, 1, tol);
  EXPECT_NEAR(f.C2_perp / c.C2_perp, 1, tol);
  EXPECT_NEAR(f.C2_S_par / c.C2_S_par, 1, tol);
  EXPECT_NEAR(f.C3_perp / c.C3_perp, 1, tol);
  EXPECT_NEAR(f.C3_S_par / c.C3_S_par, 1, tol);
  EXPECT_NEAR(f.C3_par / c.C3_par, 1, tol);
  for (const auto& r : m.residuals) {
    EXPECT_LT(r.rms_perp_Pa, 1e-8);
    EXPECT_LT(r.rms_par_Pa, 1e-8);
  }
}

TEST(AnalyticRegions, FitResidualIsTheRmsDistanceToTheForm) {
  // P⊥ = 1000 + 300 sin(2π ψ/(π/2)) on a full period: best constant 1000,
  // RMS residual 300/√2 exactly.
  const StressFunction law = [](double psi) {
    return forcelaw::Components<double>{1000 + 300 * std::sin(4 * psi), 0.0};
  };
  RegionCoefficients c;
  const FitResidual r = FitRegion1(law, 0.0, kPi / 2, &c);
  EXPECT_NEAR(c.C1_S_perp, 1000, 1e-9);
  EXPECT_NEAR(r.rms_perp_Pa, 300 / std::sqrt(2.0), 1e-9);
}

TEST(AnalyticRegions, Region1ExactLawApproachesTheDerivedAsymptote) {
  // The Eq. 15 form everywhere (ψ₁₂ = 0): P⊥ = C¹_S⊥, P∥ = C¹_∥(π/2 − ψ).
  // For it J = D = C¹_∥ in closed form (docs/analytic.md), so the
  // asymptote is k [ln(2/(ak)) + 1] = C¹_S⊥/C¹_∥ − 1.
  const RegionCoefficients c = Known();
  const StressFunction law = PiecewiseLinearLaw(c, 0.0, 0.0);
  const SmallAmplitudeAsymptote s = ComputeSmallAmplitudeAsymptote(law);
  ASSERT_TRUE(s.applicable) << s.reason;
  EXPECT_NEAR(s.par_slope_at_90_Pa / c.C1_par, 1, 1e-10);
  EXPECT_NEAR(s.inner_integral_Pa / c.C1_par, 1, 1e-8);
  double prev_err = 0.1;
  for (double q : {1e-2, 1e-3, 1e-4}) {
    const double eta = SolveStress(law, q).wave_efficiency;
    const double err = std::fabs(eta / s.Eta(q) - 1);
    // Measured 6.8e-4, 6.1e-6, 5.8e-8: O((A/λ)²) for this law (P∥ has no
    // χ² term at π/2; see docs/analytic.md).
    EXPECT_LT(err, prev_err / 50) << "relative error should fall ~ (A/lambda)^2, q = " << q;
    prev_err = err;
  }
  EXPECT_LT(prev_err, 1e-6);
  // η/(A/λ)² is not constant: it falls like 1/ln(1/(A/λ)), so Eq. 18's
  // constant 2π²(C¹_S⊥/C¹_∥ − 1) is not the limit even for this law.
  const double k18 = 2 * kPi * kPi * (c.C1_S_perp / c.C1_par - 1);
  const double r3 = SolveStress(law, 1e-3).wave_efficiency / 1e-6 / k18;
  const double r5 = SolveStress(law, 1e-5).wave_efficiency / 1e-10 / k18;
  // Measured: 0.354, 0.240, 0.183, 0.149 of Eq. 18's constant at
  // A/λ = 1e-2, 1e-3, 1e-4, 1e-5.
  EXPECT_LT(r5, r3 * 0.8);
  EXPECT_LT(r5, 0.2);
}

TEST(AnalyticRegions, Eq18IsTheExactSmallAmplitudeLimitOfTheViscousLaw) {
  // For the low-Re law (Eq. 10, forces ∝ velocity) the averaging in Eq. 17
  // is exact at leading order: η/(A/λ)² → 2π²(C_N/C_L − 1).
  const forcelaw::ForceLaw law = forcelaw::ForceLaw::Viscous({2.0, 1.0});
  Options o;
  o.rel_tol = 1e-13;
  Waveform w;
  w.amplitude_ratio = 1e-3;
  const double eta = Solve(law, w, o).wave_efficiency;
  EXPECT_NEAR(eta / (2 * kPi * kPi * (2.0 - 1.0) * 1e-6), 1, 1e-4);
}

TEST(AnalyticRegions, ViscousClosedFormMatchesRftSolve) {
  // The exact viscous η (elliptic integrals) against the quadrature and root
  // finding of rft::Solve, over small to large amplitude.
  for (double ratio : {1.5, 2.0, 4.0}) {
    const forcelaw::ForceLaw law = forcelaw::ForceLaw::Viscous({ratio, 1.0});
    Options o;
    o.rel_tol = 1e-13;
    o.points_per_panel = 24;
    for (double q : {0.01, 0.1, 0.3, 1.0, 5.0}) {
      Waveform w;
      w.amplitude_ratio = q;
      const double eta = Solve(law, w, o).wave_efficiency;
      EXPECT_NEAR(ViscousWaveEfficiency(ratio, 1.0, q) / eta, 1, 1e-9) << ratio << " " << q;
      EXPECT_NEAR(PredictAnalytic(law, w).wave_efficiency / eta, 1, 1e-9);
    }
  }
  EXPECT_EQ(PredictAnalytic(forcelaw::ForceLaw::Viscous({2, 1}), Waveform{}).region, 0);
}

TEST(AnalyticRegions, Region3ExactLawApproachesEq28Limit) {
  // The Eq. 23 form everywhere (ψ₂₃ = π/2): P⊥ = C³_⊥ψ, P∥ = C³_S∥ + C³_∥ψ.
  // η → 1 − C³_S∥/C³_⊥ (Eq. 28 at A/λ → ∞) as A/λ → ∞.
  const RegionCoefficients c = Known();
  const StressFunction law = PiecewiseLinearLaw(c, kPi / 2, kPi / 2);
  const LargeAmplitudeAsymptote l = ComputeLargeAmplitudeAsymptote(law);
  ASSERT_TRUE(l.applicable) << l.reason;
  const double limit = 1 - c.C3_S_par / c.C3_perp;
  EXPECT_NEAR(l.eta_limit, limit, 1e-10);
  EXPECT_NEAR(EtaEq28(c, 1e9), limit, 1e-9);
  const double eta10 = SolveStress(law, 10.0).wave_efficiency;
  const double eta2 = SolveStress(law, 2.0).wave_efficiency;
  // The leading term alone is off by ~ln(a)/a; the two-term asymptote by
  // ~(ln a / a)², and its error falls faster than 1/a. Measured: η(10) =
  // 0.942417, limit 0.94375, two-term 0.942447; η(2) = 0.937321, two-term
  // 0.937955.
  EXPECT_GT(std::fabs(eta10 - limit), 10 * std::fabs(eta10 - l.Eta(10.0)));
  EXPECT_LT(std::fabs(eta10 - l.Eta(10.0)), 1e-4);
  EXPECT_LT(std::fabs(eta10 - l.Eta(10.0)), std::fabs(eta2 - l.Eta(2.0)) / 5);
}

TEST(AnalyticRegions, SmallAmplitudeAsymptoteMatchesNumericalModelFor3mm) {
  // Measured (glass-3mm-lp): leading order 4.0e-2, 3.0e-3, 2.6e-4 relative at
  // A/λ = 1e-2, 1e-3, 1e-4 (O(a)); with the O(a) correction 9.2e-4, 8.7e-6,
  // 8.2e-8 (O(a²)). CP within 15% of these.
  for (const char* name : {"glass-3mm-lp", "glass-3mm-cp"}) {
    const auto law = BodyStressOf(Load(name).law);
    const SmallAmplitudeAsymptote s = ComputeSmallAmplitudeAsymptote(law);
    ASSERT_TRUE(s.applicable) << s.reason;
    auto rel = [&](double q, bool corrected) {
      const double eta = SolveStress(law, q).wave_efficiency;
      return std::fabs((corrected ? s.Eta(q) : s.EtaLeading(q)) / eta - 1);
    };
    EXPECT_LT(rel(1e-4, false), 1e-3) << name;
    EXPECT_GT(rel(1e-3, false) / rel(1e-4, false), 7) << name;  // ~ a
    EXPECT_LT(rel(1e-2, true), 2e-3) << name;
    EXPECT_LT(rel(1e-3, true), 2e-5) << name;
    EXPECT_GT(rel(1e-3, true) / rel(1e-4, true), 50) << name;   // ~ a²
  }
}

TEST(AnalyticRegions, Eq18OvershootsWellInsideRegion1For3mm) {
  // Measured: Eq. 18 / numerical = 3.4 at A/λ = 0.01 (mean |ψ| = 84°) and
  // 7.5 at A/λ = 1e-4, for glass-3mm-lp with the default regions.
  const auto law = BodyStressOf(Load("glass-3mm-lp").law);
  const RegionModel m = BuildRegionModel(law);
  ASSERT_EQ(m.status, RegionStatus::OK);
  EXPECT_GT(EtaEq18(m.coefficients, 0.01) / SolveStress(law, 0.01).wave_efficiency, 3.0);
  EXPECT_GT(EtaEq18(m.coefficients, 1e-4) / SolveStress(law, 1e-4).wave_efficiency, 6.0);
}

TEST(AnalyticRegions, LargeAmplitudeAsymptoteMatchesNumericalModelForShippedLaws) {
  for (const auto& name : kGranularSets) {
    const auto law = BodyStressOf(Load(name).law);
    const LargeAmplitudeAsymptote l = ComputeLargeAmplitudeAsymptote(law);
    ASSERT_TRUE(l.applicable) << name << ": " << l.reason;
    EXPECT_NEAR(SolveStress(law, 10.0).wave_efficiency, l.Eta(10.0), 1e-3) << name;
  }
}

TEST(AnalyticRegions, ShippedSetsStayWithinTheirErrorBands) {
  // Every A/λ of the grid, in its region, for both branches.
  for (const auto& name : kGranularSets) {
    const auto law = BodyStressOf(Load(name).law);
    const RegionModel m = BuildRegionModel(law);
    ASSERT_EQ(m.status, RegionStatus::OK) << name << ": " << m.message;
    for (int i = 1; i <= 120; ++i) {
      const double q = 0.005 * i;
      Waveform w;
      w.amplitude_ratio = q;
      const double eta = SolveStress(law, q).wave_efficiency;
      for (AnalyticBranch b : {AnalyticBranch::PRINTED, AnalyticBranch::BEST}) {
        const AnalyticResult r = PredictAnalytic(m, w, b);
        EXPECT_LE(std::fabs(r.wave_efficiency - eta), r.expected_abs_error)
            << name << " A/lambda " << q << " region " << r.region << " "
            << EnumName(b);
      }
    }
  }
}

TEST(AnalyticRegions, MeanPsiBoundariesAreTheSolutionsMeanPsi) {
  const auto law = BodyStressOf(Load("glass-3mm-lp").law);
  const RegionModel m = BuildRegionModel(law);
  EXPECT_DOUBLE_EQ(m.bounds.psi_12, SolveStress(law, 0.05).mean_abs_psi);
  EXPECT_DOUBLE_EQ(m.bounds.psi_23, SolveStress(law, 0.15).mean_abs_psi);
  // And FIXED_PSI inverts the map: the A/λ where mean |ψ| = ψ boundary.
  RegionOptions o;
  o.split = RegionSplit::FIXED_PSI;
  o.boundary_12_psi = m.bounds.psi_12;
  o.boundary_23_psi = m.bounds.psi_23;
  const RegionModel f = BuildRegionModel(law, o);
  EXPECT_NEAR(f.bounds.amplitude_12, 0.05, 1e-6);
  EXPECT_NEAR(f.bounds.amplitude_23, 0.15, 1e-6);
}

TEST(AnalyticRegions, FixedTwentySixtySplitMakesEq22ExceedOneFor3mm) {
  // Sensitivity: ψ split fixed at 20°/60° but the text's A/λ range
  // 0.05-0.15 kept; the region-2 fit then sits on the flat part of P⊥
  // (large C²_S⊥) and Eq. 22 exceeds 1 inside region 2. The mean-|ψ| split
  // keeps it below 1 (measured max 0.87, 0.81).
  for (const char* name : {"glass-3mm-lp", "glass-3mm-cp"}) {
    const auto law = BodyStressOf(Load(name).law);
    RegionOptions o;
    o.split = RegionSplit::FIXED_BOTH;
    const RegionModel fixed = BuildRegionModel(law, o);
    const RegionModel mean = BuildRegionModel(law);
    EXPECT_GT(EtaEq22(fixed.coefficients, 0.149), 1.0) << name;
    for (double q = 0.05; q < 0.15; q += 0.005) EXPECT_LT(EtaEq22(mean.coefficients, q), 1.0) << name;
  }
}

TEST(AnalyticRegions, PredictAnalyticReportsRegionBandAndSpeed) {
  const auto set = Load("glass-3mm-lp");
  Waveform w;
  w.amplitude_ratio = 0.25;
  w.periods = 1.5;
  const AnalyticResult r = PredictAnalytic(set.law, w);
  EXPECT_EQ(r.region, 3);
  EXPECT_EQ(r.expected_abs_error, ExpectedAbsError(AnalyticBranch::BEST, 3));
  const Result n = Solve(set.law, w, Options{});
  EXPECT_NEAR(r.wave_efficiency, n.wave_efficiency, r.expected_abs_error);
  EXPECT_NEAR(r.speed_per_cycle / r.wave_efficiency, n.wavelength_over_length, 1e-12);
  // Non-default regions: no calibrated band.
  AnalyticOptions o;
  o.regions.boundary_12_amplitude_ratio = 0.04;
  EXPECT_TRUE(std::isnan(PredictAnalytic(set.law, w, o).expected_abs_error));
}

TEST(AnalyticRegions, InvalidInputNamesFieldValueAndRange) {
  const auto set = Load("glass-3mm-lp");
  RegionOptions o;
  o.boundary_23_amplitude_ratio = 0.01;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "boundary_23_amplitude_ratio = 0.01 is outside (0.05, 10] (must exceed "
                 "boundary_12_amplitude_ratio)");
  EXPECT_THROW(BuildRegionModel(BodyStressOf(set.law), o), Error);
  try {
    BodyStressOf(forcelaw::ForceLaw::Viscous({2, 1}));
    FAIL() << "viscous law accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eq10 (viscous) has speed-dependent stresses"),
              std::string::npos);
  }
  RegionCoefficients c;
  EXPECT_THROW(FitRegion2(BodyStressOf(set.law), 1.0, 0.5, &c), Error);
  EXPECT_THROW(ParseEnum<RegionSplit>("middle", "split"), Error);
  EXPECT_EQ(EnumName(RegionSplit::FIXED_BOTH), "fixed-both");
}

}  // namespace
}  // namespace grft::rft
