#include "grft/core/table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"

namespace grft {

namespace {
std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(Trim(cur));
  return cells;
}
}  // namespace

Table::Table(std::vector<std::string> columns) : columns_(std::move(columns)) {
  data_.resize(columns_.size());
}

void Table::SetMeta(const std::string& key, const std::string& value) {
  for (auto& kv : metadata_) {
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  }
  metadata_.emplace_back(key, value);
}

std::string Table::Meta(const std::string& key) const {
  for (const auto& kv : metadata_)
    if (kv.first == key) return kv.second;
  return {};
}

bool Table::HasMeta(const std::string& key) const {
  for (const auto& kv : metadata_)
    if (kv.first == key) return true;
  return false;
}

bool Table::HasColumn(const std::string& name) const {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

std::size_t Table::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  std::string have;
  for (const auto& c : columns_) have += (have.empty() ? "" : ",") + c;
  throw Error(Located(source_, 0, "missing column '" + name + "' (have: " + have + ")"));
}

const std::vector<double>& Table::Column(const std::string& name) const {
  return data_[ColumnIndex(name)];
}

void Table::AddRow(const std::vector<double>& values, int source_line) {
  if (values.size() != columns_.size()) {
    throw Error(Located(source_, source_line,
                        "row has " + std::to_string(values.size()) + " cells, header has " +
                            std::to_string(columns_.size())));
  }
  for (std::size_t i = 0; i < values.size(); ++i) data_[i].push_back(values[i]);
  lines_.push_back(source_line);
  ++rows_;
}

std::string Table::ToCsv() const {
  std::ostringstream os;
  for (const auto& [k, v] : metadata_) os << "# " << k << ": " << v << "\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) os << (i ? "," : "") << columns_[i];
  os << "\n";
  os.precision(17);
  for (std::size_t r = 0; r < rows_; ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) os << (c ? "," : "") << data_[c][r];
    os << "\n";
  }
  return os.str();
}

Table ParseCsv(const std::string& text_in, const std::string& source) {
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the
  // first column's name; CR of CRLF line ends is trimmed with the cells.
  const std::string text = StripUtf8Bom(text_in);
  Table table;
  std::vector<std::pair<std::string, std::string>> meta;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    std::string t = Trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      std::string body = Trim(std::string_view(t).substr(1));
      auto colon = body.find(':');
      if (colon != std::string::npos && !have_header) {
        meta.emplace_back(Trim(std::string_view(body).substr(0, colon)),
                          Trim(std::string_view(body).substr(colon + 1)));
      }
      continue;  // other comments are ignored
    }
    auto cells = SplitCells(t);
    if (!have_header) {
      std::set<std::string> seen;
      for (const auto& c : cells) {
        if (c.empty()) throw Error(Located(source, lineno, "empty column name in header"));
        // A control character (NUL included) or a byte-order mark inside a
        // name would not survive being written and read back (a mark at the
        // start of a file is dropped), so the table could not be round-tripped.
        const bool control = std::any_of(c.begin(), c.end(), [](char ch) {
          return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f;
        });
        const std::size_t bom = c.find("\xEF\xBB\xBF");
        if (control || bom != std::string::npos) {
          std::string shown = c;  // the mark is invisible on a terminal
          if (bom != std::string::npos) shown.replace(bom, 3, "\\uFEFF");
          throw Error(Located(source, lineno,
                              "column name '" + shown +
                                  "' holds a control character or a byte-order mark"));
        }
        if (!seen.insert(c).second)
          throw Error(Located(source, lineno, "duplicate column '" + c + "' in header"));
      }
      table = Table(cells);
      table.set_source(source);
      for (const auto& [k, v] : meta) table.SetMeta(k, v);
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns().size()) {
      throw Error(Located(source, lineno,
                          "row has " + std::to_string(cells.size()) + " cells, header has " +
                              std::to_string(table.columns().size())));
    }
    std::vector<double> values(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = cells[i];
      double v = 0;
      auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
      if (c.empty() || ec != std::errc() || ptr != c.data() + c.size()) {
        throw Error(Located(source, lineno,
                            "column '" + table.columns()[i] + "': '" + c + "' is not a number"));
      }
      if (!std::isfinite(v)) {
        throw Error(Located(source, lineno,
                            "column '" + table.columns()[i] + "': '" + c + "' is not finite"));
      }
      values[i] = v;
    }
    table.AddRow(values, lineno);
  }
  if (!have_header) throw Error(Located(source, 0, "no header row (empty table)"));
  return table;
}

Table ReadCsv(const std::filesystem::path& path) { return ParseCsv(ReadFile(path, kMaxTextInputBytes), path.string()); }

void WriteCsv(const Table& table, const std::filesystem::path& path) {
  WriteFileAtomic(path, table.ToCsv());
}

}  // namespace grft
