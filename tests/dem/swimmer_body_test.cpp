// The articulated DEM swimmer (swimmer.hpp, issue 15 items 1-2): the presets'
// geometry against the thesis's rules (Sec. 3.3, Table 5, Fig. 23), the
// segment poses against BodyShape's own chain, surface velocities against
// finite differences of the positions, the free shape-changing body in vacuum
// against the conservation laws (centre of mass, momentum, angular momentum)
// and against an independent integration of its rotation, a rigid chain
// against F/M and T/I, and a tiny bed against Newton's third law.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/swimmer.hpp"
#include "grft/dem/system.hpp"
#include "grft/kinematics/body_shape.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;
constexpr double kPi = std::numbers::pi;

ContactParams SomeContact() { return {2e6, 15.0, 0.27, 20.0}; }

SwimmerMotion AtRest() {
  SwimmerMotion m;
  m.gravity_m_s2 = {0, 0, 0};
  return m;
}

// One step of the engine's call sequence without grains: AdvanceTo, then
// the closing half kick with no force.
void StepInVacuum(ArticulatedSwimmer* s, double t) {
  s->AdvanceTo(t);
  s->ReceiveForces(std::vector<Vec3>(static_cast<std::size_t>(s->FaceCount())), 0);
}

// ---------------------------------------------------------------------------
// Geometry

TEST(DemSwimmerBody, TaperedSandfishFollowsTheTaperRule) {
  const SwimmerBody b = SandfishTapered();
  ASSERT_EQ(b.segments.size(), 50u);
  EXPECT_NEAR(b.Length(), 0.12, 1e-15);
  EXPECT_NEAR(b.Mass(), 0.016, 1e-17);
  const double L = 0.12, w = 0.016, l = L / 50;
  int full = 0;
  double planform = 0;
  for (int m = 0; m < 50; ++m) {
    const SwimmerSegment& s = b.segments[m];
    const double mid = (m + 0.5) * l;
    // Sec. 3.3 written as one expression: the least of the two ramps and b.
    const double expect = w * std::min({1.0, mid / (L / 6), (L - mid) / (L - 3 * L / 5)});
    EXPECT_NEAR(s.width_m, expect, 1e-16) << "segment " << m;
    EXPECT_NEAR(s.height_m, w, 1e-18);  // no taper in height
    EXPECT_NEAR(s.length_m, l, 1e-18);
    // Uniform density: mass per volume the same for every segment.
    EXPECT_NEAR(s.mass_kg / (s.length_m * s.width_m * s.height_m),
                b.segments[20].mass_kg / (l * w * w), 1e-9);
    if (s.width_m == w) ++full;
    planform += s.length_m * s.width_m;
  }
  // Midpoints (m + 1/2)·0.24 cm inside [2 cm, 7.2 cm]: m = 8..29.
  EXPECT_EQ(full, 22);
  // The planform of the continuous taper is b L (1/12 + 13/30 + 1/5) =
  // (43/60) b L; the midpoint rule is exact on each linear piece except the
  // segment across the kink at L/6 (error below b l/4 · l/(L/6)).
  EXPECT_NEAR(planform, 43.0 / 60.0 * w * L, 0.25 * w * l * l / (L / 6));
  EXPECT_GT(b.segments[0].width_m, 0.0);
  EXPECT_LT(b.segments[0].width_m, 0.1 * w);
}

TEST(DemSwimmerBody, UniformSandfishAndRobot) {
  const SwimmerBody u = SandfishUniform();
  ASSERT_EQ(u.segments.size(), 60u);
  EXPECT_NEAR(u.Length(), 0.12, 1e-15);
  EXPECT_NEAR(u.Mass(), 0.016, 1e-17);
  for (const SwimmerSegment& s : u.segments) {
    EXPECT_NEAR(s.width_m, 0.016, 1e-18);
    EXPECT_NEAR(s.height_m, 0.016, 1e-18);
    EXPECT_NEAR(s.mass_kg, 0.016 / 60, 1e-18);
  }
  const SwimmerBody r = RobotBody();
  ASSERT_EQ(r.segments.size(), 49u);
  EXPECT_NEAR(r.Length(), 0.48, 1e-15);
  // Default mass: the uniform sandfish's density over 48 cm × 1.6 × 1.6 cm.
  EXPECT_NEAR(r.Mass(), 0.016 * 0.48 / 0.12, 1e-15);
}

TEST(DemSwimmerBody, RobotDrivesEvery48OverNMinus1thActuator) {
  const SwimmerBody r = RobotBody();
  for (int n : kinematics::RobotSegmentCounts(49)) {
    const JointKinematics k = JointKinematics::FromBodyShape(RobotKinematics(r, n, 0.2, 1.0), 0.5);
    ASSERT_EQ(k.links(), 49);
    const int step = 48 / (n - 1);
    int driven = 0;
    for (int j = 0; j < 48; ++j) {
      // Actuator a = j + 1 (1: next to the head) is driven when a is a multiple of 48/(N − 1).
      EXPECT_EQ(k.joint_driven(j), (j + 1) % step == 0) << "N = " << n << ", joint " << j;
      driven += k.joint_driven(j) ? 1 : 0;
    }
    EXPECT_EQ(driven, n - 1);
  }
  // N = 7: actuators 8, 16, ..., 48 (Fig. 23D).
  const JointKinematics k7 = JointKinematics::FromBodyShape(RobotKinematics(r, 7, 0.2, 1.0), 0.5);
  for (int a : {8, 16, 24, 32, 40, 48}) EXPECT_TRUE(k7.joint_driven(a - 1));
  // The locked joints stay straight at every instant.
  std::vector<double> ang(49), rate(49);
  for (double t : {0.0, 0.3, 1.1}) {
    k7.Evaluate(t, ang.data(), rate.data());
    for (int j = 0; j < 48; ++j)
      if (!k7.joint_driven(j)) {
        EXPECT_EQ(ang[j + 1] - ang[j], 0.0);
        EXPECT_EQ(rate[j + 1] - rate[j], 0.0);
      }
  }
  EXPECT_THROW(JointKinematics::FromBodyShape(RobotKinematics(r, 8, 0.2, 1.0), 0.5), Error);
}

