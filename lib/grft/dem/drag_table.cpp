// Drag-table layout, metadata and the resumable sweep (drag_table.hpp).
#include "grft/dem/drag_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "grft/core/error.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/run.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

namespace {

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string FormatList(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + FormatNumber(x);
  return s;
}

// The rows of a table: the Cartesian product of the sweeps, the first sweep
// varying slowest (row-major over the sweep order).
std::vector<std::vector<double>> SweepProduct(const std::vector<DragTableSweep>& sweeps) {
  std::vector<std::vector<double>> rows{{}};
  for (const DragTableSweep& s : sweeps) {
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

}  // namespace

// ---------------------------------------------------------------------------
// Layout

std::vector<DragTableColumn> DragTableResultColumns(ExperimentKind k) {
  std::vector<DragTableColumn> v;
  // Two means, then their two standard errors.
  auto pair = [&](const std::string& c1, const std::string& q1, const std::string& c2,
                  const std::string& q2, const std::string& s1, const std::string& s2) {
    v.push_back({c1, q1, false});
    v.push_back({c2, q2, false});
    v.push_back({s1, q1, true});
    v.push_back({s2, q2, true});
  };
  if (k == ExperimentKind::ROD_DRAG) {
    pair("F_perp_N", "F_perp_side_N", "F_par_N", "F_par_side_N", "F_perp_std_N", "F_par_std_N");
    pair("F_perp_cap_N", "F_perp_cap_N", "F_par_cap_N", "F_par_cap_N", "F_perp_cap_std_N",
         "F_par_cap_std_N");
    pair("F_perp_total_N", "F_perp_total_N", "F_par_total_N", "F_par_total_N",
         "F_perp_total_std_N", "F_par_total_std_N");
    v.push_back({"F_z_N", "F_z_total_N", false});
    v.push_back({"F_z_std_N", "F_z_total_N", true});
  } else if (k == ExperimentKind::PLATE_DRAG) {
    pair("sigma_Pa", "sigma_Pa", "tau_Pa", "tau_Pa", "sigma_std_Pa", "tau_std_Pa");
    v.push_back({"mu_peff", "mu_peff", false});
    v.push_back({"mu_peff_std", "mu_peff", true});
    pair("f_x_Pa", "f_x_Pa", "f_z_Pa", "f_z_Pa", "f_x_std_Pa", "f_z_std_Pa");
    pair("F_x_N", "F_x_total_N", "F_z_N", "F_z_total_N", "F_x_std_N", "F_z_std_N");
  } else if (k == ExperimentKind::PLATE_INTRUSION) {
    pair("alpha_x_N_m3", "alpha_x_N_m3", "alpha_z_N_m3", "alpha_z_N_m3", "alpha_x_std_N_m3",
         "alpha_z_std_N_m3");
    pair("F_x_N", "F_x_N", "F_z_N", "F_z_N", "F_x_std_N", "F_z_std_N");
    // The mean centre depth in the window ("depth_m" is the target, a key).
    v.push_back({"depth_mean_m", "depth_m", false});
  } else {
    pair("F_x_N", "F_x_N", "F_z_N", "F_z_N", "F_x_std_N", "F_z_std_N");
  }
  return v;
}

std::vector<std::string> DragTableKeyColumns(ExperimentKind kind,
                                             const std::vector<std::string>& swept) {
  std::vector<std::string> c = swept;
  for (const auto& a : KindAngleParameters(kind))
    if (!Contains(c, a)) c.push_back(a);
  return c;
}

const std::vector<std::string>& DragTableRunColumns() {
  static const std::vector<std::string> c = {"drift_rel",      "particles",    "removed_particles",
                                             "window_start_s", "window_end_s", "wall_s"};
  return c;
}

std::vector<std::string> DragTableColumns(ExperimentKind kind,
                                          const std::vector<std::string>& swept) {
  std::vector<std::string> c = DragTableKeyColumns(kind, swept);
  for (const auto& s : DragTableResultColumns(kind)) c.push_back(s.column);
  for (const auto& d : DragTableRunColumns()) c.push_back(d);
  return c;
}

std::vector<double> DragTableRow(const ExperimentScene& sc, const std::vector<std::string>& swept,
                                 const ExperimentResult& r) {
  std::vector<double> row;
  for (const auto& k : DragTableKeyColumns(sc.kind, swept)) row.push_back(GetSweptParameter(sc, k));
  for (const auto& s : DragTableResultColumns(sc.kind)) {
    const BlockAverage& b = r.Get(s.quantity);
    row.push_back(s.is_std ? std::max(b.standard_error, 1e-9) : b.mean);
  }
  row.insert(row.end(), {r.drift_rel, static_cast<double>(r.particles),
                         static_cast<double>(r.removed_particles), r.window_start_s,
                         r.window_end_s, r.wall_seconds});
  return row;
}

// ---------------------------------------------------------------------------
// Metadata

TableMetadata ExperimentTableMetadata(const ExperimentScene& sc,
                                      const std::vector<std::string>& swept,
                                      const SetUpRecord& rec) {
  TableMetadata t;
  auto meta = [&](const std::string& k, const std::string& v) { t.emplace_back(k, v); };
  auto is_swept = [&](const std::string& n) { return Contains(swept, n); };
  const IntruderSpec& in = sc.intruder;
  meta("kind", ExperimentKindToString(sc.kind));
  meta("scene", sc.source);
  meta("scene_hash", sc.text_hash);
  meta("medium", sc.bed.prepared() ? sc.bed.medium.name : "(saved bed " + sc.bed.file + ")");
  if (sc.bed.prepared()) {
    meta("packing", PackingToString(sc.bed.packing));
    meta("bed_seed", std::to_string(sc.bed.seed));
    meta("box_m", FormatNumber(sc.bed.lx_m) + " x " + FormatNumber(sc.bed.ly_m) + " x " +
                      FormatNumber(sc.bed.height_m));
  } else {
    meta("bed_file", sc.bed.file);
  }
  if (rec.volume_fraction >= 0) meta("volume_fraction", FormatNumber(rec.volume_fraction));
  if (rec.bed_particles > 0) meta("bed_particles", std::to_string(rec.bed_particles));
  if (!is_swept("depth_m")) meta("depth_m", FormatNumber(in.depth_m));
  if (!is_swept("speed_m_s")) meta("speed_m_s", FormatNumber(sc.motion.speed_m_s));
  meta("travel_m", FormatNumber(sc.motion.travel_m));
  meta("average_from_m", FormatNumber(sc.motion.AverageFrom()));
  meta("shape", in.shape);
  if (in.shape == "box") {
    meta("rod_width_m", FormatNumber(in.width_m));
    meta("rod_height_m", FormatNumber(in.height_m > 0 ? in.height_m : in.width_m));
    meta("rod_length_m", FormatNumber(in.length_m));
  } else if (in.shape == "plate") {
    meta("plate_width_m", FormatNumber(in.width_m));
    meta("plate_length_m", FormatNumber(in.length_m));
    meta("plate_thickness_m", FormatNumber(in.thickness_m));
  } else {
    meta("radius_m", FormatNumber(in.radius_m));
    meta("length_m", FormatNumber(in.length_m));
  }
  if (sc.kind == ExperimentKind::ROD_DRAG && !is_swept("psi_deg"))
    meta("psi_deg", FormatNumber(in.psi_deg));
  if (sc.kind == ExperimentKind::PLATE_DRAG && !is_swept("alpha_deg"))
    meta("alpha_deg", FormatNumber(in.alpha_deg));
  if (sc.kind == ExperimentKind::PLATE_INTRUSION) {
    if (!is_swept("beta_deg")) meta("beta_deg", FormatNumber(in.beta_deg));
    if (!is_swept("gamma_deg")) meta("gamma_deg", FormatNumber(sc.motion.gamma_deg));
    meta("plate_area_m2", FormatNumber(in.length_m * in.width_m));
    meta("conventions",
         "Li et al. 2013: plate tangent t = (cos beta, 0, sin beta) along its length, "
         "width along lab y; velocity v = speed (cos gamma, 0, -sin gamma); z up");
    meta("columns",
         "alpha_z_N_m3 = F_z / (A z_c) (up), alpha_x_N_m3 = -F_x / (A z_c) (> 0 opposing "
         "+x), per sample, F the total force of the grains on the plate (all faces), "
         "A = plate_length_m x plate_width_m (one face), z_c the instantaneous depth of "
         "the plate centre; depth_mean_m its mean in the window (centre at depth_m at "
         "the middle of the window)");
  }
  if (rec.mu_body >= 0)
    meta("mu_body", FormatNumber(rec.mu_body));
  else
    meta("mu_body", in.mu_body >= 0           ? FormatNumber(in.mu_body)
                    : sc.bed.prepared() ? FormatNumber(sc.bed.medium.mu_body)
                                        : std::string("medium's"));
  if (rec.dt_s > 0) meta("dt_s", FormatNumber(rec.dt_s));
  return t;
}

void SetPartMetadata(ExperimentKind kind, Table* t) {
  if (kind != ExperimentKind::ROD_DRAG) return;
  t->SetMeta("part", "sidewall");
  t->SetMeta("columns", "F_perp_N, F_par_N: sidewalls (Eq. 13); *_cap_*: the leading end cap in "
                        "the rod frame (par along the axis); *_total_*: the whole rod");
}

// ---------------------------------------------------------------------------
// The plan

ExperimentScene DragTablePlan::SceneAt(std::size_t row) const {
  ExperimentScene t = base;
  for (std::size_t i = 0; i < sweeps.size(); ++i)
    SetSweptParameter(&t, sweeps[i].name, rows.at(row)[i]);  // throws for a bad name or value
  return t;
}

std::string DragTablePlan::RowLabel(std::size_t row) const {
  std::string s;
  for (std::size_t i = 0; i < sweeps.size(); ++i)
    s += (i ? ", " : "") + sweeps[i].name + "=" + FormatNumber(rows.at(row)[i]);
  return s;
}

std::string DragTablePlan::SweepText() const {
  std::vector<std::string> v;
  for (const DragTableSweep& s : sweeps)
    v.push_back(s.spec.empty() ? s.name + "=" + FormatList(s.values) : s.spec);
  return Join(v);
}

DragTablePlan PlanDragTable(const ExperimentScene& base, std::vector<DragTableSweep> sweeps,
                            const std::string& field) {
  if (sweeps.empty()) throw Error(field + " is required");
  DragTablePlan plan;
  plan.base = base;
  plan.field = field;
  for (const DragTableSweep& s : sweeps) {
    if (Contains(plan.swept, s.name)) throw Error(field + " " + s.name + " is given twice");
    if (s.values.empty()) throw Error(field + " " + s.name + ": no values");
    plan.swept.push_back(s.name);
  }
  plan.sweeps = std::move(sweeps);
  plan.rows = SweepProduct(plan.sweeps);
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const ExperimentScene t = plan.SceneAt(i);
    std::string err;
    if (!t.IsValid(&err)) throw Error(field + " " + plan.RowLabel(i) + ": " + err);
  }
  plan.columns = DragTableColumns(base.kind, plan.swept);
  return plan;
}

// ---------------------------------------------------------------------------
// The sweep

bool DragTableOptions::IsValid(std::string* error) const {
  if (fs::path(out).extension() != ".csv")
    return ValidationFail(error, "out = '" + out + "': the table must end in .csv");
  return true;
}

namespace {

// Rows completed earlier with the same scene file, swept parameters and
// overrides (the sidecar), reused by value: a sweep may also be refined or
// coarsened, only its missing rows are computed.
Table ResumableRows(const DragTablePlan& plan, const std::string& sidecar,
                    const std::string& set_str) {
  Table done(plan.columns);
  if (!fs::exists(sidecar)) return done;
  Table old = ReadCsv(sidecar);
  if (old.Meta("scene_hash") != plan.base.text_hash || old.Meta("set") != set_str ||
      old.columns() != plan.columns)
    throw Error(sidecar + ": a partial table from a different scene, swept parameter or --set "
                "(scene_hash " + old.Meta("scene_hash") + " vs " + plan.base.text_hash + ", set '" +
                old.Meta("set") + "' vs '" + set_str + "'); delete it to start over");
  return old;
}

// The row of `done` with these swept values (its first columns), or -1.
long FindRow(const Table& done, const std::vector<double>& vals) {
  auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); };
  for (std::size_t r = 0; r < done.rows(); ++r) {
    bool match = true;
    for (std::size_t c = 0; c < vals.size() && match; ++c) match = same(done.At(r, c), vals[c]);
    if (match) return static_cast<long>(r);
  }
  return -1;
}

