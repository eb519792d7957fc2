// Runs that lose nothing: periodic checkpoints (atomic), SIGINT/SIGTERM
// handling (checkpoint, then a clean return), a progress line with rate and
// ETA on stderr, and VTK snapshots.
#pragma once

#include <string>

#include "grft/core/enum_table.hpp"
#include "grft/dem/schema_util.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

struct RunOptions {
  long steps = 0;                       ///< steps to advance (>= 0)
  /// Stop early once the kinetic energy per particle falls below this [J]
  /// (checked every check_every steps; negative: never).
  double stop_kinetic_energy_per_particle_J = -1.0;
  long check_every = 100;
  std::string checkpoint_path;          ///< empty: no checkpoints
  long checkpoint_every = 0;            ///< steps between checkpoints (0: only at the end/interrupt)
  std::string vtk_prefix;               ///< empty: no snapshots; else PREFIX_<step>.vtk
  long vtk_every = 0;
  bool progress = false;                ///< progress line on stderr
  std::string label = "dem";            ///< prefix of the progress line
  bool IsValid(std::string* error) const;

  /// The options of the result (progress and label are not); the counters
  /// are `long`, visited as unsigned integers (schema_util.hpp: so not for
  /// cli::BindFlags; grft dem run binds its flags by hand).
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    schema_util::VisitLong(a, "steps", steps, Doc("steps to advance"));
    a.Visit("stop_kinetic_energy_per_particle_J", stop_kinetic_energy_per_particle_J,
            Doc("stop early once the kinetic energy per particle is below this [J] (negative: never)"));
    schema_util::VisitLong(a, "check_every", check_every, Doc("steps between kinetic-energy checks"));
    a.Visit("checkpoint_path", checkpoint_path, Doc("checkpoint file (empty: none)"));
    schema_util::VisitLong(a, "checkpoint_every", checkpoint_every,
                           Doc("steps between checkpoints (0: only at the end or an interrupt)"));
    a.Visit("vtk_prefix", vtk_prefix, Doc("snapshots PREFIX_<step>.vtk (empty: none)"));
    schema_util::VisitLong(a, "vtk_every", vtk_every, Doc("steps between snapshots"));
  }
};

enum class RunStatus { NOT_RUN, COMPLETED, KINETIC_ENERGY_REACHED, INTERRUPTED };
inline constexpr EnumTable<RunStatus, 4> kRunStatusNames{{{{RunStatus::NOT_RUN, "NOT_RUN"},
                                                           {RunStatus::COMPLETED, "COMPLETED"},
                                                           {RunStatus::KINETIC_ENERGY_REACHED,
                                                            "KINETIC_ENERGY_REACHED"},
                                                           {RunStatus::INTERRUPTED, "INTERRUPTED"}}}};
constexpr const auto& EnumNames(RunStatus) { return kRunStatusNames; }

struct RunResult {
  RunStatus status = RunStatus::NOT_RUN;
  std::string message = "Run was not called";
  long steps_done = -1;
  double kinetic_energy_J = -1.0;
  double wall_seconds = -1.0;
  double particle_steps_per_second = -1.0;
  std::string BriefReport() const;
};

/// Advances `sim`. The guard (Simulation::Advance) throws grft::Error; the
/// last checkpoint on disk is then the last good one (it is never written
/// after a failing step). An interrupt (SIGINT/SIGTERM, after
/// InstallInterruptHandlers) writes a checkpoint and returns INTERRUPTED.
RunResult Run(Simulation& sim, const RunOptions& options);

/// Installs SIGINT/SIGTERM handlers that only set a flag (async-signal-safe).
void InstallInterruptHandlers();
bool InterruptRequested();
/// For tests: sets or clears the flag as a signal would.
void SetInterruptRequested(bool value);

}  // namespace grft::dem
