// Rigid intruders (intruder.hpp): exact signed distances, face labels, the
// Eq. 29 force between a plate and one particle written out by hand,
// per-face sums, Newton's third law, prescribed and free motion.
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;
constexpr double kPi = std::numbers::pi;

Vec3 RandomPoint(std::mt19937_64& rng, double s) {
  std::uniform_real_distribution<double> u(-s, s);
  return {u(rng), u(rng), u(rng)};
}

// Properties of an exact signed distance, checked independently of the
// formula: |∇d| = 1 with ∇d = the returned normal (central differences), and
// for outside points p − d n is on the surface (d = 0 there).
void CheckExactDistance(const Shape& s, double scale, int samples) {
  std::mt19937_64 rng(3);
  const double h = 1e-7 * scale;
  int checked = 0;
  for (int k = 0; k < samples; ++k) {
    const Vec3 p = RandomPoint(rng, scale);
    Vec3 n;
    int face = -1;
    const double d = SignedDistance(s, p, &n, &face);
    ASSERT_GE(face, 0);
    ASSERT_LT(face, s.FaceCount());
    EXPECT_NEAR(Norm(n), 1.0, 1e-12);
    Vec3 tmp;
    int f2;
    bool smooth = true;
    double comp[3];
    for (int a = 0; a < 3; ++a) {
      Vec3 e{};
      (a == 0 ? e.x : a == 1 ? e.y : e.z) = h;
      const double dp = SignedDistance(s, p + e, &tmp, &f2);
      const double dm = SignedDistance(s, p - e, &tmp, &f2);
      comp[a] = (dp - dm) / (2 * h);
      // Inside, the distance has ridges (medial axis); skip points near one.
      if (std::abs(dp + dm - 2 * d) > 1e-6 * h) smooth = false;
    }
    const Vec3 g{comp[0], comp[1], comp[2]};
    if (!smooth) continue;
    ++checked;
    EXPECT_NEAR(g.x, n.x, 1e-6);
    EXPECT_NEAR(g.y, n.y, 1e-6);
    EXPECT_NEAR(g.z, n.z, 1e-6);
    if (d > 0) {
      const double ds = SignedDistance(s, p - d * n, &tmp, &f2);
      EXPECT_NEAR(ds, 0.0, 1e-12 * scale);
    }
  }
  EXPECT_GT(checked, samples / 2);
}

TEST(DemIntruder, SignedDistancesAreExact) {
  CheckExactDistance(Shape::Box(0.01, 0.02, 0.005), 0.04, 2000);
  CheckExactDistance(Shape::Cylinder(0.008, 0.02), 0.04, 2000);
  CheckExactDistance(Shape::Plate(0.001, 0.03, 0.02), 0.05, 2000);
  CheckExactDistance(Shape::Sphere(0.01), 0.03, 500);
  CheckExactDistance(Shape::Prism({{0, -0.01}, {0.02, 0}, {0, 0.01}, {-0.005, 0}}, 0.015), 0.04, 2000);
  CheckExactDistance(Shape::HalfCylinder(0.01, 0.02, 24), 0.04, 2000);
}

// A rectangle prism and a box are two code paths for the same body.
TEST(DemIntruder, RectanglePrismEqualsBox) {
  const Shape box = Shape::Box(0.01, 0.02, 0.005);
  const Shape prism =
      Shape::Prism({{-0.01, -0.005}, {0.01, -0.005}, {0.01, 0.005}, {-0.01, 0.005}}, 0.02);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p = RandomPoint(rng, 0.04);
    Vec3 n1, n2;
    int f1, f2;
    const double d1 = SignedDistance(box, p, &n1, &f1);
    const double d2 = SignedDistance(prism, p, &n2, &f2);
    EXPECT_NEAR(d1, d2, 1e-15);
    if (d1 > 1e-6) {
      EXPECT_NEAR(Norm(n1 - n2), 0.0, 1e-12);
    }
  }
}

// A many-sided half-cylinder tends to the analytic half-cylinder: outside the
// arc its distance is |q| − r up to the polygon's sagitta r(1 − cos(π/2n)).
TEST(DemIntruder, HalfCylinderApproachesTheArc) {
  const double r = 0.01;
  const int n = 48;
  const Shape s = Shape::HalfCylinder(r, 0.05, n);
  const double sagitta = r * (1 - std::cos(kPi / (2 * n)));
  for (int k = 1; k < 36; ++k) {
    const double t = kPi * k / 36.0;
    const double rho = 1.3 * r;
    Vec3 nrm;
    int face;
    const double d = SignedDistance(s, {rho * std::cos(t), 0.0, rho * std::sin(t)}, &nrm, &face);
    EXPECT_NEAR(d, rho - r, sagitta + 1e-15) << "theta = " << t;
    EXPECT_LT(face, n);  // an arc face, not the flat side
  }
  // Below the flat side (z < 0, |x| < r) the nearest face is the flat one.
  Vec3 nrm;
  int face;
  EXPECT_NEAR(SignedDistance(s, {0.002, 0.0, -0.003}, &nrm, &face), 0.003, 1e-15);
  EXPECT_EQ(face, n);
  EXPECT_NEAR(nrm.z, -1.0, 1e-15);
  EXPECT_NEAR(s.Volume(), 0.5 * kPi * r * r * 0.1, 0.5 * kPi * r * r * 0.1 * 2e-3);
}

