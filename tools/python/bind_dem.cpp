// The DEM from Python: run an experiment scene (grft dem run SCENE.toml),
// bed information (grft dem info), and CSV tables as dicts of NumPy arrays.
// A scene run releases the GIL, reports progress to an optional callback and
// stops on Ctrl-C (KeyboardInterrupt) through the DEM's interrupt flag,
// writing nothing.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/table.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/drag_table.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"
#include "py_arrays.hpp"
#include "py_run.hpp"
#include "py_schema.hpp"

namespace grft::py {

namespace {

using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

pyb::dict ReadTable(const pyb::object& path) {
  const Table t = ReadCsv(PathArg(path, "path"));
  pyb::dict cols, meta;
  for (const auto& c : t.columns()) cols[pyb::str(c)] = ToArray(t.Column(c));
  for (const auto& [k, v] : t.metadata()) meta[pyb::str(k)] = v;
  pyb::dict d;
  d["columns"] = cols;
  d["metadata"] = meta;
  d["rows"] = t.rows();
  return d;
}

void WriteTable(const pyb::object& path, const pyb::dict& columns, const pyb::object& metadata) {
  const std::string file = PathArg(path, "path");
  std::vector<std::string> names;
  std::vector<Array> data;
  pyb::ssize_t rows = -1;
  for (const auto& [k, v] : columns) {
    const std::string name = pyb::str(k);
    pyb::array a = pyb::array::ensure(v);
    if (!a || a.ndim() != 1) throw Error("column '" + name + "' must be a 1-D array of numbers");
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw Error("column '" + name + "' must hold numbers (got dtype " + std::string(pyb::str(a.dtype())) + ")");
    Array x = Array::ensure(a);
    if (rows >= 0 && x.size() != rows)
      throw Error("column '" + name + "' has " + std::to_string(x.size()) + " rows, the first column " +
                  std::to_string(rows));
    rows = x.size();
    for (pyb::ssize_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x.data()[i]))
        throw Error("column '" + name + "' row " + std::to_string(i) + " is not finite");
    names.push_back(name);
    data.push_back(x);
  }
  if (names.empty()) throw Error("columns: give at least one column");
  Table t(names);
  if (!metadata.is_none())
    for (const auto& [k, v] : metadata.cast<pyb::dict>()) t.SetMeta(pyb::str(k), pyb::str(v));
  for (pyb::ssize_t i = 0; i < rows; ++i) {
    std::vector<double> row;
    for (const auto& x : data) row.push_back(x.data()[i]);
    t.AddRow(row);
  }
  WriteCsv(t, file);  // whole or not at all
}

pyb::dict BedInfo(const pyb::object& path) {
  const dem::LoadedState st = dem::LoadState(PathArg(path, "path"));
  const dem::Simulation sim = dem::RestoreSimulation(st, 1);
  const dem::BedInfo info = dem::MeasureBed(sim);
  pyb::dict d;
  d["medium"] = sim.scene().medium.name;
  d["n"] = info.n;
  d["volume_fraction"] = info.volume_fraction;
  d["window_particles"] = info.window_particles;
  d["height_m"] = info.height_m;
  d["kinetic_energy_J"] = info.kinetic_energy_J;
  d["max_overlap_fraction"] = info.max_overlap_fraction;
  d["box_m"] = pyb::make_tuple(sim.scene().box_m.x, sim.scene().box_m.y, sim.scene().box_m.z);
  d["step"] = sim.step();
  d["time_s"] = sim.time();
  d["dt_s"] = sim.dt();
  return d;
}

pyb::dict RunScene(const pyb::object& scene_path, const pyb::object& set, const pyb::object& series,
                   const pyb::object& progress, const pyb::kwargs& kw) {
  const dem::SetUpOptions k = ReadAllKwargs<dem::SetUpOptions>(kw, "dem_run");
  dem::ExperimentScene sc = dem::LoadExperimentScene(PathArg(scene_path, "scene"));
  if (!set.is_none()) {
    for (const auto& [name, value] : set.cast<pyb::dict>()) {
      const std::string n = pyb::str(name);
      const std::string text = n + "=" + FormatNumber(ToDouble(value, "set['" + n + "']"));
      const auto [pn, v] = dem::ParseParameterSetting(text, "set");
      dem::SetSweptParameter(&sc, pn, v);
    }
  }
  std::string series_path;
  if (!series.is_none()) series_path = PathArg(series, "series");
  dem::SetUpOptions so = k;
  so.progress = false;
  dem::SetInterruptRequested(false);
  struct Out {
    dem::ExperimentResult r;
    std::string bed;
    long bed_particles = 0;
    double volume_fraction = 0, surface_z_m = 0, dt_s = 0;
    long motion_steps = 0;
  };
  Out out = RunInterruptible<Out>(
      [&](Progress& p) {
        dem::PreparedExperiment prep = dem::SetUpExperiment(sc, so);
        dem::RunExperimentOptions ro;
        ro.label = sc.name;
        ro.on_progress = [&p](long done, long total) {
          p.total = static_cast<double>(total);
          p.done = static_cast<double>(done);
        };
        Out o;
        o.r = dem::RunExperiment(prep, ro);
        o.bed = prep.bed_path;
        o.bed_particles = prep.bed_particles;
        o.volume_fraction = prep.volume_fraction;
        o.surface_z_m = prep.surface_z_m;
        o.dt_s = prep.sim.dt();
        o.motion_steps = prep.motion_steps;
        return o;
      },
      progress, [] { dem::SetInterruptRequested(true); });
  dem::SetInterruptRequested(false);
  const dem::ExperimentResult& r = out.r;
  if (r.status == dem::ExperimentStatus::INTERRUPTED) throw pyb::error_already_set();
  pyb::dict d;
  d["scene"] = sc.source;
  d["name"] = sc.name;
  d["kind"] = std::string(EnumName(sc.kind));
  d["status"] = std::string(EnumName(r.status));
  d["message"] = r.message;
  for (const auto& name : dem::SweepableParameters())
    if (dem::KindHasParameter(sc.kind, name)) d[pyb::str(name)] = dem::GetSweptParameter(sc, name);
  pyb::dict q;
  for (const auto& [name, b] : r.quantities) {
    pyb::dict e;
    e["mean"] = b.mean;
    e["standard_error"] = b.standard_error;
    e["samples"] = b.samples;
    e["blocks"] = b.blocks;
    q[pyb::str(name)] = e;
  }
  d["quantities"] = q;
  d["window_s"] = pyb::make_tuple(r.window_start_s, r.window_end_s);
  d["drift_rel"] = r.drift_rel;
  d["particles"] = r.particles;
  d["removed_particles"] = r.removed_particles;
  d["bed"] = out.bed;
  d["bed_particles"] = out.bed_particles;
  d["volume_fraction"] = out.volume_fraction;
  d["surface_z_m"] = out.surface_z_m;
  d["dt_s"] = out.dt_s;
  d["motion_steps"] = out.motion_steps;
  pyb::dict s;
  s["time_s"] = ToArray(r.series.time_s);
  s["travel_m"] = ToArray(r.series.travel_m);
  std::vector<double> fx, fy, fz;
  for (const auto& f : r.series.total_N) {
    fx.push_back(f.x);
    fy.push_back(f.y);
    fz.push_back(f.z);
  }
  s["F_x_N"] = ToArray(fx);
  s["F_y_N"] = ToArray(fy);
  s["F_z_N"] = ToArray(fz);
  s["contacts"] = ToArray(r.series.contacts);
  d["series"] = s;
  if (!series_path.empty()) {
    Table t({"time_s", "travel_m", "F_x_N", "F_y_N", "F_z_N", "contacts"});
    t.SetMeta("source", "grft (Python) dem_run (force on the intruder, lab frame, mean over each sample)");
    for (std::size_t i = 0; i < r.series.time_s.size(); ++i)
      t.AddRow({r.series.time_s[i], r.series.travel_m[i], fx[i], fy[i], fz[i], r.series.contacts[i]});
    WriteCsv(t, series_path);
    d["series_file"] = series_path;
  }
  pyb::dict options;
  options["scene"] = ToDict(sc);
  options["set_up"] = ToDict(so);
  d["options"] = options;
  return d;
}

}  // namespace

void BindDem(pyb::module_& m) {
  m.def("_read_table", &ReadTable, pyb::arg("path"));
  m.def("_write_table", &WriteTable, pyb::arg("path"), pyb::arg("columns"), pyb::arg("metadata") = pyb::none());
  m.def("_dem_bed_info", &BedInfo, pyb::arg("path"));
  m.def("_dem_run", &RunScene, pyb::arg("scene"), pyb::arg("set") = pyb::none(),
        pyb::arg("series") = pyb::none(), pyb::arg("progress") = pyb::none());
  m.def("_fields_dem_run", [] { return FieldsOf<dem::SetUpOptions>(); });
}

}  // namespace grft::py
