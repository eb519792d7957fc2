// Python keyword arguments from an options struct's declared schema
// (grft/core/schema.hpp): the same declaration that drives the TOML readers
// and the command's flags. A field `length_m` of section `body` is the
// keyword `body_length_m` (the flag --body-length-m); values are checked
// against the declared range and enums by their names, and a keyword no
// struct declares is a TypeError naming it and the closest known keyword.
#pragma once

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "grft/core/error.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"

namespace grft::py {

namespace pyb = pybind11;

/// "body_length_m" for section "body", field "length_m"; a name that is a
/// Python keyword gets a trailing underscore (the flag --global is global_).
inline std::string KeywordName(std::string_view prefix, std::string_view field) {
  std::string out = schema::Join(prefix, field);
  for (char& c : out)
    if (c == '.') c = '_';
  static const char* const kPythonKeywords[] = {"global", "lambda", "class", "from", "import", "in",
                                                "is", "not", "and", "or", "pass", "def", "return"};
  for (const char* k : kPythonKeywords)
    if (out == k) return out + "_";
  return out;
}

/// A finite float from a Python number (int, float, NumPy scalar); bool and
/// strings are refused. Throws grft::Error naming the keyword.
double ToDouble(const pyb::handle& h, const std::string& name);

class KwargsReader {
 public:
  KwargsReader(const pyb::dict& kw, std::set<std::string>* used, std::string prefix = "")
      : kw_(kw), used_(used), prefix_(std::move(prefix)) {}

  void Visit(std::string_view n, double& v, const schema::Spec& s) {
    if (auto h = Take(n)) v = Checked(ToDouble(*h, key_), s);
  }
  void Visit(std::string_view n, std::optional<double>& v, const schema::Spec& s) {
    if (auto h = Take(n)) {
      if (h->is_none()) v.reset();
      else v = Checked(ToDouble(*h, key_), s);
    }
  }
  void Visit(std::string_view n, int& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, unsigned& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, std::uint64_t& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, bool& v, const schema::Spec&) {
    if (auto h = Take(n)) {
      if (!pyb::isinstance<pyb::bool_>(*h)) throw Error(key_ + " must be True or False");
      v = h->cast<bool>();
    }
  }
  void Visit(std::string_view n, std::string& v, const schema::Spec&) {
    if (auto h = Take(n)) {
      if (!pyb::isinstance<pyb::str>(*h)) throw Error(key_ + " must be a string");
      v = h->cast<std::string>();
    }
  }
  void Visit(std::string_view n, std::vector<double>& v, const schema::Spec& s) {
    if (auto h = Take(n)) {
      std::vector<double> out;
      for (const auto& item : pyb::iter(*h)) out.push_back(Checked(ToDouble(item, key_), s));
      v = std::move(out);
    }
  }
  template <NamedEnum E>
  void Visit(std::string_view n, E& v, const schema::Spec&) {
    if (auto h = Take(n)) {
      if (!pyb::isinstance<pyb::str>(*h))
        throw Error(key_ + " must be a string: " + EnumAllowed<E>());
      v = ParseEnum<E>(h->cast<std::string>(), key_);
    }
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    KwargsReader inner(kw_, used_, schema::Join(prefix_, name));
    sub.Describe(inner);
  }

 private:
  std::optional<pyb::handle> Take(std::string_view n) {
    key_ = KeywordName(prefix_, n);
    if (!kw_.contains(key_.c_str())) return std::nullopt;
    used_->insert(key_);
    return pyb::handle(kw_[key_.c_str()]);
  }
  double Checked(double x, const schema::Spec& s) const {
    if (!(x >= s.lo && x <= s.hi)) throw Error(OutsideRange(key_, x, schema::RangeText(s)));
    return x;
  }
  template <class I>
  void Integer(std::string_view n, I& v, const schema::Spec& s) {
    if (auto h = Take(n)) {
      if (pyb::isinstance<pyb::bool_>(*h) || !pyb::isinstance<pyb::int_>(*h))
        throw Error(key_ + " must be an integer");
      const double x = Checked(h->cast<double>(), s);
      v = static_cast<I>(x);
    }
  }
  const pyb::dict& kw_;
  std::set<std::string>* used_;
  std::string prefix_;
  std::string key_;
};

/// Reads `s`'s declared fields from `kw` (keywords not given keep the
/// struct's values); records the keywords used.
template <class S>
void ReadKwargs(const pyb::dict& kw, std::set<std::string>* used, S& s) {
  KwargsReader r(kw, used, "");
  s.Describe(r);
}

/// Throws TypeError for a keyword of `kw` not in `used` (or `also`):
/// "predict() got an unexpected keyword argument 'perods'; did you mean
/// 'periods'?".
void RefuseUnknownKwargs(const pyb::dict& kw, const std::set<std::string>& used,
                         const std::vector<std::string>& known, const std::string& function);

/// The keyword names a struct declares (for suggestions and signatures).
template <class S>
std::vector<std::string> KeywordsOf(const S& s = S{}) {
  std::vector<std::string> out;
  for (const auto& f : schema::ListFields(s)) out.push_back(KeywordName("", f.key));
  return out;
}

/// [(keyword, type, default text, doc, allowed), ...] of a struct, which
/// grft/__init__.py turns into real signatures and docstrings.
template <class S>
pyb::list FieldsOf(const S& s = S{}) {
  pyb::list out;
  for (const auto& f : schema::ListFields(s))
    out.append(pyb::make_tuple(KeywordName("", f.key), f.type, f.default_text, std::string(f.spec.doc),
                               f.allowed));
  return out;
}

/// A struct read from `kw` when it is the call's only keyword set: its
/// declared fields read, every other keyword refused (TypeError naming
/// `function` and the closest keyword).
template <class S>
S ReadAllKwargs(const pyb::dict& kw, const std::string& function) {
  S s;
  std::set<std::string> used;
  ReadKwargs(kw, &used, s);
  RefuseUnknownKwargs(kw, used, KeywordsOf<S>(), function);
  return s;
}

/// A dict of a struct's values under their keywords (enums by name).
class DictWriter {
 public:
  DictWriter(pyb::dict* out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}
  template <NamedEnum E>
  void Visit(std::string_view n, E& v, const schema::Spec&) {
    (*out_)[KeywordName(prefix_, n).c_str()] = std::string(EnumName(v));
  }
  void Visit(std::string_view n, std::optional<double>& v, const schema::Spec&) {
    (*out_)[KeywordName(prefix_, n).c_str()] = v ? pyb::cast(*v) : pyb::none();
  }
  template <class T>
  void Visit(std::string_view n, T& v, const schema::Spec&) {
    (*out_)[KeywordName(prefix_, n).c_str()] = v;
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    DictWriter inner(out_, schema::Join(prefix_, name));
    sub.Describe(inner);
  }

 private:
  pyb::dict* out_;
  std::string prefix_;
};

template <class S>
pyb::dict ToDict(const S& s) {
  pyb::dict out;
  S copy = s;
  DictWriter w(&out);
  copy.Describe(w);
  return out;
}

}  // namespace grft::py