TEST(DemIntruder, FaceLabelsOfARod) {
  const Shape s = Shape::Box(0.005, 0.02, 0.005);
  const auto names = s.FaceNames();
  const auto groups = s.FaceGroups();
  auto face_at = [&](Vec3 p) {
    Vec3 n;
    int f;
    SignedDistance(s, p, &n, &f);
    return names[static_cast<std::size_t>(f)];
  };
  EXPECT_EQ(face_at({0.006, 0.0, 0.0}), "x+");
  EXPECT_EQ(face_at({-0.006, 0.001, 0.0}), "x-");
  EXPECT_EQ(face_at({0.0, 0.0, 0.007}), "z+");
  EXPECT_EQ(face_at({0.001, -0.0205, 0.0}), "cap-");
  EXPECT_EQ(face_at({0.0, 0.021, 0.001}), "cap+");
  EXPECT_EQ(groups[4], "cap");
  EXPECT_EQ(groups[0], "side");
  const auto areas = s.FaceAreas();
  EXPECT_NEAR(areas[0], 0.01 * 0.04, 1e-15);
  EXPECT_NEAR(areas[4], 0.01 * 0.01, 1e-15);
}

TEST(DemIntruder, PoseRoundTripsAndYawSetsTheRodAngle) {
  const double psi = 30.0 * kPi / 180.0;
  const Pose q = Pose::FromYawPitch({0.1, 0.2, 0.3}, psi - kPi / 2, 0.4);
  EXPECT_NEAR(Dot(q.ex, q.ey), 0.0, 1e-15);
  EXPECT_NEAR(Dot(q.ex, q.ez), 0.0, 1e-15);
  EXPECT_NEAR(Norm(q.ey - Vec3{std::cos(psi), std::sin(psi), 0.0}), 0.0, 1e-15);
  const Vec3 p{0.01, -0.02, 0.03};
  EXPECT_NEAR(Norm(q.ToBody(q.ToLab(p)) - p), 0.0, 1e-15);
  // Right-handed: ex × ey = ez.
  const Vec3 c{q.ex.y * q.ey.z - q.ex.z * q.ey.y, q.ex.z * q.ey.x - q.ex.x * q.ey.z,
               q.ex.x * q.ey.y - q.ex.y * q.ey.x};
  EXPECT_NEAR(Norm(c - q.ez), 0.0, 1e-15);
}

TEST(DemIntruder, BadShapesAndMotionsAreRefused) {
  std::string err;
  EXPECT_FALSE(Shape::Cylinder(-0.01, 0.02).IsValid(&err));
  EXPECT_EQ(err, "shape cylinder: radius = -0.01 m must be > 0");
  EXPECT_FALSE(Shape::Prism({{0, 0}, {0, 0.01}, {0.01, 0}}, 0.01).IsValid(&err));  // clockwise
  EXPECT_NE(err.find("clockwise"), std::string::npos) << err;
  EXPECT_FALSE(Shape::Prism({{0, 0}, {0.01, 0}}, 0.01).IsValid(&err));
  EXPECT_EQ(err, "shape prism: the polygon has 2 vertices; at least 3 are needed");
  Motion m;
  m.kind = Motion::Kind::FREE;
  EXPECT_FALSE(m.IsValid(&err));
  EXPECT_EQ(err, "motion: a free body needs mass > 0 (got 0 kg)");
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  try {
    RigidIntruder body(Shape::Sphere(0.0), Pose{}, Motion{}, med.ParticleBody(), "ball");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "ball: shape sphere: radius = 0 m must be > 0");
  }
}