TEST(DemSwimmerBody, BadBodiesAreRefused) {
  SwimmerBody b = SandfishUniform();
  b.segments.resize(1);
  std::string err;
  EXPECT_FALSE(b.IsValid(&err));
  EXPECT_NE(err.find("at least 2 segments"), std::string::npos) << err;
  b = SandfishUniform();
  b.segments[3].width_m = -1;
  EXPECT_FALSE(b.IsValid(&err));
  EXPECT_NE(err.find("segment 3: width_m"), std::string::npos) << err;
  const JointKinematics k = JointKinematics::FromBodyShape(SandfishKinematics(SandfishUniform(), 0.2, 1), 4);
  EXPECT_THROW(ArticulatedSwimmer(b, k, AtRest(), SomeContact()), Error);
  EXPECT_THROW(ArticulatedSwimmer(SandfishTapered(), k, AtRest(), SomeContact()), Error);  // 50 vs 60
  EXPECT_THROW(JointKinematics::FromBodyShape(SandfishKinematics(SandfishUniform(), 0.2, 1), 0), Error);
}

// A body from a TOML table: lists with one entry per segment or one for
// all, the presets by name, and the one-line errors naming file, line and key.
TEST(DemSwimmerBody, BodiesReadFromTomlTables) {
  auto read = [](const std::string& text) {
    const TomlDoc doc = TomlDoc::FromString(text, "body.toml");
    SwimmerBody b = SwimmerBodyFromToml(doc, "body");
    doc.RefuseUnknownKeys();
    return b;
  };
  const SwimmerBody c = read(
      "[body]\nname = \"three\"\nlength_m = [0.01, 0.02, 0.03]\nwidth_m = [0.016]\n"
      "height_m = [0.01, 0.011, 0.012]\nmass_kg = [0.001]\n");
  EXPECT_EQ(c.name, "three");
  ASSERT_EQ(c.segments.size(), 3u);
  EXPECT_EQ(c.segments[1].length_m, 0.02);
  EXPECT_EQ(c.segments[2].width_m, 0.016);
  EXPECT_EQ(c.segments[2].height_m, 0.012);
  EXPECT_EQ(c.segments[0].mass_kg, 0.001);
  // The uniform sandfish written as a table is the preset.
  char mass[40];
  std::snprintf(mass, sizeof mass, "%.17g", 0.016 / 60);
  const SwimmerBody u = read(
      "[body]\nsegments = 60\nlength_m = [0.002]\nwidth_m = [0.016]\nheight_m = [0.016]\n"
      "mass_kg = [" + std::string(mass) + "]\n");
  const SwimmerBody p = SandfishUniform();
  ASSERT_EQ(u.segments.size(), 60u);
  for (int m = 0; m < 60; ++m) {
    EXPECT_NEAR(u.segments[m].length_m, p.segments[m].length_m, 1e-18);
    EXPECT_NEAR(u.segments[m].mass_kg, p.segments[m].mass_kg, 1e-15 * p.segments[m].mass_kg);
  }
  const SwimmerBody t = read("[body]\npreset = \"sandfish-tapered\"\n");
  EXPECT_EQ(t.name, "sandfish-tapered");
  EXPECT_EQ(t.segments.size(), 50u);
  EXPECT_EQ(t.segments[3].width_m, SandfishTapered().segments[3].width_m);
  EXPECT_EQ(read("[body]\npreset = \"robot\"\nname = \"r\"\n").segments.size(), 49u);
  auto error_of = [&](const std::string& text) {
    try {
      read(text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string lists = "width_m = [0.016]\nheight_m = [0.016]\nmass_kg = [0.001]\n";
  std::string e = error_of("[body]\nlength_m = [0.01, 0.02, 0.03]\nwidth_m = [0.01, 0.02]\nheight_m = [0.016]\nmass_kg = [0.001]\n");
  EXPECT_NE(e.find("body.toml:3"), std::string::npos) << e;  // the line of width_m
  EXPECT_NE(e.find("width_m"), std::string::npos) << e;
  EXPECT_NE(e.find("has 2 entries"), std::string::npos) << e;
  e = error_of("[body]\nlength_m = [0.01]\n" + lists);
  EXPECT_NE(e.find("at least 2 segments"), std::string::npos) << e;
  e = error_of("[body]\nlength_m = [0.01, -0.02]\n" + lists);
  EXPECT_NE(e.find("length_m"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.02"), std::string::npos) << e;
  e = error_of("[body]\npreset = \"robot\"\nlength_m = [0.01, 0.02]\n");
  EXPECT_NE(e.find("takes no segment lists"), std::string::npos) << e;
  e = error_of("[body]\npreset = \"lizard\"\n");
  EXPECT_NE(e.find("sandfish-uniform"), std::string::npos) << e;  // the allowed names
  e = error_of("[body]\nlenght_m = [0.01, 0.02]\n" + lists);
  EXPECT_NE(e.find("lenght_m"), std::string::npos) << e;  // the misspelling hint
  // A file: unknown keys are refused before reading, with a suggestion.
  const auto path = std::filesystem::temp_directory_path() / "grft-swimmer-body-test.toml";
  {
    std::ofstream f(path);
    f << "[body]\nlength_m = [0.01, 0.02]\n" << lists << "colour = \"red\"\n";
  }
  try {
    LoadSwimmerBody(path);
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const Error& ex) {
    EXPECT_NE(std::string(ex.what()).find("unknown key 'body.colour'"), std::string::npos) << ex.what();
  }
  {
    std::ofstream f(path);
    f << "[body]\nlength_m = [0.01, 0.02]\n" << lists;
  }
  EXPECT_EQ(LoadSwimmerBody(path).segments.size(), 2u);
  std::filesystem::remove(path);
}

// Joint angles that make the body pass through itself are refused: the
// robot's serpenoid with all 48 actuators driven at β₀ = 0.3 rad has a
// tangent-angle amplitude θ_m = β₀/(2 sin(π/48)) = 2.3 rad, beyond the
// ≈ 2.1 rad where a serpenoid loops; at β₀ = 0.1 rad (0.77 rad) it does not,
// and no Eq. 31 sandfish ever does (tangent angles within ±π/2).
TEST(DemSwimmerBody, JointAnglesThatCrossTheAxisAreRefused) {
  const SwimmerBody robot = RobotBody();
  const auto looped = JointKinematics::FromBodyShape(RobotKinematics(robot, 49, 0.2, 1.0, 0.3), 0.5);
  double tau = -1;
  int a = -1, b = -1;
  EXPECT_TRUE(AxisCrossesItself(robot, looped, 256, &tau, &a, &b));
  EXPECT_GE(b, a + 2);
  try {
    ArticulatedSwimmer s(robot, looped, AtRest(), SomeContact());
    ADD_FAILURE() << "a looping body was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cross itself"), std::string::npos) << e.what();
  }
  const auto smooth = JointKinematics::FromBodyShape(RobotKinematics(robot, 49, 0.2, 1.0, 0.1), 0.5);
  EXPECT_FALSE(AxisCrossesItself(robot, smooth, 256, nullptr, nullptr, nullptr));
  const SwimmerBody sandfish = SandfishUniform();
  for (double q : {0.05, 0.22, 0.5, 1.0})
    EXPECT_FALSE(AxisCrossesItself(
        sandfish, JointKinematics::FromBodyShape(SandfishKinematics(sandfish, q, 1.0), 4), 256, nullptr,
        nullptr, nullptr))
        << "A/lambda = " << q;
}

// ---------------------------------------------------------------------------
// Kinematics

// The segment poses against BodyShape::Evaluate, which builds the chain in
// its frame B (origin: the link centroid, = the centre of mass for equal
// segments; x axis: the mean link angle, frame_angle from the wave axis).
void CheckPosesAgainstBodyShape(const SwimmerBody& body, const kinematics::BodyShapeOptions& opt, double f) {
  const kinematics::BodyShape shape(opt);
  const int n = static_cast<int>(body.segments.size());
  ASSERT_EQ(shape.links(), n);
  ArticulatedSwimmer s(body, JointKinematics::FromBodyShape(opt, f), AtRest(), SomeContact());
  kinematics::ShapeState st;
  shape.Prepare(&st);
  const Vec3 cm{0.3, -0.1, 0.05};
  const double yaw = 0.4;
  for (double tau : {0.0, 0.13, 0.5, 0.77, 1.6}) {
    s.SetState(cm, {}, yaw, 0.0, tau / f);
    shape.Evaluate(tau, &st);
    const double cf = std::cos(yaw), sf = std::sin(yaw);
    for (int m = 0; m < n; ++m) {
      // Link angle in the wave's frame: B's angle plus B's orientation.
      EXPECT_NEAR(s.segment_yaw(m) - yaw, st.link_angle[m] + st.frame_angle, 1e-13);
      // Centre: midpoint of joints m and m + 1, rotated from B into the wave frame.
      const double bx = 0.5 * (st.joint_x[m] + st.joint_x[m + 1]);
      const double by = 0.5 * (st.joint_y[m] + st.joint_y[m + 1]);
      const double ca = std::cos(st.frame_angle), sa = std::sin(st.frame_angle);
      const double wx = ca * bx - sa * by, wy = sa * bx + ca * by;
      const Vec3 c = s.segment_pose(m).origin;
      EXPECT_NEAR(c.x, cm.x + cf * wx - sf * wy, 1e-15) << "tau " << tau << " segment " << m;
      EXPECT_NEAR(c.y, cm.y + sf * wx + cf * wy, 1e-15);
      EXPECT_EQ(c.z, cm.z);
      EXPECT_NEAR(s.segment_pose(m).ey.x, std::cos(s.segment_yaw(m)), 1e-15);
    }
  }
}

TEST(DemSwimmerBody, SegmentPosesReproduceBodyShape) {
  const SwimmerBody sandfish = SandfishUniform();
  CheckPosesAgainstBodyShape(sandfish, SandfishKinematics(sandfish, 0.22, 1.0), 4.0);
  // The robot: Eq. 32, N = 7 (six driven actuators) and N = 17, 0.5 Hz.
  const SwimmerBody robot = RobotBody();
  CheckPosesAgainstBodyShape(robot, RobotKinematics(robot, 7, 0.2, 1.0), 0.5);
  CheckPosesAgainstBodyShape(robot, RobotKinematics(robot, 17, 0.3, 1.5), 0.5);
}

// Velocity of a material point of a moving, shape-changing, rotating body
// against the central difference of its positions: error O(dt²) (ratio ≈ 4
// when dt halves).
TEST(DemSwimmerBody, SurfaceVelocityIsTheDerivativeOfPosition) {
  const SwimmerBody body = SandfishTapered();
  const kinematics::BodyShapeOptions opt = SandfishKinematics(body, 0.3, 1.0);
  const double f = 4.0;
  SwimmerMotion mo = AtRest();
  mo.initial_velocity_m_s = {0.05, -0.02, 0.0};
  mo.initial_angular_momentum = 2e-5;  // spins at ~1 rad/s as it swims
  auto error_at = [&](double dt, double* speed) {
    ArticulatedSwimmer s(body, JointKinematics::FromBodyShape(opt, f), mo, SomeContact());
    const Vec3 b{0.004, 0.0008, 0.008};  // a point on a corner region of segment 40 (body frame)
    const int m = 40;
    const int n = static_cast<int>(std::lround(0.06 / dt));
    double worst = 0;
    Vec3 prev = s.segment_pose(m).ToLab(b);
    for (int k = 1; k <= n + 1; ++k) {
      StepInVacuum(&s, k * dt);
      const Vec3 now = s.segment_pose(m).ToLab(b);
      if (k == n) {
        const Vec3 v = s.PointVelocity(m, now);
        StepInVacuum(&s, (k + 1) * dt);
        const Vec3 next = s.segment_pose(m).ToLab(b);
        const Vec3 fd = (1.0 / (2 * dt)) * (next - prev);
        worst = Norm(v - fd);
        *speed = Norm(v);
        break;
      }
      prev = now;
    }
    return worst;
  };
  double v1 = 0, v2 = 0;
  const double e1 = error_at(1e-4, &v1), e2 = error_at(5e-5, &v2);
  std::printf("surface velocity %g m/s: |v - FD| %g (dt 1e-4), %g (5e-5)\n", v1, e1, e2);
  EXPECT_GT(v1, 0.05);
  EXPECT_LT(e1, 1e-4 * v1);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_LT(e1 / e2, 4.5);
}

TEST(DemSwimmerBody, QueryFindsTheNearestSegmentWithItsFaceAndPoint) {
  const SwimmerBody body = SandfishUniform();
  const kinematics::BodyShapeOptions opt = SandfishKinematics(body, 0.22, 1.0);
  SwimmerMotion mo = AtRest();
  mo.initial_angular_momentum = 1e-6;
  ArticulatedSwimmer s(body, JointKinematics::FromBodyShape(opt, 4.0), mo, SomeContact());
  StepInVacuum(&s, 0.01);
  const double r = 0.0015;
  for (int m : {5, 30, 52}) {
    const Pose& p = s.segment_pose(m);
    const double hx = 0.008, hl = 0.5 * 0.12 / 60;
    const Vec3 centre = p.ToLab({hx + 0.5 * r, 0.2 * hl, 0.001});
    SurfaceContact c;
    ASSERT_TRUE(s.Query(centre, r, &c));
    EXPECT_EQ(c.face, 6 * m + 0);  // "x+" of segment m
    EXPECT_NEAR(c.overlap_m, 0.5 * r, 1e-15);
    EXPECT_NEAR(Norm(c.normal - p.ex), 0.0, 1e-15);
    const Vec3 surf = p.ToLab({hx, 0.2 * hl, 0.001});
    EXPECT_NEAR(Norm(c.point - surf), 0.0, 1e-15);
    EXPECT_NEAR(Norm(c.surface_velocity - s.PointVelocity(m, surf)), 0.0, 1e-15);
    // Within the bounds, and a sphere well clear of the body is no contact.
    Vec3 lo, hi;
    s.Bounds(&lo, &hi);
    EXPECT_TRUE(surf.x >= lo.x && surf.x <= hi.x && surf.y >= lo.y && surf.y <= hi.y);
    EXPECT_FALSE(s.Query(p.ToLab({hx + 1.01 * r, 0.0, 0.0}), r, &c));
  }
}

// ---------------------------------------------------------------------------
// Mechanics in vacuum

// The test's own chain: centres and their velocities relative to the centre
// of mass from the link angles, I(t) and S(t) (docs/dem-swimmer.md), written
// independently of the library's.
struct OwnChain {
  const SwimmerBody& body;
  const JointKinematics& kin;
  void InertiaAndShapeMomentum(double t, double* inertia, double* shape_mom) const {
    const std::size_t n = body.segments.size();
    std::vector<double> th(n), w(n);
    kin.Evaluate(t, th.data(), w.data());
    std::vector<double> cx(n), cy(n), vx(n), vy(n);
    double ax = 0, ay = 0;  // head tip, fixed in the shape frame
    double avx = 0, avy = 0;
    double mtot = 0, mx = 0, my = 0, mvx = 0, mvy = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const double l = body.segments[m].length_m, mass = body.segments[m].mass_kg;
      const double ux = std::cos(th[m]), uy = std::sin(th[m]);
      // centre = tip of this link − (l/2) u, tip of next = tip − l u
      cx[m] = ax - 0.5 * l * ux;
      cy[m] = ay - 0.5 * l * uy;
      vx[m] = avx - 0.5 * l * (-uy) * w[m];
      vy[m] = avy - 0.5 * l * ux * w[m];
      ax -= l * ux;
      ay -= l * uy;
      avx -= l * (-uy) * w[m];
      avy -= l * ux * w[m];
      mtot += mass;
      mx += mass * cx[m];
      my += mass * cy[m];
      mvx += mass * vx[m];
      mvy += mass * vy[m];
    }
    mx /= mtot;
    my /= mtot;
    mvx /= mtot;
    mvy /= mtot;
    double I = 0, S = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const SwimmerSegment& g = body.segments[m];
      const double own = g.mass_kg * (g.length_m * g.length_m + g.width_m * g.width_m) / 12;
      const double rx = cx[m] - mx, ry = cy[m] - my, rvx = vx[m] - mvx, rvy = vy[m] - mvy;
      I += g.mass_kg * (rx * rx + ry * ry) + own;
      S += g.mass_kg * (rx * rvy - ry * rvx) + own * w[m];
    }
    *inertia = I;
    *shape_mom = S;
  }
  // dφ/dt = −S/I from rest (L = 0), classical RK4 with `steps` steps.
  double Rotation(double t0, double t1, int steps) const {
    auto rhs = [&](double t) {
      double I, S;
      InertiaAndShapeMomentum(t, &I, &S);
      return -S / I;
    };
    const double h = (t1 - t0) / steps;
    double phi = 0;
    for (int k = 0; k < steps; ++k) {
      const double t = t0 + k * h;
      const double k1 = rhs(t), k2 = rhs(t + 0.5 * h), k4 = rhs(t + h);
      phi += h * (k1 + 4 * k2 + k4) / 6;  // RK4 of an ODE with no φ dependence = Simpson
    }
    return phi;
  }
};

// Lab-frame sums over the segments, from the poses and PointVelocity.
struct LabSums {
  Vec3 cm, momentum;
  double ang_mom = 0, scale = 0;  // L about the CM; Σ|terms| for a relative tolerance
};
LabSums Sums(const ArticulatedSwimmer& s) {
  LabSums o;
  double mtot = 0;
  for (int m = 0; m < s.segment_count(); ++m) {
    const double mass = s.body().segments[m].mass_kg;
    o.cm += mass * s.segment_pose(m).origin;
    mtot += mass;
  }
  o.cm = (1.0 / mtot) * o.cm;
  for (int m = 0; m < s.segment_count(); ++m) {
    const SwimmerSegment& g = s.body().segments[m];
    const Pose& p = s.segment_pose(m);
    const Vec3 v = s.PointVelocity(m, p.origin);
    o.momentum += g.mass_kg * v;
    // The segment's spin from the velocities of its two ends.
    const Vec3 a = p.ToLab({0, 0.5 * g.length_m, 0}), b = p.ToLab({0, -0.5 * g.length_m, 0});
    const Vec3 dv = s.PointVelocity(m, a) - s.PointVelocity(m, b), d = a - b;
    const double spin = (d.x * dv.y - d.y * dv.x) / Dot(d, d);
    const Vec3 r = p.origin - o.cm;
    const double orbital = g.mass_kg * (r.x * v.y - r.y * v.x);
    const double own = g.mass_kg * (g.length_m * g.length_m + g.width_m * g.width_m) / 12 * spin;
    o.ang_mom += orbital + own;
    o.scale += std::abs(orbital) + std::abs(own);
  }
  return o;
}

// A free shape-changing body from rest, no forces: the centre of mass stays,
// momentum and angular momentum about it stay zero (round-off), and the body
// turns as the conservation law alone says (the "falling cat").
TEST(DemSwimmerBody, FreeBodyInVacuumConservesMomentaAndTurnsAsTheShapeDictates) {
  const SwimmerBody body = SandfishTapered();  // unequal masses
  const double f = 4.0, period = 1 / f;
  const JointKinematics kin = JointKinematics::FromBodyShape(SandfishKinematics(body, 0.3, 1.0), f);
  SwimmerMotion mo = AtRest();
  mo.initial_cm_m = {0.1, 0.2, 0.03};
  mo.initial_yaw_rad = 0.25;
  const OwnChain own{body, kin};
  auto run = [&](int steps_per_cycle, double* worst_yaw_error, double* largest_turn) {
    ArticulatedSwimmer s(body, kin, mo, SomeContact());
    const double dt = period / steps_per_cycle;
    *worst_yaw_error = 0;
    *largest_turn = 0;
    for (int k = 1; k <= steps_per_cycle; ++k) {
      StepInVacuum(&s, k * dt);
      const LabSums q = Sums(s);
      EXPECT_NEAR(Norm(q.cm - mo.initial_cm_m), 0.0, 1e-15);
      EXPECT_NEAR(Norm(s.cm() - mo.initial_cm_m), 0.0, 1e-16);
      EXPECT_NEAR(Norm(q.momentum), 0.0, 1e-16);  // kg m/s; body speeds ~0.1 m/s × 16 g
      EXPECT_NEAR(q.ang_mom, 0.0, 1e-13 * q.scale);
      EXPECT_GT(q.scale, 1e-7);
      if (k % (steps_per_cycle / 8) == 0) {
        const double ref = own.Rotation(0, k * dt, 400 * k / (steps_per_cycle / 8));
        *worst_yaw_error = std::max(*worst_yaw_error, std::abs(s.yaw() - mo.initial_yaw_rad - ref));
        *largest_turn = std::max(*largest_turn, std::abs(ref));
      }
    }
    // The wave's mirror symmetry (τ → τ + ½ mirrors the shape) brings the
    // yaw back after a full cycle; the turn within it is not small.
    EXPECT_NEAR(s.yaw(), mo.initial_yaw_rad, 2 * *worst_yaw_error + 1e-12);
  };
  double e1, e2, turn;
  run(800, &e1, &turn);
  run(1600, &e2, &turn);
  std::printf("vacuum yaw: largest turn %g rad, error %g (800 steps/cycle), %g (1600)\n", turn, e1, e2);
  EXPECT_GT(turn, 0.02);  // rad: the body yaws as it undulates
  EXPECT_LT(e1, 1e-4 * turn);
  EXPECT_GT(e1 / e2, 3.5);  // second order in dt (midpoint rule)
  EXPECT_LT(e1 / e2, 4.5);
}

// A three-link "cat" whose joints trace a loop in shape space: a net
// rotation per cycle at zero angular momentum, equal to the integral of the
// conservation law.
TEST(DemSwimmerBody, ThreeLinkCatTurnsByTheIntegralOfTheConservationLaw) {
  SwimmerBody body;
  body.name = "cat";
  body.segments = {{0.04, 0.01, 0.01, 0.002}, {0.03, 0.01, 0.01, 0.004}, {0.05, 0.01, 0.01, 0.003}};
  const double a = 0.6, f = 2.0;
  const JointKinematics kin = JointKinematics::Custom(3, [a, f](double t, double* th, double* w) {
    const double p = 2 * kPi * f * t;
    th[0] = a * std::sin(p);
    th[1] = 0.0;
    th[2] = a * std::cos(p) - a;
    w[0] = 2 * kPi * f * a * std::cos(p);
    w[1] = 0.0;
    w[2] = -2 * kPi * f * a * std::sin(p);
  });
  ArticulatedSwimmer s(body, kin, AtRest(), SomeContact());
  const int n = 4000;
  const double dt = 1 / f / n;
  for (int k = 1; k <= n; ++k) StepInVacuum(&s, k * dt);
  const OwnChain own{body, kin};
  const double ref = own.Rotation(0, 1 / f, 4000);
  std::printf("cat: net turn %.12g rad, swimmer %.12g rad\n", ref, s.yaw());
  EXPECT_GT(std::abs(ref), 1e-3);  // a net turn per cycle
  // A smooth periodic integrand over a whole period: the midpoint rule
  // converges faster than any power of dt, so the two agree closely.
  EXPECT_NEAR(s.yaw(), ref, 1e-9 * std::abs(ref));
  const LabSums q = Sums(s);
  EXPECT_NEAR(q.ang_mom, 0.0, 1e-13 * q.scale);
}

// Inverse dynamics in vacuum: the Newton–Euler recursion from the head ends
// at the tail with nothing left over (the rigid motion obeys the same laws),
// and the actuators' work equals the change of the segments' kinetic energy
// (trapezoidal rule on the power: second order in dt).
TEST(DemSwimmerBody, ActuatorWorkInVacuumEqualsTheChangeOfKineticEnergy) {
  const SwimmerBody body = SandfishTapered();
  const double f = 4.0, period = 1 / f;
  const JointKinematics kin = JointKinematics::FromBodyShape(SandfishKinematics(body, 0.3, 1.0), f);
  auto run = [&](int steps, double* rel_error, double* work) {
    ArticulatedSwimmer s(body, kin, AtRest(), SomeContact());
    const double dt = 0.25 * period / steps;
    SwimmerJointLoads loads;
    auto power = [&] {
      s.JointLoads(&loads);
      double p = 0, jmax = 0, tmax = 0;
      for (std::size_t j = 0; j < loads.power.size(); ++j) {
        p += loads.power[j];
        jmax = std::max(jmax, Norm(loads.force[j]));
        tmax = std::max(tmax, std::abs(loads.torque[j]));
      }
      EXPECT_GT(tmax, 0.0);
      EXPECT_LT(Norm(loads.tail_force_residual), 1e-7 * jmax);
      EXPECT_LT(std::abs(loads.tail_torque_residual), 1e-7 * tmax);
      return p;
    };
    const double ke0 = s.KineticEnergy();
    double w = 0, p_prev = power();
    for (int k = 1; k <= steps; ++k) {
      StepInVacuum(&s, k * dt);
      const double p = power();
      w += 0.5 * dt * (p_prev + p);
      p_prev = p;
    }
    const double dke = s.KineticEnergy() - ke0;
    *work = w;
    *rel_error = std::abs(w - dke) / std::abs(dke);
  };
  double e1, e2, w1, w2;
  run(200, &e1, &w1);
  run(400, &e2, &w2);
  std::printf("actuator work over a quarter cycle %g J: |W - dKE|/dKE %g (200 steps), %g (400)\n", w1, e1, e2);
  EXPECT_GT(std::abs(w1), 1e-7);  // J
  EXPECT_LT(e1, 1e-3);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_LT(e1 / e2, 4.5);
}

// ---------------------------------------------------------------------------
// A rigid chain (joints frozen) under a constant load: velocity Verlet is
// exact for constant acceleration, so X = ½ (F/M) t² and φ = ½ (T/I) t² to
// round-off, with I = M (L² + w²)/12 (the segments tile a solid cuboid).

TEST(DemSwimmerBody, RigidChainAcceleratesAsForceOverMass) {
  const SwimmerBody body = SandfishUniform();
  for (bool free_z : {false, true}) {
    SwimmerMotion mo = AtRest();
    mo.free_vertical = free_z;
    mo.gravity_m_s2 = {0, 0, -9.81};
    ArticulatedSwimmer s(body, JointKinematics::Frozen(std::vector<double>(60, 0.0)), mo, SomeContact());
    const Vec3 F{0.03, -0.02, 0.05};
    auto load = [&] {
      // At the centre of mass (no torque), booked on segment 30's top face.
      SurfaceContact c;
      c.point = s.cm();
      c.face = 6 * 30 + 2;
      s.ReceiveContact(c, F);
      std::vector<Vec3> faces(static_cast<std::size_t>(s.FaceCount()));
      faces[static_cast<std::size_t>(c.face)] = F;
      s.ReceiveForces(faces, 1);
    };
    load();  // the force at t = 0 (Simulation::RecomputeForces)
    const double dt = 1e-4, M = 0.016;
    for (int k = 1; k <= 500; ++k) {
      s.AdvanceTo(k * dt);
      load();
    }
    const double t = 500 * dt;
    const Vec3 a{F.x / M, F.y / M, free_z ? F.z / M - 9.81 : 0.0};
    EXPECT_NEAR(s.cm().x, 0.5 * a.x * t * t, 1e-14);
    EXPECT_NEAR(s.cm().y, 0.5 * a.y * t * t, 1e-14);
    EXPECT_NEAR(s.cm().z, 0.5 * a.z * t * t, 1e-14);
    EXPECT_NEAR(s.velocity().x, a.x * t, 1e-13);
    EXPECT_NEAR(s.velocity().z, a.z * t, 1e-13);
    EXPECT_EQ(s.yaw(), 0.0);
    EXPECT_NEAR(Norm(s.total_force() - F), 0.0, 1e-17);
    EXPECT_NEAR(Norm(s.segment_forces()[30] - F), 0.0, 1e-17);
  }
}

TEST(DemSwimmerBody, RigidChainSpinsAsTorqueOverInertia) {
  const SwimmerBody body = SandfishUniform();
  ArticulatedSwimmer s(body, JointKinematics::Frozen(std::vector<double>(60, 0.0)), AtRest(), SomeContact());
  const double F = 0.02, L = 0.12, w = 0.016, M = 0.016;
  auto couple = [&] {
    // +F n̂ at the head tip, −F n̂ at the tail tip (n̂: the body's left):
    // no net force, torque F L about any point.
    const Pose& head = s.segment_pose(0);
    const Pose& tail = s.segment_pose(59);
    const Vec3 n = -1.0 * head.ex;
    SurfaceContact a, b;
    a.point = head.ToLab({0, 0.5 * L / 60, 0});
    a.face = 1;
    b.point = tail.ToLab({0, -0.5 * L / 60, 0});
    b.face = 6 * 59 + 1;
    s.ReceiveContact(a, F * n);
    s.ReceiveContact(b, -F * n);
    std::vector<Vec3> faces(static_cast<std::size_t>(s.FaceCount()));
    faces[1] = F * n;
    faces[6 * 59 + 1] = -F * n;
    s.ReceiveForces(faces, 2);
  };
  couple();
  const double dt = 1e-4;
  for (int k = 1; k <= 400; ++k) {
    s.AdvanceTo(k * dt);
    couple();
  }
  const double t = 400 * dt, I = M * (L * L + w * w) / 12;
  EXPECT_NEAR(s.inertia(), I, 1e-14 * I);
  EXPECT_NEAR(s.torque_z(), F * L, 1e-15);
  EXPECT_NEAR(s.angular_velocity(), F * L / I * t, 1e-12 * F * L / I * t);
  EXPECT_NEAR(s.yaw(), 0.5 * F * L / I * t * t, 1e-12 * 0.5 * F * L / I * t * t);
  EXPECT_NEAR(Norm(s.cm()), 0.0, 1e-16);
  EXPECT_GT(s.yaw(), 0.05);  // it turned: the couple followed the body: the couple followed the body
}

// A locked two-segment chain is the box it tiles: against the existing FREE
// RigidIntruder (intruder.hpp) on a head-on collision with rows of grains
// along its axis (no torque), the body and the grains follow the same
// trajectories to round-off.
TEST(DemSwimmerBody, LockedChainBehavesAsTheFreeRigidIntruder) {
  const Medium med = LoadMedium(MediumPath("glass-3mm"));
  Scene sc = OneSpeciesScene(med);
  const double r = sc.species[0].radius_m, l = 0.02, w = 0.012, h = 0.01, M = 0.004;
  SwimmerBody body;
  body.name = "locked";
  body.segments = {{l, w, h, 0.5 * M}, {l, w, h, 0.5 * M}};
  SwimmerMotion sm;
  sm.gravity_m_s2 = {0, 0, 0};
  sm.initial_velocity_m_s = {0.05, 0, 0};
  auto chain = std::make_shared<ArticulatedSwimmer>(body, JointKinematics::Frozen({0.0, 0.0}), sm,
                                                    med.ParticleBody());
  Motion mo;
  mo.kind = Motion::Kind::FREE;
  mo.mass_kg = M;
  mo.gravity_m_s2 = {0, 0, 0};
  mo.initial_velocity_m_s = {0.05, 0, 0};
  Pose pose;  // body y (the rod's axis) along lab x, as the chain's tangent at yaw 0
  pose.ex = {0, -1, 0};
  pose.ey = {1, 0, 0};
  pose.ez = {0, 0, 1};
  auto box = std::make_shared<RigidIntruder>(Shape::Box(0.5 * w, l, 0.5 * h), pose, mo, med.ParticleBody(), "box");
  Particles p;
  for (int k = 0; k < 3; ++k) {
    p.Add({l + 1.05 * r + 2.2 * r * k, 0, 0}, {-0.3, 0, 0}, 0);   // ahead of the head cap
    p.Add({-l - 1.2 * r - 2.2 * r * k, 0, 0}, {0.1, 0, 0}, 0);    // behind the tail cap
  }
  EngineOptions eo;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 20);
  Simulation a(sc, p, eo), b(sc, p, eo);
  a.AddIntruder(chain);
  b.AddIntruder(box);
  a.RecomputeForces();
  b.RecomputeForces();
  double largest = 0;
  for (int s = 0; s < 20; ++s) {
    a.Advance(100);
    b.Advance(100);
    EXPECT_NEAR(chain->velocity().x, box->velocity().x, 1e-13);
    EXPECT_NEAR(chain->cm().x, box->pose().origin.x, 1e-15);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_NEAR(Norm(a.particles().v[i] - b.particles().v[i]), 0.0, 1e-12);
    largest = std::max(largest, std::abs(chain->total_force().x));
  }
  EXPECT_GT(largest, 0.01);  // N: the grains did hit the caps
  EXPECT_NE(chain->velocity().x, 0.05);
  EXPECT_EQ(chain->yaw(), 0.0);
}

