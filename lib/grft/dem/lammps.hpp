// The same DEM experiment on LAMMPS (issue 9): export a grft scene as a
// LAMMPS input deck + data file, run `lmp` as a subprocess, read its output
// back, and compare the two engines. One file per part:
//   lammps_deck.cpp        ExportLammps: data file, deck (one function per
//                          section), grft-export.toml
//   lammps_import.cpp      the force file, grft-export.toml, import-lammps
//   lammps_process.cpp     finding and running lmp, its log
//   lammps_compare.cpp     grft's series, averages, the two-sphere check,
//                          CompareEngines
//   lammps_experiment.cpp  experiment scenes: their export and import in
//                          the layout of grft dem table (drag_table.hpp)
//
// Mapping (docs/dem.md, "Mapping onto LAMMPS"; docs/dem-lammps.md). LAMMPS's
// `pair_style granular` with `hertz k_N η_n0 damping viscoelastic tangential
// linear_nohistory x_t μ limit_damping` computes F_n = k_N a δ − η_n0 m_eff a v_n
// with a = √(R δ), and F_t = −min(μ F_n, x_t η_n0 m_eff a |v_t|) v̂_t. Eq. 29
// (F_n = k δ^{3/2} − G_n v_n δ^{1/2}, F_t = −min(μF_n, x_t G_n δ^{1/2}|v_t|) v̂_t)
// is reproduced exactly by
//
//   k_N = k / √R,   η_n0 = G_n / (m_eff √R),   x_t, μ unchanged,
//
// with R, m_eff the effective radius and mass LAMMPS uses for that contact:
//   particle–particle   R = r_i r_j/(r_i + r_j), m_eff = m_i m_j/(m_i + m_j)
//                       (one pair_coeff per species pair: exact);
//   flat wall (fix wall/gran), block region   R = r_i, m_eff = m_i;
//   sphere region of radius ρ                  R = r_i ρ/(r_i + ρ);
//   cylinder region of radius ρ (side)         R = r_i 2ρ/(r_i + 2ρ)
//                       (LAMMPS 29Sep2021 reports 2ρ as the side's curvature
//                       radius; measured with a resting sphere, see the test
//                       DemLammps.RegionCurvatureMapping);
//   a FREE sphere intruder is a LAMMPS atom of its own type (mass M, radius
//                       ρ), so R = r_i ρ/(r_i + ρ), m_eff = m_i M/(m_i + M).
// Walls and intruder regions take one coefficient set per fix, so every wall
// and region gets one fix per species group (exact for both species).
// Remaining inexactness: a cylinder's flat caps are given the side's R
// (k off by √(R/r_i), ≈ 8 % for the 1.6 cm rod in the 6 mm medium) and LAMMPS
// takes the region's velocity from finite differences of its displacement
// (a lag of dt/2 during oscillations).
//
// Files in an export directory DIR:
//   in.grft            the deck (runs unchanged with `lmp -in in.grft` or
//                      `mpirun -np N lmp -in in.grft`)
//   grft.data          read_data file: grains (and a FREE sphere intruder)
//   grft-export.toml   what grft needs to read the run back (dt, steps,
//                      sampling, steady window, intruder, table metadata)
//   intruder-force.txt written by LAMMPS (fix ave/time): per sample the step,
//                      time, force on the intruder (total and end caps), the
//                      number of grains touching it, its position and velocity
//   log.lammps         LAMMPS's log (Loop time: throughput)
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/table.hpp"
#include "grft/dem/averaging.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

inline constexpr const char* kLammpsDeckFile = "in.grft";
inline constexpr const char* kLammpsDataFile = "grft.data";
inline constexpr const char* kLammpsMetaFile = "grft-export.toml";
inline constexpr const char* kLammpsForceFile = "intruder-force.txt";
inline constexpr const char* kLammpsLogFile = "log.lammps";

/// `hertz k_N η_n0 damping viscoelastic tangential linear_nohistory x_t μ
/// limit_damping` for Eq. 29 with parameters p on a contact whose effective
/// radius and mass (in LAMMPS's sense) are r_eff, m_eff (header comment).
std::string LammpsGranularArgs(const ContactParams& p, double r_eff_m, double m_eff_kg);

/// What to run after the exported state and how to reduce it.
struct LammpsRunSpec {
  long steps = 0;          ///< steps to run from the exported state
  long sample_every = 10;  ///< force sample interval [steps] (values at multiples of it)
  /// Steady window [s, absolute simulation time] for the block averages of the
  /// import (the experiment's own window; negative: whole run).
  double window_start_s = -1.0;
  double window_end_s = -1.0;
  int blocks = 10;
  std::string name = "grft";  ///< scene name (deck title, table metadata)
  /// Extra `# key: value` metadata for the imported table (medium, depth_m,
  /// psi_deg, seed, ...), in order (experiments: drag_table.hpp's
  /// ExperimentTableMetadata).
  std::vector<std::pair<std::string, std::string>> metadata;
  /// Further TOML appended to grft-export.toml (the experiment's own keys,
  /// for the import's reduction; see lammps_experiment.cpp).
  std::string extra_toml;
  bool IsValid(std::string* error) const;
};

