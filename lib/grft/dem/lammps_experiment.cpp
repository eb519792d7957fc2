// The glue between experiment scenes (experiment.hpp) and LAMMPS: export a
// prepared experiment, and import LAMMPS runs of experiments into the same
// table `grft dem table` writes (drag_table.hpp: the same columns, rows and
// scene metadata), reduced by the same ReduceSeries (same steady window,
// same block averaging).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/drag_table.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

using lammps_detail::Num;

namespace {

// The key column of an imported table (one row per run): the kind's angle,
// broadside runs by depth.
std::string KeyColumn(ExperimentKind k) {
  return k == ExperimentKind::ROD_DRAG ? "psi_deg" : k == ExperimentKind::PLATE_DRAG ? "alpha_deg" : "depth_m";
}

}  // namespace

LammpsRunSpec ExperimentLammpsSpec(const PreparedExperiment& prep) {
  const ExperimentScene& sc = prep.scene;
  if (sc.kind == ExperimentKind::PLATE_INTRUSION)
    throw Error(sc.name + ": the LAMMPS export does not support plate_intrusion scenes (its "
                "import reduces rod_drag, plate_drag and broadside runs only)");
  LammpsRunSpec spec;
  spec.steps = prep.motion_steps;
  spec.sample_every = std::min(sc.run.sample_every, prep.motion_steps);
  spec.blocks = sc.run.blocks;
  spec.window_start_s = prep.start_time_s + sc.motion.AverageFrom() / sc.motion.speed_m_s;
  spec.window_end_s = prep.end_time_s;
  spec.name = sc.name;
  // The metadata of grft's own tables (drag_table.hpp), so that an
  // imported table describes its scene alike.
  SetUpRecord rec;
  rec.volume_fraction = prep.volume_fraction;
  rec.bed_particles = prep.bed_particles;
  rec.dt_s = prep.sim.dt();
  rec.mu_body = prep.body->Params().mu;
  spec.metadata = ExperimentTableMetadata(sc, {}, rec);
  const IntruderSpec& in = sc.intruder;
  std::ostringstream x;
  x << "[experiment]\n"
    << "kind = " << TomlQuote(ExperimentKindToString(sc.kind)) << "\nname = " << TomlQuote(sc.name)
    << "\nshape = " << TomlQuote(in.shape) << "\nwidth_m = " << Num(in.width_m)
    << "\nheight_m = " << Num(in.height_m) << "\nlength_m = " << Num(in.length_m)
    << "\nradius_m = " << Num(in.radius_m) << "\nthickness_m = " << Num(in.thickness_m)
    << "\nsegments = " << in.segments << "\npsi_deg = " << Num(in.psi_deg)
    << "\nalpha_deg = " << Num(in.alpha_deg) << "\ndepth_m = " << Num(in.depth_m)
    << "\nspeed_m_s = " << Num(sc.motion.speed_m_s) << "\ntravel_m = " << Num(sc.motion.travel_m)
    << "\naverage_from_m = " << Num(sc.motion.AverageFrom()) << "\nblocks = " << sc.run.blocks
    << "\nstart_time_s = " << Num(prep.start_time_s) << "\nparticles = " << prep.sim.particles().size()
    << "\nremoved_particles = " << prep.removed_particles << "\n";
  spec.extra_toml = x.str();
  return spec;
}

LammpsExportInfo ExportExperiment(const PreparedExperiment& prep, const fs::path& dir) {
  return ExportLammps(prep.sim, prep.body.get(), ExperimentLammpsSpec(prep), dir);
}

bool IsExperimentExport(const fs::path& dir) {
  const TomlDoc doc = TomlDoc::FromFile(dir / kLammpsMetaFile);
  return doc.Has("experiment.kind");
}

