// DEM drag experiments (issue 8) on the CI-size scenes of data/scenes/: the
// force accounting (faces sum to the total, Newton's third law between the
// intruder and the bed) and the physics the thesis reports (Fig. 8B: drag
// linear in depth, nearly independent of speed; Fig. 12-13: F⊥ rises and F∥
// falls with ψ beyond ~20°; Fig. 42: lift up on a cylinder, down on a
// half-cylinder with its flat side down).
//
// Tolerances: every comparison between two runs allows the physical
// tolerance the thesis states (e.g. 10 % for speed) plus twice the combined
// block-average standard error of the two means (a 2σ band: the CI scenes
// are small and their steady windows short, so the statistical error is a
// few per cent and must be allowed for, or the tests would flake with the
// seed).
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/core/table.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/experiment.hpp"

namespace grft::dem {
namespace {

std::string ScenePath(const std::string& name) {
  return std::string(GRFT_SOURCE_DIR) + "/data/scenes/" + name + ".toml";
}

SetUpOptions TestSetUp() {
  SetUpOptions o;
  o.cache_dir = GRFT_TEST_CACHE_DIR;
  o.threads = 1;
  return o;
}

// Runs are shared between tests (the ψ = 90° rod at the default depth and
// speed serves the depth, speed and ψ tests).
const ExperimentResult& Cached(const std::string& scene, const std::string& param = "",
                            double value = 0.0) {
  static std::map<std::string, ExperimentResult> cache;
  const std::string key = scene + "|" + param + "=" + FormatNumber(value);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  ExperimentScene sc = LoadExperimentScene(ScenePath(scene));
  if (!param.empty()) SetSweptParameter(&sc, param, value);
  ExperimentResult r = RunExperiment(sc, TestSetUp(), {});
  EXPECT_EQ(r.status, ExperimentStatus::COMPLETED) << r.message;
  return cache.emplace(key, std::move(r)).first->second;
}

double Sigma2(const BlockAverage& a, const BlockAverage& b) {
  return 2.0 * std::hypot(a.standard_error, b.standard_error);
}

// ---------------------------------------------------------------------------
// Scene files

TEST(ExperimentScene, LoadsTheCiScenes) {
  for (const char* n : {"rod-drag-6mm-ci", "plate-6mm-ci", "broadside-cylinder-6mm-ci",
                        "broadside-square-6mm-ci", "broadside-half-cylinder-6mm-ci",
                        "rod-drag-6mm-full", "plate-6mm-full"}) {
    const ExperimentScene s = LoadExperimentScene(ScenePath(n));
    EXPECT_EQ(s.name, n);
    EXPECT_TRUE(s.bed.prepared());
    EXPECT_EQ(s.bed.medium.name, "plastic-6mm");
    EXPECT_EQ(s.text_hash.size(), 16u);
  }
}

ExperimentScene Parse(const std::string& text) {
  return ExperimentSceneFromToml(TomlDoc::FromString(text, "s.toml"));
}

const char* kGood = R"([experiment]
kind = "rod_drag"
[bed]
file = "x.grftbed"
[intruder]
shape = "box"
width_m = 0.012
length_m = 0.03
psi_deg = 45
depth_m = 0.02
[motion]
speed_m_s = 0.1
travel_m = 0.03
)";

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentScene, EveryKeyIsChecked) {
  const ExperimentScene s = Parse(kGood);
  EXPECT_EQ(s.kind, ExperimentKind::ROD_DRAG);
  EXPECT_DOUBLE_EQ(s.intruder.psi_deg, 45.0);
  EXPECT_DOUBLE_EQ(s.motion.AverageFrom(), 0.4 * 0.03);
  EXPECT_EQ(s.bed.file, "x.grftbed");

  std::string e = ErrorOf(std::string(kGood) + "speeed = 3\n");
  EXPECT_NE(e.find("s.toml:14: unknown key 'motion.speeed'"), std::string::npos) << e;
  e = ErrorOf(std::string(kGood) + "[runn]\n");
  EXPECT_NE(e.find("s.toml:14: unknown scene section 'runn'"), std::string::npos) << e;
  std::string t = kGood;
  t.replace(t.find("psi_deg = 45"), 12, "psi_deg = 95");
  e = ErrorOf(t);
  EXPECT_NE(e.find("s.toml:9: key 'intruder.psi_deg': 95 is outside [0, 90]"), std::string::npos) << e;
  t = kGood;
  t.replace(t.find("width_m = 0.012"), 15, "radius_m = 0.01");
  e = ErrorOf(t);
  EXPECT_NE(e.find("key 'intruder.radius_m': not used by intruder.shape = box"), std::string::npos)
      << e;
  t = kGood;
  t.replace(t.find("\"rod_drag\""), 10, "\"rod_dreg\"");
  e = ErrorOf(t);
  EXPECT_NE(e.find("'rod_dreg': allowed: rod_drag, plate_drag, broadside"), std::string::npos) << e;
  t = kGood;
  t.replace(t.find("file = \"x.grftbed\""), 18, "file = \"x.grftbed\"\nseed = 3");
  e = ErrorOf(t);
  EXPECT_NE(e.find("give either bed.file"), std::string::npos) << e;
}

