// The command's flags from an options struct's declared schema
// (grft/core/schema.hpp): one flag per field, named after it
// (body_length_m -> --body-length-m), its help the field's doc with the
// default taken from the struct itself (never typed in a help string), its
// check the declared range or the enum's allowed names.
#pragma once

#include <cmath>
#include <set>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "grft/core/schema.hpp"

namespace grft::cli {

/// "--body-length-m" for "body_length_m" (prefix "swim" -> "--swim-...").
std::string FlagName(std::string_view prefix, std::string_view field);

/// CLI11 check: a finite number within the spec's range.
CLI::Validator SpecCheck(const schema::Spec& spec, bool integer);

/// "doc (default X)" or "doc (default: <default_doc>)".
std::string FlagHelp(const schema::Spec& spec, const std::string& default_text);

/// Which fields of a struct become flags.
struct BindSelection {
  std::set<std::string, std::less<>> skip;  ///< field names (dotted for sections) left out
  std::string group;                         ///< CLI11 option group ("" = none)
};

class FlagBinder {
 public:
  FlagBinder(CLI::App* app, BindSelection sel, std::string prefix = "")
      : app_(app), sel_(std::move(sel)), prefix_(std::move(prefix)) {}

  void Visit(std::string_view n, double& v, const schema::Spec& s) {
    if (Skip(n)) return;
    Group(app_->add_option(FlagName(prefix_, n), v, FlagHelp(s, schema::FormatDefault(v)))
              ->check(SpecCheck(s, false)), s);
  }
  void Visit(std::string_view n, std::optional<double>& v, const schema::Spec& s) {
    if (Skip(n)) return;
    Group(app_->add_option_function<double>(FlagName(prefix_, n), [&v](const double& x) { v = x; },
                                            FlagHelp(s, v ? schema::FormatDefault(*v) : ""))
              ->check(SpecCheck(s, false)), s);
  }
  void Visit(std::string_view n, int& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, unsigned& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, std::uint64_t& v, const schema::Spec& s) { Integer(n, v, s); }
  void Visit(std::string_view n, bool& v, const schema::Spec& s) {
    if (Skip(n)) return;
    Group(app_->add_flag(FlagName(prefix_, n), v, std::string(s.doc)), s);
  }
  void Visit(std::string_view n, std::string& v, const schema::Spec& s) {
    if (Skip(n)) return;
    Group(app_->add_option(FlagName(prefix_, n), v, FlagHelp(s, v)), s);
  }
  void Visit(std::string_view n, std::vector<double>& v, const schema::Spec& s);
  template <NamedEnum E>
  void Visit(std::string_view n, E& v, const schema::Spec& s) {
    if (Skip(n)) return;
    const std::string flag = FlagName(prefix_, n);
    CLI::Validator names(
        [](std::string& in) -> std::string {
          return EnumNames(E{}).Find(in) ? "" : "'" + in.substr(0, 40) + "': allowed: " + EnumAllowed<E>();
        },
        EnumAllowed<E>());
    Group(app_->add_option_function<std::string>(
                  flag, [&v, flag](const std::string& x) { v = ParseEnum<E>(x, flag); },
                  FlagHelp(s, std::string(EnumName(v))))
              ->check(names), s);
  }
  template <class S>
  void Section(std::string_view name, S& sub) {
    if (Skip(name)) return;
    BindSelection inner_sel = sel_;
    FlagBinder inner(app_, inner_sel, schema::Join(prefix_.empty() ? "" : prefix_, name));
    sub.Describe(inner);
  }

 private:
  bool Skip(std::string_view n) const { return sel_.skip.count(schema::Join(prefix_, n)) > 0; }
  void Group(CLI::Option* o, const schema::Spec& s) {
    if (s.required) o->required();
    if (!sel_.group.empty()) o->group(sel_.group);
  }
  template <class I>
  void Integer(std::string_view n, I& v, const schema::Spec& s) {
    if (Skip(n)) return;
    Group(app_->add_option(FlagName(prefix_, n), v, FlagHelp(s, std::to_string(v)))
              ->check(SpecCheck(s, true)), s);
  }
  CLI::App* app_;
  BindSelection sel_;
  std::string prefix_;
};

/// Adds one flag per declared field of `s` to `app`; the flags write into
/// `s`, which must outlive the parse.
template <class S>
void BindFlags(CLI::App* app, S& s, BindSelection sel = {}) {
  FlagBinder b(app, std::move(sel));
  s.Describe(b);
}

}  // namespace grft::cli
