// Cycle-averaged RFT timings: one η solve to 1e-9 and a 30-point A/λ sweep.
// Baseline in the same run: one evaluation of the mean forward force at a
// fixed η (the unit of work the root finder repeats, plus the waveform's
// setup), so the solve's cost is reported as a ratio that noise cannot fake.
// A Newton iteration is one dual-number pass (F̄ and dF̄/dη), ~1.5 plain ones.
#include <benchmark/benchmark.h>

#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace {
using namespace grft;

const forcelaw::ParameterSet& Set(const char* name) {
  static auto p3 = forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  static auto p03 =
      forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-0.3mm-lp.toml");
  return std::string(name) == "3mm" ? p3 : p03;
}

rft::Waveform Wave(const forcelaw::ParameterSet& p, double q) {
  rft::Waveform w;
  w.amplitude_ratio = q;
  w.body_length_m = p.body.length_m;
  w.body_height_m = p.body.height_m;
  return w;
}

void BM_MeanForwardForce_Baseline(benchmark::State& st) {
  const auto& p = Set("3mm");
  rft::Options o;
  o.head = rft::HeadModel::FLAT;
  for (auto _ : st) benchmark::DoNotOptimize(rft::MeanForwardForce(p.law, Wave(p, 0.2), o, 0.6));
}
BENCHMARK(BM_MeanForwardForce_Baseline);

void BM_SolveEta(benchmark::State& st) {
  const auto& p = Set(st.range(0) == 0 ? "3mm" : "0.3mm");
  rft::Options o;
  o.head = rft::HeadModel::FLAT;
  int evals = 0, iterations = 0;
  for (auto _ : st) {
    auto r = rft::Solve(p.law, Wave(p, 0.2), o);
    evals = r.force_evaluations;
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  // Quadrature passes per solve (plain or dual) and root-finder iterations.
  st.counters["force_evals"] = evals;
  st.counters["iterations"] = iterations;
  st.SetLabel(st.range(0) == 0 ? "glass-3mm-lp FH" : "glass-0.3mm-lp FH");
}
BENCHMARK(BM_SolveEta)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Sweep30(benchmark::State& st) {
  const auto& p = Set("3mm");
  rft::Options o;
  o.head = rft::HeadModel::FLAT;
  for (auto _ : st) {
    for (int i = 1; i <= 30; ++i) benchmark::DoNotOptimize(rft::Solve(p.law, Wave(p, 0.02 * i), o));
  }
}
BENCHMARK(BM_Sweep30)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
