#include "grft/fit/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include "grft/core/error.hpp"
#include "grft/fit/gsl_check.hpp"
#include "grft/fit/propagate.hpp"
#include "grft/fit/synthesize.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {
namespace {

const std::string kFits = std::string(GRFT_SOURCE_DIR) + "/fits/";
forcelaw::ParameterSet Load(const std::string& f) { return forcelaw::LoadParameterSet(kFits + f); }

std::vector<double> Angles(double from, double to, double step) {
  std::vector<double> a;
  for (double x = from; x <= to + 1e-9; x += step) a.push_back(x);
  return a;
}

void ExpectRelNear(const std::vector<double>& got, const std::vector<double>& want, double tol,
                   const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], want[i], tol * std::max(1.0, std::fabs(want[i]))) << what << " [" << i << "]";
}

// Table 2: Eq. 13 fitted to noiseless curves sampled at the thesis's angles
// (0°-90° every 10°, Fig. 12-13) returns every row of Table 2.
TEST(Fit, Eq13NoiselessCurvesReturnTable2) {
  struct Row {
    const char* file;
    RodPart part;
    std::vector<double> table2;  // C_S, C_F, C_L, γ as printed in Table 2
  };
  const Row rows[] = {
      {"glass-3mm-lp.toml", RodPart::SIDEWALL, {5.57, 2.30, -1.74, 1.93}},
      {"glass-3mm-lp.toml", RodPart::ENDCAP, {19.52, 1.24, -0.99, 0.14}},
      {"glass-3mm-cp.toml", RodPart::SIDEWALL, {7.70, 2.79, -2.03, 1.575}},
      {"glass-3mm-cp.toml", RodPart::ENDCAP, {42.16, 1.87, -1.58, 0.088}},
      {"plastic-6mm.toml", RodPart::SIDEWALL, {3.21, 1.34, -0.82, 2.79}},
      {"plastic-6mm.toml", RodPart::ENDCAP, {0.73, 0.30, -0.19, 0.52}},
  };
  for (const Row& row : rows) {
    SynthesisOptions so;
    so.part = row.part;
    so.angles_deg = Angles(0, 90, 10);
    const DragTable t = Synthesize(Load(row.file), row.file, so);
    Options o;
    o.part = row.part;
    const Result r = Fit(t, o);
    const std::string what = std::string(row.file) + " " + std::string(EnumName(row.part));
    ASSERT_TRUE(r.IsUsable()) << what << ": " << r.message;
    ExpectRelNear(r.Values(), row.table2, 1e-8, what);
    EXPECT_LT(r.rms_residual_N, 1e-10) << what;
    EXPECT_TRUE(r.starts_agree) << what << ": " << r.message;
  }
}

// Table 1: Eq. 11 fitted to noiseless cylinder totals (l = 4 cm, r = 0.79 cm,
// Fig. 8) computed from Table 1 returns Table 1.
TEST(Fit, Eq11NoiselessTotalsReturnTable1) {
  struct Row {
    const char* file;
    std::vector<double> table1;  // C_S [Pa], C_F [Pa], γ₀ [deg]
  };
  const Row rows[] = {{"glass-0.3mm-lp.toml", {0.51e4, 0.28e4, 13.84}},
                      {"glass-0.3mm-cp.toml", {0.77e4, 0.59e4, 12.21}}};
  for (const Row& row : rows) {
    SynthesisOptions so;
    so.model = FitModel::EQ11;
    so.cylinder_length_m = 0.04;
    so.angles_deg = Angles(0, 90, 10);
    const DragTable t = Synthesize(Load(row.file), row.file, so);
    Options o;
    o.model = FitModel::EQ11;
    const Result r = Fit(t, o);  // geometry from the table's metadata
    ASSERT_TRUE(r.IsUsable()) << row.file << ": " << r.message;
    ExpectRelNear(r.Values(), row.table1, 1e-8, row.file);
    ASSERT_TRUE(r.options.cylinder_length_m.has_value());
    EXPECT_DOUBLE_EQ(*r.options.cylinder_length_m, 0.04);
  }
}

