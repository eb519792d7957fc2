// Chapter II's fits from Python: grft.fit (the same fit::FitChecked and
// fit::MakeParameterSet as `grft fit`), drag tables as dicts of arrays, and
// the propagation of a set's covariance into the error of η (the library
// calls of `grft predict --uncertainty [--uncertainty-mc N --seed S]`).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/fit/checked_fit.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/fit/fit.hpp"
#include "grft/fit/propagate.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "py_arrays.hpp"
#include "py_schema.hpp"

namespace grft::py {

namespace {

// The keyword arguments of grft.fit besides fit::Options (the wrapper in
// grft/_laws.py turns data= and base= paths into these).
const std::vector<std::string> kFitArgs{"psi_deg", "F_perp_N",  "F_par_N", "F_perp_std_N", "F_par_std_N",
                                        "metadata", "data",     "base",    "name",         "description"};
const char* kArrays = "<arrays>";

pyb::object Take(const pyb::kwargs& kw, std::set<std::string>* used, const char* key) {
  used->insert(key);
  return kw.contains(key) ? pyb::reinterpret_borrow<pyb::object>(kw[key]) : pyb::none();
}

std::string StringOr(const pyb::object& h, const std::string& fallback, const std::string& name) {
  if (h.is_none()) return fallback;
  if (!pyb::isinstance<pyb::str>(h)) throw Error(name + " must be a string");
  return h.cast<std::string>();
}

/// The drag table from a file (as the command reads it: its bytes hashed)
/// or from arrays (through the same validation; hashed as the CSV
/// write_drag_table would write).
struct Data {
  fit::DragTable table;
  std::string name;  ///< the file, or "<arrays>"
  std::string hash;
  bool from_file = false;
};

Data DataFrom(const pyb::kwargs& kw, std::set<std::string>* used) {
  Data d;
  const pyb::object path = Take(kw, used, "data_path");
  const pyb::object psi = Take(kw, used, "psi_deg"), fp = Take(kw, used, "F_perp_N"), fa = Take(kw, used, "F_par_N"),
                    sp = Take(kw, used, "F_perp_std_N"), sa = Take(kw, used, "F_par_std_N"),
                    meta = Take(kw, used, "metadata");
  if (!path.is_none()) {
    if (!psi.is_none() || !fp.is_none() || !fa.is_none() || !sp.is_none() || !sa.is_none() || !meta.is_none())
      throw Error("give the drag table as data=PATH or as arrays (psi_deg, F_perp_N, F_par_N, ...), not both");
    d.name = path.cast<std::string>();
    const std::string bytes = ReadFile(d.name);
    d.table = fit::ParseDragTable(bytes, d.name, /*allow_repeats=*/true);
    d.hash = "fnv1a64:" + Fnv1a64Hex(bytes);
    d.from_file = true;
    return d;
  }
  if (psi.is_none())
    throw Error("psi_deg is required: give psi_deg, F_perp_N, F_par_N (arrays) or data= (a table, dict or path)");
  const Table t = TableArg({{"psi_deg", psi}, {"F_perp_N", fp}, {"F_par_N", fa}, {"F_perp_std_N", sp},
                            {"F_par_std_N", sa}},
                           meta, kArrays);
  if (fp.is_none() || fa.is_none()) throw Error(std::string(fp.is_none() ? "F_perp_N" : "F_par_N") + " is required");
  d.name = kArrays;
  d.table = fit::DragTableFromTable(t, /*allow_repeats=*/true);
  d.hash = "fnv1a64:" + Fnv1a64Hex(fit::ToTable(d.table).ToCsv());
  return d;
}

pyb::dict FitPy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  fit::Options o;
  ReadKwargs(kw, &used, o);
  Data data = DataFrom(kw, &used);
  // Repeated angles averaged, kept or refused as repeated_angles says (the
  // command's --repeated-angles).
  std::vector<fit::MergedAngle> merged;
  data.table = fit::ApplyRepeatedAngles(data.table, o.repeated_angles, &merged);
  const pyb::object base_obj = Take(kw, &used, "base");
  const std::string base_name = StringOr(Take(kw, &used, "base_name"), "", "base_name");
  const std::string name = StringOr(Take(kw, &used, "name"), "fit", "name");
  const std::string description = StringOr(Take(kw, &used, "description"), "", "description");
  const std::string command = StringOr(Take(kw, &used, "command"), "grft.fit", "command");
  std::vector<std::string> known = KeywordsOf<fit::Options>();
  known.insert(known.end(), kFitArgs.begin(), kFitArgs.end());
  RefuseUnknownKwargs(kw, used, known, "fit");

  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  const forcelaw::ParameterSet* base = nullptr;
  if (!base_obj.is_none()) {
    if (!pyb::isinstance<forcelaw::ParameterSet>(base_obj))
      throw Error("base must be a grft.ParameterSet or the path of one");
    base = &base_obj.cast<const forcelaw::ParameterSet&>();
    fit::CheckBase(o, nullptr, base_name);
    fit::CheckBase(o, base, base_name);
  }
  fit::CheckedFit checked;
  {
    pyb::gil_scoped_release release;  // many starts take a while: other threads run
    checked = fit::FitChecked(data.table, o, data.name);
  }
  const fit::Result& r = checked.result;
  const fit::DragTable& table = data.table;

