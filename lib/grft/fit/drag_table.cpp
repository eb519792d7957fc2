#include "grft/fit/drag_table.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"

namespace grft::fit {

bool DragTable::HasMeta(const std::string& key) const {
  for (const auto& kv : metadata)
    if (kv.first == key) return true;
  return false;
}

std::string DragTable::Meta(const std::string& key) const {
  for (const auto& kv : metadata)
    if (kv.first == key) return kv.second;
  return {};
}

void DragTable::SetMeta(const std::string& key, const std::string& value) {
  for (auto& kv : metadata) {
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  }
  metadata.emplace_back(key, value);
}

double DragTable::MetaNumberOr(const std::string& key, double fallback, double lo,
                               double hi) const {
  if (!HasMeta(key)) return fallback;
  const std::string s = Meta(key);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno != 0 || !std::isfinite(v))
    throw Error(Located(source, 0, "metadata '" + key + "': '" + s + "' is not a number"));
  RequireInRange(v, lo, hi, "metadata '" + key + "'", source);
  return v;
}

DragTable DragTableFromTable(const Table& table, bool allow_repeats) {
  DragTable t;
  t.source = table.source();
  t.metadata = table.metadata();
  // Missing columns: Table::ColumnIndex names the file and what it has.
  const auto& psi = table.Column("psi_deg");
  const auto& fp = table.Column("F_perp_N");
  const auto& fa = table.Column("F_par_N");
  const bool sp = table.HasColumn("F_perp_std_N"), sa = table.HasColumn("F_par_std_N");
  if (sp != sa) {
    throw Error(Located(t.source, 0,
                        std::string("column '") + (sp ? "F_par_std_N" : "F_perp_std_N") +
                            "' is missing: give both std columns or neither"));
  }
  if (table.rows() == 0) throw Error(Located(t.source, 0, "drag table has no rows"));
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const int line = table.LineOfRow(r);
    if (!(psi[r] >= 0.0 && psi[r] <= 90.0)) {
      throw Error(Located(t.source, line,
                          "column 'psi_deg': " + FormatNumber(psi[r]) +
                              " is outside [0, 90] (degrees between the axis and the velocity)"));
    }
    for (std::size_t q = 0; q < r && !allow_repeats; ++q) {
      if (std::fabs(psi[q] - psi[r]) <= 1e-9) {
        throw Error(Located(t.source, line,
                            "column 'psi_deg': duplicate angle " + FormatNumber(psi[r]) +
                                " (first at line " + std::to_string(table.LineOfRow(q)) +
                                "); average repeated measurements into one row with a std"));
      }
    }
    t.psi_deg.push_back(psi[r]);
    t.F_perp_N.push_back(fp[r]);
    t.F_par_N.push_back(fa[r]);
    t.lines.push_back(line);
    if (sp) {
      const double a = table.Column("F_perp_std_N")[r], b = table.Column("F_par_std_N")[r];
      for (auto [name, v] : {std::pair<const char*, double>{"F_perp_std_N", a}, {"F_par_std_N", b}}) {
        if (!(v > 0.0)) {
          throw Error(Located(t.source, line,
                              std::string("column '") + name + "': " + FormatNumber(v) +
                                  " must be > 0 (a standard deviation)"));
        }
      }
      t.F_perp_std_N.push_back(a);
      t.F_par_std_N.push_back(b);
    }
  }
  return t;
}

DragTable ParseDragTable(const std::string& csv_text, const std::string& source,
                         bool allow_repeats) {
  return DragTableFromTable(ParseCsv(csv_text, source), allow_repeats);
}

DragTable ReadDragTable(const std::filesystem::path& path, bool allow_repeats) {
  return DragTableFromTable(ReadCsv(path), allow_repeats);
}

namespace {
bool SameAngle(double a, double b) { return std::fabs(a - b) <= 1e-9; }
}  // namespace

std::string FirstRepeatedAngle(const DragTable& t) {
  for (std::size_t r = 0; r < t.size(); ++r)
    for (std::size_t q = 0; q < r; ++q)
      if (SameAngle(t.psi_deg[q], t.psi_deg[r]))
        return Located(t.source, t.lines[r],
                       "column 'psi_deg': duplicate angle " + FormatNumber(t.psi_deg[r]) +
                           " (first at line " + std::to_string(t.lines[q]) +
                           "); fit with --repeated-angles average|keep, or average the rows "
                           "into one with a std");
  return "";
}