TEST(DemSwimmerBody, InsertionRemovesTheOverlappingGrains) {
  const SwimmerBody body = SandfishUniform();
  ArticulatedSwimmer s(body, JointKinematics::FromBodyShape(SandfishKinematics(body, 0.22, 1.0), 4),
                       AtRest(), SomeContact());
  std::vector<Species> sp{{0.0015, 1e-5}};
  Particles p;
  long inside = 0;
  for (int i = -30; i <= 30; ++i)
    for (int j = -10; j <= 10; ++j) {
      const Vec3 x{0.0025 * i, 0.0025 * j, 0.0};
      p.Add(x, {}, 0);
      if (s.Distance(x, nullptr, nullptr, nullptr) < 0.0015 + 1e-4) ++inside;
    }
  const std::size_t before = p.size();
  EXPECT_GT(inside, 50);
  EXPECT_EQ(RemoveOverlappingParticles(s, 1e-4, &p, sp), inside);
  EXPECT_EQ(p.size(), before - static_cast<std::size_t>(inside));
  for (std::size_t i = 0; i < p.size(); ++i) {
    int m = -1;
    EXPECT_GE(s.Distance(p.x[i], &m, nullptr, nullptr), 0.0015 + 1e-4);
    EXPECT_GE(m, 0);
  }
}