  pyb::dict out;
  out["status"] = std::string(EnumName(r.status));
  out["message"] = r.message;
  out["model"] = std::string(EnumName(o.model));
  if (o.model == fit::FitModel::EQ13) out["part"] = std::string(EnumName(o.part));
  out["data"] = data.from_file ? pyb::object(pyb::str(data.name)) : pyb::object(pyb::none());
  out["data_hash"] = data.hash;
  int rows_merged = 0;
  for (const auto& mg : merged) rows_merged += mg.rows;
  out["rows_merged"] = rows_merged;
  pyb::dict values, errors;
  pyb::list names, details;
  for (const auto& p : r.parameters) {
    values[p.name.c_str()] = p.value;
    errors[p.name.c_str()] = p.standard_error;
    names.append(p.name);
    pyb::dict d;
    d["name"] = p.name;
    d["value"] = p.value;
    d["stderr"] = p.standard_error;
    d["lower_bound"] = p.lower;
    d["upper_bound"] = p.upper;
    d["at_bound"] = p.at_bound;
    details.append(d);
  }
  out["parameters"] = values;
  out["standard_errors"] = errors;
  out["parameter_names"] = names;
  out["parameter_details"] = details;
  out["covariance"] = ToArray(r.covariance);
  out["correlation"] = ToArray(r.correlation);
  out["covariance_scaling"] = std::string(EnumName(r.covariance_scaling_used));
  out["points"] = r.points;
  out["dof"] = r.dof;
  out["weighted"] = table.has_std();
  out["rms_residual_N"] = r.rms_residual_N;
  out["reduced_chi2"] = r.reduced_chi2;
  out["r_squared"] = r.r_squared;
  out["cost"] = r.cost;
  out["loss"] = std::string(EnumName(o.loss));
  out["loss_scale"] = o.loss_scale;
  out["starts"] = r.starts.size();
  out["starts_converged"] = r.starts_converged;
  out["starts_agreeing"] = r.starts_agreeing;
  out["starts_agree"] = r.starts_agree;
  pyb::list starts;
  for (const auto& st : r.starts) {
    pyb::dict s;
    s["initial"] = st.initial;
    s["final"] = st.final;
    s["cost"] = st.cost;
    s["converged"] = st.converged;
    s["agrees_with_best"] = st.agrees_with_best;
    s["iterations"] = st.iterations;
    starts.append(s);
  }
  out["start_results"] = starts;
  out["seed"] = o.seed;
  out["warnings"] = checked.warnings;
  out["psi_deg"] = ToArray(table.psi_deg);
  out["residuals_perp_N"] = ToArray(r.residuals_perp_N);
  out["residuals_par_N"] = ToArray(r.residuals_par_N);
  out["ceres_report"] = r.ceres_report;

