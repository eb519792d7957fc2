// Reading LAMMPS runs back (lammps.hpp): the fix ave/time force file, an
// export directory's grft-export.toml, and import-lammps's table of runs
// (experiment exports go to lammps_experiment.cpp's reduction).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

namespace {

std::vector<std::string> Split(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

const std::vector<std::string>& FixedColumns() {
  static const std::vector<std::string> c = {"TimeStep", "v_gt",  "v_gfx", "v_gfy",
                                             "v_gfz",    "v_gnc", "v_gpx", "v_gpy",
                                             "v_gpz",    "v_gvx", "v_gvy", "v_gvz"};
  return c;
}

}  // namespace

namespace lammps_detail {

std::vector<std::string> ForceColumns(int faces) {
  std::vector<std::string> c = FixedColumns();
  for (int f = 0; f < faces; ++f)
    for (const char* k : {"x", "y", "z"}) c.push_back("v_gF" + std::to_string(f) + k);
  return c;
}

std::vector<std::vector<double>> ParseAveTime(const std::string& text, const std::string& source,
                                              const std::vector<std::string>& columns,
                                              std::vector<int>* lines) {
  std::istringstream is(text);
  std::string line;
  int ln = 0;
  bool title = false, header = false;
  std::vector<std::vector<double>> rows;
  while (std::getline(is, line)) {
    ++ln;
    const std::string t = Trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (!title) {
        if (t.rfind("# Time-averaged data for fix", 0) != 0)
          throw Error(Located(source, ln,
                              "not a LAMMPS fix ave/time file (expected '# Time-averaged data for "
                              "fix ...', got '" + t.substr(0, 60) + "')"));
        title = true;
        continue;
      }
      if (!header) {
        std::vector<std::string> got = Split(t.substr(1));
        if (got != columns)
          throw Error(Located(source, ln,
                              "column header '" + Join(got) + "' differs from the expected '" +
                                  Join(columns) + "' (was the deck edited?)"));
        header = true;
        continue;
      }
      continue;  // further comments
    }
    if (!title)
      throw Error(Located(source, ln,
                          "not a LAMMPS fix ave/time file (expected '# Time-averaged data for "
                          "fix ...', got '" + t.substr(0, 60) + "')"));
    if (!header)
      throw Error(Located(source, ln, "data before the '# TimeStep ...' column header"));
    const std::vector<std::string> cells = Split(t);
    if (cells.size() != columns.size())
      throw Error(Located(source, ln,
                          std::to_string(cells.size()) + " values, expected " +
                              std::to_string(columns.size()) + " (" + Join(columns) +
                              "); a truncated or corrupt line"));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str() || *end != '\0' || !std::isfinite(v))
        throw Error(Located(source, ln,
                            "column " + columns[c] + ": '" + cells[c] + "' is not a finite number"));
      row.push_back(v);
    }
    if (!rows.empty() && row[0] <= rows.back()[0])
      throw Error(Located(source, ln,
                          "step " + cells[0] + " does not increase (previous " +
                              Num(rows.back()[0]) + ")"));
    rows.push_back(std::move(row));
    if (lines) lines->push_back(ln);
  }
  if (!title) throw Error(source + ": empty file (LAMMPS wrote nothing; see its log.lammps)");
  if (!header) throw Error(Located(source, ln, "truncated: no '# TimeStep ...' column header"));
  return rows;
}

}  // namespace lammps_detail

using lammps_detail::ForceColumns;
using lammps_detail::Normalized;
using lammps_detail::ParseAveTime;

void IntruderSeries::Add(long s, double t, Vec3 f, std::vector<Vec3> faces, Vec3 fcap, double nc,
                         Vec3 x, Vec3 v) {
  step.push_back(s);
  time_s.push_back(t);
  force_N.push_back(f);
  face_N.push_back(std::move(faces));
  cap_force_N.push_back(fcap);
  contacts.push_back(nc);
  position_m.push_back(x);
  velocity_m_s.push_back(v);
}

IntruderSeries ParseLammpsForces(const std::string& text, const std::string& source,
                                 long last_step, int faces, const std::vector<int>& cap_faces) {
  std::vector<int> lines;
  const auto rows = ParseAveTime(text, source, ForceColumns(faces), &lines);
  IntruderSeries s;
  for (const auto& r : rows) {
    std::vector<Vec3> fs(static_cast<std::size_t>(faces));
    Vec3 cap;
    for (int f = 0; f < faces; ++f) {
      const std::size_t o = 12 + 3 * static_cast<std::size_t>(f);
      fs[static_cast<std::size_t>(f)] = {r[o], r[o + 1], r[o + 2]};
    }
    for (int f : cap_faces)
      if (f >= 0 && f < faces) cap += fs[static_cast<std::size_t>(f)];
    s.Add(std::lround(r[0]), r[1], {r[2], r[3], r[4]}, std::move(fs), cap, r[5],
          {r[6], r[7], r[8]}, {r[9], r[10], r[11]});
  }
  if (last_step > 0 && (s.size() == 0 || s.step.back() < last_step))
    throw Error(source + ": truncated: the last sample is at step " +
                (s.size() ? std::to_string(s.step.back()) : std::string("(none)")) +
                " but the run ends at step " + std::to_string(last_step) +
                " (LAMMPS stopped early or is still running; see log.lammps)");
  return s;
}