TEST(ExperimentScene, SweptParameters) {
  ExperimentScene s = Parse(kGood);
  SetSweptParameter(&s, "psi_deg", 30);
  SetSweptParameter(&s, "depth_m", 0.03);
  SetSweptParameter(&s, "speed_m_s", 0.2);
  EXPECT_DOUBLE_EQ(GetSweptParameter(s, "psi_deg"), 30);
  EXPECT_DOUBLE_EQ(s.intruder.depth_m, 0.03);
  EXPECT_DOUBLE_EQ(s.motion.speed_m_s, 0.2);
  try {
    SetSweptParameter(&s, "alpha_deg", 30);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only a plate_drag scene has alpha_deg"), std::string::npos);
  }
  try {
    SetSweptParameter(&s, "psi_deg", -5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sweep psi_deg = -5 is outside [0, 90] deg"), std::string::npos)
        << e.what();
  }
  try {
    SetSweptParameter(&s, "width_m", 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: psi_deg, alpha_deg, depth_m, speed_m_s"),
              std::string::npos);
  }
}

// ---------------------------------------------------------------------------
// Force accounting

TEST(ExperimentForces, FacesSumToTotalAndNewtonsThirdLaw) {
  ExperimentScene sc = LoadExperimentScene(ScenePath("rod-drag-6mm-ci"));
  SetSweptParameter(&sc, "psi_deg", 40);  // sidewalls and both caps in contact
  PreparedExperiment prep = SetUpExperiment(sc, TestSetUp());
  EXPECT_GT(prep.removed_particles, 0);
  EXPECT_NEAR(prep.sim.time(), prep.start_time_s, 1e-12);
  prep.sim.Advance(400);  // moving: the surface velocity enters Eq. 29
  prep.sim.RecomputeForces();
  const RigidIntruder& body = *prep.body;
  ASSERT_GT(body.contacts(), 5);
  // Per-face and per-group sums equal the total (each contact has one face).
  Vec3 faces{};
  for (const Vec3& f : body.face_forces()) faces += f;
  const Vec3 tot = body.total_force();
  const Vec3 groups = body.GroupForce("side") + body.GroupForce("cap");
  const double scale = Norm(tot);
  ASSERT_GT(scale, 1e-3);
  EXPECT_LT(Norm(faces - tot), 1e-12 * scale);
  EXPECT_LT(Norm(groups - tot), 1e-12 * scale);
  EXPECT_GT(Norm(body.GroupForce("cap")), 1e-4 * scale);  // caps do take part
  // Newton's third law: the forces the body adds to the grains are exactly
  // minus the force on the body (same state, with and without the body).
  const Simulation without(prep.sim.scene(), prep.sim.particles(), prep.sim.options());
  Vec3 on_grains{};
  for (std::size_t i = 0; i < prep.sim.particles().size(); ++i)
    on_grains += prep.sim.particles().f[i] - without.particles().f[i];
  EXPECT_LT(Norm(on_grains + tot), 1e-9 * scale) << "grains " << on_grains.x << " body " << tot.x;
}

// ---------------------------------------------------------------------------
// Physics of Fig. 8B, 12-13 and 42 on the CI rod

TEST(ExperimentPhysics, RodDragGrowsLinearlyWithDepth) {
  // Fig. 8B: drag proportional to depth (granular hydrostatic pressure).
  const BlockAverage f1 = Cached("rod-drag-6mm-ci", "depth_m", 0.014).Get("F_perp_total_N");
  const BlockAverage f2 = Cached("rod-drag-6mm-ci").Get("F_perp_total_N");  // depth 0.022
  const BlockAverage f3 = Cached("rod-drag-6mm-ci", "depth_m", 0.030).Get("F_perp_total_N");
  EXPECT_GT(f2.mean, f1.mean + Sigma2(f1, f2));
  EXPECT_GT(f3.mean, f2.mean + Sigma2(f2, f3));
  // Linear: the middle point lies on the line through the outer two within
  // 10 % of its value plus 2σ (the mean of f1 and f3 has error ½√(σ1²+σ3²)).
  const double mid = 0.5 * (f1.mean + f3.mean);
  const double tol = 0.10 * f2.mean + 2.0 * std::hypot(f2.standard_error,
                                                       0.5 * std::hypot(f1.standard_error, f3.standard_error));
  EXPECT_NEAR(f2.mean, mid, tol) << f1.mean << " " << f2.mean << " " << f3.mean;
  // ... and proportional: the line's value at the surface, F(0) = F(2.2 cm)
  // − slope · 2.2 cm, is zero within 10 % of F(2.2 cm) plus 2σ of F(0)
  // (σ² = σ2² + (2.2/1.6)² (σ1² + σ3²)).
  const double slope = (f3.mean - f1.mean) / 0.016;
  const double intercept = f2.mean - slope * 0.022;
  const double k = 0.022 / 0.016;
  const double sd0 = std::sqrt(f2.standard_error * f2.standard_error +
                               k * k * (f1.standard_error * f1.standard_error +
                                        f3.standard_error * f3.standard_error));
  EXPECT_LT(std::fabs(intercept), 0.10 * f2.mean + 2.0 * sd0) << "F(0) = " << intercept;
}

TEST(ExperimentPhysics, RodDragNearlyIndependentOfSpeed) {
  // Fig. 8B / Sec. 2.3.1: over 0-40 cm/s the force changed by ~10 %.
  const BlockAverage a = Cached("rod-drag-6mm-ci").Get("F_perp_total_N");  // 10 cm/s
  const BlockAverage b = Cached("rod-drag-6mm-ci", "speed_m_s", 0.3).Get("F_perp_total_N");
  EXPECT_NEAR(b.mean, a.mean, 0.10 * a.mean + Sigma2(a, b)) << a.mean << " vs " << b.mean;
}

TEST(ExperimentPhysics, PerpRisesAndParFallsWithPsi) {
  // Fig. 12-13 (sidewalls): beyond ~20° F⊥ rises towards its plateau and F∥ falls.
  const ExperimentResult& r20 = Cached("rod-drag-6mm-ci", "psi_deg", 20);
  const ExperimentResult& r60 = Cached("rod-drag-6mm-ci", "psi_deg", 60);
  const ExperimentResult& r90 = Cached("rod-drag-6mm-ci");
  const BlockAverage p20 = r20.Get("F_perp_side_N"), p60 = r60.Get("F_perp_side_N"),
                     p90 = r90.Get("F_perp_side_N");
  const BlockAverage q20 = r20.Get("F_par_side_N"), q60 = r60.Get("F_par_side_N"),
                     q90 = r90.Get("F_par_side_N");
  EXPECT_GT(p60.mean, p20.mean + Sigma2(p20, p60));
  EXPECT_GT(p90.mean, p20.mean + Sigma2(p20, p90));
  // The CI rod is only 5 grains long: its F∥ does not fall measurably from
  // 20° to 60° (0.08-0.10 N at both, ±0.006-0.008, with bed preparation v2)
  // and falls to ~0 at 90°. The fall beyond ~20° of Fig. 13 is resolved by
  // the full-size table (FullSizeRodTableShowsFig13Trends).
  EXPECT_GT(q20.mean, q90.mean + Sigma2(q20, q90));
  EXPECT_GT(q60.mean, q90.mean + Sigma2(q60, q90));
  // At ψ = 90° the rod is symmetric about its direction of motion: F∥ ≈ 0.
  EXPECT_LT(std::fabs(q90.mean), 0.1 * p90.mean + 2.0 * q90.standard_error);
}

// The committed full-size table (data/dem/plastic-6mm-rod-drag.csv, a
// 1.6 cm x 7 cm rod in 8421 grains, its provenance in the metadata): the
// sidewall F⊥ rises with ψ and F∥ falls beyond its maximum near 20-30°
// (Fig. 12-13). Each step is checked against 2σ of the two rows.
TEST(ExperimentPhysics, FullSizeRodTableShowsFig13Trends) {
  const Table t = ReadCsv(std::string(GRFT_SOURCE_DIR) + "/data/dem/plastic-6mm-rod-drag.csv");
  const auto& psi = t.Column("psi_deg");
  const auto& fp = t.Column("F_perp_N");
  const auto& fq = t.Column("F_par_N");
  const auto& sp = t.Column("F_perp_std_N");
  const auto& sq = t.Column("F_par_std_N");
  ASSERT_GE(psi.size(), 10u);
  std::size_t imax = 0;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (fq[i] > fq[imax]) imax = i;
  EXPECT_GE(psi[imax], 10.0);
  EXPECT_LE(psi[imax], 40.0);
  for (std::size_t i = 1; i < psi.size(); ++i) {
    const double ep = 2.0 * std::hypot(sp[i], sp[i - 1]), eq = 2.0 * std::hypot(sq[i], sq[i - 1]);
    EXPECT_GT(fp[i], fp[i - 1] - ep) << "F_perp at psi = " << psi[i];
    if (psi[i - 1] >= 30.0) {
      EXPECT_LT(fq[i], fq[i - 1] + eq) << "F_par at psi = " << psi[i];
    }
  }
  // The fall from the maximum to 90° is large and significant.
  EXPECT_GT(fq[imax], fq.back() + 10.0 * std::hypot(sq[imax], sq.back()));
  EXPECT_GT(fp.back(), 1.5 * fp[1]);  // F⊥(90°) well above F⊥(10°)
}

TEST(ExperimentPhysics, LiftUpOnCylinderDownOnHalfCylinder) {
  // Fig. 42: F_z > 0 on a cylinder, F_z < 0 on a half-cylinder flat side down.
  const BlockAverage cyl = Cached("broadside-cylinder-6mm-ci").Get("lift_N");
  const BlockAverage half = Cached("broadside-half-cylinder-6mm-ci").Get("lift_N");
  EXPECT_GT(cyl.mean, 2.0 * cyl.standard_error) << cyl.mean << " +- " << cyl.standard_error;
  EXPECT_LT(half.mean, -2.0 * half.standard_error) << half.mean << " +- " << half.standard_error;
  EXPECT_GT(Cached("broadside-cylinder-6mm-ci").Get("drag_N").mean, 0.0);
}

TEST(ExperimentPhysics, PlateStressesAreCompressiveWithTheRightShearSign) {
  // Fig. 44: σ > 0 on the leading face; μ_peff = τ/σ < 0 for small α (grains
  // slide back along a plate looking down), > 0 for large α.
  const ExperimentResult& lo = Cached("plate-6mm-ci", "alpha_deg", 20);
  const ExperimentResult& hi = Cached("plate-6mm-ci", "alpha_deg", 150);
  EXPECT_GT(lo.Get("sigma_Pa").mean, 0.0);
  EXPECT_GT(hi.Get("sigma_Pa").mean, 0.0);
  EXPECT_LT(lo.Get("mu_peff").mean, -2.0 * lo.Get("mu_peff").standard_error);
  EXPECT_GT(hi.Get("mu_peff").mean, 2.0 * hi.Get("mu_peff").standard_error);
  // Coulomb bound: each face contact's friction is at most μ_body times its
  // normal force and its normal is the face normal, so |τ| <= μ_body σ holds
  // exactly for the sums and means; near α = 0 and α > 135° grains slide
  // along the face and μ_peff is close to ∓μ_body (Fig. 44B).
  const double mu = LoadExperimentScene(ScenePath("plate-6mm-ci")).bed.medium.mu_body;
  for (const ExperimentResult* r : {&lo, &hi})
    EXPECT_LE(std::fabs(r->Get("tau_Pa").mean), mu * r->Get("sigma_Pa").mean * (1 + 1e-9));
  EXPECT_NEAR(hi.Get("mu_peff").mean, mu, 0.05 + 2.0 * hi.Get("mu_peff").standard_error);
  // Lab traction of the leading face: f_x = −σ sin α + τ cos α (docs/lift.md).
  const double a = 20.0 * M_PI / 180.0;
  EXPECT_NEAR(lo.Get("f_x_Pa").mean,
              -lo.Get("sigma_Pa").mean * std::sin(a) + lo.Get("tau_Pa").mean * std::cos(a),
              1e-9 * lo.Get("sigma_Pa").mean);
}

}  // namespace
}  // namespace grft::dem
