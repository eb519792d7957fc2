#include "grft/core/toml_util.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"

namespace grft {

TomlDoc TomlDoc::FromString(const std::string& text, const std::string& source) {
  TomlDoc doc;
  doc.source_ = source;
  try {
    doc.root_ = toml::parse(StripUtf8Bom(text), source);
  } catch (const toml::parse_error& e) {
    throw Error(Located(source, static_cast<int>(e.source().begin.line),
                        "TOML syntax error: " + std::string(e.description())));
  }
  return doc;
}

TomlDoc TomlDoc::FromFile(const std::filesystem::path& path) {
  return FromString(ReadFile(path, kMaxTextInputBytes), path.string());
}

bool TomlDoc::Has(std::string_view key) const {
  return static_cast<bool>(root_.at_path(key));
}

std::string TomlDoc::Where(std::string_view key) const {
  auto node = root_.at_path(key);
  int line = node ? static_cast<int>(node.node()->source().begin.line) : 0;
  return Located(source_, line, "key '" + std::string(key) + "'");
}

double TomlDoc::Number(std::string_view key, double lo, double hi) const {
  auto node = root_.at_path(key);
  if (!node) throw Error(Where(key) + ": missing (a number in [" + FormatNumber(lo) + ", " +
                         FormatNumber(hi) + "] is required)");
  std::optional<double> v = node.value<double>();  // accepts integers too
  if (!v || !(node.is_number())) throw Error(Where(key) + ": must be a number");
  if (!std::isfinite(*v)) throw Error(Where(key) + ": " + FormatNumber(*v) + " is not finite");
  if (!(*v >= lo && *v <= hi))
    throw Error(Where(key) + ": " + FormatNumber(*v) + " is outside [" + FormatNumber(lo) + ", " +
                FormatNumber(hi) + "]");
  return *v;
}

double TomlDoc::NumberOr(std::string_view key, double fallback, double lo, double hi) const {
  if (!Has(key)) return fallback;
  return Number(key, lo, hi);
}

std::string TomlDoc::String(std::string_view key) const {
  auto node = root_.at_path(key);
  if (!node) throw Error(Where(key) + ": missing (a string is required)");
  auto v = node.value<std::string>();
  if (!v || !node.is_string()) throw Error(Where(key) + ": must be a string");
  return *v;
}

std::string TomlDoc::StringOr(std::string_view key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  return String(key);
}

std::string TomlQuote(const std::string& s) {
  // TOML basic strings: '"' and '\\' escaped, and every control character
  // (U+0000-U+001F, U+007F) as an escape, or the file would not parse back
  // (a control character in a CSV comment copied into a fit's provenance).
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace grft