LammpsExportMeta ReadLammpsExportMeta(const fs::path& dir) {
  const fs::path f = dir / kLammpsMetaFile;
  if (!fs::exists(f))
    throw Error(f.string() + ": missing; " + dir.string() +
                " is not a directory written by grft dem export-lammps");
  const TomlDoc doc = TomlDoc::FromFile(f);
  LammpsExportMeta m;
  m.name = doc.String("name");
  m.dt_s = doc.Number("dt_s", 1e-12, 1.0);
  m.first_step = static_cast<long>(doc.Number("first_step", 0, 1e15));
  m.last_step = static_cast<long>(doc.Number("last_step", 1, 1e15));
  m.sample_every = static_cast<long>(doc.Number("sample_every", 1, 1e15));
  m.window_start_s = doc.Number("window_start_s", -1e300, 1e300);
  m.window_end_s = doc.Number("window_end_s", -1e300, 1e300);
  m.blocks = static_cast<int>(doc.Number("blocks", 2, 1000));
  m.atoms = static_cast<long>(doc.Number("atoms", 0, 1e12));
  m.body_mass_kg = doc.Number("body_mass_kg", 0, 1e12);
  m.faces = static_cast<int>(doc.Number("faces", 0, 1000));
  if (doc.Has("cap_faces")) {
    const toml::array* a = doc.root()["cap_faces"].as_array();
    if (!a) throw Error(doc.Where("cap_faces") + ": must be an array of face numbers");
    for (const auto& e : *a) {
      const auto v = e.value_exact<int64_t>();
      if (!v || *v < 0 || *v >= m.faces)
        throw Error(doc.Where("cap_faces") + ": each entry must be a face number in [0, " +
                    std::to_string(m.faces) + ") (faces = " + std::to_string(m.faces) + ")");
      m.cap_faces.push_back(static_cast<int>(*v));
    }
  }
  auto vec = [&](const char* key) {
    const toml::array* a = doc.root()[key].as_array();
    if (!a || a->size() != 3) throw Error(doc.Where(key) + ": must be an array of 3 numbers");
    Vec3 v;
    double* c[3] = {&v.x, &v.y, &v.z};
    for (int k = 0; k < 3; ++k) {
      auto x = (*a)[static_cast<std::size_t>(k)].value<double>();
      if (!x) throw Error(doc.Where(key) + ": must be an array of 3 numbers");
      *c[k] = *x;
    }
    return v;
  };
  m.drag_direction = vec("drag_direction");
  m.body_axis = vec("body_axis");
  if (const toml::array* a = doc.root()["metadata"].as_array()) {
    for (const auto& e : *a) {
      const toml::array* kv = e.as_array();
      if (!kv || kv->size() != 2 || !(*kv)[0].value<std::string>() ||
          !(*kv)[1].value<std::string>())
        throw Error(doc.Where("metadata") + ": each entry must be [\"key\", \"value\"]");
      m.metadata.emplace_back(*(*kv)[0].value<std::string>(), *(*kv)[1].value<std::string>());
    }
  }
  return m;
}

IntruderSeries ReadLammpsForces(const fs::path& dir) {
  const LammpsExportMeta m = ReadLammpsExportMeta(dir);
  const fs::path f = dir / kLammpsForceFile;
  if (!fs::exists(f))
    throw Error(f.string() + ": missing (LAMMPS has not run in " + dir.string() +
                ", or failed: see " + (dir / kLammpsLogFile).string() + ")");
  IntruderSeries s =
      ParseLammpsForces(ReadFile(f), f.string(), m.last_step / m.sample_every * m.sample_every,
                        m.faces, m.cap_faces);
  return s;
}

