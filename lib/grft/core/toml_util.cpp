#include "grft/core/toml_util.hpp"

#include <algorithm>
#include <iomanip>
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

std::string TomlNumber(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  std::string s = os.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

bool ReadCovarianceTable(const TomlDoc& d, const std::vector<std::string>& known,
                         std::vector<std::string>* out_names, Eigen::MatrixXd* out) {
  if (!d.Has("covariance")) return false;
  const auto* names = d.root().at_path("covariance.parameters").as_array();
  const auto* rows = d.root().at_path("covariance.matrix").as_array();
  if (!names || !rows)
    throw Error(d.Where("covariance") + ": needs 'parameters' (strings) and 'matrix' (rows)");
  out_names->clear();
  for (const auto& nv : *names) {
    auto s = nv.value<std::string>();
    if (!s) throw Error(d.Where("covariance.parameters") + ": names must be strings");
    if (std::find(known.begin(), known.end(), *s) == known.end())
      throw Error(d.Where("covariance.parameters") + ": unknown parameter '" + *s + "'");
    out_names->push_back(*s);
  }
  const auto n = static_cast<Eigen::Index>(out_names->size());
  if (static_cast<Eigen::Index>(rows->size()) != n)
    throw Error(d.Where("covariance.matrix") + ": expected " + std::to_string(n) + " rows");
  Eigen::MatrixXd& m = *out;
  m.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto* row = (*rows)[static_cast<std::size_t>(i)].as_array();
    if (!row || static_cast<Eigen::Index>(row->size()) != n)
      throw Error(d.Where("covariance.matrix") + ": row " + std::to_string(i + 1) + " must have " +
                  std::to_string(n) + " numbers");
    for (Eigen::Index j = 0; j < n; ++j) {
      auto v = (*row)[static_cast<std::size_t>(j)].value<double>();
      if (!v || !std::isfinite(*v))
        throw Error(d.Where("covariance.matrix") + ": entry (" + std::to_string(i + 1) + ", " +
                    std::to_string(j + 1) + ") is not a finite number");
      m(i, j) = *v;
    }
  }
  if (!m.isApprox(m.transpose(), 1e-9))
    throw Error(d.Where("covariance.matrix") + ": matrix is not symmetric");
  return true;
}

std::string CovarianceTableToToml(const std::vector<std::string>& names, const Eigen::MatrixXd& m,
                                  const std::string& comment) {
  if (names.empty()) return "";
  std::ostringstream os;
  os << "\n";
  if (!comment.empty()) os << "# " << comment << "\n";
  os << "[covariance]\nparameters = [";
  for (std::size_t i = 0; i < names.size(); ++i) os << (i ? ", " : "") << TomlQuote(names[i]);
  os << "]\nmatrix = [\n";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    os << "  [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) os << (j ? ", " : "") << TomlNumber(m(i, j));
    os << "],\n";
  }
  os << "]\n";
  return os.str();
}

}  // namespace grft
