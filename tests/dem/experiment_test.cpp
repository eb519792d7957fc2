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
  EXPECT_NE(e.find("s.toml:14: unknown key 'runn'; did you mean 'run'?"), std::string::npos) << e;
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
  EXPECT_NE(e.find("s.toml:2: key 'experiment.kind': 'rod_dreg': allowed: rod_drag | plate_drag | "
                   "broadside | plate_intrusion"),
            std::string::npos)
      << e;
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
    EXPECT_NE(std::string(e.what()).find("sweep parameter = 'width_m': allowed: psi_deg | alpha_deg | "
                                         "depth_m | speed_m_s | beta_deg | gamma_deg"),
              std::string::npos)
        << e.what();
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

// ---------------------------------------------------------------------------
// plate_intrusion (Li, Zhang & Goldman 2013): conventions and geometry

constexpr double kPi = 3.14159265358979323846;

Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

void ExpectVecNear(Vec3 a, Vec3 b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

ExperimentScene IntrusionScene(double beta, double gamma) {
  ExperimentScene sc = LoadExperimentScene(ScenePath("plate-intrusion-6mm-ci"));
  SetSweptParameter(&sc, "beta_deg", beta);
  SetSweptParameter(&sc, "gamma_deg", gamma);
  return sc;
}

TEST(PlateIntrusion, LoadsItsScenes) {
  for (const char* n : {"plate-intrusion-6mm-ci", "plate-intrusion-6mm-full"}) {
    const ExperimentScene s = LoadExperimentScene(ScenePath(n));
    EXPECT_EQ(s.kind, ExperimentKind::PLATE_INTRUSION);
    EXPECT_EQ(ExperimentKindToString(s.kind), "plate_intrusion");
    EXPECT_EQ(s.intruder.shape, "plate");
    EXPECT_EQ(s.name, n);
    EXPECT_EQ(s.bed.medium.name, "plastic-6mm");
  }
  // The CI scene shares the CI plate's bed (one cache entry).
  EXPECT_EQ(LoadExperimentScene(ScenePath("plate-intrusion-6mm-ci")).bed.CacheKey(),
            LoadExperimentScene(ScenePath("plate-6mm-ci")).bed.CacheKey());
  // Every (beta, gamma) of the map fits the full scene's bed.
  ExperimentScene full = LoadExperimentScene(ScenePath("plate-intrusion-6mm-full"));
  for (double b = -60; b <= 90; b += 30)
    for (double g = -90; g <= 90; g += 45) {
      SetSweptParameter(&full, "beta_deg", b);
      SetSweptParameter(&full, "gamma_deg", g);
      std::string err;
      EXPECT_TRUE(full.IsValid(&err)) << b << " " << g << ": " << err;
    }
}

TEST(PlateIntrusion, TangentVelocityAndStartFollowTheConventions) {
  const double lx = 0.10, ly = 0.07, surface = 0.063;
  for (double beta : {-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0})
    for (double gamma : {-90.0, -45.0, 0.0, 45.0, 90.0}) {
      const ExperimentScene sc = IntrusionScene(beta, gamma);
      const PlateIntrusionPath g = PlateIntrusionGeometry(sc, surface, lx, ly);
      const std::string at = "beta " + FormatNumber(beta) + " gamma " + FormatNumber(gamma);
      const double b = beta * kPi / 180, c = gamma * kPi / 180;
      ExpectVecNear(g.tangent, {std::cos(b), 0, std::sin(b)}, 1e-15, at + " tangent");
      ExpectVecNear(g.normal, {-std::sin(b), 0, std::cos(b)}, 1e-15, at + " normal");
      ExpectVecNear(g.direction, {std::cos(c), 0, -std::sin(c)}, 1e-15, at + " direction");
      ExpectVecNear(g.velocity_m_s, 0.10 * g.direction, 1e-15, at + " velocity");
      // The centre passes through depth_m at the middle of the window.
      EXPECT_DOUBLE_EQ(g.mid_window_travel_m, 0.5 * (0.008 + 0.02)) << at;
      EXPECT_NEAR(g.DepthAt(g.mid_window_travel_m), 0.025, 1e-15) << at;
      EXPECT_NEAR(surface - (g.start_centre_m.z + g.mid_window_travel_m * g.direction.z), 0.025,
                  1e-15) << at;
      // Centred in y, the horizontal path centred in x, the end after travel_m.
      EXPECT_DOUBLE_EQ(g.start_centre_m.y, 0.5 * ly) << at;
      EXPECT_NEAR(0.5 * (g.start_centre_m.x + g.end_centre_m.x), 0.5 * lx, 1e-15) << at;
      ExpectVecNear(g.end_centre_m - g.start_centre_m, 0.02 * g.direction, 1e-15, at + " path");
      // Lab extent: l along t, w along y, thickness along n.
      EXPECT_NEAR(g.half_extent_m.x, 0.01 * std::fabs(std::cos(b)) + 0.0003 * std::fabs(std::sin(b)),
                  1e-15) << at;
      EXPECT_NEAR(g.half_extent_m.z, 0.01 * std::fabs(std::sin(b)) + 0.0003 * std::fabs(std::cos(b)),
                  1e-15) << at;
      EXPECT_NEAR(g.half_extent_m.y, 0.01, 1e-15) << at;
    }
  // The named cases: β > 0 lifts the +x end; γ = 90° is straight down,
  // −90° straight up, 0 along +x.
  const PlateIntrusionPath up = PlateIntrusionGeometry(IntrusionScene(30, -90), surface, lx, ly);
  EXPECT_GT(up.tangent.z, 0.0);
  ExpectVecNear(up.direction, {0, 0, 1}, 1e-15, "gamma -90");
  EXPECT_GT(up.DepthAt(0.0), up.DepthAt(0.02));  // rises: the depth falls
  const PlateIntrusionPath down = PlateIntrusionGeometry(IntrusionScene(30, 90), surface, lx, ly);
  ExpectVecNear(down.direction, {0, 0, -1}, 1e-15, "gamma 90");
  EXPECT_LT(down.DepthAt(0.0), down.DepthAt(0.02));
  ExpectVecNear(PlateIntrusionGeometry(IntrusionScene(0, 0), surface, lx, ly).direction, {1, 0, 0},
                1e-15, "gamma 0");
}

TEST(PlateIntrusion, MirrorImagesOfTheGeometry) {
  const double lx = 0.10, ly = 0.07, surface = 0.063;
  for (double beta : {15.0, 30.0, 60.0, 90.0})
    for (double gamma : {-90.0, 90.0}) {
      // β → −β with vertical motion: the plate's mirror image in the vertical
      // plane x = lx/2 through its path (same centre, tangent (−t_x, t_z)
      // up to orientation, same extent).
      const PlateIntrusionPath a = PlateIntrusionGeometry(IntrusionScene(beta, gamma), surface, lx, ly);
      const PlateIntrusionPath m = PlateIntrusionGeometry(IntrusionScene(-beta, gamma), surface, lx, ly);
      ExpectVecNear(m.start_centre_m, a.start_centre_m, 1e-15, "mirror start");
      EXPECT_NEAR(a.start_centre_m.x, 0.5 * lx, 1e-15);
      ExpectVecNear(m.tangent, {a.tangent.x, 0, -a.tangent.z}, 1e-15, "mirror tangent");
      ExpectVecNear(m.half_extent_m, a.half_extent_m, 1e-15, "mirror extent");
      ExpectVecNear(m.velocity_m_s, a.velocity_m_s, 1e-15, "mirror velocity");
    }
  for (double gamma : {30.0, 45.0, 90.0}) {
    // γ → −γ: the vertical velocity flips, the horizontal one stays, and the
    // two paths cross the target depth at the same travel (mirror images in
    // the plane z = surface − depth_m).
    const PlateIntrusionPath a = PlateIntrusionGeometry(IntrusionScene(20, gamma), surface, lx, ly);
    const PlateIntrusionPath m = PlateIntrusionGeometry(IntrusionScene(20, -gamma), surface, lx, ly);
    ExpectVecNear(m.direction, {a.direction.x, 0, -a.direction.z}, 1e-15, "gamma mirror");
    const double zt = surface - 0.025;
    EXPECT_NEAR(m.start_centre_m.z - zt, -(a.start_centre_m.z - zt), 1e-15);
    EXPECT_NEAR(m.end_centre_m.z - zt, -(a.end_centre_m.z - zt), 1e-15);
    EXPECT_DOUBLE_EQ(m.start_centre_m.x, a.start_centre_m.x);
  }
}

TEST(PlateIntrusion, SetUpPlacesThePlateAndItsVelocity) {
  // The set-up alone (the body held during the relaxation; no motion run).
  for (const auto& [beta, gamma] : std::vector<std::pair<double, double>>{{30, 45}, {-60, -90}}) {
    const ExperimentScene sc = IntrusionScene(beta, gamma);
    PreparedExperiment prep = SetUpExperiment(sc, TestSetUp());
    const Pose& p = prep.body->pose();
    const PlateIntrusionPath g = PlateIntrusionGeometry(sc, prep.surface_z_m, prep.sim.scene().box_m.x,
                                                        prep.sim.scene().box_m.y);
    ExpectVecNear(p.origin, g.start_centre_m, 1e-12, "origin");
    ExpectVecNear(p.ex, g.normal, 1e-15, "body x = n");
    ExpectVecNear(p.ey, g.tangent, 1e-15, "body y = t (the length l)");
    ExpectVecNear(p.ez, {0, 1, 0}, 1e-15, "body z = lab y (the width w)");
    ExpectVecNear(Cross(p.ex, p.ey), p.ez, 1e-15, "right-handed");
    ExpectVecNear(prep.body->motion().velocity_m_s, g.velocity_m_s, 1e-15, "velocity");
    EXPECT_NEAR(prep.sim.time(), prep.start_time_s, 1e-12);
    // Once moving, the body goes along v.
    prep.sim.Advance(50);
    ExpectVecNear(prep.body->velocity(), g.velocity_m_s, 1e-12, "moving");
    ExpectVecNear(prep.body->pose().origin - g.start_centre_m,
                  (prep.sim.time() - prep.start_time_s) * g.velocity_m_s, 1e-9, "displacement");
    // The plate is as specified: l along t, w across.
    const Shape& shape = prep.body->shape();
    EXPECT_DOUBLE_EQ(2 * shape.half_length_m, sc.intruder.length_m);
    EXPECT_DOUBLE_EQ(2 * shape.hz_m, sc.intruder.width_m);
    EXPECT_DOUBLE_EQ(2 * shape.hx_m, sc.intruder.thickness_m);
  }
}

TEST(PlateIntrusion, BadScenesNameTheirKeys) {
  auto err_of = [](const ExperimentScene& s) {
    std::string e;
    EXPECT_FALSE(s.IsValid(&e));
    return e;
  };
  ExperimentScene sc = IntrusionScene(0, 90);
  sc.motion.travel_m = 0.2;  // leaves the 10 cm bed
  sc.motion.average_from_m = 0.05;
  std::string e = err_of(sc);
  EXPECT_NE(e.find("motion.travel_m"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  sc = IntrusionScene(0, 0);
  sc.motion.travel_m = 0.2;
  sc.motion.average_from_m = 0.05;
  e = err_of(sc);
  EXPECT_NE(e.find("end walls"), std::string::npos) << e;
  EXPECT_NE(e.find("motion.travel_m"), std::string::npos) << e;
  sc = IntrusionScene(90, 90);
  sc.intruder.depth_m = 0.008;  // a vertical plate's top would stick out
  e = err_of(sc);
  EXPECT_NE(e.find("above the bed surface"), std::string::npos) << e;
  EXPECT_NE(e.find("intruder.depth_m"), std::string::npos) << e;
  sc = IntrusionScene(90, -90);
  sc.intruder.depth_m = 0.045;  // pulled up from near the floor
  e = err_of(sc);
  EXPECT_NE(e.find("floor"), std::string::npos) << e;
  sc = IntrusionScene(0, 90);
  sc.intruder.beta_deg = 100;
  e = err_of(sc);
  EXPECT_NE(e.find("intruder.beta_deg = 100 is outside [-90, 90]"), std::string::npos) << e;
  // Sweeps: beta_deg, gamma_deg only for plate_intrusion, within [-90, 90].
  ExperimentScene rod = LoadExperimentScene(ScenePath("rod-drag-6mm-ci"));
  for (const char* k : {"beta_deg", "gamma_deg"}) {
    try {
      SetSweptParameter(&rod, k, 0);
      ADD_FAILURE() << k;
    } catch (const Error& x) {
      EXPECT_NE(std::string(x.what()).find(std::string("only a plate_intrusion scene has ") + k),
                std::string::npos) << x.what();
    }
    try {
      SetSweptParameter(&sc, k, -91);
      ADD_FAILURE() << k;
    } catch (const Error& x) {
      EXPECT_NE(std::string(x.what()).find(std::string("sweep ") + k + " = -91 is outside [-90, 90] deg"),
                std::string::npos) << x.what();
    }
  }
  EXPECT_FALSE(KindHasParameter(ExperimentKind::PLATE_INTRUSION, "alpha_deg"));
  EXPECT_TRUE(KindHasParameter(ExperimentKind::PLATE_INTRUSION, "gamma_deg"));
  // In a scene file: gamma_deg on a rod scene, beta_deg out of range.
  e = ErrorOf(std::string(kGood) + "gamma_deg = 30\n");
  EXPECT_NE(e.find("s.toml:14: key 'motion.gamma_deg': only a plate_intrusion scene has it "
                   "(this is rod_drag)"), std::string::npos) << e;
  const std::string plate = R"([experiment]
kind = "plate_intrusion"
[bed]
file = "x.grftbed"
[intruder]
shape = "plate"
width_m = 0.02
length_m = 0.02
thickness_m = 0.0006
beta_deg = 95
depth_m = 0.02
[motion]
speed_m_s = 0.1
gamma_deg = 0
travel_m = 0.02
)";
  e = ErrorOf(plate);
  EXPECT_NE(e.find("s.toml:10: key 'intruder.beta_deg': 95 is outside [-90, 90]"), std::string::npos) << e;
  std::string t = plate;
  t.replace(t.find("gamma_deg = 0\n"), 14, "");
  t.replace(t.find("beta_deg = 95"), 13, "beta_deg = 30");
  e = ErrorOf(t);
  EXPECT_NE(e.find("motion.gamma_deg"), std::string::npos) << e;
  t = plate;
  t.replace(t.find("beta_deg = 95"), 13, "alpha_deg = 30");
  e = ErrorOf(t);
  EXPECT_NE(e.find("intruder.alpha_deg"), std::string::npos) << e;
}

// Li's signs on the CI plate (each check is beyond 2σ of its block
// standard errors): pushed straight down a horizontal plate feels α_z > 0
// and almost no α_x; a vertical plate dragged along +x feels α_x > 0
// (resisting); pulled straight up a horizontal plate feels α_z < 0, weaker
// than pushing down (Li 2013, Fig. 2: α_z(0, −90°) ≈ −0.3 α_z(0, 90°)
// generic; our CI plate gives ≈ −0.23).
TEST(PlateIntrusion, LiSignConventionsOnTheCiPlate) {
  const ExperimentResult& down = Cached("plate-intrusion-6mm-ci", "beta_deg", 0);  // γ = 90
  const BlockAverage az = down.Get("alpha_z_N_m3"), ax = down.Get("alpha_x_N_m3");
  EXPECT_GT(az.mean, 2.0 * az.standard_error) << az.mean;
  EXPECT_LT(std::fabs(ax.mean), 0.1 * az.mean + 2.0 * ax.standard_error) << ax.mean << " vs " << az.mean;

  const ExperimentScene s = IntrusionScene(90, 0);
  const ExperimentResult drag = RunExperiment(s, TestSetUp(), {});
  ASSERT_EQ(drag.status, ExperimentStatus::COMPLETED);
  const BlockAverage dx = drag.Get("alpha_x_N_m3");
  EXPECT_GT(dx.mean, 2.0 * dx.standard_error) << dx.mean;
  EXPECT_LT(drag.Get("F_x_N").mean, 0.0);  // the grains push back against +x
  // Horizontal motion: the depth is constant, so α = F / (A depth) exactly.
  const double A = s.intruder.length_m * s.intruder.width_m;
  EXPECT_NEAR(drag.Get("depth_m").mean, s.intruder.depth_m, 1e-12);
  EXPECT_NEAR(dx.mean, -drag.Get("F_x_N").mean / (A * s.intruder.depth_m), 1e-9 * dx.mean);
  EXPECT_NEAR(drag.Get("alpha_z_N_m3").mean, drag.Get("F_z_N").mean / (A * s.intruder.depth_m),
              1e-9 * dx.mean);

  const ExperimentResult up = RunExperiment(IntrusionScene(0, -90), TestSetUp(), {});
  ASSERT_EQ(up.status, ExperimentStatus::COMPLETED);
  const BlockAverage uz = up.Get("alpha_z_N_m3");
  EXPECT_LT(uz.mean, -2.0 * uz.standard_error) << uz.mean;
  EXPECT_LT(std::fabs(uz.mean), az.mean - Sigma2(uz, az)) << uz.mean << " vs " << az.mean;
  // Vertical motion: the per-sample depth moves with the plate; its window
  // mean is near depth_m (the centre passes it at the window's middle).
  EXPECT_NEAR(up.Get("depth_m").mean, 0.025, 0.002);
  EXPECT_NEAR(down.Get("depth_m").mean, 0.025, 0.002);
}

// The committed map (data/dem/plastic-6mm-plate-intrusion.csv: the full
// scene, β = −60..90° × γ = −90..90°): Li's signs and the mirror symmetries
// of vertical motion, between independent runs (15 % of the pair's mean:
// the run-to-run spread, larger than the block errors).
TEST(PlateIntrusion, FullSizeMapHasLisSignsAndMirrorSymmetry) {
  const Table t = ReadCsv(std::string(GRFT_SOURCE_DIR) + "/data/dem/plastic-6mm-plate-intrusion.csv");
  ASSERT_EQ(t.rows(), 30u);
  EXPECT_EQ(t.columns()[0], "beta_deg");
  EXPECT_EQ(t.columns()[1], "gamma_deg");
  EXPECT_EQ(t.Meta("kind"), "plate_intrusion");
  std::map<std::pair<int, int>, std::pair<double, double>> a;  // (β, γ) → (α_x, α_z)
  for (std::size_t r = 0; r < t.rows(); ++r)
    a[{static_cast<int>(t.Column("beta_deg")[r]), static_cast<int>(t.Column("gamma_deg")[r])}] = {
        t.Column("alpha_x_N_m3")[r], t.Column("alpha_z_N_m3")[r]};
  const double zeta = a.at({0, 90}).second;
  ASSERT_GT(zeta, 0.0);
  for (const auto& [k, v] : a) {
    EXPECT_LE(v.second, zeta) << k.first << " " << k.second;  // pushing a flat plate down: the largest α_z
    if (k.second == -90) {
      EXPECT_LT(v.second, 0.0) << k.first;  // pulling up: pulled down
    }
    if (k.second == 0) {
      EXPECT_GT(v.first, 0.0) << k.first;  // dragging along +x: resisted
    }
  }
  for (int g : {-90, 90}) {
    EXPECT_LT(std::fabs(a.at({0, g}).first), 0.05 * zeta);
    EXPECT_LT(std::fabs(a.at({90, g}).first), 0.05 * zeta);
    for (int b : {30, 60}) {
      const auto p = a.at({b, g}), m = a.at({-b, g});
      EXPECT_NEAR(p.second, m.second, 0.15 * 0.5 * std::fabs(p.second + m.second)) << b << " " << g;
      EXPECT_NEAR(p.first, -m.first, 0.15 * 0.5 * std::fabs(p.first - m.first)) << b << " " << g;
    }
  }
}

}  // namespace
}  // namespace grft::dem