struct LammpsExportInfo {
  std::filesystem::path deck, data, meta;
  long atoms = 0;
  long first_step = 0, last_step = 0;
  bool intruder_is_atom = false;  ///< FREE sphere exported as a LAMMPS atom
};

/// Writes the deck, data file and metadata for the simulation's current
/// state (particles, walls, gravity, medium) and the intruder (may be null)
/// into dir (created if needed). Throws grft::Error for what LAMMPS cannot
/// express: a wall that is not axis-aligned, a prism intruder, or a FREE
/// intruder that is not a sphere.
LammpsExportInfo ExportLammps(const Simulation& sim, const RigidIntruder* body,
                              const LammpsRunSpec& spec, const std::filesystem::path& dir);

/// A force time series of an intruder, from either engine.
struct IntruderSeries {
  std::vector<long> step;
  std::vector<double> time_s;
  std::vector<Vec3> force_N;      ///< total force on the intruder (lab)
  std::vector<std::vector<Vec3>> face_N;  ///< [sample][face] (intruder.hpp's face labels)
  std::vector<Vec3> cap_force_N;  ///< part on the end caps, both (0 for a sphere)
  std::vector<double> contacts;   ///< grains touching it
  std::vector<Vec3> position_m;   ///< body origin
  std::vector<Vec3> velocity_m_s;
  std::size_t size() const { return step.size(); }
  void Add(long s, double t, Vec3 f, std::vector<Vec3> faces, Vec3 fcap, double nc, Vec3 x,
           Vec3 v);
};

/// Parses intruder-force.txt text (LAMMPS fix ave/time format: two `#`
/// header lines, then per sample the step, time, total force, contact
/// count, position, velocity and 3 numbers per face of the body, `faces`
/// of them; the cap force is summed from the faces named in `cap_faces`). last_step > 0
/// demands a sample at that step (else the file is reported truncated).
/// Throws grft::Error "source:line: ..." for a missing header, a wrong
/// column list, a row with too few or too many values, a cell that is not a
/// finite number, or steps that do not increase.
IntruderSeries ParseLammpsForces(const std::string& text, const std::string& source,
                                 long last_step, int faces = 1,
                                 const std::vector<int>& cap_faces = {});

/// What an export directory says about itself (grft-export.toml).
struct LammpsExportMeta {
  std::string name;
  double dt_s = 0.0;
  long first_step = 0, last_step = 0, sample_every = 0;
  double window_start_s = -1.0, window_end_s = -1.0;
  int blocks = 10;
  long atoms = 0;
  Vec3 drag_direction;  ///< unit direction of prescribed constant velocity (0 if none)
  Vec3 body_axis;       ///< body y axis in the lab (rod axis)
  double body_mass_kg = 0.0;
  int faces = 0;                ///< faces of the body (columns of the force file)
  std::vector<int> cap_faces;   ///< faces of group "cap"
  std::vector<std::pair<std::string, std::string>> metadata;
};
LammpsExportMeta ReadLammpsExportMeta(const std::filesystem::path& dir);
/// Reads DIR/intruder-force.txt, checking it against DIR/grft-export.toml.
IntruderSeries ReadLammpsForces(const std::filesystem::path& dir);

/// The LAMMPS executable: `flag` if not empty, else $GRFT_LMP, else `lmp`
/// on PATH. Throws grft::Error naming where it looked when it is missing or
/// not executable.
std::string FindLmp(const std::string& flag);
/// Like FindLmp but returns "" instead of throwing (for tests that skip).
std::string FindLmpOrEmpty(const std::string& flag);

struct LammpsRunInfo {
  double loop_seconds = 0.0;  ///< "Loop time of T on P procs" (the last run)
  int procs = 1;
  long steps = 0;
  long atoms = 0;
  std::string log;
};
/// Runs `lmp -in deck -log log.lammps -screen none -nocite` in dir (with
/// `mpirun -np N` when mpi_np > 1). Throws grft::Error with the tail of the
/// log when LAMMPS fails.
LammpsRunInfo RunLammps(const std::string& lmp, const std::filesystem::path& dir,
                        const std::string& deck = kLammpsDeckFile, int mpi_np = 1);
/// Parses the last "Loop time of ..." line of a log.
LammpsRunInfo ParseLammpsLog(const std::string& log, const std::string& source);