// A plate moving into one resting particle: the force is Eq. 29 written
// out here by hand, F_n = k δ^{3/2} − G_n v_n δ^{1/2} along the face normal
// and Coulomb μ F_n against the sliding, on the particle, and exactly the
// opposite on the plate's front face.
TEST(DemIntruder, PlateOnOneParticleFeelsEq29) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(med);
  const double r = sc.species[0].radius_m;
  const double delta = 1e-4;
  // Plate: thin along body x, its front face (x+) at x = 0, moving +x at
  // 0.1 m/s and sliding along +z at 0.5 m/s relative to the particle.
  const double ht = 0.001;
  const Pose pose = Pose::FromYawPitch({-ht, 0.0, 0.0}, 0.0, 0.0);
  Motion mo;
  mo.kind = Motion::Kind::PRESCRIBED;
  mo.velocity_m_s = {0.1, 0.0, 0.5};
  ContactParams cp = med.ParticleBody();
  auto body = std::make_shared<RigidIntruder>(Shape::Plate(ht, 0.02, 0.02), pose, mo, cp, "plate");
  Particles p;
  p.Add({r - delta, 0.0, 0.0}, {0, 0, 0}, 0);
  EngineOptions eo;
  eo.dt_s = 1e-6;
  Simulation sim(sc, p, eo);
  sim.AddIntruder(body);
  sim.RecomputeForces();
  const double vn = -0.1;  // particle velocity minus plate velocity, along n = +x
  const double fn = med.hardness_k * std::pow(delta, 1.5) - med.damping_gn * vn * std::sqrt(delta);
  // Sliding speed 0.5 m/s is above the regularisation speed, so the
  // friction is μ F_n opposing v_t = (0, 0, −0.5): +z on the particle.
  ASSERT_GT(cp.x_t * cp.gn * std::sqrt(delta) * 0.5, cp.mu * fn);
  const Vec3 expected{fn, 0.0, cp.mu * fn};
  const Vec3 fp = sim.particles().f[0];
  EXPECT_NEAR(fp.x, expected.x, 1e-12 * fn);
  EXPECT_NEAR(fp.y, 0.0, 1e-15);
  EXPECT_NEAR(fp.z, expected.z, 1e-12 * fn);
  const Vec3 front = body->GroupForce("front");
  EXPECT_NEAR(front.x, -expected.x, 1e-12 * fn);
  EXPECT_NEAR(front.z, -expected.z, 1e-12 * fn);
  EXPECT_EQ(body->contacts(), 1);
  EXPECT_EQ(Norm(body->GroupForce("back")), 0.0);
}

// A box rod in a dense random gas: the faces' forces sum to the total, and
// the total is exactly minus the change the body makes to the particles'
// forces (Newton's third law), to rounding.
TEST(DemIntruder, FaceForcesSumToTotalAndNewtonsThirdLawHolds) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(med);
  const double r = sc.species[0].radius_m;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.03, 0.03), uv(-0.2, 0.2);
  const Shape rod = Shape::Box(0.006, 0.02, 0.006);
  const Pose pose = Pose::FromYawPitch({0, 0, 0}, 0.3, 0.2);
  Particles p;
  // Particles near the rod surface (overlap < 0.3 r), none overlapping each other much.
  for (int attempt = 0; attempt < 200000 && p.size() < 150; ++attempt) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    Vec3 n;
    int f;
    const double d = SignedDistance(rod, pose.ToBody(x), &n, &f);
    if (d < 0.7 * r || d > 1.1 * r) continue;
    bool clash = false;
    for (std::size_t i = 0; i < p.size() && !clash; ++i) clash = Norm(p.x[i] - x) < 1.9 * r;
    if (!clash) p.Add(x, {uv(rng), uv(rng), uv(rng)}, 0);
  }
  EngineOptions eo;
  eo.dt_s = 1e-6;
  Simulation bare(sc, p, eo);
  Simulation with(sc, p, eo);
  Motion mo;
  mo.kind = Motion::Kind::PRESCRIBED;
  mo.velocity_m_s = {0.1, 0.02, -0.03};
  auto body = std::make_shared<RigidIntruder>(rod, pose, mo, med.ParticleBody(), "rod");
  with.AddIntruder(body);
  with.RecomputeForces();
  Vec3 reaction;
  for (std::size_t i = 0; i < p.size(); ++i)
    reaction += with.particles().f[i] - bare.particles().f[i];
  Vec3 faces;
  for (const Vec3& f : body->face_forces()) faces += f;
  const Vec3 total = body->total_force();
  EXPECT_GT(body->contacts(), 30);
  EXPECT_GT(Norm(total), 1e-3);
  EXPECT_NEAR(Norm(faces - total), 0.0, 1e-15 * Norm(total));
  EXPECT_NEAR(Norm(total + reaction), 0.0, 1e-12 * Norm(total));
  EXPECT_NEAR(Norm(body->GroupForce("side") + body->GroupForce("cap") - total), 0.0,
              1e-14 * Norm(total));
  EXPECT_GT(Norm(body->GroupForce("cap")), 0.0);  // some grains touch the end caps
}

