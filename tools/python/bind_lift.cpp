// Chapter IV's plate laws from Python: Li et al. 2013's generic α over NumPy
// arrays of angles; drag and lift on a cross-section (grft.lift) and the
// wedge-angle sweep of Fig. 49 (grft.wedge_sweep), through the same library
// calls as `grft lift` (lift/law_setup.hpp, IntegrateShape).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/lift/law_setup.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/shape.hpp"
#include "grft/lift/shape_integral.hpp"
#include "py_arrays.hpp"
#include "py_schema.hpp"

namespace grft::py {

namespace pyb = pybind11;
using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

pyb::object TakeArg(const pyb::kwargs& kw, std::set<std::string>* used, const char* key) {
  used->insert(key);
  return kw.contains(key) ? pyb::reinterpret_borrow<pyb::object>(kw[key]) : pyb::none();
}

double OptionalNumber(const pyb::object& h, const char* key) { return h.is_none() ? kNaN : ToDouble(h, key); }

/// A plate table from a path (read as the command reads it) or from a dict
/// of arrays alpha_deg, sigma_Pa, tau_Pa (+ "metadata"), through the same
/// validation; the arrays are named "<NAME arrays>" in errors.
lift::PlateTable PlateTableArg(const pyb::object& h, const std::string& name) {
  if (pyb::isinstance<pyb::str>(h)) return lift::ReadPlateTable(h.cast<std::string>());
  if (!pyb::isinstance<pyb::dict>(h))
    throw Error(name + " must be a path or a dict of arrays alpha_deg, sigma_Pa, tau_Pa");
  const pyb::dict d = h.cast<pyb::dict>();
  for (const auto& [k, v] : d) {
    const std::string key = pyb::str(k);
    if (key != "alpha_deg" && key != "sigma_Pa" && key != "tau_Pa" && key != "metadata")
      throw Error(name + ": unknown column '" + key + "' (allowed: alpha_deg, sigma_Pa, tau_Pa, metadata)");
  }
  auto col = [&](const char* c) -> pyb::object {
    if (!d.contains(c)) throw Error(name + ": column '" + std::string(c) + "' is missing");
    return d[c];
  };
  const Table t = TableArg({{"alpha_deg", col("alpha_deg")}, {"sigma_Pa", col("sigma_Pa")}, {"tau_Pa", col("tau_Pa")}},
                           d.contains("metadata") ? pyb::object(d["metadata"]) : pyb::object(pyb::none()),
                           "<" + name + " arrays>");
  return lift::PlateTableFrom(t);
}

struct LiftInputs {
  lift::IntegrationOptions integration;
  lift::PlateModelOptions models;
  lift::PlateLawSetup law;
  pyb::dict options;
};

// The law and the integration options from the keywords (the caller reads
// its own first and refuses unknown keywords after).
LiftInputs ReadLift(const pyb::kwargs& kw, std::set<std::string>* used) {
  LiftInputs in;
  ReadKwargs(kw, used, in.integration);
  ReadKwargs(kw, used, in.models);
  lift::PlateLawSpec spec;
  const pyb::object stress = TakeArg(kw, used, "stress"), model = TakeArg(kw, used, "model");
  const pyb::object friction = TakeArg(kw, used, "wedge_friction"), fit = TakeArg(kw, used, "fit_wedge");
  const pyb::object fit_gamma = TakeArg(kw, used, "fit_gamma");
  spec.table_depth_m = OptionalNumber(TakeArg(kw, used, "table_depth_m"), "table_depth_m");
  if (!std::isnan(spec.table_depth_m)) RequireInRange(spec.table_depth_m, 1e-9, 1000, "table_depth_m");
  if (!stress.is_none() && !model.is_none())
    throw Error("give exactly one plate law: stress=TABLE or model=" + EnumAllowed<lift::PlateModel>());
  if (!model.is_none()) {
    if (!pyb::isinstance<pyb::str>(model)) throw Error("model must be a string: " + EnumAllowed<lift::PlateModel>());
    spec.model = ParseEnum<lift::PlateModel>(model.cast<std::string>(), "model");
  } else if (stress.is_none()) {
    spec.model = lift::PlateModel::WEDGE;  // grft.lift's default law
  }
  if (!fit_gamma.is_none()) {
    if (!pyb::isinstance<pyb::bool_>(fit_gamma)) throw Error("fit_gamma must be True or False");
    spec.fit_gamma = fit_gamma.cast<bool>();
  }
  if (!fit.is_none() && spec.model != lift::PlateModel::WEDGE) throw Error("fit_wedge needs model='wedge'");
  spec.models = in.models;
  spec.depth_m = in.integration.depth_m;
  if (!stress.is_none()) spec.stress = PlateTableArg(stress, "stress");
  if (spec.model == lift::PlateModel::WEDGE) {
    if (!friction.is_none()) spec.wedge_friction = PlateTableArg(friction, "wedge_friction");
    if (!fit.is_none()) spec.fit_wedge = PlateTableArg(fit, "fit_wedge");
  }
  {
    pyb::gil_scoped_release release;  // a wedge fit runs Ceres
    in.law = lift::MakePlateLaw(spec);
  }
  in.options["integration"] = ToDict(in.integration);
  if (spec.model == lift::PlateModel::WEDGE) in.options["wedge"] = ToDict(in.models.wedge);
  if (spec.model == lift::PlateModel::LI2013) in.options["li"] = ToDict(in.models.li);
  return in;
}

std::vector<std::string> LiftKeywords(std::vector<std::string> own) {
  for (const auto& k : KeywordsOf<lift::IntegrationOptions>()) own.push_back(k);
  for (const auto& k : KeywordsOf<lift::PlateModelOptions>()) own.push_back(k);
  for (const char* k : {"stress", "model", "wedge_friction", "fit_wedge", "fit_gamma", "table_depth_m"})
    own.emplace_back(k);
  return own;
}

pyb::dict LawDict(const lift::PlateLawSetup& law) {
  pyb::dict d = RecordToDict(law.info);
  if (law.fit_info) d["fit"] = RecordToDict(*law.fit_info);
  return d;
}

void RequireDepth(const lift::IntegrationOptions& o) {
  if (std::isnan(o.depth_m))
    throw Error("depth_m is required: the depth below the free surface of the shape's vertical mid-point");
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
}

lift::Shape ShapeArg(const pyb::object& h, double size_m, double wedge_length_m) {
  if (h.is_none()) throw Error("shape is required: " + lift::ShapeSpecAllowed() + ", or an (n, 2) array of x_m, z_m");
  if (pyb::isinstance<pyb::str>(h)) return lift::Shape::FromSpec(h.cast<std::string>(), size_m, wedge_length_m);
  // A polygon's vertices as an (n, 2) array of x, z [m].
  if (!std::isnan(size_m)) throw Error("size_m does not apply to a polygon given as vertices (they are in metres)");
  pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast> a;
  try {
    a = pyb::module_::import("numpy").attr("asarray")(h, "float64");
  } catch (const pyb::error_already_set&) {
    throw Error("shape must be a string (" + lift::ShapeSpecAllowed() + ") or an (n, 2) array of x_m, z_m");
  }
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw Error("shape: the vertices must be an (n, 2) array of x_m, z_m, got shape " +
                std::string(pyb::str(pyb::object(a).attr("shape"))));
  std::vector<lift::Point> v;
  const auto r = a.unchecked<2>();
  for (pyb::ssize_t i = 0; i < a.shape(0); ++i) {
    if (!std::isfinite(r(i, 0)) || !std::isfinite(r(i, 1)))
      throw Error("shape[" + std::to_string(i) + "]: every vertex coordinate must be finite");
    v.push_back({r(i, 0), r(i, 1)});
  }
  return lift::Shape::Polygon(std::move(v), "shape");
}

pyb::dict LiftPy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  const pyb::object shape_obj = TakeArg(kw, &used, "shape");
  const double size_m = OptionalNumber(TakeArg(kw, &used, "size_m"), "size_m");
  const double wedge_length_m = OptionalNumber(TakeArg(kw, &used, "wedge_length_m"), "wedge_length_m");
  LiftInputs in = ReadLift(kw, &used);
  RefuseUnknownKwargs(kw, used, LiftKeywords({"shape", "size_m", "wedge_length_m"}), "lift");
  const lift::IntegrationOptions& o = in.integration;
  RequireDepth(o);
  const lift::Shape shape = ShapeArg(shape_obj, size_m, wedge_length_m);
  lift::ShapeForces r;
  {
    pyb::gil_scoped_release release;
    r = lift::IntegrateShape(shape, *in.law.law, o);
  }
  if (!r.IsUsable()) throw Error(shape.name() + ": " + r.message);
  pyb::dict out;
  out["law"] = LawDict(in.law);
  out["law_description"] = in.law.law->Describe();
  out["shape"] = shape.name();
  out["size_m"] = std::isnan(size_m) ? pyb::object(pyb::none()) : pyb::object(pyb::float_(size_m));
  out["depth_m"] = o.depth_m;
  out["length_m"] = o.length_m;
  out["depth_correction"] = o.depth_correction;
  out["quadrature"] = std::string(EnumName(o.quadrature));
  out["status"] = std::string(EnumName(r.status));
  out["message"] = r.message;
  out["drag_N"] = r.drag_N;
  out["lift_N"] = r.lift_N;
  out["force_x_N"] = r.force_x_N;
  out["force_z_N"] = r.force_z_N;
  out["abs_error_N"] = r.abs_error_N;
  out["leading_length_m"] = r.leading_length_m;
  out["alpha_min_deg"] = lift::TidyDegrees(r.alpha_min_rad);
  out["alpha_max_deg"] = lift::TidyDegrees(r.alpha_max_rad);
  out["evaluations"] = r.evaluations;
  if (!in.law.fit_report.empty()) out["wedge_fit_report"] = in.law.fit_report;
  out["options"] = in.options;
  return out;
}

