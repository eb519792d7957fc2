// The declared shape of an options struct: one visitor over its fields with
// name, default (the struct's own initialiser), range and doc, from which
// every reader and writer is derived (the model: drake's
// multibody_plant_config.h, `template <typename Archive> void
// Serialize(Archive*)`):
//
//   struct SwimmerOptions {
//     double periods = 1.0;
//     HeadModel head = HeadModel::NONE;
//     template <class Archive>
//     void Describe(Archive& a) {
//       a.Visit("periods", periods,
//               schema::Doc("xi, wavelengths along the body").Range(0.05, 20));
//       a.Visit("head", head, schema::Doc("head model"));
//     }
//   };
//
// Derived from that one declaration:
//   - TOML reading (ReadToml): present keys range-checked, absent ones keep
//     the struct's default, required ones reported missing with a
//     misspelling hint, and every key declared so TomlDoc::RefuseUnknownKeys
//     can refuse the rest with a suggestion;
//   - checking a struct built in code (CheckRanges), for IsValid;
//   - JSON of the values used (core/schema_json.hpp);
//   - the command's flags (tools/grft/schema_cli.hpp) and the Python
//     module's keyword arguments.
//
// Field types: double, int, unsigned, std::uint64_t, bool, std::string, any
// enum with an EnumNames table (core/enum_table.hpp), std::optional<double>
// (absent: a default described by DefaultDoc(...), e.g. "the parameter set's
// body") and std::vector<double>; a nested struct with its own Describe is a
// section (Archive::Section), a TOML table and a flag prefix.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/error.hpp"
#include "grft/core/toml_util.hpp"

namespace grft::schema {

/// What is declared about one field besides its name and default. Built
/// with Doc("...") and chained setters:
///   Doc("xi, wavelengths along the body").Range(0.05, 20)
struct Spec {
  std::string_view doc;
  double lo = -std::numeric_limits<double>::infinity();  ///< numbers: inclusive range
  double hi = std::numeric_limits<double>::infinity();
  bool required = false;         ///< TOML: must be present (flags: must be given)
  std::string_view default_doc;  ///< shown instead of the default value ("the set's body")

  constexpr Spec Range(double low, double high) const {
    Spec s = *this;
    s.lo = low;
    s.hi = high;
    return s;
  }
  constexpr Spec Required() const {
    Spec s = *this;
    s.required = true;
    return s;
  }
  constexpr Spec DefaultDoc(std::string_view text) const {
    Spec s = *this;
    s.default_doc = text;
    return s;
  }
};

/// A Spec with its doc string; see Spec.
constexpr Spec Doc(std::string_view doc) {
  Spec s;
  s.doc = doc;
  return s;
}

/// "[lo, hi]" of a spec, for messages.
std::string RangeText(const Spec& spec);

/// A dotted key ("body.length_m") from a section prefix and a field name.
inline std::string Join(std::string_view prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : std::string(prefix) + "." + std::string(name);
}

/// Visits fields and reads them from a TOML document (see ReadToml).
class TomlReader {
 public:
  TomlReader(const TomlDoc& doc, std::string prefix) : doc_(doc), prefix_(std::move(prefix)) {}

  void Visit(std::string_view name, double& v, const Spec& s) {
    const std::string key = Join(prefix_, name);
    if (s.required || doc_.Has(key)) v = doc_.Number(key, s.lo, s.hi);
  }
  void Visit(std::string_view name, std::optional<double>& v, const Spec& s) {
    const std::string key = Join(prefix_, name);
    if (s.required || doc_.Has(key)) v = doc_.Number(key, s.lo, s.hi);
  }
  void Visit(std::string_view name, int& v, const Spec& s) { ReadInteger(name, v, s); }
  void Visit(std::string_view name, unsigned& v, const Spec& s) { ReadInteger(name, v, s); }
  void Visit(std::string_view name, std::uint64_t& v, const Spec& s) { ReadInteger(name, v, s); }
  void Visit(std::string_view name, bool& v, const Spec& s);
  void Visit(std::string_view name, std::string& v, const Spec& s) {
    const std::string key = Join(prefix_, name);
    if (s.required || doc_.Has(key)) v = doc_.String(key);
  }
  void Visit(std::string_view name, std::vector<double>& v, const Spec& s);
  template <NamedEnum E>
  void Visit(std::string_view name, E& v, const Spec& s) {
    const std::string key = Join(prefix_, name);
    if (!(s.required || doc_.Has(key))) return;
    const std::string text = doc_.String(key);
    try {
      v = ParseEnum<E>(text, key);
    } catch (const Error& e) {
      throw Error(doc_.Where(key) + ": '" + text.substr(0, 60) + "': allowed: " + EnumAllowed<E>());
    }
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    TomlReader inner(doc_, Join(prefix_, name));
    sub.Describe(inner);
  }

 private:
  template <class I>
  void ReadInteger(std::string_view name, I& v, const Spec& s) {
    const std::string key = Join(prefix_, name);
    if (!(s.required || doc_.Has(key))) return;
    const double lo = std::max<double>(s.lo, static_cast<double>(std::numeric_limits<I>::lowest()));
    const double hi = std::min<double>(s.hi, static_cast<double>(std::numeric_limits<I>::max()));
    const double x = doc_.Number(key, lo, hi);
    if (x != std::floor(x)) throw Error(doc_.Where(key) + ": must be an integer");
    v = static_cast<I>(x);
  }
  const TomlDoc& doc_;
  std::string prefix_;
};

/// Declares a struct's keys in a TomlDoc without reading them.
class Declarer {
 public:
  Declarer(const TomlDoc& doc, std::string prefix) : doc_(doc), prefix_(std::move(prefix)) {}
  template <class T>
  void Visit(std::string_view name, T&, const Spec&) {
    doc_.Declare(Join(prefix_, name));
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    Declarer inner(doc_, Join(prefix_, name));
    sub.Describe(inner);
  }

