// Trajectories and quasi-static equilibria (motion.hpp) against closed forms
// and physical signs.
#include "grft/rft3d/motion.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/lift/li2013.hpp"

namespace grft::rft3d {
namespace {

constexpr double kZeta = 3.0e5;

LiElementLaw Generic() { return LiElementLaw(LiSeries::Generic(kZeta)); }

TEST(LegRotation, HangingPlateSweptAboutItsTopEdgeMatchesTheClosedForm) {
  // A plate L long hanging from a hip at the surface, rotating about +y:
  // every point moves along −x at a speed ∝ its depth ℓ; rate independence
  // makes each element a vertical plate dragged horizontally, so
  //   F_x = ζ α_x(π/2, 0) w L²/2,   F_z = ζ α_z(π/2, 0) w L²/2,
  //   τ_y = −ζ α_x(π/2, 0) w L³/3 (about the hip).
  // Thin: the rotation makes the front half of the bottom edge move slightly
  // down, so the edge (area ∝ t) leads with α(0, ~0); at t = 10 µm that is
  // below 1e-4 of the face's force.
  const double L = 0.06, w = 0.02, t = 1e-5;
  Body plate = MakePlate(L, w, t, 0.002);
  Mesh m = plate.mesh;
  for (auto& v : m.vertices) v.x() += L / 2;  // spans x ∈ [0, L]: the hip at one end
  plate = BodyFromMesh(m, "hanging plate");
  LegRotation leg;
  leg.angular_speed_rad_s = 2.0;
  leg.start_angle_rad = M_PI / 2;  // body +x → lab −z: hanging down
  leg.sweep_rad = 0.2;
  leg.steps = 3;
  const Trajectory tr = RunTrajectory(plate, Generic(), leg, {});
  ASSERT_EQ(tr.samples.size(), 3u);
  const ForceResult& f = tr.samples[0].forces;
  const lift::Li2013Alpha a = lift::Li2013Generic(M_PI / 2, 0.0);
  EXPECT_NEAR(f.force_N.x(), kZeta * a.alpha_x * w * L * L / 2, 1e-4 * kZeta * a.alpha_x * w * L * L);
  EXPECT_NEAR(f.force_N.z(), kZeta * a.alpha_z * w * L * L / 2, 1e-3 * kZeta * a.alpha_z * w * L * L);
  // The centroid rule is not exact for the ℓ² moment: O(h²).
  EXPECT_NEAR(f.torque_N_m.y(), -kZeta * a.alpha_x * w * L * L * L / 3, 2e-3 * kZeta * w * L * L * L);
  // Later samples: rotated by 0.1 and 0.2 rad.
  EXPECT_NEAR(tr.samples[2].angle_rad, 0.2, 1e-15);
  EXPECT_NEAR(tr.samples[2].time_s, 0.1, 1e-15);
}

TEST(WheelRolling, PlainWheelForceIsSteadyAndThrustGrowsWithSlip) {
  const double R = 0.05, W = 0.04;
  const Body wheel = MakeWheel(R, W, 0, 0, 0, 0.004);
  WheelRolling m;
  m.radius_m = R;
  m.axle_z_m = R - 0.01;  // 1 cm sinkage
  m.angular_speed_rad_s = 2.0;
  m.duration_s = 1.0;
  m.steps = 50;
  double prev = -1e300;
  for (double s : {-0.5, 0.0, 0.3, 0.6, 1.0}) {
    m.slip = s;
    const Trajectory t = RunTrajectory(wheel, Generic(), m, {});
    const ForceResult mean = MeanForces(t);
    // Steady to the mesh's discreteness (a polygon wheel).
    for (const auto& smp : t.samples)
      EXPECT_NEAR(smp.forces.force_N.z(), mean.force_N.z(), 0.05 * mean.force_N.z());
    EXPECT_GT(mean.force_N.z(), 0.0);
    if (s <= 0.6) {
      EXPECT_GT(mean.force_N.x(), prev) << "slip " << s;  // drawbar pull grows with slip
    }
    prev = mean.force_N.x();
    if (s == -0.5) {
      EXPECT_LT(mean.force_N.x(), 0.0);  // towed faster than it rolls: resisted
    }
    if (s == 1.0) {
      EXPECT_GT(mean.force_N.x(), 0.0);  // spinning in place pushes forward
    }
    // Driven (s > 0), the grains resist the spin: the torque opposes ω (+y).
    if (s > 0) {
      EXPECT_LT(mean.torque_N_m.y(), 0.0);
    }
  }
}

TEST(FootSinkage, FlatFootSinksToTheClosedFormDepth) {
  // A horizontal plate foot carrying W sinks until ζ A d = W.
  const double lx = 0.05, wy = 0.04, t = 0.002, W = 20.0;
  const Body foot = MakePlate(lx, wy, t, 0.01);
  const SinkageResult r = FootSinkage(foot, Generic(), Eigen::Matrix3d::Identity(), W, {});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.sinkage_m, W / (kZeta * lx * wy), 1e-10);
  EXPECT_NEAR(r.forces.force_N.z(), W, 1e-8);
}

TEST(FootSinkage, TooLargeALoadIsRefusedWithTheCapacity) {
  const Body foot = MakePlate(0.01, 0.01, 0.002, 0.01);
  try {
    FootSinkage(foot, Generic(), Eigen::Matrix3d::Identity(), 1e9, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot carry"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FootSinkage(foot, Generic(), Eigen::Matrix3d::Identity(), -1.0, {}), Error);
  EXPECT_THROW(FootSinkage(foot, Generic(), Eigen::Matrix3d::Identity(), NAN, {}), Error);
}

TEST(WheelSinkage, CarriesTheLoadAndSinksDeeperUnderMore) {
  const double R = 0.05;
  const Body wheel = MakeWheel(R, 0.04, 6, 0.005, 0.003, 0.004);
  WheelRolling m;
  m.radius_m = R;
  m.angular_speed_rad_s = 2.0;
  m.slip = 0.2;
  double prev = -1e300;
  for (double load : {5.0, 10.0, 20.0}) {
    const SinkageResult r = WheelSinkage(wheel, Generic(), m, 6, 8, load, {});
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(r.forces.force_N.z(), load, 1e-6 * load);
    EXPECT_GT(r.sinkage_m, prev);
    prev = r.sinkage_m;
  }
}

TEST(Motion, InvalidTrajectoriesAreRefused) {
  const Body box = MakeBox(0.02, 0.02, 0.02, 0.01);
  WheelRolling w;
  w.slip = 2.0;
  EXPECT_THROW(RunTrajectory(box, Generic(), w, {}), Error);
  w.slip = 0.0;
  w.steps = 0;
  EXPECT_THROW(RunTrajectory(box, Generic(), w, {}), Error);
  LegRotation leg;
  leg.angular_speed_rad_s = NAN;
  EXPECT_THROW(RunTrajectory(box, Generic(), leg, {}), Error);
  LinearIntrusion li;
  li.direction = Vec3(1, 1, 0);  // not a unit vector
  EXPECT_THROW(RunTrajectory(box, Generic(), li, {}), Error);
}

TEST(LinearIntrusion, PlateIntrudingAlongALineFeelsDepthProportionalForce) {
  // Straight down, a horizontal plate's force grows linearly with depth.
  const double lx = 0.03, wy = 0.03, t = 0.001;
  const Body plate = MakePlate(lx, wy, t, 0.01);
  LinearIntrusion m;
  m.start.position_m = Vec3(0, 0, -0.01);
  m.direction = -Vec3::UnitZ();
  m.speed_m_s = 0.01;
  m.distance_m = 0.04;
  m.steps = 5;
  const Trajectory tr = RunTrajectory(plate, Generic(), m, {});
  for (const auto& s : tr.samples) {
    const double d = -s.pose.position_m.z() + t / 2;
    EXPECT_NEAR(s.forces.force_N.z(), kZeta * lx * wy * d, 1e-9);
  }
}

}  // namespace
}  // namespace grft::rft3d