pyb::dict WedgeSweepPy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  const pyb::object angles = TakeArg(kw, &used, "alpha_deg");
  const pyb::object size = TakeArg(kw, &used, "size_m");
  const double wedge_length_m = OptionalNumber(TakeArg(kw, &used, "wedge_length_m"), "wedge_length_m");
  LiftInputs in = ReadLift(kw, &used);
  RefuseUnknownKwargs(kw, used, LiftKeywords({"alpha_deg", "size_m", "wedge_length_m"}), "wedge_sweep");
  RequireDepth(in.integration);
  if (size.is_none()) throw Error("size_m is required (the wedge height H)");
  const double height = ToDouble(size, "size_m");
  RequireInRange(height, 1e-9, 100, "size_m");
  const std::vector<double> alpha = VectorArg(angles, "alpha_deg");
  for (std::size_t i = 0; i < alpha.size(); ++i)
    if (!(alpha[i] > 0 && alpha[i] < 180))
      throw Error("alpha_deg[" + std::to_string(i) + "] = " + FormatNumber(alpha[i]) +
                  " deg is outside (0, 180) deg");
  lift::WedgeSweep w;
  {
    pyb::gil_scoped_release release;
    w = lift::SweepWedge(alpha, height, wedge_length_m, *in.law.law, in.integration);
  }
  std::vector<double> drag, lift_, fx, fz;
  for (const auto& r : w.forces) {
    drag.push_back(r.drag_N);
    lift_.push_back(r.lift_N);
    fx.push_back(r.force_x_N);
    fz.push_back(r.force_z_N);
  }
  pyb::dict out;
  out["law"] = LawDict(in.law);
  out["law_description"] = in.law.law->Describe();
  out["alpha_deg"] = ToArray(w.alpha_deg);
  out["drag_N"] = ToArray(drag);
  out["lift_N"] = ToArray(lift_);
  out["force_x_N"] = ToArray(fx);
  out["force_z_N"] = ToArray(fz);
  out["depth_m"] = in.integration.depth_m;
  out["size_m"] = height;
  out["length_m"] = in.integration.length_m;
  out["mean_length_m"] = w.mean_length_m;
  out["options"] = in.options;
  return out;
}

}  // namespace

