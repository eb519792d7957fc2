// Drag tables of DEM experiments (issue 8, 16): the layout of the table
// `grft fit` reads (key columns, result columns, run diagnostics), the
// metadata that records how it was made, and the resumable sweep that fills
// it row by row. `grft dem table` runs the sweep; `grft dem import-lammps`
// (lammps_experiment.cpp) writes LAMMPS runs of the same scenes in the same
// layout with the same metadata, so that both read alike.
//
// Layout of a row (DragTableColumns):
//   key columns     the swept parameters in sweep order, then the kind's
//                   angles that are not swept (rod_drag psi_deg, plate_drag
//                   alpha_deg, plate_intrusion beta_deg and gamma_deg;
//                   experiment.hpp KindAngleParameters)
//   result columns  per kind (DragTableResultColumns): means and standard
//                   errors of ExperimentResult quantities, e.g. rod_drag
//                   F_perp_N, F_par_N, F_perp_std_N, F_par_std_N, ...
//   run columns     drift_rel, particles, removed_particles, window_start_s,
//                   window_end_s, wall_s
//
// Resuming: rows are kept in OUT.partial.csv (written atomically after each
// row) and reused by value when the scene file, the overrides and the
// columns are the same, so an interrupted sweep continues where it stopped
// and a refined or coarsened sweep computes only its missing rows.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/table.hpp"
#include "grft/dem/experiment.hpp"

