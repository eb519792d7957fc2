// RunSwimmer (issue 15 item 3) on a tiny bed: a lattice of 3 mm grains in a
// walled box around a 6-segment body, no gravity, one short cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/dem/swim_run.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;

SwimmerBody TinyBody() {
  SwimmerBody body;
  body.name = "tiny";
  for (int m = 0; m < 6; ++m) body.segments.push_back({0.04 / 6, 0.01, 0.01, 0.003 / 6});
  return body;
}

// A simple-cubic lattice (spacing 2.1 r: no contacts at rest) in a walled
// box 7 cm x 3 cm x 2.2 cm, one spacing clear of the side walls (a lattice
// jammed against them trips the overlap guard), the body to be inserted
// along x at its centre.
Simulation TinyBed() {
  Medium med = LoadMedium(MediumPath("glass-3mm"));
  Scene sc = OneSpeciesScene(med);
  const double lx = 0.07, ly = 0.03, lz = 0.022;
  AddBoxWalls(&sc, lx, ly, med.mu_body, med.mu_body);
  sc.box_m = {lx, ly, lz};
  const double r = sc.species[0].radius_m, h = 2.1 * r;
  // Symmetric under the half turn about the vertical through the box's
  // centre (x, y) -> (lx - x, ly - y): the offsets from the centre are ±i h.
  Particles p;
  const int nx = static_cast<int>((0.5 * lx - 1.05 * r) / h) - 1, ny = static_cast<int>((0.5 * ly - 1.05 * r) / h) - 1;
  for (int i = -nx; i <= nx; ++i)
    for (int j = -ny; j <= ny; ++j)
      for (double z = r * 1.05; z < lz - r; z += h) p.Add({0.5 * lx + i * h, 0.5 * ly + j * h, z}, {0, 0, 0}, 0);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 20);
  eo.min_rows_per_thread = 0;
  return Simulation(sc, std::move(p), eo);
}

SwimRunOptions TinyOptions() {
  SwimRunOptions o;
  o.frequency_Hz = 10.0;
  o.cycles = 1.0;
  o.average_cycles = 1.0;
  o.start_cm_m = {0.035, 0.015, 0.011};
  o.sample_every = 20;
  return o;
}

TEST(DemSwimRun, TinyBedGivesFiniteMeasures) {
  const Simulation bed = TinyBed();
  const SwimmerBody body = TinyBody();
  const auto shape = SandfishKinematics(body, 0.25, 1.0);
  const SwimRunResult r = RunSwimmer(bed, body, shape, TinyOptions());
  std::printf("tiny swim: %ld grains (%ld removed), %ld steps, eta %g, %g bl/cycle, yaw %g deg, "
              "lateral rms %g m, power %g W, COT %g, %.2f s\n",
              r.particles, r.removed_particles, r.steps, r.wave_efficiency, r.speed_per_cycle,
              r.yaw_amplitude_deg, r.lateral_rms_mean_m, r.mean_power_W, r.cost_of_transport, r.wall_seconds);
  ASSERT_EQ(r.status, SwimStatus::COMPLETED);
  EXPECT_GT(r.removed_particles, 0);
  EXPECT_GT(r.particles, 100);
  EXPECT_TRUE(std::isfinite(r.wave_efficiency));
  EXPECT_TRUE(std::isfinite(r.yaw_amplitude_deg));
  EXPECT_TRUE(std::isfinite(r.mean_power_W));
  ASSERT_EQ(r.lateral_rms_m.size(), 6u);
  for (double v : r.lateral_rms_m) EXPECT_TRUE(std::isfinite(v) && v > 0);
  // The RMS joint torques: one per joint, and the RMS of the series' torques.
  ASSERT_EQ(r.joint_torque_rms_Nm.size(), 5u);
  {
    const std::size_t joint = 2;
    double sum = 0;
    for (const auto& tau : r.series.joint_torque_Nm) sum += tau[joint] * tau[joint];
    // The window is the whole (one-cycle) run: every sample.
    EXPECT_NEAR(r.joint_torque_rms_Nm[joint], std::sqrt(sum / static_cast<double>(r.series.joint_torque_Nm.size())),
                1e-12 * r.joint_torque_rms_Nm[joint]);
    EXPECT_GT(r.joint_torque_rms_Nm[joint], 0.0);
  }
  // The samples: one at the start, then every sample_every steps.
  EXPECT_EQ(r.series.time_s.size(), static_cast<std::size_t>((r.steps + 19) / 20 + 1));
  EXPECT_EQ(r.series.segment_force_N.front().size(), 6u);
  // η and the speed per cycle are the same speed in two units: their ratio
  // is L / λ exactly.
  EXPECT_NEAR(r.speed_per_cycle * r.body_length_m, r.wave_efficiency * r.wavelength_m,
              1e-12 * std::abs(r.wave_efficiency * r.wavelength_m) + 1e-300);
  // The grains did work on nothing: the actuators did work on the grains.
  EXPECT_GT(r.mean_power_W, 0.0);
}