// ---------------------------------------------------------------------------
// A tiny bed: a short Eq. 31 swimmer amid ~300 grains of 3 mm glass, no
// gravity, no walls, the vertical motion free, so that body + grains is a
// closed system: the total momentum is conserved to round-off at every step
// (Newton's third law through the per-face forces and the two half kicks),
// the segment forces sum to the total, 1 and 2 threads give the same bits.

struct TinyBed {
  Scene scene;
  Particles grains;
  std::shared_ptr<ArticulatedSwimmer> body;
};

TinyBed MakeTinyBed(bool frictionless = false) {
  Medium med = LoadMedium(MediumPath("glass-3mm"));
  if (frictionless) med.mu_pp = med.mu_body = 0.0;
  TinyBed b{OneSpeciesScene(med), {}, nullptr};
  SwimmerBody body;
  body.name = "tiny";
  for (int m = 0; m < 6; ++m) body.segments.push_back({0.04 / 6, 0.01, 0.01, 0.003 / 6});
  SwimmerMotion mo;
  mo.free_vertical = true;
  mo.gravity_m_s2 = {0, 0, 0};
  // 10 Hz: lateral surface speeds ~0.3 m/s, so contacts load within 300 steps.
  b.body = std::make_shared<ArticulatedSwimmer>(
      body, JointKinematics::FromBodyShape(SandfishKinematics(body, 0.25, 1.0), 10.0), mo,
      med.ParticleBody());
  const double r = b.scene.species[0].radius_m, h = 2.1 * r;
  for (int i = -14; i <= 14; ++i)
    for (int j = -7; j <= 7; ++j)
      for (int k = -5; k <= 5; ++k) {
        const Vec3 x{i * h, j * h + 0.3 * h, k * h + 0.2 * h};
        Vec3 normal;
        const double d = b.body->Distance(x, nullptr, &normal, nullptr);
        // A shell of grains, the nearest just touching, all moving toward
        // the body at 0.5 m/s so that contacts load within the run.
        if (d > 0.95 * r && d < 2.6 * r) b.grains.Add(x, -0.5 * normal, 0);
      }
  return b;
}