TEST(Fit, RecoversEq12AndEq10FromNoiselessData) {
  {
    ModelSetup s;
    s.model = FitModel::EQ12;
    s.cylinder_length_m = 0.05;
    s.cylinder_radius_m = 0.006;
    const std::vector<double> truth{7000, 1500, 25};
    SynthesisOptions so;
    so.model = FitModel::EQ12;
    so.angles_deg = Angles(5, 85, 8);
    const DragTable t = SynthesizeFromParameters(truth, s, so);
    Options o;
    o.model = FitModel::EQ12;
    const Result r = Fit(t, o);
    ASSERT_TRUE(r.IsUsable()) << r.message;
    ExpectRelNear(r.Values(), truth, 1e-8, "eq12");
  }
  {
    ModelSetup s;
    s.model = FitModel::EQ10;
    s.speed_m_s = 0.1;
    s.area_m2 = 2e-3;
    const std::vector<double> truth{30, 14};
    SynthesisOptions so;
    so.model = FitModel::EQ10;
    so.angles_deg = Angles(0, 90, 15);
    const DragTable t = SynthesizeFromParameters(truth, s, so);
    Options o;
    o.model = FitModel::EQ10;
    o.starts = 3;
    const Result r = Fit(t, o);
    ASSERT_TRUE(r.IsUsable()) << r.message;
    ExpectRelNear(r.Values(), truth, 1e-8, "eq10");
    EXPECT_EQ(r.starts_agreeing, 3);
  }
}

// The 95 % interval p̂ ± 1.96σ covers the true parameters in 90-99 % of 200
// seeded noisy data sets (weighted fit with the true std, absolute covariance).
TEST(Fit, NinetyFivePercentIntervalsCoverTheTruth) {
  const forcelaw::ParameterSet set = Load("glass-3mm-lp.toml");
  const std::vector<double> truth = ParametersFromSet(set, FitModel::EQ13, RodPart::SIDEWALL);
  std::vector<int> inside(truth.size(), 0);
  const int kSets = 200;
  for (int seed = 1; seed <= kSets; ++seed) {
    SynthesisOptions so;
    so.angles_deg = Angles(0, 90, 7.5);
    so.noise_rel = 0.03;
    so.seed = static_cast<std::uint64_t>(seed);
    const DragTable t = Synthesize(set, "glass-3mm-lp.toml", so);
    Options o;
    o.starts = 1;
    const Result r = Fit(t, o);
    ASSERT_TRUE(r.IsUsable()) << "seed " << seed << ": " << r.message;
    for (std::size_t k = 0; k < truth.size(); ++k)
      if (std::fabs(r.parameters[k].value - truth[k]) <= 1.96 * r.parameters[k].standard_error)
        ++inside[k];
  }
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double frac = inside[k] / static_cast<double>(kSets);
    std::cout << "coverage " << ModelParameters(FitModel::EQ13)[k].name << " " << frac << "\n";
    EXPECT_GE(frac, 0.90) << ModelParameters(FitModel::EQ13)[k].name;
    EXPECT_LE(frac, 0.99) << ModelParameters(FitModel::EQ13)[k].name;
  }
}