// plate_intrusion: the path of every row against the measured surface of
// the bed (the plan checked it against the fill height), so that no row
// fails midway. False when interrupted while the bed was prepared.
bool CheckPlatePathsOnTheBed(const DragTablePlan& plan, const SetUpOptions& set_up) {
  std::string path, err;
  std::optional<Simulation> bed;
  try {
    bed.emplace(LoadOrPrepareBed(plan.base, set_up, &path));
  } catch (const Error&) {
    if (InterruptRequested()) return false;
    throw;
  }
  const double surface = MeasureBed(*bed).height_m;
  for (std::size_t i = 0; i < plan.rows.size(); ++i)
    if (!CheckPlateIntrusionPath(plan.SceneAt(i), surface, bed->scene().box_m.x,
                                 bed->scene().box_m.y, 2.0 * bed->scene().MaxRadius(), &err))
      throw Error(plan.field + " " + plan.RowLabel(i) + ": " + err + " (bed surface measured at " +
                  FormatNumber(surface) + " m in " + path + ")");
  return true;
}

// The table's metadata: its source, the scene, how it was swept (right
// after what), the averaging and the command.
void SetTableMetadata(const DragTablePlan& plan, const DragTableOptions& o, const SetUpRecord& rec,
                      const std::string& set_str, Table* t) {
  t->SetMeta("source", "DEM: grft dem table (lib/grft/dem/experiment.cpp, thesis Sec. 3.2, Eq. 29)");
  t->SetMeta("synthetic", "false");
  for (const auto& [k, v] : ExperimentTableMetadata(plan.base, plan.swept, rec)) {
    t->SetMeta(k, v);
    if (k == "scene_hash") {
      t->SetMeta("sweep", plan.SweepText());
      if (!set_str.empty()) t->SetMeta("set", set_str);
      t->SetMeta("grft_version", o.grft_version);
    }
  }
  t->SetMeta("averaging", "block average over the steady window (travel >= average_from_m), " +
                              std::to_string(plan.base.run.blocks) +
                              " blocks; *_std_* = standard error");
  t->SetMeta("command", o.command_line);
}