TEST(DemSwimmerBody, TinyBedKeepsNewtonsThirdLawAndStaysFinite) {
  TinyBed b = MakeTinyBed();
  const std::size_t n = b.grains.size();
  ASSERT_GT(n, 100u);
  ASSERT_LT(n, 500u);
  std::printf("tiny bed: %zu grains\n", n);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(b.scene, 1.0, 20);
  eo.min_rows_per_thread = 0;
  Simulation sim(b.scene, b.grains, eo);
  sim.AddIntruder(b.body);
  sim.RecomputeForces();
  const double mg = b.scene.species[0].mass_kg, M = b.body->mass();
  auto grain_momentum = [&] {
    Vec3 q;
    for (std::size_t i = 0; i < n; ++i) q += mg * sim.particles().v[i];
    return q;
  };
  Vec3 qg = grain_momentum(), qb = M * b.body->velocity();
  double largest = 0, worst = 0;
  long max_contacts = 0;
  std::vector<int> loaded(b.body->body().segments.size(), 0);
  for (int s = 0; s < 400; ++s) {
    sim.Advance(1);
    const Vec3 qg1 = grain_momentum(), qb1 = M * b.body->velocity();
    // The grains' momentum change is minus the body's, at every step.
    worst = std::max(worst, Norm((qg1 - qg) + (qb1 - qb)));
    largest = std::max(largest, Norm(qb1 - qb));
    qg = qg1;
    qb = qb1;
    Vec3 seg_sum;
    for (const Vec3& f : b.body->segment_forces()) seg_sum += f;
    EXPECT_NEAR(Norm(seg_sum - b.body->total_force()), 0.0, 1e-14 * (Norm(b.body->total_force()) + 1e-30));
    max_contacts = std::max(max_contacts, b.body->contacts());
    for (std::size_t m = 0; m < loaded.size(); ++m)
      if (Norm(b.body->segment_forces()[m]) > 0) loaded[m] = 1;
    ASSERT_TRUE(IsFinite(b.body->cm()) && std::isfinite(b.body->yaw()));
  }
  std::printf("dt %g s, contacts at most %ld, worst %g of %g\n", eo.dt_s, max_contacts, worst, largest);
  EXPECT_GT(max_contacts, 20);
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-12 * largest);
  // Inverse dynamics with the grains' forces and torques per segment: the
  // recursion ends at the tail with nothing left over.
  SwimmerJointLoads loads;
  b.body->JointLoads(&loads);
  double jmax = 0, tmax = 0;
  for (std::size_t j = 0; j < loads.force.size(); ++j) {
    jmax = std::max(jmax, Norm(loads.force[j]));
    tmax = std::max(tmax, std::abs(loads.torque[j]));
  }
  EXPECT_GT(tmax, 0.0);
  EXPECT_LT(Norm(loads.tail_force_residual), 1e-7 * jmax);
  EXPECT_LT(std::abs(loads.tail_torque_residual), 1e-7 * tmax);
  int segments_loaded = 0;
  for (int l : loaded) segments_loaded += l;
  EXPECT_EQ(segments_loaded, 6);  // every segment was touched: forces are reported per segment
  EXPECT_LT(Norm(b.body->cm()), 0.01);  // m: the body stayed where it was, give or take
}