// GSL's multifit_nlinear (finite-difference Jacobian, no bounds) on the same
// noisy data agrees to 1e-6 in the parameters and 1e-4 in the covariance.
TEST(Fit, AgreesWithGslMultifitNlinear) {
  struct Case {
    FitModel model;
    RodPart part;
    const char* file;
    bool weighted;
  };
  const Case cases[] = {{FitModel::EQ13, RodPart::SIDEWALL, "plastic-6mm.toml", true},
                        {FitModel::EQ13, RodPart::ENDCAP, "plastic-6mm.toml", false},
                        {FitModel::EQ13, RodPart::SIDEWALL, "glass-3mm-cp.toml", false},
                        {FitModel::EQ11, RodPart::SIDEWALL, "glass-0.3mm-cp.toml", true}};
  for (const Case& c : cases) {
    SynthesisOptions so;
    so.model = c.model;
    so.part = c.part;
    so.angles_deg = Angles(0, 90, 5);
    so.noise_rel = 0.05;
    so.seed = 7;
    so.write_std = c.weighted;
    const DragTable t = Synthesize(Load(c.file), c.file, so);
    Options o;
    o.model = c.model;
    o.part = c.part;
    const Result r = Fit(t, o);
    ASSERT_TRUE(r.IsUsable()) << c.file << ": " << r.message;
    for (const auto& p : r.parameters) ASSERT_FALSE(p.at_bound) << p.name;
    // GSL starts from the truth, not from Ceres' answer.
    const GslFitResult g =
        FitWithGsl(t, o, ParametersFromSet(Load(c.file), c.model, c.part));
    ASSERT_TRUE(g.converged) << g.message;
    ExpectRelNear(r.Values(), g.parameters, 1e-6, c.file);
    double dmax = 0;
    for (std::size_t k = 0; k < g.parameters.size(); ++k)
      dmax = std::max(dmax, std::fabs(r.Values()[k] - g.parameters[k]) / std::fabs(g.parameters[k]));
    std::cout << "gsl " << c.file << " " << EnumName(c.part) << " " << EnumName(c.model)
              << ": max relative parameter difference " << dmax << "\n";
    for (Eigen::Index i = 0; i < g.covariance.rows(); ++i)
      for (Eigen::Index j = 0; j < g.covariance.cols(); ++j)
        EXPECT_NEAR(r.covariance(i, j), g.covariance(i, j),
                    1e-4 * std::sqrt(g.covariance(i, i) * g.covariance(j, j)))
            << c.file << " (" << i << ", " << j << ")";
  }
}

// One gross outlier (F⊥ at 40° tripled): the plain fit is pulled off by many
// standard errors, Cauchy/Huber/soft-L1 fits stay with the truth.
TEST(Fit, RobustLossIgnoresAGrossOutlier) {
  const forcelaw::ParameterSet set = Load("glass-3mm-lp.toml");
  const std::vector<double> truth = ParametersFromSet(set, FitModel::EQ13, RodPart::SIDEWALL);
  SynthesisOptions so;
  so.angles_deg = Angles(0, 90, 5);
  so.noise_rel = 0.01;
  so.seed = 3;
  DragTable t = Synthesize(set, "glass-3mm-lp.toml", so);
  t.F_perp_N[8] *= 3.0;  // ψ = 40°
  auto worst_sigma = [&](const Result& r) {
    double w = 0;
    for (std::size_t k = 0; k < truth.size(); ++k)
      w = std::max(w, std::fabs(r.parameters[k].value - truth[k]) / r.parameters[k].standard_error);
    return w;
  };
  auto worst_rel = [&](const Result& r) {
    double w = 0;
    for (std::size_t k = 0; k < truth.size(); ++k)
      w = std::max(w, std::fabs(r.parameters[k].value - truth[k]) / std::fabs(truth[k]));
    return w;
  };
  Options plain;
  const Result rp = Fit(t, plain);
  ASSERT_TRUE(rp.IsUsable()) << rp.message;
  EXPECT_GT(worst_rel(rp), 0.10);
  EXPECT_GT(worst_sigma(rp), 5.0);
  EXPECT_GT(rp.reduced_chi2, 10.0);
  for (Loss loss : {Loss::CAUCHY, Loss::HUBER, Loss::SOFT_L1}) {
    Options o;
    o.loss = loss;
    o.loss_scale = 2.0;  // 2σ
    const Result r = Fit(t, o);
    ASSERT_TRUE(r.IsUsable()) << EnumName(loss) << ": " << r.message;
    EXPECT_LT(worst_rel(r), 0.03) << EnumName(loss);
    EXPECT_LT(worst_sigma(r), 3.0) << EnumName(loss);
  }
}

