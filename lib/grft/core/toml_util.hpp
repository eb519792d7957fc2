// Reading TOML parameter files with messages that name the file, the key
// (dotted path), its line, and the allowed range.
#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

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

  /// Declares a dotted key as one this file kind knows, whether or not it is
  /// present. Every accessor above declares the key it is asked for; code
  /// that reads a node through root() declares it here. A declared table
  /// accepts everything below it (e.g. a free-form [provenance]).
  void Declare(std::string_view dotted_key) const;
  /// Throws grft::Error for the first key present in the file that no
  /// reader declared: "FILE:LINE: unknown key 'body.lenght_m'; did you mean
  /// 'length_m'? (known in [body]: height_m, length_m)". Call it after the
  /// file has been read (the declarations are the schema).
  void RefuseUnknownKeys() const;
  /// For a key that is required but absent: "; is 'lenght_m' (line 5) a
  /// misspelling of it?" when an undeclared key in the same table is close
  /// to it, else "".
  std::string MisspellingHint(std::string_view dotted_key) const;

 private:
  std::string source_;
  toml::table root_;
  mutable std::set<std::string, std::less<>> declared_;
};

/// Levenshtein distance between two names (for "did you mean").
std::size_t EditDistance(std::string_view a, std::string_view b);
/// The candidate closest to `name` when it is close enough to be a likely
/// misspelling (distance <= max(2, |name| / 3), or one is a prefix of the
/// other); "" otherwise.
std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates);

/// A TOML basic string literal for s: quotes, with `"` and `\` escaped and
/// control characters escaped (for writing parameter sets and metadata files).
std::string TomlQuote(const std::string& s);
/// A TOML key for k: bare when it is only A-Z a-z 0-9 _ -, else quoted as
/// TomlQuote does (a provenance key read as "a b" or "a.b" is written back
/// so that it reads back as the same one key).
std::string TomlKey(const std::string& k);

/// A number for a TOML file that reads back bit for bit (17 significant
/// digits; a ".0" appended to integral values so TOML keeps it a float).
std::string TomlNumber(double v);

/// The optional [covariance] table of a parameter set:
///   parameters = ["name", ...]   matrix = [[...], ...]   (symmetric, finite)
/// Returns false when absent. Every name must be in `known`. Throws
/// grft::Error naming the file, the key and its line.
bool ReadCovarianceTable(const TomlDoc& doc, const std::vector<std::string>& known,
                         std::vector<std::string>* names, Eigen::MatrixXd* matrix);
/// The same table as TOML text ("" when names is empty), after a leading
/// comment line when `comment` is not empty.
std::string CovarianceTableToToml(const std::vector<std::string>& names, const Eigen::MatrixXd& matrix,
                                  const std::string& comment = "");

}  // namespace grft