TEST(DemIntruder, PrescribedMotionFollowsItsFormula) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Motion mo;
  mo.kind = Motion::Kind::PRESCRIBED;
  mo.velocity_m_s = {0.05, 0, 0};
  mo.amplitude_m = {0, 0.01, 0};
  mo.frequency_Hz = 2.0;
  mo.start_time_s = 0.1;
  RigidIntruder body(Shape::Cylinder(0.005, 0.02), Pose{}, mo, med.ParticleBody(), "osc");
  const double dt = 1e-3;
  for (int s = 1; s <= 500; ++s) {
    body.AdvanceTo(s * dt);
    const double tau = std::max(s * dt - 0.1, 0.0);
    EXPECT_NEAR(body.pose().origin.x, 0.05 * tau, 1e-15);
    EXPECT_NEAR(body.pose().origin.y, 0.01 * std::sin(4 * kPi * tau), 1e-15);
    const double tm = (s - 0.5) * dt;
    const double vy = tm < 0.1 ? 0.0 : 0.01 * 4 * kPi * std::cos(4 * kPi * (tm - 0.1));
    EXPECT_NEAR(body.velocity().y, vy, 1e-14);
  }
}

// A free sphere in free fall: velocity Verlet is exact for constant
// acceleration, z(t) = z0 + v0 t − g t²/2.
TEST(DemIntruder, FreeBodyFallsExactly) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(med);
  Motion mo;
  mo.kind = Motion::Kind::FREE;
  mo.mass_kg = 0.385;
  mo.initial_velocity_m_s = {0, 0, -1.0};
  auto ball = std::make_shared<RigidIntruder>(Shape::Sphere(0.03175), Pose::FromYawPitch({0, 0, 1.0}, 0, 0),
                                              mo, med.ParticleBody(), "ball");
  Particles p;
  p.Add({0.5, 0.5, 0.0}, {0, 0, 0}, 0, kFixed);  // far away
  EngineOptions eo;
  eo.dt_s = 4e-5;
  Simulation sim(sc, p, eo);
  sim.AddIntruder(ball);
  sim.RecomputeForces();
  sim.Advance(2500);
  const double t = sim.time();
  EXPECT_NEAR(ball->pose().origin.z, 1.0 - 1.0 * t - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(ball->velocity().z, -1.0 - 9.81 * t, 1e-12);
}

// A free sphere striking free particles without gravity: the total momentum
// of body + particles is conserved (the engine gives both the same force).
TEST(DemIntruder, FreeBodyAndParticlesConserveMomentum) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(med);
  const double r = sc.species[0].radius_m, m = sc.species[0].mass_kg;
  Motion mo;
  mo.kind = Motion::Kind::FREE;
  mo.mass_kg = 0.001;
  mo.initial_velocity_m_s = {0.5, 0, 0};
  mo.gravity_m_s2 = {0, 0, 0};
  auto ball = std::make_shared<RigidIntruder>(Shape::Sphere(0.01), Pose{}, mo, med.ParticleBody(), "ball");
  Particles p;
  for (int k = 0; k < 5; ++k) p.Add({0.0125 + r + 2.05 * r * k, 0.001 * k, -0.0005 * k}, {0, 0, 0}, 0);
  EngineOptions eo;
  eo.dt_s = 2e-6;
  eo.max_impact_speed_m_s = 1.0;
  Simulation sim(sc, p, eo);
  sim.AddIntruder(ball);
  sim.RecomputeForces();
  auto momentum = [&] {
    Vec3 q = mo.mass_kg * ball->velocity();
    for (std::size_t i = 0; i < sim.particles().size(); ++i) q += m * sim.particles().v[i];
    return q;
  };
  const Vec3 q0 = momentum();
  sim.Advance(20000);
  EXPECT_LT(ball->velocity().x, 0.45);  // it did hit the particles
  EXPECT_NEAR(Norm(momentum() - q0), 0.0, 1e-12 * Norm(q0));
}

TEST(DemIntruder, RemovesOverlappingParticles) {
  const Medium med = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(med);
  const double r = sc.species[0].radius_m;
  RigidIntruder body(Shape::Cylinder(0.008, 0.02), Pose{}, Motion{}, med.ParticleBody(), "rod");
  Particles p;
  p.Add({0.0, 0.0, 0.008 + 0.5 * r}, {}, 0);   // overlaps
  p.Add({0.0, 0.0, 0.008 + 1.5 * r}, {}, 0);   // clear
  p.Add({0.0, 0.02 + 0.9 * r, 0.0}, {}, 0);    // overlaps the end cap
  p.Add({0.0, 0.0, 0.0}, {}, 0);               // inside
  const long removed = RemoveOverlappingParticles(body, 0.0, &p, sc.species);
  EXPECT_EQ(removed, 3);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.id[0], 1u);
}

}  // namespace
}  // namespace grft::dem
