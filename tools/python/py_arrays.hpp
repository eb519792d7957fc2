// NumPy arrays in and out of the bindings: 1-D float arguments checked once
// (shape, dtype, finiteness) with messages naming the argument; results as
// NumPy arrays; Records (core/record.hpp) as dicts.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "grft/core/error.hpp"
#include "grft/core/record.hpp"
#include "grft/core/table.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/forcelaw/plausibility.hpp"

namespace grft::py {

namespace pyb = pybind11;

/// The values of a 1-D array-like of real numbers (list, tuple, NumPy array,
/// pandas Series). @throws grft::Error naming `name` for another shape, a
/// dtype that is not real numbers (bool, str, complex, dates, objects that do
/// not convert), or a value that is not finite (naming its index).
inline std::vector<double> VectorArg(const pyb::handle& h, const std::string& name) {
  if (h.is_none()) throw Error(name + " is required (a 1-D array of numbers)");
  const pyb::module_ np = pyb::module_::import("numpy");
  pyb::object a;
  try {
    a = np.attr("asarray")(h);
  } catch (const pyb::error_already_set& e) {
    throw Error(name + " is not an array of numbers (" + std::string(pyb::str(e.value())) + ")");
  }
  const std::string dtype = pyb::str(a.attr("dtype"));
  const std::string kind = pyb::str(a.attr("dtype").attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u" && kind != "O")
    throw Error(name + " must hold real numbers, got dtype " + dtype);
  const int ndim = a.attr("ndim").cast<int>();
  if (ndim != 1)
    throw Error(name + " must be a 1-D array, got shape " + std::string(pyb::str(a.attr("shape"))));
  pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast> arr;
  try {
    arr = a.attr("astype")("float64");
  } catch (const pyb::error_already_set&) {
    throw Error(name + " must hold real numbers, got dtype " + dtype + " with values that are not numbers");
  }
  std::vector<double> out(arr.data(), arr.data() + arr.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw Error(name + "[" + std::to_string(i) + "] = " + FormatNumber(out[i]) + ": every value must be finite");
  return out;
}

/// Refuses arrays of different lengths: "F_par_N has 9 values but psi_deg has 10".
inline void RequireSameLength(const std::vector<std::pair<std::string, const std::vector<double>*>>& arrays) {
  for (std::size_t i = 1; i < arrays.size(); ++i)
    if (arrays[i].second->size() != arrays[0].second->size())
      throw Error(arrays[i].first + " has " + std::to_string(arrays[i].second->size()) + " values but " +
                  arrays[0].first + " has " + std::to_string(arrays[0].second->size()));
}

/// A table of named 1-D columns (checked, of one length) with `metadata`
/// (a dict of str → str/number, or None), named `source` in the library's
/// errors; row i is "line" i + 1. Columns whose value is None are left out.
inline Table TableArg(const std::vector<std::pair<std::string, pyb::object>>& columns, const pyb::handle& metadata,
                      const std::string& source) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  for (const auto& [n, h] : columns) {
    if (h.is_none()) continue;
    names.push_back(n);
    values.push_back(VectorArg(h, n));
  }
  std::vector<std::pair<std::string, const std::vector<double>*>> check;
  for (std::size_t i = 0; i < names.size(); ++i) check.emplace_back(names[i], &values[i]);
  RequireSameLength(check);
  Table t(names);
  t.set_source(source);
  if (!metadata.is_none()) {
    if (!pyb::isinstance<pyb::dict>(metadata)) throw Error("metadata must be a dict of key: value");
    for (const auto& [k, v] : metadata.cast<pyb::dict>()) {
      const std::string key = pyb::str(k);
      std::string text;
      if (pyb::isinstance<pyb::str>(v)) {
        text = v.cast<std::string>();
      } else if (pyb::isinstance<pyb::bool_>(v)) {
        text = v.cast<bool>() ? "true" : "false";
      } else if (pyb::isinstance<pyb::int_>(v) || pyb::isinstance<pyb::float_>(v)) {
        text = FormatNumber(v.cast<double>());
      } else {
        text = pyb::str(v);
      }
      t.SetMeta(key, text);
    }
  }
  const std::size_t rows = values.empty() ? 0 : values[0].size();
  std::vector<double> row(names.size());
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) row[c] = values[c][r];
    t.AddRow(row, static_cast<int>(r + 1));
  }
  return t;
}

/// A NumPy array holding a copy of v.
inline pyb::array_t<double> ToArray(const std::vector<double>& v) {
  pyb::array_t<double> a(static_cast<pyb::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// A path argument (str or os.PathLike) as a string; grft.Error naming
/// `name` otherwise.
inline std::string PathArg(const pyb::handle& h, const std::string& name) {
  if (pyb::isinstance<pyb::str>(h) || pyb::hasattr(h, "__fspath__")) return pyb::str(h).cast<std::string>();
  throw Error(name + " must be a path");
}

/// A parameter set read from a path, as the command reads one: a set whose
/// stress scale is orders of magnitude off rho g z at the depth its
/// provenance states gives a Python UserWarning naming the likely unit slip
/// (forcelaw/plausibility.hpp; the command prints the same line).
inline forcelaw::ParameterSet LoadParameterSetWarning(const std::string& path) {
  forcelaw::ParameterSet set = forcelaw::LoadParameterSet(path);
  const std::string w = forcelaw::ParameterSetUnitSlipWarning(set, path);
  if (!w.empty() && PyErr_WarnEx(PyExc_UserWarning, OneLineMessage(w).c_str(), 1) != 0)
    throw pyb::error_already_set();  // warnings turned into errors
  return set;
}

/// A table's columns as NumPy arrays and its metadata as a dict (in order).
inline pyb::dict TableToDict(const Table& t) {
  pyb::dict out;
  for (const auto& c : t.columns()) out[c.c_str()] = ToArray(t.Column(c));
  pyb::dict meta;
  for (const auto& [k, v] : t.metadata()) meta[k.c_str()] = v;
  out["metadata"] = meta;
  return out;
}


inline pyb::array_t<double> ToArray(const Eigen::MatrixXd& m) {
  pyb::array_t<double> a({static_cast<pyb::ssize_t>(m.rows()), static_cast<pyb::ssize_t>(m.cols())});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return a;
}

inline pyb::array_t<double> ToArray(const Eigen::Vector3d& v) { return ToArray(std::vector<double>{v.x(), v.y(), v.z()}); }

/// Three finite numbers (x, y, z). @throws grft::Error naming `name`.
inline Eigen::Vector3d Vec3Arg(const pyb::handle& h, const std::string& name) {
  std::vector<double> v;
  try {
    v = VectorArg(h, name);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (" + name + " is three numbers x, y, z)");
  }
  if (v.size() != 3) throw Error(name + " must be three numbers (x, y, z), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

inline pyb::dict RecordToDict(const Record& r) {
  pyb::dict d;
  for (const auto& [k, v] : r.fields()) std::visit([&](const auto& x) { d[k.c_str()] = x; }, v);
  return d;
}

}  // namespace grft::py