  // The set `grft fit --out` would write (eq13 needs the base's other part).
  pyb::object set = pyb::none();
  if (o.model != fit::FitModel::EQ13 || base) {
    fit::SetInfo info;
    info.name = name;
    info.description = description.empty() ? fit::DefaultDescription(o, data.name) : description;
    info.data_file = data.name;
    info.data_hash = data.hash;
    info.command = command;
    info.base = base;
    info.base_file = base_name;
    const std::string toml = fit::WrittenSetToml(fit::MakeParameterSet(r, table, info), "<grft.fit>");
    set = pyb::cast(forcelaw::ParseParameterSet(toml, "<grft.fit>"));
  }
  out["parameter_set"] = set;
  if (base) {
    out["base"] = base_name;
    out["from_base"] = fit::ParametersFromBase(o);
  }
  out["options"] = ToDict(r.options);  // as used: geometry resolved from the table
  return out;
}

pyb::dict ReadDragTablePy(const std::string& path) {
  const fit::DragTable t = fit::ReadDragTable(path);
  pyb::dict out = TableToDict(fit::ToTable(t));
  out["source"] = t.source;
  return out;
}

void WriteDragTablePy(const std::string& path, const pyb::kwargs& kw) {
  std::set<std::string> used;
  const pyb::object psi = Take(kw, &used, "psi_deg"), fp = Take(kw, &used, "F_perp_N"),
                    fa = Take(kw, &used, "F_par_N"), sp = Take(kw, &used, "F_perp_std_N"),
                    sa = Take(kw, &used, "F_par_std_N"), meta = Take(kw, &used, "metadata");
  RefuseUnknownKwargs(kw, used, {"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N", "metadata", "data"},
                      "write_drag_table");
  for (auto [h, n] : {std::pair{&psi, "psi_deg"}, {&fp, "F_perp_N"}, {&fa, "F_par_N"}})
    if (h->is_none()) throw Error(std::string(n) + " is required");
  const Table t = TableArg({{"psi_deg", psi}, {"F_perp_N", fp}, {"F_par_N", fa}, {"F_perp_std_N", sp},
                            {"F_par_std_N", sa}},
                           meta, kArrays);
  fit::WriteDragTable(fit::DragTableFromTable(t), path);
}

// ---- propagation of the covariance into eta ----

double NumberOr(const pyb::kwargs& kw, std::set<std::string>* used, const char* key, double fallback, double lo,
                double hi) {
  const pyb::object h = Take(kw, used, key);
  if (h.is_none()) return fallback;
  const double v = ToDouble(h, key);
  RequireInRange(v, lo, hi, key);
  return v;
}

pyb::dict PropagatePy(const forcelaw::ParameterSet& set, const pyb::kwargs& kw) {
  std::set<std::string> used;
  // The waveform as grft predict builds it (MakeRftSetup's ranges); the
  // swimmer options (head, kinematics, thrust scale) keep rft::Options'
  // defaults: head none, lateral, thrust scale 1.
  rft::Waveform wave;
  wave.amplitude_ratio = NumberOr(kw, &used, "amplitude_ratio", 0.2, 0.0, 10.0);
  wave.periods = NumberOr(kw, &used, "periods", 1.0, 1e-6, 1000.0);
  wave.body_length_m = NumberOr(kw, &used, "body_length_m", set.body.length_m, 1e-6, 100.0);
  wave.body_height_m = NumberOr(kw, &used, "body_height_m", set.body.height_m, 1e-6, 100.0);
  fit::PropagationOptions po;
  po.step_in_sigma = NumberOr(kw, &used, "step_in_sigma", po.step_in_sigma, 0, 1e6);
  const pyb::object mc = Take(kw, &used, "uncertainty_mc");
  int samples = 0;
  if (!mc.is_none()) {
    if (pyb::isinstance<pyb::bool_>(mc) || !pyb::isinstance<pyb::int_>(mc))
      throw Error("uncertainty_mc must be an integer");
    const double x = mc.cast<double>();
    if (!(x >= 0 && x <= 1000000))
      throw Error("uncertainty_mc = " + FormatNumber(x) + " is outside [0, 1000000]");
    samples = static_cast<int>(x);
  }
  const pyb::object seed_obj = Take(kw, &used, "seed");
  std::uint64_t seed = 1;
  if (!seed_obj.is_none()) {
    if (pyb::isinstance<pyb::bool_>(seed_obj) || !pyb::isinstance<pyb::int_>(seed_obj))
      throw Error("seed must be an integer");
    seed = seed_obj.cast<std::uint64_t>();
  }
  RefuseUnknownKwargs(kw, used,
                      {"amplitude_ratio", "periods", "body_length_m", "body_height_m", "uncertainty_mc", "seed",
                       "step_in_sigma"},
                      "propagate");
  const rft::Options options;
  std::string err;
  if (!po.IsValid(&err)) throw Error(err);
  if (!rft::IsValid(wave, &err)) throw Error(err);
  fit::PropagationResult lin;
  fit::MonteCarloResult mcr;
  {
    pyb::gil_scoped_release release;
    lin = fit::PropagateWaveEfficiency(set, wave, options, po);
    if (lin.status != fit::PropagationStatus::NO_COVARIANCE && samples > 0)
      mcr = fit::SampleWaveEfficiency(set, wave, options, samples, seed);
  }
  if (lin.status == fit::PropagationStatus::NO_COVARIANCE) throw Error(lin.message);
  pyb::dict out;
  out["wave_efficiency"] = lin.wave_efficiency;
  out["speed_per_cycle"] = lin.speed_per_cycle;
  out["wave_efficiency_stderr"] = lin.wave_efficiency_stderr;
  out["speed_per_cycle_stderr"] = lin.speed_per_cycle_stderr;
  out["uncertainty_method"] = "linearised (central differences of rft::Solve)";
  out["uncertainty_status"] = fit::PropagationStatusToString(lin.status);
  out["uncertainty_message"] = lin.message;
  out["uncertainty_parameters"] = lin.parameters;
  out["gradient"] = ToArray(std::vector<double>(lin.gradient.data(), lin.gradient.data() + lin.gradient.size()));
  out["solves"] = lin.solves;
  out["amplitude_ratio"] = wave.amplitude_ratio;
  out["periods"] = wave.periods;
  out["body_length_m"] = wave.body_length_m;
  out["body_height_m"] = wave.body_height_m;
  out["step_in_sigma"] = po.step_in_sigma;
  if (mcr.samples > 0) {
    out["mc_samples"] = mcr.samples;
    out["mc_failed"] = mcr.failed;
    out["wave_efficiency_mc_mean"] = mcr.mean;
    out["wave_efficiency_mc_stddev"] = mcr.stddev;
    out["seed"] = seed;
  }
  return out;
}

}  // namespace