/// Advances sim by `steps`, sampling the body at the absolute steps that
/// are multiples of sample_every: the values at that step (what the
/// exported deck writes), or with mean_over_steps the mean over the
/// sample_every steps ending there (experiment.hpp's ForceSeries style).
/// Writes the wall-clock time of the run to *seconds when not null.
IntruderSeries RunGrftSeries(Simulation* sim, const RigidIntruder& body, long steps,
                             long sample_every, double* seconds, bool mean_over_steps = false);

/// Block averages of one series over the spec's window.
struct SeriesAverages {
  BlockAverage fx, fy, fz;
  BlockAverage drag;  ///< −F·v̂ for a constant prescribed velocity v̂ (else |F|)
  BlockAverage cap_drag;
};
SeriesAverages AverageSeries(const IntruderSeries& s, Vec3 drag_direction, double t_start_s,
                             double t_end_s, int blocks, const std::string& what);

/// The drag-table row of a rod dragged along drag_direction with its axis
/// along `axis`: F_perp = −F·ê_⊥ and F_par = −F·ê_∥ with ê_∥ = ±axis and ê_⊥
/// the horizontal normal to it, both oriented along the motion (so both are
/// resistive and ≥ 0 on average, the convention of lib/grft/fit tables).
void DragComponents(Vec3 force, Vec3 drag_direction, Vec3 axis, double* f_perp, double* f_par);

/// import-lammps: reads one export directory, or every immediate
/// subdirectory holding a grft-export.toml, one table row per run.
/// Exports of experiment scenes (ExportExperiment) are reduced by
/// experiment.hpp's ReduceSeries (the same steady window and block
/// averaging as grft's own runs) into the columns of `grft dem table`
/// (rod_drag: psi_deg, F_perp_N, F_par_N, F_perp_std_N, F_par_std_N, ...:
/// what `grft fit` reads). Other exports give psi_deg/F_perp_N/... (drag)
/// or F_x_N/F_y_N/F_z_N means with BlockAverageInWindow over their window.
Table ImportLammpsTable(const std::filesystem::path& dir);

// --- experiment scenes (lammps_experiment.cpp) ---------------------------------

/// The run spec of a prepared experiment: its motion steps, sampling,
/// blocks, steady window (travel >= average_from_m) and table metadata, and
/// the [experiment] keys the import needs to call ReduceSeries.
LammpsRunSpec ExperimentLammpsSpec(const PreparedExperiment& prep);
/// ExportLammps(prep.sim, prep.body, ExperimentLammpsSpec(prep), dir).
LammpsExportInfo ExportExperiment(const PreparedExperiment& prep, const std::filesystem::path& dir);
/// True when dir's grft-export.toml has an [experiment] table.
bool IsExperimentExport(const std::filesystem::path& dir);
/// Reduces the LAMMPS run in dir with ReduceSeries (as RunExperiment does).
ExperimentResult ReduceLammpsExperiment(const std::filesystem::path& dir,
                                        ExperimentScene* scene_out, double* start_time_s);
Table ImportLammpsExperimentTable(const std::vector<std::filesystem::path>& runs,
                                  const std::filesystem::path& dir);

// --- the two-sphere mapping check ------------------------------------------

struct TwoSphereCheck {
  double dt_s = 0.0;
  double e_grft = 0.0, e_lammps = 0.0;            ///< −Δv_n after / Δv_n before
  double tc_grft_s = 0.0, tc_lammps_s = 0.0;      ///< contact duration
  double vt_after_grft = 0.0, vt_after_lammps = 0.0;  ///< relative tangential velocity after
};
/// Two spheres of the medium's two species collide at relative normal speed
/// v (and tangential vt) with dt = t_c(v)/steps_per_contact, in grft and in
/// LAMMPS (lmp empty: grft only). The contact time is the time between the
/// two crossings of centre distance = r_i + r_j, linearly interpolated in
/// both engines' per-step distance series.
TwoSphereCheck RunTwoSphereCheck(const Medium& medium, double v_m_s, double vt_m_s,
                                 double steps_per_contact, const std::string& lmp,
                                 const std::filesystem::path& workdir);

// --- side-by-side comparison ---------------------------------------------------

struct EngineComparison {
  SeriesAverages grft, lammps;
  double drag_ratio = 0.0;      ///< LAMMPS / grft mean drag
  double drag_ratio_se = 0.0;   ///< its standard error (from both)
  double grft_seconds = 0.0, lammps_seconds = 0.0;
  double throughput_ratio = 0.0;  ///< grft / LAMMPS particle-steps per second
  long atoms = 0, steps = 0;
  std::string BriefReport() const;
};
/// Exports sim + body to dir, runs LAMMPS there, then advances sim itself
/// by the same steps, and compares the block averages over the window.
EngineComparison CompareEngines(Simulation* sim, const RigidIntruder& body,
                                const LammpsRunSpec& spec, const std::string& lmp,
                                const std::filesystem::path& dir);

}  // namespace grft::dem
