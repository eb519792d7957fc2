// grft dem: the soft-sphere DEM of thesis Sec. 3.2 (lib/grft/dem).
//   grft dem bed  --medium M.toml --box LXxLYxLZ --packing loose|close --seed N --out BED
//   grft dem info BED [--json]
//   grft dem run  STATE --steps N --out OUT [--checkpoint CK --checkpoint-every K] [--vtk-prefix P --vtk-every K]
//   grft dem run  SCENE.toml [--set NAME=VALUE]... [--series F.csv] [--json]   (an experiment)
//   grft dem swim SCENE.toml [--series F.csv] [--json]   (the articulated swimmer, issue 15)
//   grft dem table --scene SCENE.toml --sweep NAME=FROM:TO:STEP [--sweep NAME2=...] --out T.csv [--json]
//                  (several --sweep: the Cartesian product, the first varying slowest)
// SIGINT/SIGTERM: a checkpoint is written and the command exits with 130.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "dem_cli_util.hpp"
#include "dem_schema_cli.hpp"
#include "commands.hpp"
#include "grft/core/table.hpp"
#include "grft/core/error.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/drag_table.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"
#include "grft/dem/swim_run.hpp"

namespace grft::cli {

namespace {

struct BedFlags {
  std::string medium, box, out, vtk;
  dem::BedOptions options;  // --packing, --seed, --threads, --ke-threshold, ... (BindFlags)
  bool json = false, quiet = false;
};

struct InfoFlags {
  std::string bed;
  bool json = false;
};

struct RunFlags {
  std::string state, out, checkpoint, vtk_prefix;
  long steps = -1, checkpoint_every = 0, vtk_every = 0;
  int threads = 1;
  bool threads_set = false;
  bool json = false, quiet = false;
  // experiment form (STATE ends in .toml)
  std::vector<std::string> set;
  std::string series, bed_cache;
};

nlohmann::json InfoJson(const dem::Simulation& sim, const dem::BedInfo& info) {
  nlohmann::json j;
  j["medium"] = sim.scene().medium.name;
  j["n"] = info.n;
  j["volume_fraction"] = info.volume_fraction;
  j["window_particles"] = info.window_particles;
  j["height_m"] = info.height_m;
  j["kinetic_energy_J"] = info.kinetic_energy_J;
  j["max_overlap_fraction"] = info.max_overlap_fraction;
  j["box_m"] = {sim.scene().box_m.x, sim.scene().box_m.y, sim.scene().box_m.z};
  j["step"] = sim.step();
  j["time_s"] = sim.time();
  j["dt_s"] = sim.dt();
  return j;
}

std::string InfoText(const dem::Simulation& sim, const dem::BedInfo& info) {
  std::ostringstream os;
  os.precision(6);
  os << "medium               " << sim.scene().medium.name << "\n"
     << "particles N          " << info.n << "\n"
     << "volume fraction      " << info.volume_fraction << "  (interior window, "
     << info.window_particles << " particles)\n"
     << "height               " << info.height_m << " m\n"
     << "kinetic energy       " << info.kinetic_energy_J << " J\n"
     << "max overlap          " << 100.0 * info.max_overlap_fraction << " % of a diameter\n"
     << "box                  " << sim.scene().box_m.x << " x " << sim.scene().box_m.y << " x "
     << sim.scene().box_m.z << " m\n"
     << "time                 " << sim.time() << " s (step " << sim.step() << ", dt "
     << sim.dt() << " s)\n";
  return os.str();
}

void RunBed(const BedFlags& f) {
  // Validate everything before computing.
  dem::BedOptions o = f.options;
  o.medium = dem::LoadMedium(f.medium);
  ParseBox(f.box, &o.lx_m, &o.ly_m, &o.height_m);
  o.progress = !f.quiet;
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  CheckOutPath(f.out, "--out");
  if (!f.vtk.empty()) CheckOutPath(f.vtk, "--vtk");
  dem::InstallInterruptHandlers();
  dem::BedResult r;
  dem::Simulation sim = dem::PrepareBed(o, &r);
  if (dem::InterruptRequested()) {
    const std::string ck = f.out + ".ckpt";
    dem::SaveState(sim, dem::StateKind::CHECKPOINT, ck);
    throw ExitRequest(kInterruptedExitStatus,
                      "interrupted; the unfinished bed was written to " + ck +
                          " (continue it with: grft dem run " + ck + " --steps N --out " + f.out +
                          ")");
  }
  dem::SaveState(sim, dem::StateKind::BED, f.out);
  if (!f.vtk.empty()) dem::WriteVtk(sim, f.vtk);
  if (f.json) {
    nlohmann::json j = InfoJson(sim, r.info);
    j["status"] = EnumName(r.status);
    j["message"] = r.message;
    j["packing"] = EnumName(o.packing);
    j["seed"] = o.seed;
    j["out"] = f.out;
    j["options"] = schema::ToJson(o);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "status               " << EnumName(r.status) << " (" << r.message
              << ")\n"
              << InfoText(sim, r.info) << "written              " << f.out << "\n";
  }
}

void RunInfo(const InfoFlags& f) {
  const dem::LoadedState st = dem::LoadState(f.bed);
  const dem::Simulation sim = dem::RestoreSimulation(st, 1);
  const dem::BedInfo info = dem::MeasureBed(sim);
  if (f.json) {
    nlohmann::json j = InfoJson(sim, info);
    j["kind"] = EnumName(st.kind);
    j["format_version"] = dem::kStateFormatVersion;
    j["options"] = {{"bed", f.bed}};  // dem info's one input
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "file                 " << f.bed << " ("
              << EnumName(st.kind) << ", format v"
              << dem::kStateFormatVersion << ")\n"
              << InfoText(sim, info);
  }
}

void RunExperimentScene(const RunFlags& f);

void RunRun(const RunFlags& f) {
  if (std::filesystem::path(f.state).extension() == ".toml") return RunExperimentScene(f);
  if (!f.set.empty() || !f.series.empty() || !f.bed_cache.empty())
    throw Error("--set, --series and --bed-cache are only used with a scene (SCENE.toml)");
  RequireInRange(f.threads, 1, 256, "--threads");
  if (f.steps < 0) throw Error("--steps is required with a bed or checkpoint (N >= 0)");
  CheckOutPath(f.out, "--out");
  if (!f.checkpoint.empty()) CheckOutPath(f.checkpoint, "--checkpoint");
  if (!f.vtk_prefix.empty()) CheckOutPath(f.vtk_prefix, "--vtk-prefix");
  const dem::LoadedState st = dem::LoadState(f.state);
  dem::Simulation sim = dem::RestoreSimulation(st, f.threads);
  dem::RunOptions ro;
  ro.steps = f.steps;
  ro.checkpoint_path = f.checkpoint.empty() ? f.out + ".ckpt" : f.checkpoint;
  ro.checkpoint_every = f.checkpoint_every;
  ro.vtk_prefix = f.vtk_prefix;
  ro.vtk_every = f.vtk_every;
  ro.progress = !f.quiet;
  ro.label = "dem run";
  std::string err;
  if (!ro.IsValid(&err)) throw Error(err);
  // Say up front how to resume: after a SIGKILL nothing can be printed.
  if (!f.quiet)
    std::cerr << "[dem run] "
              << (ro.checkpoint_every > 0
                      ? "a checkpoint every " + std::to_string(ro.checkpoint_every) + " steps goes to " +
                            ro.checkpoint_path
                      : "a checkpoint goes to " + ro.checkpoint_path +
                            " at the end or on Ctrl-C only (--checkpoint-every N keeps one as it runs)")
              << "; after a stop, resume with: grft dem run " << ro.checkpoint_path
              << " --steps <steps left> --out " << f.out << "\n";
  dem::InstallInterruptHandlers();
  const dem::RunResult r = dem::Run(sim, ro);
  if (r.status == dem::RunStatus::INTERRUPTED) {
    throw ExitRequest(kInterruptedExitStatus,
                      r.message + " (resume with: grft dem run " + ro.checkpoint_path +
                          " --steps " + std::to_string(f.steps - r.steps_done) + " --out " +
                          f.out + ")");
  }
  dem::SaveState(sim, st.kind, f.out);
  const dem::BedInfo info = dem::MeasureBed(sim);
  if (f.json) {
    nlohmann::json j = InfoJson(sim, info);
    j["status"] = EnumName(r.status);
    j["particle_steps_per_second"] = r.particle_steps_per_second;
    j["options"] = schema::ToJson(ro);
    j["options"]["threads"] = f.threads;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << r.BriefReport() << "\n" << InfoText(sim, info);
  }
}

// ---------------------------------------------------------------------------
// Experiments (issue 8): grft dem run SCENE.toml, grft dem table.

constexpr const char* kGrftVersion = "grft " GRFT_VERSION;

nlohmann::json ExperimentJson(const dem::ExperimentScene& sc, const dem::SetUpOptions& so,
                              const dem::PreparedExperiment& prep, const dem::ExperimentResult& r) {
  nlohmann::json j;
  j["scene"] = sc.source;
  j["name"] = sc.name;
  j["kind"] = EnumName(sc.kind);
  j["status"] = EnumName(r.status);
  j["message"] = r.message;
  for (const auto& k : dem::SweepableParameters())
    if (dem::KindHasParameter(sc.kind, k)) j[k] = dem::GetSweptParameter(sc, k);
  nlohmann::json q = nlohmann::json::object();
  for (const auto& [name, b] : r.quantities)
    q[name] = {{"mean", JsonNumber(b.mean)}, {"standard_error", JsonNumber(b.standard_error)},
               {"samples", b.samples}, {"blocks", b.blocks}};
  j["quantities"] = q;
  j["window_s"] = {JsonNumber(r.window_start_s), JsonNumber(r.window_end_s)};
  j["drift_rel"] = JsonNumber(r.drift_rel);
  j["particles"] = r.particles;
  j["removed_particles"] = r.removed_particles;
  j["bed"] = prep.bed_path;
  j["bed_particles"] = prep.bed_particles;
  j["volume_fraction"] = JsonNumber(prep.volume_fraction);
  j["surface_z_m"] = prep.surface_z_m;
  j["dt_s"] = prep.sim.dt();
  j["motion_steps"] = prep.motion_steps;
  j["wall_seconds"] = r.wall_seconds;
  j["particle_steps_per_second"] = r.particle_steps_per_second;
  // The configuration of the result: the scene with its --set overrides,
  // its medium's values (a prepared bed) and the set-up options.
  nlohmann::json options = {{"scene", schema::ToJson(sc)}, {"set_up", schema::ToJson(so)}};
  if (sc.bed.prepared()) options["medium"] = schema::ToJson(sc.bed.medium);
  j["options"] = options;
  return j;
}

void WriteSeries(const dem::ExperimentResult& r, const dem::Shape& shape, const std::string& path) {
  std::vector<std::string> groups;
  for (const auto& g : shape.FaceGroups())
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  std::vector<std::string> cols{"time_s", "travel_m", "F_x_N", "F_y_N", "F_z_N", "contacts"};
  for (const auto& g : groups)
    for (const char* c : {"_x_N", "_y_N", "_z_N"}) cols.push_back("F_" + g + c);
  Table t(cols);
  t.SetMeta("source", "grft dem run (force on the intruder, lab frame, mean over each sample)");
  for (std::size_t k = 0; k < r.series.time_s.size(); ++k) {
    const dem::Vec3 f = r.series.total_N[k];
    std::vector<double> row{r.series.time_s[k], r.series.travel_m[k], f.x, f.y, f.z,
                            r.series.contacts[k]};
    for (const auto& g : groups) {
      const dem::Vec3 gf = r.series.Group(k, g, shape);
      row.insert(row.end(), {gf.x, gf.y, gf.z});
    }
    t.AddRow(row);
  }
  WriteCsv(t, path);
}

void RunExperimentScene(const RunFlags& f) {
  if (f.steps >= 0 || !f.out.empty() || !f.checkpoint.empty() || !f.vtk_prefix.empty())
    throw Error("--steps, --out, --checkpoint and --vtk-prefix are for a bed or checkpoint; a "
                "scene runs its own motion (use --series to keep the force time series)");
  dem::ExperimentScene sc = dem::LoadExperimentScene(f.state);
  for (const auto& s : f.set) {
    const auto [name, v] = dem::ParseParameterSetting(s, "--set");
    dem::SetSweptParameter(&sc, name, v);
  }
  if (f.threads_set) RequireInRange(f.threads, 1, 256, "--threads");
  if (!f.series.empty()) CheckOutPath(f.series, "--series");
  dem::SetUpOptions so;
  so.cache_dir = f.bed_cache;
  so.threads = f.threads_set ? f.threads : -1;
  so.progress = !f.quiet;
  dem::InstallInterruptHandlers();
  std::optional<dem::PreparedExperiment> prepared;
  try {
    prepared.emplace(dem::SetUpExperiment(sc, so));
  } catch (const Error&) {
    if (dem::InterruptRequested())
      throw ExitRequest(kInterruptedExitStatus, "interrupted during the set-up (nothing written)");
    throw;
  }
  dem::PreparedExperiment& prep = *prepared;
  dem::RunExperimentOptions ro;
  ro.progress = !f.quiet;
  ro.label = sc.name;
  const dem::ExperimentResult r = dem::RunExperiment(prep, ro);
  if (r.status == dem::ExperimentStatus::INTERRUPTED) {
    throw ExitRequest(kInterruptedExitStatus, r.message + " (nothing written)");
  }
  if (!f.series.empty()) WriteSeries(r, prep.body->shape(), f.series);
  if (f.json) {
    std::cout << ExperimentJson(sc, so, prep, r).dump(2) << "\n";
  } else {
    std::cout << sc.name << " (" << EnumName(sc.kind) << "): "
              << r.BriefReport() << "\n  window " << FormatNumber(r.window_start_s) << " - "
              << FormatNumber(r.window_end_s) << " s, drift " << FormatNumber(100 * r.drift_rel)
              << " %, " << r.particles << " grains (" << r.removed_particles << " removed), bed "
              << prep.bed_path << ", phi " << FormatNumber(prep.volume_fraction) << "\n";
  }
}

// "FROM:TO:STEP" or a list "V1,V2,..." (strictly increasing).
std::vector<double> ParseSweepValues(const std::string& spec, const std::string& flag) {
  if (spec.find(',') == std::string::npos) return ParseRange(spec, flag);
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    const std::string part = spec.substr(start, end - start);
    char* stop = nullptr;
    const double x = std::strtod(part.c_str(), &stop);
    if (part.empty() || stop != part.c_str() + part.size() || !std::isfinite(x))
      throw Error(flag + " " + spec + ": '" + part + "' is not a number (expected FROM:TO:STEP or V1,V2,...)");
    if (!v.empty() && !(x > v.back()))
      throw Error(flag + " " + spec + ": the values must increase strictly");
    v.push_back(x);
    start = end + 1;
  }
  return v;
}

struct TableFlags {
  std::string scene, out, bed_cache;
  std::vector<std::string> sweep;  ///< one or more NAME=SPEC (the first varies slowest)
  std::vector<std::string> set;
  int threads = 1;
  bool threads_set = false;
  bool json = false, quiet = false;
  std::string command_line;
};

std::string FmtList(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : " ") + FormatNumber(x);
  return s;
}

