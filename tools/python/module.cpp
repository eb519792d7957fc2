// The grft Python module (_grft, wrapped by the grft package): the library
// from Python, a client beside the command (DESIGN.md). Errors are
// grft.Error (a ValueError) with the command's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>

#include <toml++/toml.h>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "py_arrays.hpp"
#include "py_schema.hpp"

namespace grft::py {

double ToDouble(const pyb::handle& h, const std::string& name) {
  if (pyb::isinstance<pyb::bool_>(h) || pyb::isinstance<pyb::str>(h) || h.is_none())
    throw Error(name + " must be a number");
  double x = 0;
  try {
    x = pyb::cast<double>(h);
  } catch (const pyb::cast_error&) {
    throw Error(name + " must be a number");
  }
  if (!std::isfinite(x)) throw Error(name + " = " + FormatNumber(x) + " is not finite");
  return x;
}

void RefuseUnknownKwargs(const pyb::dict& kw, const std::set<std::string>& used,
                         const std::vector<std::string>& known, const std::string& function) {
  for (const auto& item : kw) {
    const std::string k = pyb::str(item.first);
    if (used.count(k)) continue;
    std::string msg = function + "() got an unexpected keyword argument '" + k + "'";
    const std::string best = ClosestName(k, known);
    if (!best.empty()) msg += "; did you mean '" + best + "'?";
    throw pyb::type_error(msg);
  }
}

namespace {

// TOML <-> Python dict, for parameter sets built from or shown as dicts.
toml::table TableFromDict(const pyb::dict& d, const std::string& where);

toml::array ArrayFromList(const pyb::handle& l, const std::string& where) {
  toml::array a;
  for (const auto& item : pyb::iter(l)) {
    if (pyb::isinstance<pyb::list>(item) || pyb::isinstance<pyb::tuple>(item))
      a.push_back(ArrayFromList(item, where));
    else if (pyb::isinstance<pyb::str>(item))
      a.push_back(item.cast<std::string>());
    else
      a.push_back(ToDouble(item, where));
  }
  return a;
}

toml::table TableFromDict(const pyb::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = pyb::str(k);
    const std::string at = where.empty() ? key : where + "." + key;
    if (pyb::isinstance<pyb::dict>(v))
      t.insert(key, TableFromDict(v.cast<pyb::dict>(), at));
    else if (pyb::isinstance<pyb::str>(v))
      t.insert(key, v.cast<std::string>());
    else if (pyb::isinstance<pyb::bool_>(v))
      t.insert(key, v.cast<bool>());
    else if (pyb::isinstance<pyb::list>(v) || pyb::isinstance<pyb::tuple>(v) ||
             pyb::isinstance<pyb::array>(v))
      t.insert(key, ArrayFromList(v, at));
    else
      t.insert(key, ToDouble(v, at));
  }
  return t;
}

pyb::object FromNode(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    pyb::dict d;
    for (const auto& [k, v] : *t) d[pyb::str(std::string(k.str()))] = FromNode(v);
    return d;
  }
  if (const auto* a = n.as_array()) {
    pyb::list l;
    for (const auto& v : *a) l.append(FromNode(v));
    return l;
  }
  if (auto s = n.value_exact<std::string>()) return pyb::str(*s);
  if (auto b = n.value_exact<bool>()) return pyb::bool_(*b);
  if (auto x = n.value<double>()) return pyb::float_(*x);
  return pyb::none();
}

void BindParameterSet(pyb::module_& m) {
  using forcelaw::ParameterSet;
  pyb::class_<ParameterSet>(m, "ParameterSet", R"(A force law with its reference geometry, default body and provenance
(the TOML files of fits/; docs/models.md). Load with ParameterSet.load(path),
build from a dict with ParameterSet.from_dict(d) (the TOML layout as nested
dicts; unknown keys are refused), write with save(path).)")
      .def_static(
          "load",
          [](const pyb::object& path) {
            return LoadParameterSetWarning(pyb::str(pyb::module_::import("os").attr("fspath")(path)).cast<std::string>());
          },
          pyb::arg("path"),
          "Reads a parameter set (TOML); raises grft.Error naming the file, line and key.")
      .def_static(
          "from_dict",
          [](const pyb::dict& d) {
            std::ostringstream os;
            os << TableFromDict(d, "");
            return forcelaw::ParseParameterSet(os.str(), "<dict>");
          },
          pyb::arg("d"), "A parameter set from the TOML layout given as nested dicts.")
      .def(
          "to_dict",
          [](const ParameterSet& s) {
            const std::string text = forcelaw::ToToml(s);
            const toml::table t = toml::parse(std::string_view(text), std::string_view("<set>"));
            return FromNode(t);
          },
          "The set as nested dicts (the TOML layout).")
      .def("to_toml", [](const ParameterSet& s) { return forcelaw::ToToml(s); }, "The set as TOML text.")
      .def(
          "save",
          [](const ParameterSet& s, const pyb::object& path) {
            WriteFileAtomic(pyb::str(pyb::module_::import("os").attr("fspath")(path)).cast<std::string>(),
                            forcelaw::ToToml(s));
          },
          pyb::arg("path"), "Writes the set (whole or not at all).")
      .def_readwrite("name", &ParameterSet::name)
      .def_readwrite("description", &ParameterSet::description)
      .def_readonly("source_file", &ParameterSet::source_file)
      .def_property_readonly("model", [](const ParameterSet& s) { return forcelaw::ModelToString(s.law.model()); })
      .def_property_readonly(
          "parameters",
          [](const ParameterSet& s) {
            pyb::dict d;
            for (const auto& p : s.law.Parameters()) d[pyb::str(p.name)] = p.value;
            return d;
          },
          "The law's parameters by unit-suffixed name.")
      .def_property_readonly("body_length_m", [](const ParameterSet& s) { return s.body.length_m; })
      .def_property_readonly("body_height_m", [](const ParameterSet& s) { return s.body.height_m; })
      .def_property_readonly("covariance_parameters",
                             [](const ParameterSet& s) { return s.covariance_parameters; })
      .def_property_readonly(
          "covariance",
          [](const ParameterSet& s) {
            pyb::array_t<double> a({s.covariance.rows(), s.covariance.cols()});
            auto r = a.mutable_unchecked<2>();
            for (Eigen::Index i = 0; i < s.covariance.rows(); ++i)
              for (Eigen::Index j = 0; j < s.covariance.cols(); ++j) r(i, j) = s.covariance(i, j);
            return a;
          },
          "The covariance of covariance_parameters (NumPy array; empty when the set has none).")
      .def("__repr__", [](const ParameterSet& s) {
        return "<grft.ParameterSet '" + s.name + "' model " + forcelaw::ModelToString(s.law.model()) + ">";
      });
}

}  // namespace

}  // namespace grft::py

PYBIND11_MODULE(_grft, m) {
  namespace py = grft::py;
  m.doc() = "grft: resistive forces and sand-swimming in dry granular media (C++ core)";
  // grft.Error is a ValueError: bad input, with the command's one-line message.
  static pybind11::exception<grft::Error> error(m, "Error", PyExc_ValueError);
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const grft::Error& e) {
      error(grft::OneLineMessage(e.what()).c_str());
    }
  });
  py::BindParameterSet(m);
  py::BindAll(m);
}
