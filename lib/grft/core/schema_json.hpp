// JSON of an options struct's values, from its declared schema
// (core/schema.hpp): the record of the options a result was computed with.
// Header-only over nlohmann::json, which the command and the tests link.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "grft/core/schema.hpp"

namespace grft::schema {

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json* out) : out_(out) {}
  void Visit(std::string_view n, double& v, const Spec&) { (*out_)[std::string(n)] = Number(v); }
  void Visit(std::string_view n, std::optional<double>& v, const Spec&) {
    (*out_)[std::string(n)] = v ? Number(*v) : nlohmann::json(nullptr);
  }
  void Visit(std::string_view n, std::vector<double>& v, const Spec&) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(Number(x));
    (*out_)[std::string(n)] = a;
  }
  template <NamedEnum E>
  void Visit(std::string_view n, E& v, const Spec&) {
    (*out_)[std::string(n)] = std::string(EnumName(v));
  }
  template <class T>
  void Visit(std::string_view n, T& v, const Spec&) {
    (*out_)[std::string(n)] = v;
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    nlohmann::json inner = nlohmann::json::object();
    JsonWriter w(&inner);
    sub.Describe(w);
    (*out_)[std::string(name)] = inner;
  }

 private:
  static nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
  nlohmann::json* out_;
};

/// {"name": value, ...} of every declared field (NaN/inf as null).
template <class S>
nlohmann::json ToJson(const S& s) {
  nlohmann::json out = nlohmann::json::object();
  S copy = s;
  JsonWriter w(&out);
  copy.Describe(w);
  return out;
}

}  // namespace grft::schema