// Without friction every force between grains, and between a grain and the
// body, acts along the line through the grain's centre and the contact
// point, so the total angular momentum about the vertical (grains' r × m v,
// the body's M X × V + L) is conserved to round-off; this checks the torque
// the engine hands over (Intruder::ReceiveContact) and the contact points.
TEST(DemSwimmerBody, TinyFrictionlessBedConservesAngularMomentum) {
  TinyBed b = MakeTinyBed(/*frictionless=*/true);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(b.scene, 1.0, 20);
  Simulation sim(b.scene, b.grains, eo);
  sim.AddIntruder(b.body);
  sim.RecomputeForces();
  const double mg = b.scene.species[0].mass_kg, M = b.body->mass();
  auto lz = [&](double* scale) {
    double l = 0;
    *scale = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      const Vec3 x = sim.particles().x[i], v = sim.particles().v[i];
      l += mg * (x.x * v.y - x.y * v.x);
      *scale += mg * std::abs(x.x * v.y - x.y * v.x);
    }
    const Vec3 X = b.body->cm(), V = b.body->velocity();
    return l + M * (X.x * V.y - X.y * V.x) + b.body->angular_momentum();
  };
  double scale;
  const double l0 = lz(&scale);
  double worst = 0, body_change = 0;
  const double lb0 = b.body->angular_momentum();
  for (int s = 0; s < 400; ++s) {
    sim.Advance(1);
    double sc;
    worst = std::max(worst, std::abs(lz(&sc) - l0));
    scale = std::max(scale, sc);
    body_change = std::max(body_change, std::abs(b.body->angular_momentum() - lb0));
  }
  std::printf("frictionless bed: |dL_z| %g, body's L changed by up to %g, grain scale %g\n", worst, body_change, scale);
  EXPECT_GT(body_change, 1e-9);  // kg m²/s: the grains did torque the body
  EXPECT_LT(worst, 1e-12 * scale);
}