ExperimentResult ReduceLammpsExperiment(const fs::path& dir, ExperimentScene* scene_out,
                                        double* start_time_s) {
  const TomlDoc doc = TomlDoc::FromFile(dir / kLammpsMetaFile);
  ExperimentScene sc;
  sc.source = (dir / kLammpsMetaFile).string();
  sc.kind = ExperimentKindFromString(doc.String("experiment.kind"), doc.Where("experiment.kind"));
  sc.name = doc.String("experiment.name");
  IntruderSpec& in = sc.intruder;
  in.shape = doc.String("experiment.shape");
  in.width_m = doc.Number("experiment.width_m", -1, 10);
  in.height_m = doc.Number("experiment.height_m", -1, 10);
  in.length_m = doc.Number("experiment.length_m", -1, 10);
  in.radius_m = doc.Number("experiment.radius_m", -1, 10);
  in.thickness_m = doc.Number("experiment.thickness_m", -1, 10);
  in.segments = static_cast<int>(doc.Number("experiment.segments", 3, 10000));
  in.psi_deg = doc.Number("experiment.psi_deg", 0, 90);
  in.alpha_deg = doc.Number("experiment.alpha_deg", 0, 180);
  in.depth_m = doc.Number("experiment.depth_m", 0, 10);
  sc.motion.speed_m_s = doc.Number("experiment.speed_m_s", 1e-9, 100);
  sc.motion.travel_m = doc.Number("experiment.travel_m", 0, 100);
  sc.motion.average_from_m = doc.Number("experiment.average_from_m", 0, 100);
  sc.run.blocks = static_cast<int>(doc.Number("experiment.blocks", 2, 1000));
  const double start = doc.Number("experiment.start_time_s", 0, 1e12);
  const Shape shape = in.MakeShape();
  const IntruderSeries ls = ReadLammpsForces(dir);
  if (!ls.face_N.empty() && static_cast<int>(ls.face_N[0].size()) != shape.FaceCount())
    throw Error((dir / kLammpsForceFile).string() + ": " + std::to_string(ls.face_N[0].size()) +
                " faces, the " + in.shape + " has " + std::to_string(shape.FaceCount()));
  ExperimentResult r;
  ForceSeries& s = r.series;
  s.groups = shape.FaceGroups();
  for (std::size_t k = 0; k < ls.size(); ++k) {
    s.time_s.push_back(ls.time_s[k]);
    s.travel_m.push_back(sc.motion.speed_m_s * (ls.time_s[k] - start));
    s.face_N.push_back(ls.face_N[k]);
    s.total_N.push_back(ls.force_N[k]);
    s.contacts.push_back(ls.contacts[k]);
  }
  ReduceSeries(sc, shape, start, &r);
  r.status = ExperimentStatus::COMPLETED;
  r.message = "LAMMPS run in " + dir.string();
  r.particles = static_cast<long>(doc.Number("experiment.particles", 0, 1e12));
  r.removed_particles = static_cast<long>(doc.Number("experiment.removed_particles", 0, 1e12));
  const fs::path log = dir / kLammpsLogFile;
  if (fs::exists(log)) {
    try {
      r.wall_seconds = ParseLammpsLog(ReadFile(log), log.string()).loop_seconds;
    } catch (const Error&) {
      r.wall_seconds = 0;
    }
  }
  if (scene_out) *scene_out = sc;
  if (start_time_s) *start_time_s = start;
  return r;
}

Table ImportLammpsExperimentTable(const std::vector<fs::path>& runs, const fs::path& dir) {
  struct Row {
    double key;
    std::vector<double> v;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, std::string>> common;
  ExperimentKind kind = ExperimentKind::ROD_DRAG;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ExperimentScene sc;
    const ExperimentResult r = ReduceLammpsExperiment(runs[i], &sc, nullptr);
    const LammpsExportMeta m = ReadLammpsExportMeta(runs[i]);
    if (i == 0) {
      kind = sc.kind;
      common = m.metadata;
    } else {
      if (sc.kind != kind)
        throw Error(runs[i].string() + ": a " + ExperimentKindToString(sc.kind) + " run among " +
                    ExperimentKindToString(kind) + " runs");
      std::vector<std::pair<std::string, std::string>> keep;
      for (const auto& kv : common)
        if (std::find(m.metadata.begin(), m.metadata.end(), kv) != m.metadata.end())
          keep.push_back(kv);
      common = keep;
    }
    // The row grft dem table writes for this scene swept over the key.
    Row row;
    row.key = GetSweptParameter(sc, KeyColumn(kind));
    row.v = DragTableRow(sc, {KeyColumn(kind)}, r);
    rows.push_back(std::move(row));
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.key < b.key; });
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].key == rows[i - 1].key)
      throw Error(dir.string() + ": two runs at " + KeyColumn(kind) + " = " +
                  FormatNumber(rows[i].key));
  const std::vector<std::string> cols = DragTableColumns(kind, {KeyColumn(kind)});
  Table t(cols);
  t.SetMeta("source", "DEM: LAMMPS (pair_style granular, Eq. 29 mapped as in docs/dem-lammps.md), "
                      "imported by grft dem import-lammps from " + dir.string());
  t.SetMeta("synthetic", "false");
  t.SetMeta("engine", "lammps");
  for (const auto& kv : common)
    if (kv.first != KeyColumn(kind)) t.SetMeta(kv.first, kv.second);
  t.SetMeta("averaging",
            "block average over the steady window (travel >= average_from_m), ReduceSeries of "
            "lib/grft/dem/experiment.hpp as for grft's own tables; *_std_* = standard error");
  SetPartMetadata(kind, &t);
  t.SetMeta("wall_s", "LAMMPS loop time of each run");
  for (const Row& r : rows) t.AddRow(r.v);
  return t;
}

}  // namespace grft::dem