 private:
  const TomlDoc& doc_;
  std::string prefix_;
};

/// Reads the fields of `s` under table `section` ("" for the top level) of
/// `doc`. Keys absent from the file keep the values `s` holds (its
/// defaults). Declares every key, so call doc.RefuseUnknownKeys() after all
/// of the file's readers ran.
template <class S>
void ReadToml(const TomlDoc& doc, std::string_view section, S& s) {
  // Declare every field first, so a missing required key's misspelling hint
  // never points at a correct key that is merely not read yet.
  S copy = s;
  Declarer d(doc, std::string(section));
  copy.Describe(d);
  TomlReader r(doc, std::string(section));
  s.Describe(r);
}

/// Checks every number of a struct built in code against its declared
/// range (finite where the range is finite): the shared body of IsValid.
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void Visit(std::string_view name, double& v, const Spec& s) { Check(name, v, s); }
  void Visit(std::string_view name, std::optional<double>& v, const Spec& s) {
    if (v) Check(name, *v, s);
  }
  void Visit(std::string_view name, int& v, const Spec& s) { Check(name, v, s); }
  void Visit(std::string_view name, unsigned& v, const Spec& s) { Check(name, v, s); }
  void Visit(std::string_view name, std::uint64_t& v, const Spec& s) {
    Check(name, static_cast<double>(v), s);
  }
  void Visit(std::string_view name, std::vector<double>& v, const Spec& s) {
    for (double x : v) Check(name, x, s);
  }
  template <class T>
  void Visit(std::string_view, T&, const Spec&) {}  // strings, bools, enums
  template <class S>
  void Section(std::string_view name, S& sub) {
    RangeChecker inner(Join(prefix_, name));
    sub.Describe(inner);
    if (!inner.error_.empty() && error_.empty()) error_ = inner.error_;
  }
  const std::string& error() const { return error_; }

 private:
  void Check(std::string_view name, double v, const Spec& s) {
    if (!error_.empty()) return;
    if (!(v >= s.lo && v <= s.hi)) error_ = OutsideRange(Join(prefix_, name), v, RangeText(s));
  }
  std::string prefix_;
  std::string error_;
};

/// Ceres-style check of a struct's declared ranges: false with the first
/// offending field in *error.
template <class S>
bool CheckRanges(const S& s, std::string* error) {
  S copy = s;
  RangeChecker c;
  copy.Describe(c);
  if (c.error().empty()) return true;
  return ValidationFail(error, c.error());
}

/// One declared field, as the generic listing (ListFields) gives it: for
/// docs, the Python module's signatures and tests.
struct FieldInfo {
  std::string key;   ///< dotted: section.name
  std::string type;  ///< number | integer | boolean | string | enum | optional number | numbers
  std::string default_text;
  std::string allowed;  ///< enums: "a | b | c"
  Spec spec;
};

std::string FormatDefault(double v);

/// Collects FieldInfo rows (see ListFields).
class Lister {
 public:
  explicit Lister(std::vector<FieldInfo>* out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}
  void Visit(std::string_view n, double& v, const Spec& s) { Add(n, "number", FormatDefault(v), "", s); }
  void Visit(std::string_view n, std::optional<double>& v, const Spec& s) {
    Add(n, "optional number", v ? FormatDefault(*v) : std::string(s.default_doc), "", s);
  }
  void Visit(std::string_view n, int& v, const Spec& s) { Add(n, "integer", std::to_string(v), "", s); }
  void Visit(std::string_view n, unsigned& v, const Spec& s) { Add(n, "integer", std::to_string(v), "", s); }
  void Visit(std::string_view n, std::uint64_t& v, const Spec& s) { Add(n, "integer", std::to_string(v), "", s); }
  void Visit(std::string_view n, bool& v, const Spec& s) { Add(n, "boolean", v ? "true" : "false", "", s); }
  void Visit(std::string_view n, std::string& v, const Spec& s) { Add(n, "string", v, "", s); }
  void Visit(std::string_view n, std::vector<double>& v, const Spec& s) {
    std::string t;
    for (double x : v) t += (t.empty() ? "" : ",") + FormatDefault(x);
    Add(n, "numbers", t, "", s);
  }
  template <NamedEnum E>
  void Visit(std::string_view n, E& v, const Spec& s) {
    Add(n, "enum", std::string(EnumName(v)), EnumAllowed<E>(), s);
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    Lister inner(out_, Join(prefix_, name));
    sub.Describe(inner);
  }

 private:
  void Add(std::string_view n, std::string type, std::string def, std::string allowed, const Spec& s) {
    out_->push_back({Join(prefix_, n), std::move(type), std::move(def), std::move(allowed), s});
  }
  std::vector<FieldInfo>* out_;
  std::string prefix_;
};

/// Every declared field of S with its default (S{}'s values).
template <class S>
std::vector<FieldInfo> ListFields(const S& s = S{}) {
  std::vector<FieldInfo> out;
  S copy = s;
  Lister l(&out);
  copy.Describe(l);
  return out;
}

}  // namespace grft::schema