// A swimmer joining a simulation that is not at t = 0 (a restored bed)
// starts its clock there: the same run shifted in time gives the same bits.
TEST(DemSwimmerBody, TheBodysClockStartsWhereTheSimulationIs) {
  Vec3 cm[2];
  for (int shifted = 0; shifted < 2; ++shifted) {
    TinyBed b = MakeTinyBed();
    EngineOptions eo;
    eo.max_impact_speed_m_s = 1.0;
    eo.dt_s = ChooseTimeStep(b.scene, 1.0, 20);
    Simulation sim(b.scene, b.grains, eo);
    const long start = shifted ? 1000 : 0;
    if (shifted) sim.Restore(b.grains, start, 0, b.grains.x);
    SwimmerMotion mo;
    mo.free_vertical = true;
    mo.gravity_m_s2 = {0, 0, 0};
    mo.initial_time_s = sim.time();
    const double t0 = sim.time();
    // The tiny bed's gait, started at t0 (held at τ = 0 before).
    auto body = std::make_shared<ArticulatedSwimmer>(
        b.body->body(), JointKinematics::FromBodyShape(SandfishKinematics(b.body->body(), 0.25, 1.0), 10.0, t0),
        mo, b.body->Params());
    sim.AddIntruder(body);
    sim.RecomputeForces();
    sim.Advance(100);
    cm[shifted] = body->cm();
    EXPECT_LT(Norm(body->velocity()), 1.0);  // m/s: no jump over the gap
  }
  EXPECT_NEAR(Norm(cm[0] - cm[1]), 0.0, 1e-12);
}