// grft dem table: flags to a plan and options, dem::RunDragTable
// (lib/grft/dem/drag_table.hpp) computes and writes, progress and summary here.
void RunTable(const TableFlags& f) {
  // Validate everything before computing.
  dem::ExperimentScene base = dem::LoadExperimentScene(f.scene);
  for (const auto& s : f.set) {
    const auto [name, v] = dem::ParseParameterSetting(s, "--set");
    dem::SetSweptParameter(&base, name, v);
  }
  std::vector<dem::DragTableSweep> sweeps;
  for (const std::string& arg : f.sweep) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos)
      throw Error("--sweep '" + arg + "': expected NAME=FROM:TO:STEP, e.g. psi_deg=0:90:10");
    dem::DragTableSweep s;
    s.name = arg.substr(0, eq);
    s.spec = arg;
    for (const auto& o : sweeps)
      if (o.name == s.name) throw Error("--sweep " + s.name + " is given twice");
    s.values = ParseSweepValues(arg.substr(eq + 1), "--sweep " + s.name);
    sweeps.push_back(std::move(s));
  }
  const dem::DragTablePlan plan = dem::PlanDragTable(base, std::move(sweeps), "--sweep");
  if (std::filesystem::path(f.out).extension() != ".csv")
    throw Error("--out " + f.out + ": the table must end in .csv");
  CheckOutPath(f.out, "--out");
  if (f.threads_set) RequireInRange(f.threads, 1, 256, "--threads");

  dem::DragTableOptions o;
  o.out = f.out;
  o.set = f.set;
  o.set_up.cache_dir = f.bed_cache;
  o.set_up.threads = f.threads_set ? f.threads : -1;
  o.set_up.progress = !f.quiet;
  o.progress = !f.quiet;
  o.grft_version = kGrftVersion;
  o.command_line = f.command_line;
  if (!f.quiet)
    o.on_row = [&plan](const dem::DragTableRowDone& d) {
      const std::string row = plan.sweeps.size() == 1
                                  ? plan.swept[0] + " = " + FormatNumber(plan.rows[d.row][0])
                                  : plan.RowLabel(d.row);
      std::cerr << "[" << plan.base.name << "] row " << row << " done ("
                << FormatNumber(d.wall_seconds) << " s)\n";
    };
  // Say up front how to resume: after a SIGKILL nothing can be printed.
  if (!f.quiet)
    std::cerr << "[" << plan.base.name << "] finished rows are kept in " << f.out
              << ".partial.csv; if this run stops (even killed), rerun the same command to resume\n";
  dem::InstallInterruptHandlers();
  const dem::DragTableResult r = dem::RunDragTable(plan, o);
  if (r.status == dem::DragTableStatus::INTERRUPTED)
    throw ExitRequest(kInterruptedExitStatus,
                      r.message + " (rerun the same command to resume)");
  if (f.json) {
    nlohmann::json j;
    j["out"] = r.out;
    if (!r.endcap_out.empty()) j["endcap_out"] = r.endcap_out;
    j["rows"] = r.rows;
    j["computed_rows"] = r.computed_rows;
    j["resumed_rows"] = r.resumed_rows;
    if (plan.sweeps.size() == 1) {
      j["sweep"] = f.sweep[0];
    } else {
      j["sweep"] = f.sweep;
    }
    j["bed"] = r.bed_path;
    j["volume_fraction"] = JsonNumber(r.volume_fraction);
    j["columns"] = r.columns;
    // The configuration: the scene with its --set overrides (the swept
    // parameters hold the base scene's values), the sweeps and the set-up.
    nlohmann::json options = {{"scene", schema::ToJson(plan.base)}, {"sweep", plan.SweepText()}};
    if (plan.base.bed.prepared()) options["medium"] = schema::ToJson(plan.base.bed.medium);
    j["options"] = options;
    std::cout << j.dump(2) << "\n";
  } else {
    std::string what;
    for (const auto& s : plan.sweeps)
      what += (what.empty() ? "" : " x ") + s.name + " = " + FmtList(s.values);
    std::cout << "wrote " << r.out << " (" << r.rows << " rows: " << r.computed_rows
              << " computed, " << r.resumed_rows << " resumed; " << what << ")\n";
    if (!r.endcap_out.empty()) std::cout << "wrote " << r.endcap_out << " (end-cap part)\n";
    if (r.sidecar_kept)
      std::cout << "kept " << r.sidecar << ": it holds " << (r.kept_rows - r.rows)
                << " rows outside this sweep\n";
  }
}

}  // namespace

