// DEM throughput: particle-steps per second on a settled bed of ~30,000
// 6 mm particles (thesis Table 4 medium), grft with 1 and 2 threads, and
// LAMMPS (Debian's /usr/bin/lmp, pair_style granular hertz + damping
// viscoelastic + tangential linear_nohistory, fix nve, same N, dt, skin)
// side by side in the same run. Also checks the parameter mapping with a
// two-sphere collision (head-on and oblique) in both codes.
//
//   bench_dem [--bed FILE] [--box LXxLYxLZ] [--steps N] [--lmp PATH] [benchmark flags]
//
// The bed is prepared once (grft dem bed --box 0.30x0.15x0.12 --packing loose
// --seed 7) and cached in FILE (default: bench_dem_bed.grftbed in the
// working directory). Report ratios, not absolute times.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/lammps.hpp"

namespace fs = std::filesystem;
using namespace grft::dem;

namespace {

std::string g_bed = "bench_dem_bed.grftbed";
std::string g_box = "0.30x0.15x0.12";
std::string g_lmp;  // --lmp, else $GRFT_LMP, else lmp on PATH (FindLmp)
long g_steps = 2000;
double g_rate[3] = {0, 0, 0};      // wall clock: grft 1 thread, grft 2 threads, LAMMPS
double g_rate_cpu[3] = {0, 0, 0};  // per CPU second (robust on a loaded machine)

double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
std::size_t g_bytes = 0, g_n = 0;

LoadedState& Bed() {
  static LoadedState st = [] {
    if (!fs::exists(g_bed)) {
      BedOptions o;
      o.medium = LoadMedium(std::string(GRFT_SOURCE_DIR) + "/data/media/plastic-6mm.toml");
      std::sscanf(g_box.c_str(), "%lfx%lfx%lf", &o.lx_m, &o.ly_m, &o.height_m);
      o.packing = Packing::LOOSE;
      o.seed = 7;
      o.threads = 2;
      o.progress = true;
      BedResult r;
      Simulation s = PrepareBed(o, &r);
      std::fprintf(stderr, "prepared bed: %s\n", r.BriefReport().c_str());
      SaveState(s, StateKind::BED, g_bed);
    }
    return LoadState(g_bed);
  }();
  return st;
}

void BM_GrftDem(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const LoadedState& st = Bed();
  double seconds = 0, cpu = 0;
  for (auto _ : state) {
    Simulation s = RestoreSimulation(st, threads);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ProcessCpuSeconds();
    s.Advance(g_steps);
    cpu += ProcessCpuSeconds() - c0;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(el);
    seconds += el;
    g_bytes = s.MemoryBytes();
  }
  g_rate_cpu[threads == 1 ? 0 : 1] = static_cast<double>(state.iterations()) *
                                      static_cast<double>(g_steps) *
                                      static_cast<double>(st.particles.size()) / cpu;
  state.counters["particle_steps_per_cpu_s"] = g_rate_cpu[threads == 1 ? 0 : 1];
  g_n = st.particles.size();
  const double rate = static_cast<double>(state.iterations()) * static_cast<double>(g_steps) *
                      static_cast<double>(g_n) / seconds;
  g_rate[threads == 1 ? 0 : 1] = rate;
  state.counters["particle_steps_per_s"] = rate;
  state.counters["N"] = static_cast<double>(g_n);
  state.counters["bytes_per_particle"] = static_cast<double>(g_bytes) / static_cast<double>(g_n);
}

// --- LAMMPS (deck, mapping and subprocess: lib/grft/dem/lammps.hpp) ---------

void BM_Lammps(benchmark::State& state) {
  const LoadedState& st = Bed();
  const std::string dir = (fs::temp_directory_path() / "grft_bench_lammps").string();
  const Simulation sim = RestoreSimulation(st, 1);
  LammpsRunSpec spec;
  spec.steps = g_steps;
  spec.sample_every = g_steps;
  spec.name = "bench_dem bed";
  ExportLammps(sim, nullptr, spec, dir);
  const std::string lmp = FindLmp(g_lmp);
  double seconds = 0, cpu = 0;
  for (auto _ : state) {
    const LammpsRunInfo run = RunLammps(lmp, dir);
    const std::string& log = run.log;
    const double el = run.loop_seconds;
    std::smatch mc;
    double cpu_frac = 1.0;  // LAMMPS prints "NN.N% CPU use with 1 MPI tasks"
    if (std::regex_search(log, mc, std::regex("([0-9.]+)% CPU use"))) cpu_frac = std::stod(mc[1]) / 100.0;
    state.SetIterationTime(el);
    seconds += el;
    cpu += el * cpu_frac;
  }
  g_rate_cpu[2] = static_cast<double>(state.iterations()) * static_cast<double>(g_steps) *
                  static_cast<double>(st.particles.size()) / cpu;
  state.counters["particle_steps_per_cpu_s"] = g_rate_cpu[2];
  const double rate = static_cast<double>(state.iterations()) * static_cast<double>(g_steps) *
                      static_cast<double>(st.particles.size()) / seconds;
  g_rate[2] = rate;
  state.counters["particle_steps_per_s"] = rate;
}

// Two-sphere check: relative velocity after a head-on (e) and an oblique
// (tangential velocity change) collision at 0.48 m/s, in both codes
// (RunTwoSphereCheck, lammps.hpp).
void MappingCheck() {
  const Medium m = LoadMedium(std::string(GRFT_SOURCE_DIR) + "/data/media/plastic-6mm.toml");
  const std::string lmp = FindLmp(g_lmp);
  for (int oblique = 0; oblique < 2; ++oblique) {
    const double v = 0.48, vt = oblique ? 0.3 : 0.0;
    const TwoSphereCheck c = RunTwoSphereCheck(
        m, v, vt, 200, lmp, fs::temp_directory_path() / "grft_bench_lammps_pair");
    std::printf("mapping check (%s, 0.48 m/s%s): grft e = %.6f, LAMMPS e = %.6f; contact time grft "
                "%.6e s, LAMMPS %.6e s", oblique ? "oblique" : "head-on",
                oblique ? ", v_t = 0.3 m/s" : "", c.e_grft, c.e_lammps, c.tc_grft_s,
                c.tc_lammps_s);
    if (oblique)
      std::printf("; relative tangential v after: grft %.6f, LAMMPS %.6f m/s (before: %.2f)",
                  c.vt_after_grft, c.vt_after_lammps, -vt);
    std::printf("\n");
  }
}

}  // namespace