// The bed is symmetric under the half turn about the vertical through the
// start point, so a swimmer started heading -x (yaw pi) is the rotated image
// of the one heading +x: the same speed along its heading, the same yaw
// amplitude and power, and the lab displacement reverses. Not to round-off:
// the neighbour lists visit the grains in another order and sin(pi) is not
// 0, and the grains' collisions amplify those 1e-16 differences (0.3 % seen
// after one cycle); a frame error in any measure (the heading projection,
// the yaw, the lateral axis) would be of order 1.
TEST(DemSwimRun, HalfTurnedSwimmerSwimsTheSame) {
  const Simulation bed = TinyBed();
  const SwimmerBody body = TinyBody();
  const auto shape = SandfishKinematics(body, 0.25, 1.0);
  SwimRunOptions o = TinyOptions();
  const SwimRunResult a = RunSwimmer(bed, body, shape, o);
  o.start_yaw_rad = 3.14159265358979323846;
  const SwimRunResult b = RunSwimmer(bed, body, shape, o);
  std::printf("half turn: eta %.12g vs %.12g, yaw %.12g vs %.12g, power %.12g vs %.12g, dx %.12g vs %.12g\n",
              a.wave_efficiency, b.wave_efficiency, a.yaw_amplitude_deg, b.yaw_amplitude_deg, a.mean_power_W,
              b.mean_power_W, a.displacement_m.x, b.displacement_m.x);
  EXPECT_EQ(a.removed_particles, b.removed_particles);
  ASSERT_EQ(a.status, SwimStatus::COMPLETED);
  ASSERT_EQ(b.status, SwimStatus::COMPLETED);
  ASSERT_GT(std::abs(a.displacement_m.x), 1e-3);  // m: it did move
  EXPECT_NEAR(b.wave_efficiency, a.wave_efficiency, 0.02 * std::abs(a.wave_efficiency));
  EXPECT_NEAR(b.displacement_m.x, -a.displacement_m.x, 0.02 * std::abs(a.displacement_m.x));
  EXPECT_NEAR(b.yaw_amplitude_deg, a.yaw_amplitude_deg, 0.02 * a.yaw_amplitude_deg);
  EXPECT_NEAR(b.mean_power_W, a.mean_power_W, 0.02 * a.mean_power_W);
  EXPECT_NEAR(b.lateral_rms_mean_m, a.lateral_rms_mean_m, 0.02 * a.lateral_rms_mean_m);
}

TEST(DemSwimRun, RefusesBadOptions) {
  const Simulation bed = TinyBed();
  const SwimmerBody body = TinyBody();
  const auto shape = SandfishKinematics(body, 0.25, 1.0);
  SwimRunOptions o = TinyOptions();
  o.average_cycles = 2.0;
  EXPECT_THROW(RunSwimmer(bed, body, shape, o), Error);
  o = TinyOptions();
  o.frequency_Hz = 0.0;
  EXPECT_THROW(RunSwimmer(bed, body, shape, o), Error);
}

// The [swimmer] keys map onto the kinematics grft swim takes: Eq. 32 with
// N segments for the robot, Eq. 31 with one link per segment otherwise.
TEST(DemSwimRun, SceneKeysGiveTheKinematics) {
  namespace fs = std::filesystem;
  const fs::path f = fs::temp_directory_path() / "grft_swim_scene_test.toml";
  auto load = [&](const std::string& swimmer, const std::string& body) {
    std::ofstream(f) << "[swimmer]\n" << swimmer << "\n[body]\n" << body << "\n[bed]\nmedium = \""
                     << MediumPath("plastic-6mm") << "\"\nbox_m = [0.6, 0.2, 0.08]\n";
    return LoadSwimScene(f);
  };
  SwimScene robot = load("kinematics = \"robot\"\nsegments = 7\namplitude_ratio = 0.2\nperiods = 1.5",
                         "preset = \"robot\"");
  const auto k = robot.Shape();
  EXPECT_EQ(k.kind, kinematics::BodyKind::ROBOT_EQ32);
  EXPECT_EQ(k.segments, 7);
  EXPECT_EQ(k.periods, 1.5);
  EXPECT_EQ(robot.body.segments.size(), 49u);
  EXPECT_EQ(robot.swimmer.name, "grft_swim_scene_test");
  SwimScene fish = load("amplitude_ratio = 0.25", "preset = \"sandfish-uniform\"");
  EXPECT_EQ(fish.Shape().kind, kinematics::BodyKind::SEGMENTED_EQ31);
  EXPECT_EQ(fish.Shape().segments, 60);
  EXPECT_EQ(fish.Shape().amplitude_ratio, 0.25);
  // Robot-only keys on Eq. 31, an unknown key, a missing [body]: refused.
  EXPECT_THROW(load("segments = 7", "preset = \"sandfish-uniform\""), Error);
  EXPECT_THROW(load("amplitude = 0.2", "preset = \"sandfish-uniform\""), Error);
  std::ofstream(f) << "[swimmer]\n[bed]\nmedium = \"x.toml\"\nbox_m = [0.6, 0.2, 0.08]\n";
  EXPECT_THROW(LoadSwimScene(f), Error);
  fs::remove(f);
}

}  // namespace
}  // namespace grft::dem