void AddDemTableCommand(CLI::App* dem) {
  auto t = std::make_shared<TableFlags>();
  CLI::App* table = dem->add_subcommand(
      "table", "run an experiment scene over a sweep and write a drag/stress table "
               "(the format grft fit reads; resumable row by row)");
  table->add_option("--scene", t->scene, "experiment scene (data/scenes/*.toml)")->required();
  table->add_option("--sweep", t->sweep,
                    "NAME=FROM:TO:STEP or NAME=V1,V2,... with NAME psi_deg, alpha_deg, depth_m, "
                    "speed_m_s, beta_deg or gamma_deg; repeatable: the rows are the Cartesian "
                    "product, the first --sweep varying slowest")
      ->required()
      ->allow_extra_args(false);
  table->add_option("--out", t->out, "table to write (.csv); rod psi sweeps also write "
                                     "OUT-endcap.csv")
      ->required();
  table->add_option("--set", t->set, "override another parameter, NAME=VALUE; repeatable");
  table->add_option("--threads", t->threads, "OpenMP threads (default the scene's run.threads)")
      ->each([t](const std::string&) { t->threads_set = true; });
  table->add_option("--bed-cache", t->bed_cache,
                    "folder of cached prepared beds (default $GRFT_DEM_CACHE or ./.grft-cache)");
  table->add_flag("--json", t->json, "print a JSON summary");
  table->add_flag("--quiet", t->quiet, "no progress lines");
  table->callback([t, table]() {
    t->command_line = "grft dem table --scene " + t->scene;
    for (const auto& s : t->sweep) t->command_line += " --sweep " + s;
    t->command_line += " --out " + t->out;
    for (const auto& s : t->set) t->command_line += " --set " + s;
    (void)table;
    RunTable(*t);
  });
}

