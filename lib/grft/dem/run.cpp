#include "grft/dem/run.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/progress.hpp"
#include "grft/dem/io.hpp"

namespace grft::dem {

namespace {
volatile std::sig_atomic_t g_interrupt = 0;
extern "C" void GrftDemOnSignal(int) { g_interrupt = 1; }

std::string Hms(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}
}  // namespace

void InstallInterruptHandlers() {
  std::signal(SIGINT, GrftDemOnSignal);
  std::signal(SIGTERM, GrftDemOnSignal);
}
bool InterruptRequested() { return g_interrupt != 0; }
void SetInterruptRequested(bool v) { g_interrupt = v ? 1 : 0; }

bool RunOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (steps < 0) return fail("steps = " + std::to_string(steps) + " must be >= 0");
  if (check_every < 1) return fail("check_every = " + std::to_string(check_every) + " must be >= 1");
  if (checkpoint_every < 0)
    return fail("checkpoint_every = " + std::to_string(checkpoint_every) + " must be >= 0");
  if (vtk_every < 0) return fail("vtk_every = " + std::to_string(vtk_every) + " must be >= 0");
  return true;
}

std::string RunResult::BriefReport() const {
  std::ostringstream os;
  os << EnumName(status) << ": " << message << " (" << steps_done << " steps, "
     << wall_seconds << " s, " << particle_steps_per_second << " particle-steps/s)";
  return os.str();
}

RunResult Run(Simulation& sim, const RunOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ProgressLine line;  // in place on a terminal, whole lines every 10 s in a log
  RunResult r;
  const long start = sim.step();
  const double n = static_cast<double>(sim.particles().size());
  auto snapshot = [&]() {
    if (o.vtk_prefix.empty()) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%09ld.vtk", sim.step());
    WriteVtk(sim, o.vtk_prefix + buf);
  };
  auto checkpoint = [&]() {
    if (!o.checkpoint_path.empty()) SaveState(sim, StateKind::CHECKPOINT, o.checkpoint_path);
  };
  if (o.vtk_every > 0) snapshot();
  r.status = RunStatus::COMPLETED;
  r.message = "advanced the requested number of steps";
  long done = 0;
  while (done < o.steps) {
    if (InterruptRequested()) {
      checkpoint();
      r.status = RunStatus::INTERRUPTED;
      r.message = "interrupted by a signal at step " + std::to_string(sim.step()) +
                  (o.checkpoint_path.empty() ? std::string(" (no checkpoint path set)")
                                             : "; checkpoint written to " + o.checkpoint_path);
      break;
    }
    // Chunk to the next event (check, checkpoint, snapshot or end).
    long chunk = std::min(o.steps - done, o.check_every);
    sim.Advance(chunk);  // throws on the guard; last checkpoint on disk is kept
    done += chunk;
    const long abs_step = sim.step();
    if (o.checkpoint_every > 0 && (abs_step - start) % o.checkpoint_every < chunk) checkpoint();
    if (o.vtk_every > 0 && (abs_step - start) % o.vtk_every < chunk) snapshot();
    if (o.stop_kinetic_energy_per_particle_J >= 0 &&
        sim.KineticEnergy() / n < o.stop_kinetic_energy_per_particle_J) {
      r.status = RunStatus::KINETIC_ENERGY_REACHED;
      r.message = "kinetic energy per particle fell below " +
                  FormatNumber(o.stop_kinetic_energy_per_particle_J) + " J";
      break;
    }
    if (o.progress && line.Due()) {
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      const double rate = static_cast<double>(done) / el;
      char buf[512];
      std::snprintf(buf, sizeof buf, "[%s] step %ld/%ld  t = %.4g s  KE = %.3g J  %.3g particle-steps/s  ETA %s",
                    o.label.c_str(), done, o.steps, sim.time(), sim.KineticEnergy(), rate * n,
                    Hms(static_cast<double>(o.steps - done) / rate).c_str());
      line.Print(buf);
    }
  }
  if (o.progress) line.Finish();
  if (r.status != RunStatus::INTERRUPTED && !o.checkpoint_path.empty()) checkpoint();
  r.steps_done = done;
  r.kinetic_energy_J = sim.KineticEnergy();
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.particle_steps_per_second =
      r.wall_seconds > 0 ? static_cast<double>(done) * n / r.wall_seconds : 0.0;
  return r;
}

}  // namespace grft::dem
