// RunSwimmer (issue 15 item 3) on a tiny bed: a lattice of 3 mm grains in a
// walled box around a 6-segment body, no gravity, one short cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

// A simple-cubic lattice (spacing 2.1 r: no contacts at rest) filling a
// walled box 7 cm x 3 cm x 2.2 cm, the body to be inserted along x at its
// centre.
Simulation TinyBed() {
  Medium med = LoadMedium(MediumPath("glass-3mm"));
  Scene sc = OneSpeciesScene(med);
  const double lx = 0.07, ly = 0.03, lz = 0.022;
  AddBoxWalls(&sc, lx, ly, med.mu_body, med.mu_body);
  sc.box_m = {lx, ly, lz};
  const double r = sc.species[0].radius_m, h = 2.1 * r;
  Particles p;
  for (double x = r * 1.05; x < lx - r; x += h)
    for (double y = r * 1.05; y < ly - r; y += h)
      for (double z = r * 1.05; z < lz - r; z += h) p.Add({x, y, z}, {0, 0, 0}, 0);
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

}  // namespace
}  // namespace grft::dem