void BindFit(pyb::module_& m) {
  m.def("_fit", &FitPy);
  m.def("_fit_fields", [] { return FieldsOf<fit::Options>(); });
  m.def("_read_drag_table", &ReadDragTablePy, pyb::arg("path"));
  m.def("_write_drag_table", &WriteDragTablePy, pyb::arg("path"));
  m.def("_propagate", &PropagatePy, pyb::arg("set"));
  m.def("_propagate_fields", [] {
    // Not declared structs (rft::Waveform is being reworked): their defaults
    // read from the library's initialisers, so none is typed twice.
    const rft::Waveform w;
    const fit::PropagationOptions po;
    pyb::list l;
    auto row = [&](const char* k, const char* type, const std::string& def, const char* doc) {
      l.append(pyb::make_tuple(k, type, def, doc, ""));
    };
    row("amplitude_ratio", "number", schema::FormatDefault(w.amplitude_ratio), "A/lambda, in [0, 10]");
    row("periods", "number", schema::FormatDefault(w.periods), "xi, wavelengths along the body");
    row("body_length_m", "optional number", "the set's body", "body arc length L [m] (default: the set's body)");
    row("body_height_m", "optional number", "the set's body", "body height h [m] (default: the set's body)");
    row("uncertainty_mc", "integer", "0", "also this many Monte Carlo samples of the parameters (0: none)");
    row("seed", "integer", "1", "seed of the Monte Carlo sampling");
    row("step_in_sigma", "number", schema::FormatDefault(po.step_in_sigma),
        "finite-difference step in units of each parameter's sigma");
    return l;
  });
}

}  // namespace grft::py
