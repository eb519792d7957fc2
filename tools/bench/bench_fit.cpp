// Benchmarks of grft fit: one Eq. 13 fit with covariance on 20 points
// (target < 5 ms), against two baselines measured in the same run: a plain
// evaluation of the 40 residuals (double) and one rft::Solve (Eq. 9).
//
//   build/tools/bench/bench_fit --benchmark_min_time=0.5
// docs/validation.md (section 3) reports the ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "grft/core/units.hpp"
#include "grft/fit/fit.hpp"
#include "grft/fit/propagate.hpp"
#include "grft/fit/synthesize.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace {

using namespace grft;

const forcelaw::ParameterSet& Set() {
  static const forcelaw::ParameterSet s =
      forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  return s;
}

const fit::DragTable& Table20() {
  static const fit::DragTable t = [] {
    fit::SynthesisOptions so;
    so.angles_deg.clear();
    for (int i = 0; i < 20; ++i) so.angles_deg.push_back(90.0 * i / 19.0);
    so.noise_rel = 0.05;
    so.seed = 1;
    return fit::Synthesize(Set(), "glass-3mm-lp.toml", so);
  }();
  return t;
}

// Baseline 1: the 40 residuals of the problem, evaluated once in double.
void BM_ResidualEvaluation20(benchmark::State& state) {
  const fit::DragTable& t = Table20();
  const fit::ModelSetup s;
  const std::vector<double> p = fit::ParametersFromSet(Set(), fit::FitModel::EQ13, fit::RodPart::SIDEWALL);
  for (auto _ : state) {
    double sum = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto f = fit::ModelForces(s, p.data(), t.psi_deg[i] * grft::kPi / 180.0);
      sum += (f.perp - t.F_perp_N[i]) / t.F_perp_std_N[i] + (f.par - t.F_par_N[i]) / t.F_par_std_N[i];
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_ResidualEvaluation20);

// Baseline 2: one cycle-averaged RFT solve (Eq. 9) with the same law.
void BM_RftSolve(benchmark::State& state) {
  rft::Waveform w;
  w.body_length_m = Set().body.length_m;
  w.body_height_m = Set().body.height_m;
  for (auto _ : state) benchmark::DoNotOptimize(rft::Solve(Set().law, w, rft::Options{}).wave_efficiency);
}
BENCHMARK(BM_RftSolve);

// The target: one Eq. 13 fit (one start) with ceres::Covariance on 20 points.
void BM_FitEq13WithCovariance20(benchmark::State& state) {
  fit::Options o;
  o.starts = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const fit::Result r = fit::Fit(Table20(), o);
    if (!r.IsUsable()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.parameters[0].value);
  }
}
BENCHMARK(BM_FitEq13WithCovariance20)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);

// Linearised η uncertainty (9 RFT solves for a 4-parameter covariance).
void BM_PropagateWaveEfficiency(benchmark::State& state) {
  fit::Options o;
  o.starts = 1;
  const fit::Result r = fit::Fit(Table20(), o);
  fit::SetInfo info;
  info.base = &Set();
  const forcelaw::ParameterSet s = fit::MakeParameterSet(r, Table20(), info);
  rft::Waveform w;
  w.body_length_m = s.body.length_m;
  w.body_height_m = s.body.height_m;
  for (auto _ : state)
    benchmark::DoNotOptimize(fit::PropagateWaveEfficiency(s, w, rft::Options{}).wave_efficiency_stderr);
}
BENCHMARK(BM_PropagateWaveEfficiency)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