// The end-cap part of a rod psi_deg table as its own drag table (grft fit
// --model eq13 --part endcap).
Table EndcapTable(const Table& out, const DragTablePlan& plan, const DragTableOptions& o,
                  const SetUpRecord& rec, const std::string& set_str) {
  Table cap({"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N"});
  SetTableMetadata(plan, o, rec, set_str, &cap);
  cap.SetMeta("part", "endcap");
  cap.SetMeta("columns", "the leading end cap in the rod frame: F_par_N along the rod axis, "
                         "F_perp_N across it (docs/fit.md, eq13 --part endcap)");
  for (std::size_t r = 0; r < out.rows(); ++r)
    cap.AddRow({out.At(r, out.ColumnIndex("psi_deg")), out.At(r, out.ColumnIndex("F_perp_cap_N")),
                out.At(r, out.ColumnIndex("F_par_cap_N")),
                out.At(r, out.ColumnIndex("F_perp_cap_std_N")),
                out.At(r, out.ColumnIndex("F_par_cap_std_N"))});
  return cap;
}

}  // namespace

DragTableResult RunDragTable(const DragTablePlan& plan, const DragTableOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  DragTableResult res;
  res.out = o.out;
  res.sidecar = o.out + ".partial.csv";
  res.columns = plan.columns;
  const std::string set_str = Join(o.set);
  Table done = ResumableRows(plan, res.sidecar, set_str);
  auto interrupted = [&]() {
    res.status = DragTableStatus::INTERRUPTED;
    res.kept_rows = static_cast<long>(done.rows());
    res.sidecar_kept = fs::exists(res.sidecar);
    res.message = "interrupted; " + std::to_string(done.rows()) + " completed rows are kept in " +
                  res.sidecar;
    return res;
  };
  bool any_missing = false;
  for (const auto& vals : plan.rows) any_missing = any_missing || FindRow(done, vals) < 0;
  if (plan.base.kind == ExperimentKind::PLATE_INTRUSION && any_missing &&
      !CheckPlatePathsOnTheBed(plan, o.set_up))
    return interrupted();

  // The missing rows, each kept in the sidecar as soon as it is done
  // (metadata from the last set-up, or kept in the sidecar).
  SetUpRecord rec;
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    if (FindRow(done, plan.rows[i]) >= 0) {
      ++res.resumed_rows;
      continue;
    }
    const ExperimentScene sc = plan.SceneAt(i);
    std::optional<PreparedExperiment> prepared;
    try {
      prepared.emplace(SetUpExperiment(sc, o.set_up));
    } catch (const Error&) {
      if (InterruptRequested()) return interrupted();
      throw;
    }
    PreparedExperiment& prep = *prepared;
    rec.dt_s = prep.sim.dt();
    rec.volume_fraction = prep.volume_fraction;
    rec.bed_particles = prep.bed_particles;
    res.bed_path = prep.bed_path;
    RunExperimentOptions ro;
    ro.progress = o.progress;
    ro.label = sc.name + " " + plan.RowLabel(i) + " (" + std::to_string(i + 1) + "/" +
               std::to_string(plan.rows.size()) + ")";
    const ExperimentResult r = RunExperiment(prep, ro);
    if (r.status == ExperimentStatus::INTERRUPTED) return interrupted();
    done.AddRow(DragTableRow(sc, plan.swept, r));
    done.SetMeta("scene_hash", plan.base.text_hash);
    done.SetMeta("sweep", plan.SweepText());
    done.SetMeta("set", set_str);
    done.SetMeta("volume_fraction", FormatNumber(rec.volume_fraction));
    // Kept so that a table finished from the sidecar alone has them too.
    done.SetMeta("dt_s", FormatNumber(rec.dt_s));
    done.SetMeta("bed_particles", std::to_string(rec.bed_particles));
    WriteCsv(done, res.sidecar);  // atomic: a row is either complete or absent
    ++res.computed_rows;
    if (o.on_row) o.on_row({i, r.wall_seconds});
  }
  if (rec.volume_fraction < 0 && done.HasMeta("volume_fraction"))
    rec.volume_fraction = std::stod(done.Meta("volume_fraction"));
  if (rec.dt_s <= 0 && done.HasMeta("dt_s")) rec.dt_s = std::stod(done.Meta("dt_s"));
  if (rec.bed_particles <= 0 && done.HasMeta("bed_particles"))
    rec.bed_particles = std::stol(done.Meta("bed_particles"));

  // The table: metadata first, rows in sweep order.
  Table out(plan.columns);
  SetTableMetadata(plan, o, rec, set_str, &out);
  SetPartMetadata(plan.base.kind, &out);
  for (const auto& vals : plan.rows) {
    const long r = FindRow(done, vals);
    if (r < 0) continue;
    std::vector<double> row(plan.columns.size());
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = done.At(static_cast<std::size_t>(r), c);
    out.AddRow(row);
  }
  WriteCsv(out, o.out);
  if (plan.base.kind == ExperimentKind::ROD_DRAG && plan.swept == std::vector<std::string>{"psi_deg"}) {
    res.endcap_out = o.out.substr(0, o.out.size() - 4) + "-endcap.csv";
    WriteCsv(EndcapTable(out, plan, o, rec, set_str), res.endcap_out);
  }
  // The sidecar goes once every row it holds is in the output; rows of
  // values outside this sweep keep it (they are reused by a later sweep).
  res.rows = static_cast<long>(out.rows());
  res.kept_rows = static_cast<long>(done.rows());
  res.sidecar_kept = done.rows() > out.rows();
  if (!res.sidecar_kept) fs::remove(res.sidecar);
  res.volume_fraction = rec.volume_fraction;
  res.status = DragTableStatus::COMPLETED;
  res.message = "wrote " + o.out;
  return res;
}

std::pair<std::string, double> ParseParameterSetting(const std::string& s, const std::string& flag) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(flag + " '" + s + "': expected NAME=VALUE, e.g. psi_deg=30");
  const std::string name = s.substr(0, eq), val = s.substr(eq + 1);
  char* end = nullptr;
  const double v = std::strtod(val.c_str(), &end);
  if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v))
    throw Error(flag + " '" + s + "': '" + val + "' is not a number");
  if (!kSweepParameterNames.Find(name))
    throw Error(flag + " '" + s + "': '" + name + "' is not one of " + EnumAllowed<SweepParameter>());
  return {name, v};
}

}  // namespace grft::dem