BENCHMARK(BM_GrftDem)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Lammps)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&](std::string* out) {
      if (i + 1 < argc) *out = argv[++i];
    };
    std::string tmp;
    if (a == "--bed") val(&g_bed);
    else if (a == "--box") val(&g_box);
    else if (a == "--lmp") val(&g_lmp);
    else if (a == "--steps") { val(&tmp); g_steps = std::stol(tmp); }
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  try {
    MappingCheck();
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem: %s\n", e.what());
    return 1;
  }
  std::printf("N = %zu, %ld steps, dt = %.4g s; bytes/particle = %.1f\n", g_n, g_steps,
              Bed().options.dt_s, static_cast<double>(g_bytes) / static_cast<double>(g_n));
  if (g_rate[0] > 0 && g_rate[2] > 0) {
    std::printf("grft(1 thread) / LAMMPS(1 proc) particle-steps/s ratio (wall clock): %.2f\n",
                g_rate[0] / g_rate[2]);
    std::printf("grft(1 thread) / LAMMPS(1 proc) particle-steps per CPU second ratio: %.2f\n",
                g_rate_cpu[0] / g_rate_cpu[2]);
  }
  if (g_rate[0] > 0 && g_rate[1] > 0)
    std::printf("grft speed-up 1 -> 2 threads: %.2f\n", g_rate[1] / g_rate[0]);
  benchmark::Shutdown();
  return 0;
}
