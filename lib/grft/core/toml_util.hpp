// Reading TOML parameter files with messages that name the file, the key
// (dotted path), its line, and the allowed range.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace grft {

/// A parsed TOML document together with the name of its source.
class TomlDoc {
 public:
  /// Parses a file; throws grft::Error("FILE:LINE: TOML syntax error: ...").
  static TomlDoc FromFile(const std::filesystem::path& path);
  /// Parses text; `source` names it in errors.
  static TomlDoc FromString(const std::string& text, const std::string& source);

  const std::string& source() const { return source_; }
  const toml::table& root() const { return root_; }

  /// True when the dotted key exists.
  bool Has(std::string_view dotted_key) const;

  /// Required number (integer or float) with lo <= value <= hi.
  double Number(std::string_view dotted_key, double lo, double hi) const;
  /// Optional number; `fallback` when absent; range-checked when present.
  double NumberOr(std::string_view dotted_key, double fallback, double lo, double hi) const;
  /// Required string.
  std::string String(std::string_view dotted_key) const;
  std::string StringOr(std::string_view dotted_key, const std::string& fallback) const;

  /// "FILE:LINE: key 'k': msg" for a key (line of the node when present).
  std::string Where(std::string_view dotted_key) const;

 private:
  std::string source_;
  toml::table root_;
};

/// A TOML basic string literal for s: quotes, with `"` and `\` escaped and
/// newlines written as \n (for writing parameter sets and metadata files).
std::string TomlQuote(const std::string& s);

}  // namespace grft
