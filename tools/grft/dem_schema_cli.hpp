// Flags of the grft dem subcommands from the library's declared options
// (schema_cli.hpp's BindFlags), for commands that bind a few fields of a
// struct, or bind a field under a flag name that does not follow it.
#pragma once

#include <set>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "grft/core/error.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

/// BindFlags for the named top-level fields of `s` only (the flags are
/// named after them: ke_threshold -> --ke-threshold).
template <class S>
void BindFlagsOf(CLI::App* app, S& s, const std::set<std::string, std::less<>>& fields) {
  BindSelection sel;
  for (const schema::FieldInfo& f : schema::ListFields(s)) {
    const std::string top = f.key.substr(0, f.key.find('.'));
    if (!fields.count(top)) sel.skip.insert(top);
  }
  BindFlags(app, s, sel);
}

/// The declared field `key` (dotted) of `s`, with its default.
template <class S>
schema::FieldInfo DeclaredField(const S& s, std::string_view key) {
  for (schema::FieldInfo& f : schema::ListFields(s))
    if (f.key == key) return f;
  throw Error("no declared field '" + std::string(key) + "'");
}

/// A number flag whose name does not follow its field (kept for
/// compatibility): help, default and range from the field's declaration.
template <class S>
CLI::Option* AddDeclaredOption(CLI::App* app, const std::string& flag, double& v, const S& s,
                               std::string_view key) {
  const schema::FieldInfo f = DeclaredField(s, key);
  return app->add_option(flag, v, FlagHelp(f.spec, f.default_text))->check(SpecCheck(f.spec, false));
}

/// A boolean flag whose name does not follow its field: help from the field.
template <class S>
CLI::Option* AddDeclaredFlag(CLI::App* app, const std::string& flag, bool& v, const S& s,
                             std::string_view key) {
  return app->add_flag(flag, v, std::string(DeclaredField(s, key).spec.doc));
}

}  // namespace grft::cli