Table ImportLammpsTable(const fs::path& dir) {
  std::vector<fs::path> runs;
  if (fs::exists(dir / kLammpsMetaFile)) {
    runs.push_back(dir);
  } else if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && fs::exists(e.path() / kLammpsMetaFile)) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
  } else {
    throw Error(dir.string() + ": no such directory");
  }
  if (runs.empty())
    throw Error(dir.string() + ": neither it nor a subdirectory holds " + kLammpsMetaFile +
                " (write one with grft dem export-lammps)");
  if (IsExperimentExport(runs.front())) return ImportLammpsExperimentTable(runs, dir);
  struct Row {
    double psi;
    std::vector<double> v;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, std::string>> common;
  bool drag = true;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const LammpsExportMeta m = ReadLammpsExportMeta(runs[r]);
    const IntruderSeries s = ReadLammpsForces(runs[r]);
    const std::string what = (runs[r] / kLammpsForceFile).string();
    const bool is_drag = Norm(m.drag_direction) > 0;
    if (r == 0) {
      drag = is_drag;
      common = m.metadata;
    } else {
      if (drag != is_drag)
        throw Error(runs[r].string() + ": mixes drag and non-drag runs in one table");
      std::vector<std::pair<std::string, std::string>> keep;
      for (const auto& kv : common)
        for (const auto& kv2 : m.metadata)
          if (kv == kv2) keep.push_back(kv);
      common = keep;
    }
    double t0 = m.window_start_s, t1 = m.window_end_s;
    if (t0 < 0) t0 = s.time_s.front();
    if (t1 < 0) t1 = s.time_s.back();
    std::vector<double> fp, fa, fpc, fac;
    for (std::size_t i = 0; i < s.size(); ++i) {
      double a = 0, b = 0, c = 0, d = 0;
      if (is_drag) {
        DragComponents(s.force_N[i], m.drag_direction, m.body_axis, &a, &b);
        DragComponents(s.cap_force_N[i], m.drag_direction, m.body_axis, &c, &d);
      }
      fp.push_back(a);
      fa.push_back(b);
      fpc.push_back(c);
      fac.push_back(d);
    }
    const SeriesAverages av = AverageSeries(s, m.drag_direction, t0, t1, m.blocks, what);
    Row row;
    const Vec3 v = Normalized(m.drag_direction);
    const Vec3 ax = Normalized(Vec3{m.body_axis.x, m.body_axis.y, 0});
    row.psi = is_drag ? RadToDeg(std::acos(std::min(1.0, std::fabs(Dot(v, ax))))) : 0.0;
    row.psi = std::round(row.psi * 1e9) / 1e9;
    if (is_drag) {
      const BlockAverage p = BlockAverageInWindow(s.time_s, fp, t0, t1, m.blocks, what + " F_perp");
      const BlockAverage q = BlockAverageInWindow(s.time_s, fa, t0, t1, m.blocks, what + " F_par");
      const BlockAverage pc =
          BlockAverageInWindow(s.time_s, fpc, t0, t1, m.blocks, what + " F_perp cap");
      const BlockAverage qc =
          BlockAverageInWindow(s.time_s, fac, t0, t1, m.blocks, what + " F_par cap");
      row.v = {row.psi,          p.mean,           q.mean,         p.standard_error,
               q.standard_error, pc.mean,          qc.mean,        av.fx.mean,
               av.fy.mean,       av.fz.mean,       av.fx.standard_error, av.fz.standard_error,
               static_cast<double>(p.samples), p.t_start_s, p.t_end_s};
    } else {
      row.v = {av.fx.mean, av.fy.mean, av.fz.mean, av.fx.standard_error, av.fy.standard_error,
               av.fz.standard_error, static_cast<double>(av.fx.samples), av.fx.t_start_s,
               av.fx.t_end_s};
    }
    rows.push_back(row);
  }
  Table t(drag ? std::vector<std::string>{"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N",
                                          "F_par_std_N", "F_perp_cap_N", "F_par_cap_N", "F_x_N",
                                          "F_y_N", "F_z_N", "F_x_std_N", "F_z_std_N", "samples",
                                          "window_start_s", "window_end_s"}
               : std::vector<std::string>{"F_x_N", "F_y_N", "F_z_N", "F_x_std_N", "F_y_std_N",
                                          "F_z_std_N", "samples", "window_start_s",
                                          "window_end_s"});
  for (const auto& kv : common)
    if (kv.first != "psi_deg") t.SetMeta(kv.first, kv.second);
  t.SetMeta("engine", "LAMMPS (pair_style granular, imported by grft dem import-lammps)");
  t.SetMeta("source", "LAMMPS runs in " + dir.string());
  t.SetMeta("averaging", "block average over the steady window (lib/grft/dem/averaging.hpp); "
                         "*_std_N are standard errors of the mean");
  if (drag) {
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.psi < b.psi; });
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i].psi == rows[i - 1].psi)
        throw Error(dir.string() + ": two runs at psi_deg = " + FormatNumber(rows[i].psi));
  }
  for (const Row& r : rows) t.AddRow(r.v);
  return t;
}

}  // namespace grft::dem