void BindLift(pyb::module_& m) {
  m.def(
      "_li2013_alpha",
      [](const Array& beta, const Array& gamma) {
        if (beta.size() != gamma.size()) throw Error("beta_rad and gamma_rad must have the same length");
        Array ax(beta.size()), az(beta.size());
        const double* b = beta.data();
        const double* g = gamma.data();
        double* x = ax.mutable_data();
        double* z = az.mutable_data();
        {
          pyb::gil_scoped_release release;
          for (pyb::ssize_t i = 0; i < beta.size(); ++i) {
            const auto a = lift::Li2013Generic(b[i], g[i]);
            x[i] = a.alpha_x;
            z[i] = a.alpha_z;
          }
        }
        return pyb::make_tuple(ax, az);
      },
      pyb::arg("beta_rad"), pyb::arg("gamma_rad"));
  m.def("_lift", &LiftPy);
  m.def("_wedge_sweep", &WedgeSweepPy);
  m.def("_lift_fields", [] {
    pyb::list l = FieldsOf<lift::IntegrationOptions>();
    for (const auto& f : FieldsOf<lift::PlateModelOptions>()) l.append(f);
    return l;
  });
}

void BindAll(pyb::module_& m) {
  BindLift(m);
  BindRft(m);
  BindDem(m);
  BindFit(m);
  BindRft3d(m);
  BindBench(m);
}

}  // namespace grft::py
