// DEM throughput: particle-steps per second on a settled bed of ~30,000
// 6 mm particles (thesis Table 4 medium), grft with 1 and 2 threads, and
// LAMMPS (Debian's /usr/bin/lmp, pair_style granular hertz + damping
// viscoelastic + tangential linear_nohistory, fix nve, same N, dt, skin)
// side by side in the same run. Also checks the parameter mapping with a
// two-sphere collision (head-on and oblique) in both codes.
//
//   bench_dem [--bed FILE] [--box LXxLYxLZ] [--steps N] [--lmp PATH] [--rounds R]
//             [benchmark flags]
//
// --rounds R (the protocol for the reported numbers): R rounds, each running
// grft with 1 thread, grft with 2 threads and LAMMPS once, in an order that
// rotates from round to round, so that all three see the same machine load;
// the ratios are formed within each round and their medians reported (the
// machine is shared and noisy: a single run is not a measurement). Each
// grft run is a fresh process of this program, as each LAMMPS run is. On a
// machine shared with other busy processes run it with
// OMP_WAIT_POLICY=passive: libgomp's default spin-waiting at the barriers
// (two per step) collapses when a spinning thread is descheduled (2
// threads then ran 8x slower than 1 at load 9); passive waiting costs ~1 %
// on an idle machine at this size (a few µs per barrier, ~1 ms per step).
//
// The bed is prepared once (grft dem bed --box 0.30x0.15x0.12 --packing loose
// --seed 7) and cached in FILE (default: bench_dem_bed.grftbed in the
// working directory). Report ratios, not absolute times.
#include <benchmark/benchmark.h>

#include <algorithm>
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
#include <vector>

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
int g_rounds = 0;
int g_one_run = 0;  // internal: time one run with this many threads, print it, exit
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

// One LAMMPS run of the bench bed: its loop time (wall) and loop time x its
// reported CPU use.
void TimeLammps(double* wall, double* cpu) {
  static std::string dir;
  static std::string lmp;
  if (dir.empty()) {
    const LoadedState& st = Bed();
    dir = (fs::temp_directory_path() / "grft_bench_lammps").string();
    const Simulation sim = RestoreSimulation(st, 1);
    LammpsRunSpec spec;
    spec.steps = g_steps;
    spec.sample_every = g_steps;
    spec.name = "bench_dem bed";
    ExportLammps(sim, nullptr, spec, dir);
    lmp = FindLmp(g_lmp);
  }
  const LammpsRunInfo run = RunLammps(lmp, dir);
  std::smatch mc;
  double cpu_frac = 1.0;  // LAMMPS prints "NN.N% CPU use with 1 MPI tasks"
  if (std::regex_search(run.log, mc, std::regex("([0-9.]+)% CPU use")))
    cpu_frac = std::stod(mc[1]) / 100.0;
  *wall = run.loop_seconds;
  *cpu = run.loop_seconds * cpu_frac;
}

void BM_Lammps(benchmark::State& state) {
  const LoadedState& st = Bed();
  double seconds = 0, cpu = 0;
  for (auto _ : state) {
    double el = 0, c = 0;
    TimeLammps(&el, &c);
    state.SetIterationTime(el);
    seconds += el;
    cpu += c;
  }
  g_rate_cpu[2] = static_cast<double>(state.iterations()) * static_cast<double>(g_steps) *
                  static_cast<double>(st.particles.size()) / cpu;
  state.counters["particle_steps_per_cpu_s"] = g_rate_cpu[2];
  const double rate = static_cast<double>(state.iterations()) * static_cast<double>(g_steps) *
                      static_cast<double>(st.particles.size()) / seconds;
  g_rate[2] = rate;
  state.counters["particle_steps_per_s"] = rate;
}

// One timed grft run in this process: wall seconds, CPU seconds (process).
void TimeGrftHere(int threads, double* wall, double* cpu) {
  const LoadedState& st = Bed();
  Simulation s = RestoreSimulation(st, threads);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpuSeconds();
  s.Advance(g_steps);
  *cpu = ProcessCpuSeconds() - c0;
  *wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_bytes = s.MemoryBytes();
  g_n = st.particles.size();
}