namespace {

struct SwimFlags {
  std::string scene, series, bed_cache;
  int threads = 1;
  bool threads_set = false;
  bool json = false, quiet = false;
};

nlohmann::json SwimJson(const dem::SwimScene& sc, const dem::SetUpOptions& so, const dem::SwimSceneResult& out) {
  const dem::SwimRunResult& r = out.run;
  nlohmann::json j;
  j["name"] = sc.swimmer.name;
  j["body"] = sc.body.name;
  j["status"] = std::string(EnumName(r.status));
  j["wave_efficiency"] = JsonNumber(r.wave_efficiency);
  j["speed_per_cycle"] = JsonNumber(r.speed_per_cycle);
  j["mean_speed_m_s"] = JsonNumber(r.mean_speed_m_s);
  j["yaw_amplitude_deg"] = JsonNumber(r.yaw_amplitude_deg);
  j["lateral_rms_mean_m"] = JsonNumber(r.lateral_rms_mean_m);
  nlohmann::json lat = nlohmann::json::array();
  for (double v : r.lateral_rms_m) lat.push_back(JsonNumber(v));
  j["lateral_rms_m"] = lat;
  j["mean_power_W"] = JsonNumber(r.mean_power_W);
  nlohmann::json tau = nlohmann::json::array();
  for (double v : r.joint_torque_rms_Nm) tau.push_back(JsonNumber(v));
  j["joint_torque_rms_Nm"] = tau;
  j["cost_of_transport"] = JsonNumber(r.cost_of_transport);
  j["displacement_m"] = {JsonNumber(r.displacement_m.x), JsonNumber(r.displacement_m.y),
                         JsonNumber(r.displacement_m.z)};
  j["wavelength_m"] = r.wavelength_m;
  j["body_length_m"] = r.body_length_m;
  j["body_mass_kg"] = r.body_mass_kg;
  j["segments"] = sc.body.segments.size();
  j["start_cm_m"] = {out.start_cm_m.x, out.start_cm_m.y, out.start_cm_m.z};
  j["surface_z_m"] = out.surface_z_m;
  j["bed"] = out.bed_path;
  j["particles"] = r.particles;
  j["removed_particles"] = r.removed_particles;
  j["steps"] = r.steps;
  j["dt_s"] = r.dt_s;
  j["wall_seconds"] = r.wall_seconds;
  nlohmann::json options = {{"scene", schema::ToJson(sc)}, {"set_up", schema::ToJson(so)}};
  nlohmann::json body;
  for (const char* k : {"length_m", "width_m", "height_m", "mass_kg"}) body[k] = nlohmann::json::array();
  for (const auto& m : sc.body.segments) {
    body["length_m"].push_back(m.length_m);
    body["width_m"].push_back(m.width_m);
    body["height_m"].push_back(m.height_m);
    body["mass_kg"].push_back(m.mass_kg);
  }
  body["name"] = sc.body.name;
  options["scene"]["body"] = body;
  if (sc.bed.prepared()) options["medium"] = schema::ToJson(sc.bed.medium);
  j["options"] = options;
  return j;
}

void WriteSwimSeries(const dem::SwimRunResult& r, const std::string& path) {
  const std::size_t segs = r.series.segment_force_N.empty() ? 0 : r.series.segment_force_N.front().size();
  std::vector<std::string> cols{"time_s", "x_m", "y_m", "z_m", "yaw_rad", "power_W"};
  for (std::size_t m = 0; m < segs; ++m)
    for (const char* c : {"_x_N", "_y_N", "_z_N"}) cols.push_back("F" + std::to_string(m) + c);
  for (std::size_t m = 0; m + 1 < segs; ++m) cols.push_back("tau" + std::to_string(m) + "_Nm");
  Table t(cols);
  t.SetMeta("source", "grft dem swim (centre of mass, yaw, actuator power, force of the grains on each "
                      "segment from the head, lab frame, joint torques tau_j, instantaneous at each sample)");
  for (std::size_t k = 0; k < r.series.time_s.size(); ++k) {
    const dem::Vec3 c = r.series.cm_m[k];
    std::vector<double> row{r.series.time_s[k], c.x, c.y, c.z, r.series.yaw_rad[k], r.series.power_W[k]};
    for (const dem::Vec3& f : r.series.segment_force_N[k]) row.insert(row.end(), {f.x, f.y, f.z});
    row.insert(row.end(), r.series.joint_torque_Nm[k].begin(), r.series.joint_torque_Nm[k].end());
    t.AddRow(row);
  }
  WriteCsv(t, path);
}

void RunSwim(const SwimFlags& f) {
  const dem::SwimScene sc = dem::LoadSwimScene(f.scene);
  if (f.threads_set) RequireInRange(f.threads, 1, 256, "--threads");
  if (!f.series.empty()) CheckOutPath(f.series, "--series");
  dem::SetUpOptions so;
  so.cache_dir = f.bed_cache;
  so.threads = f.threads_set ? f.threads : -1;
  dem::InstallInterruptHandlers();
  std::optional<dem::SwimSceneResult> result;
  try {
    result.emplace(dem::RunSwimScene(sc, so, !f.quiet));
  } catch (const Error&) {
    if (dem::InterruptRequested())
      throw ExitRequest(kInterruptedExitStatus, "interrupted during the set-up (nothing written)");
    throw;
  }
  const dem::SwimRunResult& r = result->run;
  if (r.status == dem::SwimStatus::INTERRUPTED)
    throw ExitRequest(kInterruptedExitStatus, r.message + " (nothing written)");
  if (!f.series.empty()) WriteSwimSeries(r, f.series);
  if (f.json) {
    std::cout << SwimJson(sc, so, *result).dump(2) << "\n";
  } else {
    std::cout << sc.swimmer.name << " (" << sc.body.name << ", " << sc.body.segments.size()
              << " segments): eta " << FormatNumber(r.wave_efficiency) << ", "
              << FormatNumber(r.speed_per_cycle) << " body lengths/cycle, yaw amplitude "
              << FormatNumber(r.yaw_amplitude_deg) << " deg, lateral RMS "
              << FormatNumber(r.lateral_rms_mean_m) << " m, power " << FormatNumber(r.mean_power_W)
              << " W, COT " << FormatNumber(r.cost_of_transport) << "\n  " << r.particles << " grains ("
              << r.removed_particles << " removed), " << r.steps << " steps, bed " << result->bed_path
              << ", " << FormatNumber(r.wall_seconds) << " s\n";
  }
}

void AddDemSwimCommand(CLI::App* dem) {
  auto w = std::make_shared<SwimFlags>();
  CLI::App* swim = dem->add_subcommand(
      "swim", "the articulated swimmer (thesis Ch. III) undulating in a bed: wave efficiency, speed, "
              "yaw, lateral displacement, actuator power");
  swim->add_option("SCENE", w->scene, "swimmer scene SCENE.toml ([swimmer], [body], [bed], [run])")->required();
  swim->add_option("--series", w->series, "write the time series (CSV)");
  swim->add_option("--bed-cache", w->bed_cache,
                   "folder of cached prepared beds (default $GRFT_DEM_CACHE or ./.grft-cache)");
  swim->add_option("--threads", w->threads, "OpenMP threads (default the scene's run.threads)")
      ->each([w](const std::string&) { w->threads_set = true; });
  swim->add_flag("--json", w->json, "print the result as JSON");
  swim->add_flag("--quiet", w->quiet, "no progress line");
  swim->callback([w]() { RunSwim(*w); });
}

}  // namespace