TEST(Fit, SeveralStartsAgreeAndAreReported) {
  SynthesisOptions so;
  so.noise_rel = 0.05;
  so.seed = 11;
  const DragTable t = Synthesize(Load("glass-3mm-cp.toml"), "cp", so);
  Options o;
  o.starts = 6;
  o.seed = 42;
  const Result r = Fit(t, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  ASSERT_EQ(r.starts.size(), 6u);
  EXPECT_EQ(r.starts_agreeing, 6);
  EXPECT_TRUE(r.starts_agree);
  EXPECT_EQ(r.message, "6 of 6 starts agree");
  // The starts really differ (γ drawn at random) and are reproducible.
  EXPECT_NE(r.starts[1].initial[3], r.starts[2].initial[3]);
  const Result again = Fit(t, o);
  EXPECT_EQ(again.starts[3].initial, r.starts[3].initial);
  EXPECT_EQ(again.Values(), r.Values());
}

TEST(Fit, GoodnessOfFitAndCorrelation) {
  SynthesisOptions so;
  so.angles_deg = Angles(0, 90, 2);
  so.noise_rel = 0.02;
  so.seed = 5;
  const DragTable t = Synthesize(Load("glass-3mm-lp.toml"), "lp", so);
  const Result r = Fit(t, Options{});
  ASSERT_TRUE(r.IsUsable());
  EXPECT_EQ(r.points, 46);
  EXPECT_EQ(r.dof, 92 - 4);
  // χ²/dof of a correct model with the true σ is 1 ± √(2/dof) ≈ 1 ± 0.15.
  EXPECT_NEAR(r.reduced_chi2, 1.0, 0.45);
  EXPECT_GT(r.r_squared, 0.99);
  EXPECT_LT(r.r_squared, 1.0);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(r.correlation(i, i), 1.0);
  EXPECT_LE(r.correlation.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  EXPECT_NEAR(r.correlation(1, 2), r.covariance(1, 2) / std::sqrt(r.covariance(1, 1) * r.covariance(2, 2)), 1e-12);
  // Without std the covariance is scaled by s²: the errors stay comparable.
  DragTable u = t;
  u.F_perp_std_N.clear();
  u.F_par_std_N.clear();
  const Result ru = Fit(u, Options{});
  ASSERT_TRUE(ru.IsUsable());
  EXPECT_EQ(ru.covariance_scaling_used, CovarianceScaling::RESIDUAL);
  EXPECT_TRUE(std::isnan(ru.reduced_chi2));
  EXPECT_NEAR(ru.parameters[0].standard_error / r.parameters[0].standard_error, 1.0, 0.6);
}

// ---------------------------------------------------------------------------
// Refusals.

TEST(FitRefuses, FewerAnglesThanParameters) {
  const DragTable t = ParseDragTable("psi_deg,F_perp_N,F_par_N\n0,0,1\n45,2,1\n90,3,0\n", "few.csv");
  const Result r = Fit(t, Options{});
  EXPECT_EQ(r.status, Status::TOO_FEW_POINTS);
  EXPECT_EQ(r.message,
            "few.csv has 3 angle(s); model eq13 has 4 parameters and needs at least 4 angles");
  EXPECT_FALSE(r.IsUsable());
}

TEST(FitRefuses, AnglesInANarrowBand) {
  const DragTable t = ParseDragTable(
      "psi_deg,F_perp_N,F_par_N\n40,4,1\n42,4.1,1\n44,4.2,0.9\n46,4.3,0.9\n48,4.4,0.8\n", "narrow.csv");
  const Result r = Fit(t, Options{});
  EXPECT_EQ(r.status, Status::NARROW_ANGLES);
  EXPECT_EQ(r.message,
            "the angles in narrow.csv span only 8 deg (40 to 48); at least 20 deg are needed to "
            "determine the shape of the law");
}

TEST(FitRefuses, MissingCylinderGeometry) {
  const DragTable t = ParseDragTable(
      "psi_deg,F_perp_N,F_par_N\n0,0,1\n30,2,1\n60,3,0.5\n90,3,0\n", "cyl.csv");
  Options o;
  o.model = FitModel::EQ11;
  const Result r = Fit(t, o);
  EXPECT_EQ(r.status, Status::MISSING_GEOMETRY);
  EXPECT_EQ(r.message,
            "model eq11 needs the cylinder's length l and radius r: give --cylinder-length-m and "
            "--cylinder-radius-m, or metadata '# cylinder_length_m: ...' and "
            "'# cylinder_radius_m: ...' in cyl.csv");
}

TEST(FitRefuses, SingularCovariance) {
  // No normal force at all: C_S = 0 and γ is then undetermined.
  const DragTable t = ParseDragTable(
      "psi_deg,F_perp_N,F_par_N\n0,0,0.56\n20,0,1.9\n40,0,1.1\n60,0,0.92\n80,0,0.38\n90,0,0\n",
      "flat.csv");
  const Result r = Fit(t, Options{});
  EXPECT_EQ(r.status, Status::SINGULAR_COVARIANCE);
  EXPECT_EQ(r.message,
            "singular covariance: the data in flat.csv do not constrain gamma (zero sensitivity "
            "at the fit)");
}

TEST(FitRefuses, DegenerateParameters) {
  // Eq. 12 with γ₀ → 90°: sin β₀ ≈ cot γ₀ sin ψ, so the data fix only the
  // product C_S cot γ₀, and the Jacobian columns of C_S and γ₀ become
  // parallel (their difference is O(cot² γ₀) ≈ 3e-6 here).
  ModelSetup s;
  s.model = FitModel::EQ12;
  s.cylinder_length_m = 0.04;
  s.cylinder_radius_m = 0.0079;
  SynthesisOptions so;
  so.model = FitModel::EQ12;
  DragTable t = SynthesizeFromParameters({5100, 2800, 89.9}, s, so);
  t.source = "flat-top.csv";
  Options o;
  o.model = FitModel::EQ12;
  o.initial = {5100, 2800, 89.9};
  o.starts = 1;
  o.min_reciprocal_condition = 1e-4;
  const Result r = Fit(t, o);
  EXPECT_EQ(r.status, Status::SINGULAR_COVARIANCE) << r.message;
  EXPECT_NE(r.message.find("singular covariance: the data in flat-top.csv cannot separate "),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("C_S_Pa"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("gamma0_deg"), std::string::npos) << r.message;
  // The same data at a well-conditioned γ₀ are accepted at that threshold.
  t = SynthesizeFromParameters({5100, 2800, 20}, s, so);
  o.initial.clear();
  o.starts = 2;
  EXPECT_TRUE(Fit(t, o).IsUsable());
}

// A weakly determined fit that runs off along a valley: the 3 mm LP end cap
// (γ = 0.14) with 5 % noise, unweighted; C_S → ∞, γ → 0 with C_S·γ fixed.
TEST(FitRefuses, ReportsARunawayValleyAsNotConverged) {
  SynthesisOptions so;
  so.part = RodPart::ENDCAP;
  so.angles_deg = Angles(0, 90, 5);
  so.noise_rel = 0.05;
  so.seed = 7;
  so.write_std = false;
  const DragTable t = Synthesize(Load("glass-3mm-lp.toml"), "lp", so);
  Options o;
  o.part = RodPart::ENDCAP;
  o.max_iterations = 50;
  const Result r = Fit(t, o);
  EXPECT_EQ(r.status, Status::NOT_CONVERGED);
  EXPECT_EQ(r.message.rfind("none of 4 starts converged within 50 iterations; the parameters may "
                            "run off along a valley", 0), 0u)
      << r.message;
  for (const auto& sr : r.starts) {
    EXPECT_LT(sr.final[3], 0.14 / 1.5);   // γ heading to 0 (truth 0.14)
    EXPECT_GT(sr.final[0], 19.52 * 1.5);  // C_S heading to ∞ (truth 19.52)
    EXPECT_NEAR(sr.final[0] * sr.final[3], 19.52 * 0.14, 0.05 * 19.52 * 0.14);  // C_S·γ kept
  }
}

TEST(FitRefuses, InvalidOptionsThrowWithTheField) {
  const DragTable t = ParseDragTable("psi_deg,F_perp_N,F_par_N\n0,0,1\n90,1,0\n", "t.csv");
  Options o;
  o.starts = 0;
  try {
    Fit(t, o);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "fit options: starts = 0 is outside [1, 10000]");
  }
  o = Options{};
  o.loss_scale = -1;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "loss_scale = -1 is outside (0, 1e12]");
  EXPECT_TRUE(Options{}.IsValid(&err));
}

// ---------------------------------------------------------------------------
// Written parameter sets.

TEST(FitParameterSet, Eq13SetLoadsAndGivesTheSameLaw) {
  const forcelaw::ParameterSet base = Load("glass-3mm-lp.toml");
  SynthesisOptions so;
  so.noise_rel = 0.03;
  so.seed = 9;
  const DragTable t = Synthesize(base, "glass-3mm-lp.toml", so);
  const Result r = Fit(t, Options{});
  ASSERT_TRUE(r.IsUsable());
  SetInfo info;
  info.name = "refit";
  info.data_file = "data.csv";
  info.data_hash = "fnv1a64:0";
  info.base = &base;
  info.base_file = "fits/glass-3mm-lp.toml";
  const forcelaw::ParameterSet set = MakeParameterSet(r, t, info);
  const forcelaw::ParameterSet back = forcelaw::ParseParameterSet(forcelaw::ToToml(set), "refit.toml");
  ASSERT_EQ(back.law.model(), forcelaw::Model::ROD_EQ13);
  const auto& s = back.law.rod_sidewall();
  EXPECT_EQ(std::vector<double>({s.C_S, s.C_F, s.C_L, s.gamma}), r.Values());
  EXPECT_EQ(back.law.rod_endcap().C_S, base.law.rod_endcap().C_S);
  EXPECT_EQ(back.law.geometry().rod_length_m, 0.04);
  for (double psi = 0; psi <= 1.5708; psi += 0.1) {
    EXPECT_EQ(back.law.BodyStress(psi, 1).perp, set.law.BodyStress(psi, 1).perp);
    EXPECT_EQ(back.law.HeadCapForce(psi, 1).par, base.law.HeadCapForce(psi, 1).par);
  }
  ASSERT_EQ(back.covariance_parameters,
            std::vector<std::string>({"sidewall.C_S_N", "sidewall.C_F_N", "sidewall.C_L_N",
                                      "sidewall.gamma"}));
  EXPECT_TRUE(back.covariance.isApprox(r.covariance, 1e-15));
  bool has_hash = false;
  for (const auto& [k, v] : back.provenance) has_hash = has_hash || (k == "data_hash" && v == "fnv1a64:0");
  EXPECT_TRUE(has_hash);
}

TEST(FitParameterSet, Eq13EndcapKeepsBaseSidewallAndItsCovariance) {
  forcelaw::ParameterSet base = Load("plastic-6mm.toml");
  base.covariance_parameters = {"sidewall.C_S_N", "sidewall.gamma"};
  base.covariance = Eigen::Matrix2d{{0.01, 0.002}, {0.002, 0.04}};
  SynthesisOptions so;
  so.part = RodPart::ENDCAP;
  so.noise_rel = 0.02;
  const DragTable t = Synthesize(base, "plastic-6mm.toml", so);
  Options o;
  o.part = RodPart::ENDCAP;
  const Result r = Fit(t, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  SetInfo info;
  info.base = &base;
  const forcelaw::ParameterSet set = MakeParameterSet(r, t, info);
  EXPECT_EQ(set.law.rod_sidewall().C_S, base.law.rod_sidewall().C_S);
  EXPECT_EQ(set.law.rod_endcap().C_S, r.parameters[0].value);
  ASSERT_EQ(set.covariance_parameters.size(), 6u);
  EXPECT_EQ(set.covariance_parameters[4], "sidewall.C_S_N");
  EXPECT_EQ(set.covariance(5, 5), 0.04);
  EXPECT_EQ(set.covariance(0, 5), 0.0);
  EXPECT_NO_THROW(forcelaw::ParseParameterSet(forcelaw::ToToml(set), "x.toml"));
}

TEST(FitParameterSet, RefusesEq13WithoutBaseAndMismatchedEndcapRod) {
  const forcelaw::ParameterSet base = Load("plastic-6mm.toml");
  SynthesisOptions so;
  so.part = RodPart::ENDCAP;
  DragTable t = Synthesize(base, "plastic-6mm.toml", so);
  Options o;
  o.part = RodPart::ENDCAP;
  const Result r = Fit(t, o);
  ASSERT_TRUE(r.IsUsable());
  try {
    MakeParameterSet(r, t, SetInfo{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "eq13: fitting one part (endcap) needs --base SET.toml to supply the "
                           "other part of the parameter set");
  }
  t.source = "cap.csv";
  t.SetMeta("rod_length_m", "0.04");  // plastic-6mm's rod is 7 cm long
  SetInfo info;
  info.base = &base;
  info.base_file = "fits/plastic-6mm.toml";
  try {
    MakeParameterSet(r, t, info);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "cap.csv: metadata 'rod_length_m' = 0.04 differs from the base set's "
                           "0.07 (fits/plastic-6mm.toml); the base's sidewall forces refer to "
                           "its own rod");
  }
}

TEST(FitParameterSet, Eq11SetIsACylinderLawThatRoundTrips) {
  SynthesisOptions so;
  so.model = FitModel::EQ11;
  so.noise_rel = 0.02;
  const DragTable t = Synthesize(Load("glass-0.3mm-lp.toml"), "lp", so);
  Options o;
  o.model = FitModel::EQ11;
  const Result r = Fit(t, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  const forcelaw::ParameterSet set = MakeParameterSet(r, t, SetInfo{});
  const forcelaw::ParameterSet back = forcelaw::ParseParameterSet(forcelaw::ToToml(set), "x.toml");
  EXPECT_EQ(back.law.model(), forcelaw::Model::CYLINDER_EQ12);
  EXPECT_NEAR(back.law.cylinder().gamma0 * 180 / std::numbers::pi, r.parameters[2].value, 1e-12);
  EXPECT_DOUBLE_EQ(back.law.geometry().cylinder_radius_m, 0.0079);
  EXPECT_EQ(back.covariance_parameters[2], "parameters.gamma0_deg");
  // Eq. 11 totals from the written law equal the fit's model.
  const auto& c = back.law.cylinder();
  const auto f = forcelaw::CylinderTotal(c, 0.7, 0.04, 0.0079);
  const std::vector<double> v = r.Values();
  const auto g = ModelForces(ModelSetup{FitModel::EQ11, RodPart::SIDEWALL, 0.04, 0.0079, 1, 1}, v.data(), 0.7);
  EXPECT_NEAR(f.perp, g.perp, 1e-12 * std::fabs(g.perp));
  EXPECT_NEAR(f.par, g.par, 1e-12 * std::fabs(g.par));
}

// The names a fit prints and reads are one table per enum; the declared
// ranges of Options are what IsValid checks.
TEST(FitEnums, NamesComeFromOneTablePerEnum) {
  EXPECT_EQ(EnumAllowed<FitModel>(), "eq10 | eq11 | eq12 | eq13");
  EXPECT_EQ(EnumAllowed<RodPart>(), "sidewall | endcap");
  EXPECT_EQ(EnumAllowed<Loss>(), "none | huber | cauchy | soft_l1");
  EXPECT_EQ(EnumAllowed<CovarianceScaling>(), "auto | absolute | residual");
  EXPECT_EQ(EnumName(Status::SINGULAR_COVARIANCE), "SINGULAR_COVARIANCE");
  EXPECT_EQ(PropagationStatusToString(PropagationStatus::NO_COVARIANCE), "NO_COVARIANCE");
  EXPECT_EQ(ParseEnum<Loss>("soft_l1", "--loss"), Loss::SOFT_L1);
  Options o;
  o.min_angle_span_deg = 120;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "min_angle_span_deg = 120 is outside [0, 90]");
  o = Options{};
  o.cylinder_radius_m = -1.0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "cylinder_radius_m = -1 is outside [1e-09, 1000000]");
}

}  // namespace
}  // namespace grft::fit
