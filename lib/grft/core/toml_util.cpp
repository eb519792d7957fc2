#include "grft/core/toml_util.hpp"

#include <algorithm>
#include <iomanip>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <functional>
#include <limits>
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
  Declare(key);
  return static_cast<bool>(root_.at_path(key));
}

void TomlDoc::Declare(std::string_view key) const { declared_.emplace(key); }

namespace {

std::string ParentOf(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}
std::string LeafOf(std::string_view key) {
  const auto dot = key.rfind('.');
  return std::string(dot == std::string_view::npos ? key : key.substr(dot + 1));
}

}  // namespace

std::size_t EditDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment (Damerau-Levenshtein without repeated edits of
  // one substring): a swap of neighbours ("lenght" for "length") is one edit.
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (best.empty()) return "";
  // Short names need a closer match: "z" is not a misspelling of "b".
  const std::size_t limit = name.size() <= 3 ? 1 : std::max<std::size_t>(2, name.size() / 3);
  if (best_d >= name.size()) return "";
  const bool prefix = name.size() >= 3 && best.size() >= 3 &&
                      (best.rfind(name, 0) == 0 || std::string_view(name).rfind(best, 0) == 0);
  return best_d <= limit || prefix ? best : "";
}

void TomlDoc::RefuseUnknownKeys() const {
  // A key is known when it, or a table above it, was declared.
  auto known = [&](const std::string& key) {
    for (std::string k = key; !k.empty(); k = ParentOf(k))
      if (declared_.count(k)) return true;
    return false;
  };
  // Keys declared directly in table `parent` (for the suggestion).
  auto siblings = [&](const std::string& parent) {
    // Declared keys of that table, and tables below it that hold declared keys.
    std::set<std::string> out;
    const std::string lead = parent.empty() ? "" : parent + ".";
    for (const auto& d : declared_) {
      if (d.rfind(lead, 0) != 0 || d.size() == lead.size()) continue;
      const std::string rest = d.substr(lead.size());
      out.insert(rest.substr(0, rest.find('.')));
    }
    return std::vector<std::string>(out.begin(), out.end());
  };
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, node] : t) {
          const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          if (known(key)) continue;
          if (const auto* sub = node.as_table(); sub && declared_.lower_bound(key + ".") !=
                                                        declared_.end() &&
                                                    declared_.lower_bound(key + ".")->rfind(key + ".", 0) == 0) {
            walk(*sub, key);  // a table some of whose keys are declared
            continue;
          }
          const std::string parent = prefix;
          const std::vector<std::string> near = siblings(parent);
          std::string msg = Located(source_, static_cast<int>(node.source().begin.line),
                                    "unknown key '" + key + "'");
          const std::string best = ClosestName(std::string(k.str()), near);
          if (!best.empty()) msg += "; did you mean '" + best + "'?";
          if (!near.empty()) {
            std::string list;
            for (const auto& n : near) list += (list.empty() ? "" : ", ") + n;
            msg += " (known " + (parent.empty() ? std::string("at the top level") : "in [" + parent + "]") +
                   ": " + list + ")";
          } else {
            msg += " (nothing is read from " +
                   (parent.empty() ? std::string("the top level") : "[" + parent + "]") + ")";
          }
          throw Error(msg);
        }
      };
  walk(root_, "");
}

std::string TomlDoc::MisspellingHint(std::string_view key) const {
  const std::string parent = ParentOf(key);
  const toml::table* t = parent.empty() ? &root_ : root_.at_path(parent).as_table();
  if (!t) return "";
  std::vector<std::string> undeclared;
  for (const auto& [k, node] : *t) {
    const std::string full = parent.empty() ? std::string(k.str()) : parent + "." + std::string(k.str());
    if (!declared_.count(full)) undeclared.emplace_back(k.str());
  }
  const std::string best = ClosestName(LeafOf(key), undeclared);
  if (best.empty()) return "";
  const auto node = t->get(best);
  return "; is '" + best + "' (line " + std::to_string(node->source().begin.line) +
         ") a misspelling of it?";
}

std::string TomlDoc::Where(std::string_view key) const {
  auto node = root_.at_path(key);
  int line = node ? static_cast<int>(node.node()->source().begin.line) : 0;
  return Located(source_, line, "key '" + std::string(key) + "'");
}

double TomlDoc::Number(std::string_view key, double lo, double hi) const {
  Declare(key);
  auto node = root_.at_path(key);
  if (!node) throw Error(Where(key) + ": missing (a number in [" + FormatNumber(lo) + ", " +
                         FormatNumber(hi) + "] is required)" + MisspellingHint(key));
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
  Declare(key);
  auto node = root_.at_path(key);
  if (!node) throw Error(Where(key) + ": missing (a string is required)" + MisspellingHint(key));
  auto v = node.value<std::string>();
  if (!v || !node.is_string()) throw Error(Where(key) + ": must be a string");
  return *v;
}

std::string TomlDoc::StringOr(std::string_view key, const std::string& fallback) const {
  if (!Has(key)) return fallback;
  return String(key);
}

std::string TomlKey(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
  return bare ? k : TomlQuote(k);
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
