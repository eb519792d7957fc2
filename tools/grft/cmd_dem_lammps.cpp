// grft dem export-lammps / import-lammps / compare / validate (issue 9):
// the same DEM experiment on LAMMPS (lib/grft/dem/lammps.hpp).
//   grft dem export-lammps SCENE.toml --out DIR [--set NAME=VALUE] [--bed-cache DIR]
//   grft dem import-lammps DIR --out data/NAME.csv
//   grft dem compare SCENE.toml [--lmp PATH] [--dir DIR]
//   grft dem validate osc-rod|impact ... (Fig. 39, Fig. 21; both engines with --lammps)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "dem_cli_util.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/core/table.hpp"
#include "grft/dem/drag_table.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_validate.hpp"

namespace grft::cli {

namespace {

namespace fs = std::filesystem;

struct SceneFlags {
  std::string scene, out, bed_cache, lmp, dir;
  std::vector<std::string> set;
  int threads = 1;
  bool json = false, quiet = false;
};

dem::ExperimentScene LoadScene(const SceneFlags& f) {
  dem::ExperimentScene sc = dem::LoadExperimentScene(f.scene);
  for (const auto& s : f.set) {
    const auto [name, v] = dem::ParseParameterSetting(s, "--set");
    dem::SetSweptParameter(&sc, name, v);
  }
  if (sc.kind == dem::ExperimentKind::PLATE_INTRUSION)  // refused before any bed is made
    throw Error(f.scene + ": the LAMMPS export does not support plate_intrusion scenes");
  return sc;
}

dem::SetUpOptions SetUp(const SceneFlags& f) {
  RequireInRange(f.threads, 1, 256, "--threads");
  dem::SetUpOptions so;
  so.cache_dir = f.bed_cache;
  so.threads = f.threads;
  so.progress = !f.quiet && !f.json;
  return so;
}


nlohmann::json BA(const dem::BlockAverage& b) {
  return {{"mean", JsonNumber(b.mean)}, {"standard_error", JsonNumber(b.standard_error)},
          {"samples", b.samples}, {"blocks", b.blocks}};
}

void ExportCmd(const SceneFlags& f) {
  if (f.out.empty()) throw Error("--out DIR is required");
  if (fs::exists(f.out) && !fs::is_directory(f.out))
    throw Error("--out = '" + f.out + "' exists and is not a directory");
  const dem::ExperimentScene sc = LoadScene(f);
  dem::PreparedExperiment prep = dem::SetUpExperiment(sc, SetUp(f));
  const dem::LammpsExportInfo info = dem::ExportExperiment(prep, f.out);
  if (f.json) {
    nlohmann::json j;
    j["dir"] = f.out;
    j["deck"] = info.deck.string();
    j["data"] = info.data.string();
    j["meta"] = info.meta.string();
    j["atoms"] = info.atoms;
    j["first_step"] = info.first_step;
    j["last_step"] = info.last_step;
    j["dt_s"] = prep.sim.dt();
    j["run"] = "cd " + f.out + " && lmp -in " + dem::kLammpsDeckFile;
    j["options"] = {{"scene", schema::ToJson(sc)}, {"set_up", schema::ToJson(SetUp(f))}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "wrote " << info.deck.string() << ", " << info.data.string() << ", "
              << info.meta.string() << " (" << info.atoms << " atoms, steps " << info.first_step
              << " -> " << info.last_step << ", dt " << FormatNumber(prep.sim.dt()) << " s)\n"
              << "run:  cd " << f.out << " && lmp -in " << dem::kLammpsDeckFile
              << "   (or mpirun -np N lmp -in " << dem::kLammpsDeckFile << ")\n"
              << "then: grft dem import-lammps " << f.out << " --out data/NAME.csv\n";
  }
}

void ImportCmd(const std::string& dir, const std::string& out, bool json) {
  if (out.empty()) throw Error("--out FILE.csv is required");
  CheckOutPath(out, "--out");
  const Table t = dem::ImportLammpsTable(dir);
  WriteCsv(t, out);
  if (json) {
    nlohmann::json j;
    j["out"] = out;
    j["rows"] = t.rows();
    j["columns"] = t.columns();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "wrote " << out << " (" << t.rows() << " rows from LAMMPS runs in " << dir << ")\n";
  }
}

void CompareCmd(const SceneFlags& f) {
  const std::string lmp = dem::FindLmp(f.lmp);
  const dem::ExperimentScene sc = LoadScene(f);
  SceneFlags g = f;
  g.threads = 1;  // throughput: one core each
  dem::PreparedExperiment prep = dem::SetUpExperiment(sc, SetUp(g));
  const std::string dir =
      f.dir.empty() ? (fs::temp_directory_path() / ("grft-compare-" + sc.name)).string() : f.dir;
  const dem::LammpsRunSpec spec = dem::ExperimentLammpsSpec(prep);
  const dem::EngineComparison c = dem::CompareEngines(&prep.sim, *prep.body, spec, lmp, dir);
  if (f.json) {
    nlohmann::json j;
    j["scene"] = sc.source;
    j["dir"] = dir;
    j["atoms"] = c.atoms;
    j["steps"] = c.steps;
    j["window_s"] = {spec.window_start_s, spec.window_end_s};
    j["grft"] = {{"drag_N", BA(c.grft.drag)}, {"F_x_N", BA(c.grft.fx)}, {"F_y_N", BA(c.grft.fy)},
                 {"F_z_N", BA(c.grft.fz)}, {"seconds", c.grft_seconds}};
    j["lammps"] = {{"drag_N", BA(c.lammps.drag)}, {"F_x_N", BA(c.lammps.fx)},
                   {"F_y_N", BA(c.lammps.fy)}, {"F_z_N", BA(c.lammps.fz)},
                   {"seconds", c.lammps_seconds}};
    j["drag_ratio_lammps_over_grft"] = JsonNumber(c.drag_ratio);
    j["drag_ratio_standard_error"] = JsonNumber(c.drag_ratio_se);
    j["throughput_ratio_grft_over_lammps"] = JsonNumber(c.throughput_ratio);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << sc.name << ": " << c.BriefReport() << "\n";
  }
}

// --- validations ---------------------------------------------------------------

struct ValidateFlags {
  std::string medium = "data/media/plastic-6mm.toml", box = "0.12x0.14x0.06", bed_cache,
              out, lmp, dir, analyze;
  std::uint64_t seed = 7;
  double amplitude_m = 0.0159, frequency_Hz = 4.0, cycles = 2.0, depth_m = 0.03;
  double speed_m_s = 1.4, duration_s = 0.15;
  long sample_every = 10;
  int threads = 1;
  bool lammps = false, json = false, quiet = false;
};

dem::BedOptions BedFrom(const ValidateFlags& f) {
  dem::BedOptions b;
  b.medium = dem::LoadMedium(f.medium);
  ParseBox(f.box, &b.lx_m, &b.ly_m, &b.height_m);
  b.seed = f.seed;
  b.threads = f.threads;
  b.steps_per_contact = 10;
  b.ke_threshold = 1e-3;
  b.max_settle_time_s = 1.0;
  return b;
}

void WriteSeriesCsv(const dem::IntruderSeries& s, const std::string& path, const std::string& source,
                    const std::vector<std::pair<std::string, std::string>>& meta) {
  Table t({"time_s", "x_m", "y_m", "z_m", "v_x_m_s", "v_z_m_s", "F_x_N", "F_y_N", "F_z_N",
           "contacts"});
  t.SetMeta("source", source);
  for (const auto& kv : meta) t.SetMeta(kv.first, kv.second);
  for (std::size_t k = 0; k < s.size(); ++k)
    t.AddRow({s.time_s[k], s.position_m[k].x, s.position_m[k].y, s.position_m[k].z,
              s.velocity_m_s[k].x, s.velocity_m_s[k].z, s.force_N[k].x, s.force_N[k].y,
              s.force_N[k].z, s.contacts[k]});
  WriteCsv(t, path);
}

std::string Stem(const std::string& out) {
  return out.size() > 4 && out.substr(out.size() - 4) == ".csv" ? out.substr(0, out.size() - 4) : out;
}

nlohmann::json OscJson(const dem::OscillationMetrics& m) {
  return {{"recovery_travel_m", m.recovery_travel_m},
          {"recovery_travel_se_m", m.recovery_travel_se_m},
          {"recovery_fraction_of_2A", m.recovery_fraction},
          {"mean_over_peak", m.mean_over_peak},
          {"peak_force_N", m.peak_force_N},
          {"half_cycles", m.half_cycles}};
}

// Re-analyses a series written by `validate osc-rod` (its start_time_s metadata).
void AnalyzeCmd(const ValidateFlags& f) {
  const Table t = ReadCsv(f.analyze);
  if (!t.HasMeta("start_time_s"))
    throw Error(f.analyze + ": no '# start_time_s' metadata (not written by grft dem validate)");
  const double start = std::stod(t.Meta("start_time_s"));
  dem::IntruderSeries s;
  const auto& tt = t.Column("time_s");
  const auto& x = t.Column("x_m");
  const auto& fx = t.Column("F_x_N");
  for (std::size_t k = 0; k < t.rows(); ++k)
    s.Add(static_cast<long>(k), tt[k], {fx[k], 0, 0}, {}, {}, 0, {x[k], 0, 0}, {});
  const dem::OscillationMetrics m =
      dem::AnalyzeOscillation(s, f.amplitude_m, f.frequency_Hz, start, 0.8);
  nlohmann::json j = OscJson(m);
  j["series"] = f.analyze;
  std::cout << j.dump(2) << "\n";
}

void ValidateCmd(const std::string& which, const ValidateFlags& f) {
  if (!f.analyze.empty()) return AnalyzeCmd(f);
  if (f.out.empty()) throw Error("--out FILE.csv is required");
  CheckOutPath(f.out, "--out");
  RequireInRange(static_cast<double>(f.sample_every), 1, 1e6, "--sample-every");
  const std::string lmp = f.lammps ? dem::FindLmp(f.lmp) : "";
  dem::PreparedRun run = [&] {
    if (which == "osc-rod") {
      dem::OscRodOptions o;
      o.bed = BedFrom(f);
      o.bed_cache = f.bed_cache;
      o.amplitude_m = f.amplitude_m;
      o.frequency_Hz = f.frequency_Hz;
      o.cycles = f.cycles;
      o.depth_m = f.depth_m;
      o.threads = f.threads;
      o.progress = !f.quiet && !f.json;
      return dem::SetUpOscillatingRod(o);
    }
    dem::ImpactOptions o;
    o.bed = BedFrom(f);
    o.bed_cache = f.bed_cache;
    o.speed_m_s = f.speed_m_s;
    o.duration_s = f.duration_s;
    o.threads = f.threads;
    o.progress = !f.quiet && !f.json;
    return dem::SetUpSphereImpact(o);
  }();
  std::vector<std::pair<std::string, std::string>> meta = {
      {"medium", run.sim.scene().medium.name},
      {"box_m", f.box},
      {"bed_seed", std::to_string(f.seed)},
      {"particles", std::to_string(run.sim.particles().size())},
      {"dt_s", FormatNumber(run.sim.dt())},
      {"start_time_s", FormatNumber(run.start_time_s)},
      {"sample_every", std::to_string(f.sample_every)}};
  if (which == "osc-rod") {
    meta.push_back({"amplitude_m", FormatNumber(f.amplitude_m)});
    meta.push_back({"frequency_Hz", FormatNumber(f.frequency_Hz)});
    meta.push_back({"depth_m", FormatNumber(f.depth_m)});
  } else {
    meta.push_back({"speed_m_s", FormatNumber(f.speed_m_s)});
    meta.push_back({"sphere_mass_kg", FormatNumber(run.body->motion().mass_kg)});
    meta.push_back({"sphere_radius_m", FormatNumber(run.body->shape().radius_m)});
  }
  dem::LammpsRunSpec spec;
  spec.steps = run.steps;
  spec.sample_every = f.sample_every;
  spec.name = "validate " + which;
  spec.metadata = meta;
  dem::IntruderSeries ls;
  double lammps_s = 0;
  if (f.lammps) {
    const std::string dir = f.dir.empty() ? Stem(f.out) + "-lammps" : f.dir;
    dem::ExportLammps(run.sim, run.body.get(), spec, dir);
    lammps_s = dem::RunLammps(lmp, dir).loop_seconds;
    ls = dem::ReadLammpsForces(dir);
  }
  const double z_start = run.body->pose().origin.z;
  double grft_s = 0;
  const dem::IntruderSeries gs = dem::RunGrftSeries(&run.sim, *run.body, run.steps, f.sample_every, &grft_s);
  WriteSeriesCsv(gs, f.out, "grft dem validate " + which + " (grft DEM)", meta);
  if (f.lammps) WriteSeriesCsv(ls, Stem(f.out) + "-lammps.csv", "grft dem validate " + which + " (LAMMPS)", meta);
  nlohmann::json j;
  j["out"] = f.out;
  j["particles"] = run.sim.particles().size();
  j["steps"] = run.steps;
  j["dt_s"] = run.sim.dt();
  j["grft_seconds"] = grft_s;
  if (f.lammps) j["lammps_seconds"] = lammps_s;
  std::ostringstream text;
  auto engines = [&](auto fn) {
    fn("grft", gs);
    if (f.lammps) fn("lammps", ls);
  };
  if (which == "osc-rod") {
    engines([&](const std::string& e, const dem::IntruderSeries& s) {
      const dem::OscillationMetrics m =
          dem::AnalyzeOscillation(s, f.amplitude_m, f.frequency_Hz, run.start_time_s, 0.8);
      j[e] = OscJson(m);
      text << e << ": |F_x| reaches 80 % of its peak " << FormatNumber(m.peak_force_N)
           << " N after " << FormatNumber(1e3 * m.recovery_travel_m) << " ± "
           << FormatNumber(1e3 * m.recovery_travel_se_m) << " mm of travel ("
           << FormatNumber(100 * m.recovery_fraction) << " % of 2A); mean/peak "
           << FormatNumber(m.mean_over_peak) << " (square wave: 1), " << m.half_cycles
           << " half cycles\n";
    });
  } else {
    engines([&](const std::string& e, const dem::IntruderSeries& s) {
      const double a = dem::PeakDecelerationG(s, run.body->motion().mass_kg);
      double zmin = 1e300;
      for (const auto& x : s.position_m) zmin = std::min(zmin, x.z);
      j[e] = {{"peak_deceleration_g", a}, {"penetration_m", z_start - zmin},
              {"final_speed_m_s", s.size() ? std::fabs(s.velocity_m_s.back().z) : 0.0}};
      text << e << ": peak deceleration " << FormatNumber(a) << " g at impact speed "
           << FormatNumber(f.speed_m_s) << " m/s; penetration " << FormatNumber(z_start - zmin)
           << " m\n";
    });
  }
  if (f.json) std::cout << j.dump(2) << "\n";
  else std::cout << text.str() << "wrote " << f.out << (f.lammps ? " and its -lammps.csv" : "") << "\n";
}

}  // namespace

void AddDemLammpsCommands(CLI::App& app) {
  CLI::App* dem = app.get_subcommand("dem");

  auto ex = std::make_shared<SceneFlags>();
  CLI::App* e = dem->add_subcommand(
      "export-lammps", "write a LAMMPS deck + data file that runs an experiment scene "
                       "(pair_style granular with Eq. 29 mapped exactly; docs/dem-lammps.md)");
  e->add_option("scene", ex->scene, "experiment scene (data/scenes/*.toml)")->required();
  e->add_option("--out", ex->out, "directory to write in.grft, grft.data, grft-export.toml")->required();
  e->add_option("--set", ex->set, "override a parameter, NAME=VALUE (psi_deg, alpha_deg, depth_m, speed_m_s)");
  e->add_option("--bed-cache", ex->bed_cache, "folder of cached beds (default $GRFT_DEM_CACHE or ./.grft-cache)");
  e->add_option("--threads", ex->threads, "threads for preparing the bed and relaxing");
  e->add_flag("--json", ex->json, "print a JSON summary");
  e->add_flag("--quiet", ex->quiet, "no progress line");
  e->callback([ex] { ExportCmd(*ex); });

  auto im = std::make_shared<SceneFlags>();
  CLI::App* i = dem->add_subcommand(
      "import-lammps", "read LAMMPS runs of exported scenes back into a table (the format "
                       "grft fit reads; same steady window and block averaging as grft dem table)");
  i->add_option("dir", im->dir, "an export directory, or a folder of them (one row each)")->required();
  i->add_option("--out", im->out, "table to write (.csv)")->required();
  i->add_flag("--json", im->json, "print a JSON summary");
  i->callback([im] { ImportCmd(im->dir, im->out, im->json); });

  auto cf = std::make_shared<SceneFlags>();
  CLI::App* c = dem->add_subcommand(
      "compare", "run one scene in grft and in LAMMPS: ratio of mean drag (with each one's "
                 "standard error) and of throughput, one core each");
  c->add_option("scene", cf->scene, "experiment scene (data/scenes/*.toml)")->required();
  c->add_option("--set", cf->set, "override a parameter, NAME=VALUE");
  c->add_option("--lmp", cf->lmp, "LAMMPS executable (default $GRFT_LMP, else lmp on PATH)");
  c->add_option("--dir", cf->dir, "where the LAMMPS run goes (default a temporary folder)");
  c->add_option("--bed-cache", cf->bed_cache, "folder of cached beds");
  c->add_flag("--json", cf->json, "print JSON");
  c->add_flag("--quiet", cf->quiet, "no progress line");
  c->callback([cf] { CompareCmd(*cf); });

  CLI::App* v = dem->add_subcommand(
      "validate", "thesis validations in grft (and LAMMPS with --lammps): osc-rod (Fig. 39), "
                  "impact (Fig. 21)");
  v->require_subcommand(1);
  for (const std::string which : {"osc-rod", "impact"}) {
    auto vf = std::make_shared<ValidateFlags>();
    if (which == "impact") vf->box = "0.15x0.15x0.15";  // deeper than the sphere sinks at 3 m/s
    CLI::App* s = v->add_subcommand(
        which, which == "osc-rod"
                   ? "10 cm x 1.6 cm square rod oscillating normal to its axis, x = A sin(2 pi f t)"
                   : "6.35 cm, 385 g sphere dropped into the bed (FREE motion)");
    s->add_option("--medium", vf->medium, "medium TOML")->capture_default_str();
    s->add_option("--box", vf->box, "bed LXxLYxLZ [m], " + std::string(kBoxRangeText))
        ->capture_default_str();
    s->add_option("--seed", vf->seed, "bed seed")->capture_default_str();
    s->add_option("--bed-cache", vf->bed_cache,
                  "folder of cached beds, keyed by the bed's options (as for grft dem run; "
                  "default: not cached)");
    s->add_option("--sample-every", vf->sample_every, "steps per force sample (their mean)")
        ->capture_default_str();
    if (which == "osc-rod") {
      s->add_option("--amplitude-m", vf->amplitude_m, "A")->capture_default_str();
      s->add_option("--frequency-hz", vf->frequency_Hz, "f")->capture_default_str();
      s->add_option("--cycles", vf->cycles, "cycles simulated")->capture_default_str();
      s->add_option("--depth-m", vf->depth_m, "rod mid-point depth")->capture_default_str();
      s->add_option("--analyze", vf->analyze,
                    "only analyse a series this command wrote (with its --frequency-hz, "
                    "--amplitude-m)");
    } else {
      s->add_option("--speed-m-s", vf->speed_m_s, "impact speed")->capture_default_str();
      s->add_option("--duration-s", vf->duration_s, "simulated time")->capture_default_str();
    }
    s->add_option("--threads", vf->threads, "grft threads")->capture_default_str();
    s->add_option("--out", vf->out, "force series (.csv); LAMMPS's goes to OUT-lammps.csv");
    s->add_flag("--lammps", vf->lammps, "also run LAMMPS on the same state");
    s->add_option("--lmp", vf->lmp, "LAMMPS executable");
    s->add_option("--dir", vf->dir, "LAMMPS run folder (default OUT-lammps/)");
    s->add_flag("--json", vf->json, "print JSON");
    s->add_flag("--quiet", vf->quiet, "no progress line");
    s->callback([vf, which] { ValidateCmd(which, *vf); });
  }
}

GRFT_REGISTER_COMMAND(AddDemLammpsCommands, 71)

}  // namespace grft::cli
