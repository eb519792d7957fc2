// Benchmarks for the 3D RFT (issue 20): the force and torque on a body of
// about 10,000 elements against a plain loop over the same elements (the
// same transforms, depth and leading test, summing area × depth × normal,
// no law), and a 1,000-step wheel trajectory. Compare ratios between rows
// of one run, not absolute times.
#include <benchmark/benchmark.h>

#include <cmath>

#include "grft/core/units.hpp"
#include "grft/rft3d/body.hpp"
#include "grft/rft3d/motion.hpp"
#include "grft/rft3d/rft3d.hpp"

namespace {
using namespace grft::rft3d;

// A sphere of radius 2 cm with the coarsest h giving at least 10,000
// triangles (10,016).
const Body& Sphere10k() {
  static const Body b = [] {
    double h = 0.004;
    Body s = MakeSphere(0.02, h);
    while (s.elements.size() < 10000) s = MakeSphere(0.02, h *= 0.99);
    return s;
  }();
  return b;
}

Pose Sunk() {
  Pose p;
  p.rotation = Pose::FromRollPitchYaw(0.1, 0.2, 0.3);
  p.position_m = Vec3(0, 0, -0.015);
  return p;
}

Twist Motion() {
  Twist t;
  t.velocity_m_s = Vec3(0.1, 0.02, -0.05);
  t.angular_velocity_rad_s = Vec3(0.3, 1.0, -0.2);
  return t;
}

// Baseline: the loop without the law (what any element sum costs).
void BM_PlainLoop10k(benchmark::State& st) {
  const Body& b = Sphere10k();
  const Pose p = Sunk();
  const Twist t = Motion();
  for (auto _ : st) {
    Vec3 F = Vec3::Zero(), T = Vec3::Zero();
    for (const Element& e : b.elements) {
      const Vec3 r = p.rotation * e.center;
      const Vec3 n = p.rotation * e.normal;
      const Vec3 v = t.velocity_m_s + t.angular_velocity_rad_s.cross(r);
      const double d = -(r.z() + p.position_m.z());
      if (!(d > 0) || !(n.dot(v) > 0)) continue;
      const Vec3 f = (e.area_m2 * d) * n;
      F += f;
      T += r.cross(f);
    }
    benchmark::DoNotOptimize(F);
    benchmark::DoNotOptimize(T);
  }
  st.counters["elements"] = static_cast<double>(b.elements.size());
}
BENCHMARK(BM_PlainLoop10k)->Unit(benchmark::kMicrosecond);

void BM_ForceTorque10k(benchmark::State& st) {
  const Body& b = Sphere10k();
  const LiElementLaw law(LiSeries::Generic(1e6));
  const Pose p = Sunk();
  const Twist t = Motion();
  for (auto _ : st) benchmark::DoNotOptimize(EvaluateForces(b, law, p, t));
  st.counters["elements"] = static_cast<double>(b.elements.size());
}
BENCHMARK(BM_ForceTorque10k)->Unit(benchmark::kMicrosecond);

void BM_WheelTrajectory1000Steps(benchmark::State& st) {
  const Body w = MakeWheel(0.1, 0.08, 12, 0.01, 0.004, 0.005);
  const LiElementLaw law(LiSeries::Generic(1e6));
  WheelRolling m;
  m.radius_m = 0.1;
  m.axle_z_m = 0.08;
  m.slip = 0.3;
  m.angular_speed_rad_s = 2.0;
  m.duration_s = grft::kPi;
  m.steps = 1000;
  for (auto _ : st) benchmark::DoNotOptimize(RunTrajectory(w, law, m, {}));
  st.counters["elements"] = static_cast<double>(w.elements.size());
}
BENCHMARK(BM_WheelTrajectory1000Steps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