namespace grft::dem {

/// `# key: value` lines of a table, in file order.
using TableMetadata = std::vector<std::pair<std::string, std::string>>;

/// One result column: the column name, the ExperimentResult quantity it
/// holds, and whether it is that quantity's standard error (else its mean).
struct DragTableColumn {
  std::string column, quantity;
  bool is_std = false;
};

/// The result columns of a kind, in table order.
std::vector<DragTableColumn> DragTableResultColumns(ExperimentKind kind);
/// The key columns: `swept` in order, then the kind's angles not in it.
std::vector<std::string> DragTableKeyColumns(ExperimentKind kind,
                                             const std::vector<std::string>& swept);
/// The run-diagnostic columns that end every row (drift_rel ... wall_s).
const std::vector<std::string>& DragTableRunColumns();
/// Key, result and run columns.
std::vector<std::string> DragTableColumns(ExperimentKind kind,
                                          const std::vector<std::string>& swept);
/// The row of one experiment: the scene's key values, the result's means
/// and standard errors (a standard error of exactly 0, a force that is
/// identically zero, is floored at 1e-9 of the unit: grft fit needs std > 0),
/// and its run diagnostics.
std::vector<double> DragTableRow(const ExperimentScene& scene,
                                 const std::vector<std::string>& swept,
                                 const ExperimentResult& result);

/// What a set-up measured that a table records besides the scene.
struct SetUpRecord {
  double volume_fraction = -1.0;  ///< the bed's φ; negative: not known (left out)
  long bed_particles = 0;         ///< grains of the bed; <= 0: not known (left out)
  double dt_s = 0.0;              ///< time step; <= 0: not known (left out)
  /// Friction of the body as run; negative: from the scene (its intruder's
  /// mu_body, else the prepared bed's medium's, else "medium's").
  double mu_body = -1.0;
};

/// The metadata that describes an experiment scene in a table: kind, scene,
/// scene_hash, the bed (medium, packing, bed_seed, box_m, or bed_file),
/// volume_fraction, bed_particles, depth_m, speed_m_s, travel_m,
/// average_from_m, the intruder's shape and sizes, its angles, the
/// plate_intrusion conventions, mu_body and dt_s. Parameters in `swept` are
/// left out (they are key columns).
TableMetadata ExperimentTableMetadata(const ExperimentScene& scene,
                                      const std::vector<std::string>& swept,
                                      const SetUpRecord& record);
/// rod_drag tables say which part the main columns hold ("part: sidewall"
/// and a "columns" line); other kinds: nothing.
void SetPartMetadata(ExperimentKind kind, Table* table);

// --- the sweep -----------------------------------------------------------------

/// One swept parameter (experiment.hpp SweepableParameters) and its values.
struct DragTableSweep {
  std::string name;            ///< e.g. "psi_deg"
  std::vector<double> values;  ///< in table order
  /// As the user wrote it, e.g. "psi_deg=0:90:10" (the table's `sweep`
  /// metadata); empty: NAME=V1,V2,...
  std::string spec;
};

/// A validated sweep: every row's scene, in table order (the Cartesian
/// product of the sweeps, the first varying slowest).
struct DragTablePlan {
  ExperimentScene base;
  std::vector<DragTableSweep> sweeps;
  std::vector<std::string> swept;           ///< the sweeps' names
  std::vector<std::vector<double>> rows;    ///< swept values of each row
  std::vector<std::string> columns;         ///< DragTableColumns
  std::string field = "sweep";              ///< how messages name the sweep
  /// The scene of row i (base with the row's swept values).
  ExperimentScene SceneAt(std::size_t row) const;
  /// "psi_deg=30" or "beta_deg=-60, gamma_deg=90".
  std::string RowLabel(std::size_t row) const;
  /// The sweeps' specs joined by spaces (the `sweep` metadata).
  std::string SweepText() const;
};

/// Checks the sweeps against the scene (known names, each given once, every
/// row's scene valid) and lays the table out. Throws grft::Error naming
/// `field` (the command passes "--sweep"), the row and the scene's message.
DragTablePlan PlanDragTable(const ExperimentScene& base, std::vector<DragTableSweep> sweeps,
                            const std::string& field = "sweep");

/// Reported after each computed row.
struct DragTableRowDone {
  std::size_t row = 0;          ///< index in the plan
  double wall_seconds = 0.0;    ///< of this row's run
};

struct DragTableOptions {
  std::string out;  ///< the table (.csv); rod psi_deg sweeps also write OUT-endcap.csv
  /// The overrides applied to the scene, NAME=VALUE as given (`set`
  /// metadata; a partial table is reused only with the same overrides).
  std::vector<std::string> set;
  SetUpOptions set_up;            ///< bed cache, threads, progress of the set-ups
  bool progress = false;          ///< RunExperiment's progress line
  std::string grft_version;       ///< recorded as grft_version
  std::string command_line;       ///< recorded as command
  std::function<void(const DragTableRowDone&)> on_row;  ///< may be empty
  bool IsValid(std::string* error) const;
};

enum class DragTableStatus { NOT_RUN, COMPLETED, INTERRUPTED };

struct DragTableResult {
  DragTableStatus status = DragTableStatus::NOT_RUN;
  std::string message = "RunDragTable was not called";
  std::string out, endcap_out;   ///< files written (endcap_out empty: none)
  std::string sidecar;           ///< OUT.partial.csv
  long rows = 0;                 ///< rows of the table written
  long computed_rows = 0, resumed_rows = 0;
  long kept_rows = 0;            ///< rows in the sidecar (interrupted, or outside this sweep)
  bool sidecar_kept = false;     ///< it holds rows outside this sweep (or the run was interrupted)
  std::string bed_path;          ///< bed of the last computed row ("" when none was)
  double volume_fraction = -1.0;
  std::vector<std::string> columns;
};

/// Computes the rows of the plan that the sidecar does not hold, then writes
/// the table. SIGINT/SIGTERM (run.hpp's flag, handlers installed by the
/// caller) stops it with INTERRUPTED: the completed rows stay in the
/// sidecar and nothing else is written. Throws grft::Error for a sidecar of
/// a different scene, overrides or layout, and when the DEM fails.
DragTableResult RunDragTable(const DragTablePlan& plan, const DragTableOptions& options);

/// "NAME=VALUE" (NAME one of SweepableParameters, VALUE a finite number);
/// throws grft::Error naming `field` otherwise.
std::pair<std::string, double> ParseParameterSetting(const std::string& text,
                                                     const std::string& field);

}  // namespace grft::dem
