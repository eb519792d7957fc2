// Bodies, media and the α-map fit as grft rft3d and the Python module build
// them (rft3d/setup.hpp).
#include "grft/rft3d/setup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft3d {
namespace {

const std::string kSrc = std::string(GRFT_SOURCE_DIR) + "/";

std::string MessageOf(const BodySpec& b) {
  try {
    MakeBody(b);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Rft3dSetup, BodyFromKindAndSizes) {
  BodySpec b;
  b.body = "plate";
  b.length_m = 0.05;
  b.width_m = 0.04;
  b.thickness_m = 0.005;
  const BodySetup s = MakeBody(b);
  const Body direct = MakePlate(0.05, 0.04, 0.005, 0.05 / 20);
  EXPECT_EQ(s.body.elements.size(), direct.elements.size());
  EXPECT_EQ(s.body.name, direct.name);
  EXPECT_EQ(std::get<std::string>(s.info.Get("kind")), "plate");
  EXPECT_EQ(std::get<std::int64_t>(s.info.Get("elements")), static_cast<std::int64_t>(direct.elements.size()));
  EXPECT_EQ(std::get<double>(s.info.Get("area_m2")), direct.TotalArea());
}

TEST(Rft3dSetup, BodyErrorsNameTheFlag) {
  BodySpec b;
  EXPECT_NE(MessageOf(b).find("give exactly one body"), std::string::npos);
  b.body = "plate";
  b.length_m = 0.05;
  b.width_m = 0.04;
  EXPECT_EQ(MessageOf(b), "--thickness-m is required for a plate");
  b.thickness_m = 0.005;
  b.radius_m = 0.01;
  EXPECT_EQ(MessageOf(b), "--radius-m does not apply to --body plate");
  BodySpec c;
  c.body = "c-leg";
  c.radius_m = 0.03;
  c.width_m = 0.01;
  c.thickness_m = 0.004;
  const BodySetup leg = MakeBody(c);
  EXPECT_EQ(std::get<double>(leg.info.Get("arc_deg")), 180.0);
  BodySpec w;
  w.body = "wheel";
  w.radius_m = 0.05;
  w.width_m = 0.03;
  w.grousers = 6;
  EXPECT_EQ(MessageOf(w), "--grouser-height-m is required for a wheel with grousers");
}

TEST(Rft3dSetup, MediumDefaultsToLisGenericShape) {
  const MediumSetup m = MakeMedium(MediumSpec{}, EvaluateOptions{});
  EXPECT_EQ(std::get<std::string>(m.info.Get("kind")), "li2013-generic");
  EXPECT_EQ(std::get<double>(m.info.Get("zeta_N_m3")), 1e6);
  MediumSpec two;
  two.zeta_N_m3 = 1e5;
  two.medium = kSrc + "fits/plastic-6mm-dem-rft3d.toml";
  EXPECT_THROW(MakeMedium(two, EvaluateOptions{}), Error);
  MediumSpec depth;
  depth.table_depth_m = 0.04;
  EXPECT_THROW(MakeMedium(depth, EvaluateOptions{}), Error);
  MediumSpec set;
  set.medium = kSrc + "fits/plastic-6mm-dem-rft3d.toml";
  const MediumSetup s = MakeMedium(set, EvaluateOptions{});
  EXPECT_EQ(std::get<std::string>(s.info.Get("kind")), "li2013");
}

TEST(Rft3dSetup, ForcesAboveTheSurfaceAreRefused) {
  BodySpec b;
  b.body = "sphere";
  b.radius_m = 0.01;
  const BodySetup s = MakeBody(b);
  const MediumSetup m = MakeMedium(MediumSpec{}, EvaluateOptions{});
  Pose p;
  p.position_m = Vec3(0, 0, 0.5);
  Twist t;
  t.velocity_m_s = Vec3(0, 0, -1);
  EXPECT_THROW(EvaluateSubmergedForces(s.body, *m.law, p, t, m.options), Error);
  p.position_m = Vec3(0, 0, -0.05);
  const ForceResult r = EvaluateSubmergedForces(s.body, *m.law, p, t, m.options);
  EXPECT_EQ(r.force_N, EvaluateForces(s.body, *m.law, p, t, m.options).force_N);
  EXPECT_GT(r.force_N.z(), 0);
}

TEST(Rft3dSetup, AlphaMapFitWithGenericComparisonAndProvenance) {
  const Table t = ReadCsv(kSrc + "data/dem/plastic-6mm-plate-intrusion.csv");
  AlphaFitOptions o;
  const AlphaMapFit f = FitAlphaMap(t, o, "map.csv", "my-set", "the command");
  EXPECT_EQ(f.samples.size(), t.rows());
  EXPECT_EQ(f.beta_deg.size(), t.rows());
  EXPECT_EQ(f.generic.form, AlphaFitForm::GENERIC_SCALED);
  EXPECT_EQ(f.set.name, "my-set");
  bool has_command = false;
  for (const auto& [k, v] : f.set.provenance) has_command = has_command || (k == "fit_command" && v == "the command");
  EXPECT_TRUE(has_command);
  EXPECT_EQ(f.fit.parameters, FitAlpha(AlphaSamplesFromTable(t), o).parameters);
}

TEST(Rft3dSetup, WheelRollsAtTheSinkageOrTheLoad) {
  BodySpec b;
  b.body = "wheel";
  b.radius_m = 0.05;
  b.width_m = 0.03;
  const BodySetup body = MakeBody(b);
  const MediumSetup m = MakeMedium(MediumSpec{}, EvaluateOptions{});
  WheelRolling w = DefaultWheelRolling();
  EXPECT_EQ(w.steps, 360);
  w.steps = 12;
  w.slip = 0.2;
  WheelInputs in;
  EXPECT_THROW(CheckWheelInputs(b, in), Error);  // neither sinkage nor load
  in.sinkage_m = 0.01;
  const TrajectoryRun run = RollWheel(body, m, b, w, in);
  // The same trajectory as the motion built by hand.
  WheelRolling direct = w;
  direct.radius_m = 0.05;
  direct.duration_s = 2 * kPi / w.angular_speed_rad_s;
  direct.axle_z_m = 0.0 + 0.05 - 0.01;
  const Trajectory t = RunTrajectory(body.body, *m.law, direct, m.options);
  EXPECT_EQ(run.wheel.axle_z_m, direct.axle_z_m);
  ASSERT_EQ(run.trajectory.samples.size(), t.samples.size());
  EXPECT_EQ(run.trajectory.samples[5].forces.force_N, t.samples[5].forces.force_N);
  EXPECT_EQ(std::get<double>(run.info.Get("drawbar_pull_N")), MeanForces(t).force_N.x());
  in.sinkage_m = std::nan("");
  in.load_N = 5;
  in.phases = 4;
  const TrajectoryRun loaded = RollWheel(body, m, b, w, in);
  EXPECT_TRUE(std::get<bool>(loaded.info.Get("sinkage_converged")));
  EXPECT_NEAR(MeanForces(loaded.trajectory).force_N.z(), 5.0, 0.5);
}

TEST(Rft3dSetup, IntrusionDirectionAndSubmergedTrajectories) {
  const Vec3 down = IntrusionDirection(90, nullptr, "");
  EXPECT_NEAR(down.z(), -1.0, 1e-15);
  const Vec3 d(3, 0, -4);
  EXPECT_EQ(IntrusionDirection(std::nan(""), &d, "3,0,-4"), d.normalized());
  EXPECT_THROW(IntrusionDirection(std::nan(""), nullptr, ""), Error);
  const Vec3 zero = Vec3::Zero();
  EXPECT_THROW(IntrusionDirection(std::nan(""), &zero, "0,0,0"), Error);
  EXPECT_THROW(IntrusionDirection(200, nullptr, ""), Error);
  BodySpec b;
  b.body = "sphere";
  b.radius_m = 0.01;
  const BodySetup body = MakeBody(b);
  const MediumSetup m = MakeMedium(MediumSpec{}, EvaluateOptions{});
  LinearIntrusion li = DefaultLinearIntrusion();
  EXPECT_EQ(li.steps, 101);
  li.steps = 3;
  li.start.position_m = Vec3(0, 0, 1);
  li.direction = Vec3::UnitX();
  EXPECT_THROW(RequireSubmerged(RunTrajectory(body.body, *m.law, li, m.options), m.options), Error);
  li.start.position_m = Vec3(0, 0, -0.05);
  EXPECT_NO_THROW(RequireSubmerged(RunTrajectory(body.body, *m.law, li, m.options), m.options));
  EXPECT_EQ(DefaultLegRotation().steps, 181);
}

}  // namespace
}  // namespace grft::rft3d