DragTable MergeRepeatedAngles(const DragTable& t, std::vector<MergedAngle>* merged) {
  // Groups of row indices at one angle, in the order of first appearance.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t r = 0; r < t.size(); ++r) {
    bool placed = false;
    for (auto& g : groups) {
      if (SameAngle(t.psi_deg[g.front()], t.psi_deg[r])) {
        g.push_back(r);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({r});
  }
  if (merged) merged->clear();
  const std::vector<double>* F[2] = {&t.F_perp_N, &t.F_par_N};
  const std::vector<double>* S[2] = {&t.F_perp_std_N, &t.F_par_std_N};
  // Per group and component: mean, sum of squared deviations.
  std::vector<std::array<double, 2>> mean(groups.size()), ss(groups.size());
  double pooled_ss[2] = {0, 0};
  double pooled_dof = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double n = static_cast<double>(groups[g].size());
    for (int c = 0; c < 2; ++c) {
      double m = 0;
      for (std::size_t r : groups[g]) m += (*F[c])[r];
      m /= n;
      double q = 0;
      for (std::size_t r : groups[g]) q += ((*F[c])[r] - m) * ((*F[c])[r] - m);
      mean[g][c] = m;
      ss[g][c] = q;
      pooled_ss[c] += q;
    }
    pooled_dof += n - 1;
  }
  DragTable out;
  out.source = t.source;
  out.metadata = t.metadata;
  const double sp[2] = {pooled_dof > 0 ? std::sqrt(pooled_ss[0] / pooled_dof) : 0.0,
                        pooled_dof > 0 ? std::sqrt(pooled_ss[1] / pooled_dof) : 0.0};
  // Without std columns, the merged table has std only when the scatter
  // gives a noise level for both components.
  const bool with_std = t.has_std() || (sp[0] > 0 && sp[1] > 0);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& rows = groups[g];
    const double n = static_cast<double>(rows.size());
    out.psi_deg.push_back(t.psi_deg[rows.front()]);
    out.F_perp_N.push_back(mean[g][0]);
    out.F_par_N.push_back(mean[g][1]);
    out.lines.push_back(t.lines[rows.front()]);
    if (rows.size() >= 2 && merged) {
      MergedAngle ma;
      ma.psi_deg = t.psi_deg[rows.front()];
      ma.rows = static_cast<int>(rows.size());
      for (std::size_t r : rows) ma.lines.push_back(t.lines[r]);
      merged->push_back(ma);
    }
    if (!with_std) continue;
    double sd[2];
    for (int c = 0; c < 2; ++c) {
      const double s = rows.size() >= 2 ? std::sqrt(ss[g][c] / (n - 1)) : 0.0;
      if (t.has_std()) {
        double v = 0;
        for (std::size_t r : rows) v += (*S[c])[r] * (*S[c])[r];
        sd[c] = std::max(s / std::sqrt(n), std::sqrt(v) / n);
      } else {
        sd[c] = (s > 0 ? s : sp[c]) / std::sqrt(n);
      }
    }
    out.F_perp_std_N.push_back(sd[0]);
    out.F_par_std_N.push_back(sd[1]);
  }
  return out;
}

DragTable ApplyRepeatedAngles(const DragTable& t, RepeatedAngles mode,
                              std::vector<MergedAngle>* merged) {
  if (merged) merged->clear();
  if (mode == RepeatedAngles::KEEP) return t;
  const std::string first = FirstRepeatedAngle(t);
  if (first.empty()) return t;
  if (mode == RepeatedAngles::REFUSE) throw Error(first);
  return MergeRepeatedAngles(t, merged);
}

Table ToTable(const DragTable& t) {
  std::vector<std::string> cols{"psi_deg", "F_perp_N", "F_par_N"};
  if (t.has_std()) {
    cols.push_back("F_perp_std_N");
    cols.push_back("F_par_std_N");
  }
  Table out(cols);
  for (const auto& [k, v] : t.metadata) out.SetMeta(k, v);
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<double> row{t.psi_deg[i], t.F_perp_N[i], t.F_par_N[i]};
    if (t.has_std()) {
      row.push_back(t.F_perp_std_N[i]);
      row.push_back(t.F_par_std_N[i]);
    }
    out.AddRow(row);
  }
  return out;
}

void WriteDragTable(const DragTable& t, const std::filesystem::path& path) {
  WriteCsv(ToTable(t), path);
}

}  // namespace grft::fit