// One timed grft run in a fresh process of this program (--one-run), as
// LAMMPS runs in its own: no OpenMP thread of an earlier run is left
// spinning on the other core (with OMP_WAIT_POLICY=active an idle pool
// thread of the 2-thread run spins through the next runs, which showed as
// a 1-thread run using 1.6-1.8 CPU seconds per second).
void TimeGrft(int threads, double* wall, double* cpu) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string cmd = quote(self) + " --bed " + quote(g_bed) + " --steps " +
                          std::to_string(g_steps) + " --one-run " + std::to_string(threads);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw grft::Error("bench_dem: cannot start " + cmd);
  char line[512] = {0};
  std::string out;
  while (std::fgets(line, sizeof line, pipe)) out += line;
  const int rc = pclose(pipe);
  std::size_t bytes = 0, n = 0;
  if (rc != 0 || std::sscanf(out.c_str(), "one-run %lf %lf %zu %zu", wall, cpu, &bytes, &n) != 4)
    throw grft::Error("bench_dem: the timed run failed (" + cmd + "): " + out);
  g_bytes = bytes;
  g_n = n;
}

double LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return l;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Interleaved rounds (see the header); prints every round and the medians.
void Rounds(int rounds) {
  std::vector<double> r1w, r1c, r21, rcpu;
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  std::printf("OMP_WAIT_POLICY=%s\n", policy ? policy : "(unset: libgomp default)");
  // cpu2/cpu1: process CPU time of the 2-thread run over the 1-thread run, the
  // work the second thread adds (spinning included under the default policy);
  // with passive waiting, 2 / (cpu2/cpu1) bounds the speed-up an idle 2-core
  // machine could show (it cannot see load imbalance, which only idles).
  std::printf("round  load  grft1[Mps/s]  grft2[Mps/s]  lammps[Mps/s]  grft1/lmp(wall)  grft1/lmp(cpu)  2thr/1thr  cpu2/cpu1\n");
  for (int r = 0; r < rounds; ++r) {
    double w1 = 0, c1 = 0, w2 = 0, c2 = 0, wl = 0, cl = 0;
    const double load = LoadAverage();
    for (int q = 0; q < 3; ++q) {
      const int which = (q + r) % 3;
      if (which == 0) TimeGrft(1, &w1, &c1);
      if (which == 1) TimeGrft(2, &w2, &c2);
      if (which == 2) TimeLammps(&wl, &cl);
    }
    const double ps = static_cast<double>(g_steps) * static_cast<double>(g_n);
    r1w.push_back(wl / w1);
    r1c.push_back(cl / c1);
    r21.push_back(w1 / w2);
    rcpu.push_back(c2 / c1);
    std::printf("%5d  %4.1f  %12.3f  %12.3f  %13.3f  %15.2f  %14.2f  %9.2f  %9.2f\n", r, load,
                1e-6 * ps / w1, 1e-6 * ps / w2, 1e-6 * ps / wl, r1w.back(), r1c.back(), r21.back(),
                rcpu.back());
    std::fflush(stdout);
  }
  std::printf("medians over %d rounds: grft(1 thread)/LAMMPS(1 proc) %.2f (wall), %.2f (per CPU s); "
              "speed-up 1 -> 2 threads %.2f (wall); cpu2/cpu1 %.3f\n",
              rounds, Median(r1w), Median(r1c), Median(r21), Median(rcpu));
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
    else if (a == "--rounds") { val(&tmp); g_rounds = std::stoi(tmp); }
    else if (a == "--one-run") { val(&tmp); g_one_run = std::stoi(tmp); }
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  try {
    if (g_one_run > 0) {  // the child of TimeGrft()
      double wall = 0, cpu = 0;
      TimeGrftHere(g_one_run, &wall, &cpu);
      std::printf("one-run %.9g %.9g %zu %zu\n", wall, cpu, g_bytes, g_n);
      return 0;
    }
    MappingCheck();
    if (g_rounds > 0) {
      Rounds(g_rounds);
      std::printf("N = %zu, %ld steps, dt = %.4g s; bytes/particle = %.1f\n", g_n, g_steps,
                  Bed().options.dt_s, static_cast<double>(g_bytes) / static_cast<double>(g_n));
      return 0;
    }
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