// A checkpoint of the grains (io.hpp) and the swimmer's State(): the run
// continues bit for bit.
TEST(DemSwimmerBody, ACheckpointContinuesBitForBit) {
  TinyBed b = MakeTinyBed();
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(b.scene, 1.0, 20);
  Simulation a(b.scene, b.grains, eo);
  a.AddIntruder(b.body);
  a.RecomputeForces();
  a.Advance(150);
  const std::string bytes = SerializeState(a, StateKind::CHECKPOINT);
  const SwimmerState saved = b.body->State();
  a.Advance(150);
  TinyBed fresh = MakeTinyBed();
  fresh.body->Restore(saved);
  Simulation c = RestoreSimulation(ParseState(bytes, "mem"), 1);
  c.AddIntruder(fresh.body);
  c.Advance(150);
  const SwimmerState x = b.body->State(), y = fresh.body->State();
  EXPECT_EQ(std::memcmp(&x.cm_m, &y.cm_m, sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(&x.velocity_m_s, &y.velocity_m_s, sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(&x.yaw_rad, &y.yaw_rad, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&x.angular_momentum, &y.angular_momentum, sizeof(double)), 0);
  EXPECT_EQ(0, std::memcmp(a.particles().x.data(), c.particles().x.data(), a.particles().size() * sizeof(Vec3)));
  EXPECT_NE(x.angular_momentum, saved.angular_momentum);  // it moved on after the checkpoint
}

TEST(DemSwimmerBody, TinyBedGivesTheSameBitsOnOneAndTwoThreads) {
  Vec3 cm[2];
  double yaw[2];
  for (int t = 0; t < 2; ++t) {
    TinyBed b = MakeTinyBed();
    EngineOptions eo;
    eo.max_impact_speed_m_s = 1.0;
    eo.dt_s = ChooseTimeStep(b.scene, 1.0, 20);
    eo.min_rows_per_thread = 0;
    eo.threads = t + 1;
    Simulation sim(b.scene, b.grains, eo);
    sim.AddIntruder(b.body);
    sim.RecomputeForces();
    sim.Advance(200);
    cm[t] = b.body->cm();
    yaw[t] = b.body->yaw();
  }
  EXPECT_EQ(std::memcmp(&cm[0], &cm[1], sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(&yaw[0], &yaw[1], sizeof(double)), 0);
}

}  // namespace
}  // namespace grft::dem