void AddDemCommand(CLI::App& app) {
  CLI::App* dem = app.add_subcommand("dem", "soft-sphere DEM (thesis Sec. 3.2, Eq. 29): beds and runs");
  dem->require_subcommand(1);

  auto b = std::make_shared<BedFlags>();
  CLI::App* bed = dem->add_subcommand("bed", "prepare a settled bed (random placement, overlap "
                                             "removal, settling under gravity)");
  bed->add_option("--medium", b->medium, "medium TOML (data/media/*.toml)")->required();
  bed->add_option("--box", b->box, "container LXxLYxLZ in metres (LZ: fill height)")->required();
  // Help, defaults and ranges from dem::BedOptions's declaration; two flags
  // keep their names, which do not follow the fields.
  BindFlagsOf(bed, b->options, {"packing", "seed", "threads", "ke_threshold"});
  AddDeclaredOption(bed, "--max-settle-time", b->options.max_settle_time_s, b->options, "max_settle_time_s");
  AddDeclaredFlag(bed, "--relax", b->options.relax_with_medium_law, b->options, "relax_with_medium_law");
  bed->add_option("--out", b->out, "bed file to write (.grftbed)")->required();
  bed->add_option("--vtk", b->vtk, "also write a VTK snapshot of the bed");
  bed->add_flag("--json", b->json, "print the result as JSON");
  bed->add_flag("--quiet", b->quiet, "no progress line on stderr");
  bed->callback([b]() { RunBed(*b); });

  auto i = std::make_shared<InfoFlags>();
  CLI::App* info = dem->add_subcommand("info", "N, volume fraction, height and kinetic energy of a bed");
  info->add_option("BED", i->bed, "bed or checkpoint file")->required();
  info->add_flag("--json", i->json, "print as JSON");
  info->callback([i]() { RunInfo(*i); });

  auto r = std::make_shared<RunFlags>();
  CLI::App* run = dem->add_subcommand("run", "continue a bed or checkpoint for N steps "
                                             "(checkpoints, VTK snapshots, resumable)");
  run->add_option("STATE", r->state, "bed or checkpoint file, or an experiment scene SCENE.toml")
      ->required();
  run->add_option("--steps", r->steps, "steps to advance (bed/checkpoint)");
  run->add_option("--out", r->out, "state file to write at the end (bed/checkpoint)");
  run->add_option("--set", r->set, "scene: override a swept parameter, NAME=VALUE (NAME " +
                                       EnumAllowed<dem::SweepParameter>() + "); repeatable");
  run->add_option("--series", r->series, "scene: write the force time series (CSV)");
  run->add_option("--bed-cache", r->bed_cache,
                  "scene: folder of cached prepared beds (default $GRFT_DEM_CACHE or ./.grft-cache)");
  run->add_option("--checkpoint", r->checkpoint, "checkpoint file (default OUT.ckpt)");
  run->add_option("--checkpoint-every", r->checkpoint_every, "steps between checkpoints");
  run->add_option("--vtk-prefix", r->vtk_prefix, "write PREFIX_<step>.vtk snapshots");
  run->add_option("--vtk-every", r->vtk_every, "steps between snapshots");
  run->add_option("--threads", r->threads, "OpenMP threads (scene: default its run.threads)")
      ->each([r](const std::string&) { r->threads_set = true; });
  run->add_flag("--json", r->json, "print the result as JSON");
  run->add_flag("--quiet", r->quiet, "no progress line");
  run->callback([r]() { RunRun(*r); });

  AddDemTableCommand(dem);
  AddDemSwimCommand(dem);
}

GRFT_REGISTER_COMMAND(AddDemCommand, 70)

}  // namespace grft::cli
