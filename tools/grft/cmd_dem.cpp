// grft dem: the soft-sphere DEM of thesis Sec. 3.2 (lib/grft/dem).
//   grft dem bed  --medium M.toml --box LXxLYxLZ --packing loose|close --seed N --out BED
//   grft dem info BED [--json]
//   grft dem run  STATE --steps N --out OUT [--checkpoint CK --checkpoint-every K] [--vtk-prefix P --vtk-every K]
//   grft dem run  SCENE.toml [--set NAME=VALUE]... [--series F.csv] [--json]   (an experiment)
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
#include "grft/dem/experiment.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"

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
    std::cerr << "grft: interrupted; the unfinished bed was written to " << ck
              << " (continue it with: grft dem run " << ck << " --steps N --out " << f.out
              << ")\n";
    std::exit(130);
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
  dem::InstallInterruptHandlers();
  const dem::RunResult r = dem::Run(sim, ro);
  if (r.status == dem::RunStatus::INTERRUPTED) {
    std::cerr << "grft: " << r.message << " (resume with: grft dem run " << ro.checkpoint_path
              << " --steps " << (f.steps - r.steps_done) << " --out " << f.out << ")\n";
    std::exit(130);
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

// "NAME=VALUE" → (name, value).
std::pair<std::string, double> ParseSet(const std::string& s, const std::string& flag) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(flag + " '" + s + "': expected NAME=VALUE, e.g. psi_deg=30");
  const std::string name = s.substr(0, eq), val = s.substr(eq + 1);
  char* end = nullptr;
  const double v = std::strtod(val.c_str(), &end);
  if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v))
    throw Error(flag + " '" + s + "': '" + val + "' is not a number");
  if (!dem::kSweepParameterNames.Find(name))
    throw Error(flag + " '" + s + "': '" + name + "' is not one of " + EnumAllowed<dem::SweepParameter>());
  return {name, v};
}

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
    const auto [name, v] = ParseSet(s, "--set");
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
    if (dem::InterruptRequested()) {
      std::cerr << "grft: interrupted during the set-up (nothing written)\n";
      std::exit(130);
    }
    throw;
  }
  dem::PreparedExperiment& prep = *prepared;
  dem::RunExperimentOptions ro;
  ro.progress = !f.quiet;
  ro.label = sc.name;
  const dem::ExperimentResult r = dem::RunExperiment(prep, ro);
  if (r.status == dem::ExperimentStatus::INTERRUPTED) {
    std::cerr << "grft: " << r.message << " (nothing written)\n";
    std::exit(130);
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

// Columns of a table row: (column, quantity, is_std).
struct ColumnSpec {
  std::string column, quantity;
  bool is_std;
};

std::vector<ColumnSpec> KindColumns(dem::ExperimentKind k) {
  auto pair = [](std::vector<ColumnSpec>* v, const std::string& c1, const std::string& q1,
                 const std::string& c2, const std::string& q2, const std::string& s1,
                 const std::string& s2) {
    v->push_back({c1, q1, false});
    v->push_back({c2, q2, false});
    v->push_back({s1, q1, true});
    v->push_back({s2, q2, true});
  };
  std::vector<ColumnSpec> v;
  if (k == dem::ExperimentKind::ROD_DRAG) {
    pair(&v, "F_perp_N", "F_perp_side_N", "F_par_N", "F_par_side_N", "F_perp_std_N", "F_par_std_N");
    pair(&v, "F_perp_cap_N", "F_perp_cap_N", "F_par_cap_N", "F_par_cap_N", "F_perp_cap_std_N",
         "F_par_cap_std_N");
    pair(&v, "F_perp_total_N", "F_perp_total_N", "F_par_total_N", "F_par_total_N",
         "F_perp_total_std_N", "F_par_total_std_N");
    v.push_back({"F_z_N", "F_z_total_N", false});
    v.push_back({"F_z_std_N", "F_z_total_N", true});
  } else if (k == dem::ExperimentKind::PLATE_DRAG) {
    pair(&v, "sigma_Pa", "sigma_Pa", "tau_Pa", "tau_Pa", "sigma_std_Pa", "tau_std_Pa");
    v.push_back({"mu_peff", "mu_peff", false});
    v.push_back({"mu_peff_std", "mu_peff", true});
    pair(&v, "f_x_Pa", "f_x_Pa", "f_z_Pa", "f_z_Pa", "f_x_std_Pa", "f_z_std_Pa");
    pair(&v, "F_x_N", "F_x_total_N", "F_z_N", "F_z_total_N", "F_x_std_N", "F_z_std_N");
  } else if (k == dem::ExperimentKind::PLATE_INTRUSION) {
    pair(&v, "alpha_x_N_m3", "alpha_x_N_m3", "alpha_z_N_m3", "alpha_z_N_m3", "alpha_x_std_N_m3",
         "alpha_z_std_N_m3");
    pair(&v, "F_x_N", "F_x_N", "F_z_N", "F_z_N", "F_x_std_N", "F_z_std_N");
    // The mean centre depth in the window ("depth_m" is the target, a key).
    v.push_back({"depth_mean_m", "depth_m", false});
  } else {
    pair(&v, "F_x_N", "F_x_N", "F_z_N", "F_z_N", "F_x_std_N", "F_z_std_N");
  }
  return v;
}

// The key columns of a row: the swept parameters in --sweep order, then the
// kind's angles that are not swept (rod psi_deg, plate alpha_deg,
// plate_intrusion beta_deg and gamma_deg). For one sweep of the older kinds
// this is the layout they always had.
std::vector<std::string> KeyColumns(const dem::ExperimentScene& sc,
                                    const std::vector<std::string>& swept) {
  std::vector<std::string> c = swept;
  for (const auto& a : dem::KindAngleParameters(sc.kind))
    if (std::find(c.begin(), c.end(), a) == c.end()) c.push_back(a);
  return c;
}

std::vector<std::string> TableColumns(const dem::ExperimentScene& sc,
                                      const std::vector<std::string>& swept) {
  std::vector<std::string> c = KeyColumns(sc, swept);
  for (const auto& s : KindColumns(sc.kind)) c.push_back(s.column);
  for (const char* d : {"drift_rel", "particles", "removed_particles", "window_start_s",
                        "window_end_s", "wall_s"})
    c.push_back(d);
  return c;
}

std::vector<double> TableRow(const dem::ExperimentScene& sc, const std::vector<std::string>& swept,
                             const dem::ExperimentResult& r) {
  std::vector<double> row;
  for (const auto& k : KeyColumns(sc, swept)) row.push_back(dem::GetSweptParameter(sc, k));
  for (const auto& s : KindColumns(sc.kind)) {
    const dem::BlockAverage& b = r.Get(s.quantity);
    // grft fit needs std > 0; a block SE of exactly zero (a force that is
    // identically zero) is floored at 1e-9 of the unit.
    row.push_back(s.is_std ? std::max(b.standard_error, 1e-9) : b.mean);
  }
  row.insert(row.end(), {r.drift_rel, static_cast<double>(r.particles),
                         static_cast<double>(r.removed_particles), r.window_start_s,
                         r.window_end_s, r.wall_seconds});
  return row;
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

struct Sweep {
  std::string name, spec;       ///< spec: the whole NAME=... argument
  std::vector<double> values;
};

// The rows of a table: the Cartesian product of the sweeps, the first sweep
// varying slowest (row-major over the --sweep order).
std::vector<std::vector<double>> SweepProduct(const std::vector<Sweep>& sweeps) {
  std::vector<std::vector<double>> rows{{}};
  for (const Sweep& s : sweeps) {
    std::vector<std::vector<double>> next;
    for (const auto& r : rows)
      for (double v : s.values) {
        next.push_back(r);
        next.back().push_back(v);
      }
    rows = std::move(next);
  }
  return rows;
}

// "psi_deg=30" or "beta_deg=-60, gamma_deg=90".
std::string RowLabel(const std::vector<Sweep>& sweeps, const std::vector<double>& vals) {
  std::string s;
  for (std::size_t i = 0; i < sweeps.size(); ++i)
    s += (i ? ", " : "") + sweeps[i].name + "=" + FormatNumber(vals[i]);
  return s;
}

void RunTable(const TableFlags& f) {
  // Validate everything before computing.
  dem::ExperimentScene base = dem::LoadExperimentScene(f.scene);
  for (const auto& s : f.set) {
    const auto [name, v] = ParseSet(s, "--set");
    dem::SetSweptParameter(&base, name, v);
  }
  std::vector<Sweep> sweeps;
  for (const std::string& arg : f.sweep) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos)
      throw Error("--sweep '" + arg + "': expected NAME=FROM:TO:STEP, e.g. psi_deg=0:90:10");
    Sweep s;
    s.name = arg.substr(0, eq);
    s.spec = arg;
    for (const Sweep& o : sweeps)
      if (o.name == s.name) throw Error("--sweep " + s.name + " is given twice");
    s.values = ParseSweepValues(arg.substr(eq + 1), "--sweep " + s.name);
    sweeps.push_back(std::move(s));
  }
  if (sweeps.empty()) throw Error("--sweep is required");
  std::vector<std::string> swept;
  for (const Sweep& s : sweeps) swept.push_back(s.name);
  const std::vector<std::vector<double>> combos = SweepProduct(sweeps);
  auto scene_at = [&](const std::vector<double>& vals) {
    dem::ExperimentScene t = base;
    for (std::size_t i = 0; i < sweeps.size(); ++i)
      dem::SetSweptParameter(&t, sweeps[i].name, vals[i]);  // throws for a bad name or value
    return t;
  };
  for (const auto& vals : combos) {
    const dem::ExperimentScene t = scene_at(vals);
    std::string err;
    if (!t.IsValid(&err)) throw Error("--sweep " + RowLabel(sweeps, vals) + ": " + err);
  }
  if (std::filesystem::path(f.out).extension() != ".csv")
    throw Error("--out " + f.out + ": the table must end in .csv");
  CheckOutPath(f.out, "--out");
  if (f.threads_set) RequireInRange(f.threads, 1, 256, "--threads");
  const std::vector<std::string> cols = TableColumns(base, swept);
  const std::string sidecar = f.out + ".partial.csv";
  const std::string set_str = [&] {
    std::string s;
    for (const auto& x : f.set) s += (s.empty() ? "" : " ") + x;
    return s;
  }();
  const std::string sweep_str = [&] {
    std::string s;
    for (const auto& x : f.sweep) s += (s.empty() ? "" : " ") + x;
    return s;
  }();

  // Resume: rows completed earlier with the same scene file, swept parameters
  // and overrides are reused by value (so a sweep may also be refined or
  // coarsened: only its missing rows are computed).
  Table done(cols);
  if (std::filesystem::exists(sidecar)) {
    Table old = ReadCsv(sidecar);
    if (old.Meta("scene_hash") != base.text_hash || old.Meta("set") != set_str ||
        old.columns() != cols)
      throw Error(sidecar + ": a partial table from a different scene, swept parameter or --set "
                  "(scene_hash " + old.Meta("scene_hash") + " vs " + base.text_hash + ", set '" +
                  old.Meta("set") + "' vs '" + set_str + "'); delete it to start over");
    done = old;
  }
  // A row is identified by its swept values (the first columns).
  auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); };
  auto find_row = [&](const std::vector<double>& vals) -> long {
    for (std::size_t r = 0; r < done.rows(); ++r) {
      bool match = true;
      for (std::size_t c = 0; c < vals.size() && match; ++c) match = same(done.At(r, c), vals[c]);
      if (match) return static_cast<long>(r);
    }
    return -1;
  };
  dem::SetUpOptions so;
  so.cache_dir = f.bed_cache;
  so.threads = f.threads_set ? f.threads : -1;
  so.progress = !f.quiet;
  dem::InstallInterruptHandlers();
  auto interrupted = [&]() {
    std::cerr << "grft: interrupted; " << done.rows() << " completed rows are kept in "
              << sidecar << " (rerun the same command to resume)\n";
    std::exit(130);
  };
  // Metadata (from the first row's set-up, or kept in the sidecar).
  const dem::IntruderSpec& in = base.intruder;
  long computed = 0, skipped = 0;
  double dt = 0.0, phi = -1.0;
  long bed_n = 0;
  std::string bed_path;
  bool any_missing = false;
  for (const auto& vals : combos) any_missing = any_missing || find_row(vals) < 0;
  if (base.kind == dem::ExperimentKind::PLATE_INTRUSION && any_missing) {
    // The path of every row against the measured surface of the bed (the
    // validation above used the fill height), so that no row fails midway.
    std::string path;
    dem::Simulation bed = [&] {
      try {
        return dem::LoadOrPrepareBed(base, so, &path);
      } catch (const Error&) {
        if (dem::InterruptRequested()) interrupted();
        throw;
      }
    }();
    const double surface = dem::MeasureBed(bed).height_m;
    for (const auto& vals : combos) {
      std::string err;
      if (!dem::CheckPlateIntrusionPath(scene_at(vals), surface, bed.scene().box_m.x,
                                        bed.scene().box_m.y, 2.0 * bed.scene().MaxRadius(), &err))
        throw Error("--sweep " + RowLabel(sweeps, vals) + ": " + err + " (bed surface measured at " +
                    FormatNumber(surface) + " m in " + path + ")");
    }
  }
  for (std::size_t i = 0; i < combos.size(); ++i) {
    const std::vector<double>& vals = combos[i];
    if (find_row(vals) >= 0) {
      ++skipped;
      continue;
    }
    dem::ExperimentScene sc = scene_at(vals);
    std::optional<dem::PreparedExperiment> prepared;
    try {
      prepared.emplace(dem::SetUpExperiment(sc, so));
    } catch (const Error&) {
      if (dem::InterruptRequested()) interrupted();
      throw;
    }
    dem::PreparedExperiment& prep = *prepared;
    dt = prep.sim.dt();
    phi = prep.volume_fraction;
    bed_n = prep.bed_particles;
    bed_path = prep.bed_path;
    dem::RunExperimentOptions ro;
    ro.progress = !f.quiet;
    ro.label = sc.name + " " + RowLabel(sweeps, vals) + " (" + std::to_string(i + 1) + "/" +
               std::to_string(combos.size()) + ")";
    const dem::ExperimentResult r = dem::RunExperiment(prep, ro);
    if (r.status == dem::ExperimentStatus::INTERRUPTED) interrupted();
    done.AddRow(TableRow(sc, swept, r));
    done.SetMeta("scene_hash", base.text_hash);
    done.SetMeta("sweep", sweep_str);
    done.SetMeta("set", set_str);
    done.SetMeta("volume_fraction", FormatNumber(phi));
    // Kept so that a table finished from the sidecar alone has them too.
    done.SetMeta("dt_s", FormatNumber(dt));
    done.SetMeta("bed_particles", std::to_string(bed_n));
    WriteCsv(done, sidecar);  // atomic: a row is either complete or absent
    ++computed;
    if (!f.quiet)
      std::cerr << "[" << sc.name << "] row " << (sweeps.size() == 1 ? swept[0] + " = " + FormatNumber(vals[0])
                                                                  : RowLabel(sweeps, vals))
                << " done (" << FormatNumber(r.wall_seconds) << " s)\n";
  }
  if (phi < 0 && done.HasMeta("volume_fraction")) phi = std::stod(done.Meta("volume_fraction"));
  if (dt <= 0 && done.HasMeta("dt_s")) dt = std::stod(done.Meta("dt_s"));
  if (bed_n <= 0 && done.HasMeta("bed_particles")) bed_n = std::stol(done.Meta("bed_particles"));
  auto is_swept = [&](const std::string& n) {
    return std::find(swept.begin(), swept.end(), n) != swept.end();
  };

  // The final table: rows in sweep order, metadata first.
  Table out(cols);
  auto add_meta = [&](Table* t) {
    t->SetMeta("source", "DEM: grft dem table (lib/grft/dem/experiment.cpp, thesis Sec. 3.2, Eq. 29)");
    t->SetMeta("synthetic", "false");
    t->SetMeta("kind", dem::ExperimentKindToString(base.kind));
    t->SetMeta("scene", base.source);
    t->SetMeta("scene_hash", base.text_hash);
    t->SetMeta("sweep", sweep_str);
    if (!set_str.empty()) t->SetMeta("set", set_str);
    t->SetMeta("grft_version", kGrftVersion);
    t->SetMeta("medium", base.bed.prepared() ? base.bed.medium.name : "(saved bed " + base.bed.file + ")");
    if (base.bed.prepared()) {
      t->SetMeta("packing", dem::PackingToString(base.bed.packing));
      t->SetMeta("bed_seed", std::to_string(base.bed.seed));
      t->SetMeta("box_m", FormatNumber(base.bed.lx_m) + " x " + FormatNumber(base.bed.ly_m) +
                              " x " + FormatNumber(base.bed.height_m));
    } else {
      t->SetMeta("bed_file", base.bed.file);
    }
    if (phi >= 0) t->SetMeta("volume_fraction", FormatNumber(phi));
    if (bed_n > 0) t->SetMeta("bed_particles", std::to_string(bed_n));
    if (!is_swept("depth_m")) t->SetMeta("depth_m", FormatNumber(in.depth_m));
    if (!is_swept("speed_m_s")) t->SetMeta("speed_m_s", FormatNumber(base.motion.speed_m_s));
    t->SetMeta("travel_m", FormatNumber(base.motion.travel_m));
    t->SetMeta("average_from_m", FormatNumber(base.motion.AverageFrom()));
    t->SetMeta("shape", in.shape);
    if (in.shape == "box") {
      t->SetMeta("rod_width_m", FormatNumber(in.width_m));
      t->SetMeta("rod_height_m", FormatNumber(in.height_m > 0 ? in.height_m : in.width_m));
      t->SetMeta("rod_length_m", FormatNumber(in.length_m));
    } else if (in.shape == "plate") {
      t->SetMeta("plate_width_m", FormatNumber(in.width_m));
      t->SetMeta("plate_length_m", FormatNumber(in.length_m));
      t->SetMeta("plate_thickness_m", FormatNumber(in.thickness_m));
    } else {
      t->SetMeta("radius_m", FormatNumber(in.radius_m));
      t->SetMeta("length_m", FormatNumber(in.length_m));
    }
    if (base.kind == dem::ExperimentKind::ROD_DRAG && !is_swept("psi_deg"))
      t->SetMeta("psi_deg", FormatNumber(in.psi_deg));
    if (base.kind == dem::ExperimentKind::PLATE_DRAG && !is_swept("alpha_deg"))
      t->SetMeta("alpha_deg", FormatNumber(in.alpha_deg));
    if (base.kind == dem::ExperimentKind::PLATE_INTRUSION) {
      if (!is_swept("beta_deg")) t->SetMeta("beta_deg", FormatNumber(in.beta_deg));
      if (!is_swept("gamma_deg")) t->SetMeta("gamma_deg", FormatNumber(base.motion.gamma_deg));
      t->SetMeta("plate_area_m2", FormatNumber(in.length_m * in.width_m));
      t->SetMeta("conventions",
                 "Li et al. 2013: plate tangent t = (cos beta, 0, sin beta) along its length, "
                 "width along lab y; velocity v = speed (cos gamma, 0, -sin gamma); z up");
      t->SetMeta("columns",
                 "alpha_z_N_m3 = F_z / (A z_c) (up), alpha_x_N_m3 = -F_x / (A z_c) (> 0 opposing "
                 "+x), per sample, F the total force of the grains on the plate (all faces), "
                 "A = plate_length_m x plate_width_m (one face), z_c the instantaneous depth of "
                 "the plate centre; depth_mean_m its mean in the window (centre at depth_m at "
                 "the middle of the window)");
    }
    t->SetMeta("mu_body", in.mu_body >= 0 ? FormatNumber(in.mu_body)
                                          : (base.bed.prepared() ? FormatNumber(base.bed.medium.mu_body)
                                                                 : std::string("medium's")));
    if (dt > 0) t->SetMeta("dt_s", FormatNumber(dt));
    t->SetMeta("averaging", "block average over the steady window (travel >= average_from_m), " +
                                std::to_string(base.run.blocks) + " blocks; *_std_* = standard error");
    t->SetMeta("command", f.command_line);
  };
  add_meta(&out);
  if (base.kind == dem::ExperimentKind::ROD_DRAG) {
    out.SetMeta("part", "sidewall");
    out.SetMeta("columns", "F_perp_N, F_par_N: sidewalls (Eq. 13); *_cap_*: the leading end cap in "
                           "the rod frame (par along the axis); *_total_*: the whole rod");
  }
  for (const auto& vals : combos) {
    const long r = find_row(vals);
    if (r < 0) continue;
    std::vector<double> row(cols.size());
    for (std::size_t c = 0; c < cols.size(); ++c) row[c] = done.At(static_cast<std::size_t>(r), c);
    out.AddRow(row);
  }
  WriteCsv(out, f.out);
  std::string endcap;
  if (base.kind == dem::ExperimentKind::ROD_DRAG && swept.size() == 1 && swept[0] == "psi_deg") {
    // The end-cap part as its own drag table (grft fit --model eq13 --part endcap).
    Table cap({"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N"});
    add_meta(&cap);
    cap.SetMeta("part", "endcap");
    cap.SetMeta("columns", "the leading end cap in the rod frame: F_par_N along the rod axis, "
                           "F_perp_N across it (docs/fit.md, eq13 --part endcap)");
    for (std::size_t r = 0; r < out.rows(); ++r)
      cap.AddRow({out.At(r, out.ColumnIndex("psi_deg")), out.At(r, out.ColumnIndex("F_perp_cap_N")),
                  out.At(r, out.ColumnIndex("F_par_cap_N")),
                  out.At(r, out.ColumnIndex("F_perp_cap_std_N")),
                  out.At(r, out.ColumnIndex("F_par_cap_std_N"))});
    std::string stem = f.out.substr(0, f.out.size() - 4);
    endcap = stem + "-endcap.csv";
    WriteCsv(cap, endcap);
  }
  // The sidecar goes once every row it holds is in the output; rows of
  // values outside this sweep keep it (they are reused by a later sweep).
  const bool extra_rows = done.rows() > out.rows();
  if (!extra_rows) std::filesystem::remove(sidecar);
  if (f.json) {
    nlohmann::json j;
    j["out"] = f.out;
    if (!endcap.empty()) j["endcap_out"] = endcap;
    j["rows"] = out.rows();
    j["computed_rows"] = computed;
    j["resumed_rows"] = skipped;
    if (sweeps.size() == 1) {
      j["sweep"] = f.sweep[0];
    } else {
      j["sweep"] = f.sweep;
    }
    j["bed"] = bed_path;
    j["volume_fraction"] = JsonNumber(phi);
    j["columns"] = cols;
    std::cout << j.dump(2) << "\n";
  } else {
    std::string what;
    for (const Sweep& s : sweeps) what += (what.empty() ? "" : " x ") + s.name + " = " + FmtList(s.values);
    std::cout << "wrote " << f.out << " (" << out.rows() << " rows: " << computed << " computed, "
              << skipped << " resumed; " << what << ")\n";
    if (!endcap.empty()) std::cout << "wrote " << endcap << " (end-cap part)\n";
    if (extra_rows)
      std::cout << "kept " << sidecar << ": it holds " << (done.rows() - out.rows())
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
}

GRFT_REGISTER_COMMAND(AddDemCommand, 70)

}  // namespace grft::cli
