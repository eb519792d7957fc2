// Drag tables: forces measured (or simulated) on an intruder dragged at a set
// of angles ψ between its axis and its velocity.
//
// CSV (core/table.hpp) with unit-suffixed columns
//   psi_deg, F_perp_N, F_par_N            required
//   F_perp_std_N, F_par_std_N             optional, together: 1σ per point
// and `# key: value` metadata on top (source, medium, depth_m, speed_m_s,
// rod_width_m, rod_height_m, rod_length_m, cylinder_length_m,
// cylinder_radius_m, synthetic, ...). data/README.md documents the format.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/table.hpp"

namespace grft::fit {

struct DragTable {
  std::string source;  ///< file it was read from ("" when built in memory)
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<double> psi_deg;
  std::vector<double> F_perp_N;
  std::vector<double> F_par_N;
  /// Per-point standard deviations; both empty when the table has none.
  std::vector<double> F_perp_std_N;
  std::vector<double> F_par_std_N;
  /// Source line of each row (0 when built in memory).
  std::vector<int> lines;

  std::size_t size() const { return psi_deg.size(); }
  bool has_std() const { return !F_perp_std_N.empty(); }
  bool HasMeta(const std::string& key) const;
  /// "" when absent.
  std::string Meta(const std::string& key) const;
  void SetMeta(const std::string& key, const std::string& value);
  /// A metadata value as a number in [lo, hi]; fallback when absent.
  /// @throws grft::Error naming the file, the key and the range.
  double MetaNumberOr(const std::string& key, double fallback, double lo, double hi) const;
};

/// What to do with several rows at the same angle ψ (docs/fit.md).
enum class RepeatedAngles {
  /// Merge them into one row: the mean, with the standard error of the mean
  /// as its std (MergeRepeatedAngles).
  AVERAGE,
  /// Fit every row as an independent point.
  KEEP,
  /// Refuse the table, naming both lines.
  REFUSE,
};
inline constexpr EnumTable<RepeatedAngles, 3> kRepeatedAnglesNames{
    {{{RepeatedAngles::AVERAGE, "average"},
      {RepeatedAngles::KEEP, "keep"},
      {RepeatedAngles::REFUSE, "refuse"}}}};
constexpr const auto& EnumNames(RepeatedAngles) { return kRepeatedAnglesNames; }

/// Validates a parsed CSV table as a drag table. @throws grft::Error with
/// "file:line: ..." for a missing column, an angle outside [0°, 90°], a
/// duplicate angle (unless allow_repeats), a standard deviation that is not
/// > 0, a table with only one of the two std columns, or no rows. (ParseCsv
/// already rejects cells that are not finite numbers, with file:line.)
DragTable DragTableFromTable(const Table& table, bool allow_repeats = false);
/// ParseCsv + DragTableFromTable.
DragTable ParseDragTable(const std::string& csv_text, const std::string& source,
                         bool allow_repeats = false);
DragTable ReadDragTable(const std::filesystem::path& path, bool allow_repeats = false);

/// One angle at which rows were merged.
struct MergedAngle {
  double psi_deg = 0;
  int rows = 0;             ///< rows merged (≥ 2)
  std::vector<int> lines;   ///< their source lines
};

/// The first repeated angle as "file:line: column 'psi_deg': duplicate angle
/// ... (first at line ...)"; "" when every angle is distinct.
std::string FirstRepeatedAngle(const DragTable& t);

/// The table with the rows at each angle (within 1e-9 deg) merged, in the
/// order of first appearance. The merged value is the mean of the rows; its
/// std, per component:
///  - with std columns: max(s/√n, √(Σσᵢ²)/n), the scatter's standard error
///    or the propagated per-point std, whichever is larger (rows not merged
///    keep their std);
///  - without: s/√n, where s is the rows' sample std, or the pooled sample
///    std of all merged angles s_p (Σ(x−x̄)² / Σ(n−1)) where s = 0; rows not
///    merged get s_p. When s_p = 0 (every repeat identical) the table stays
///    without std columns.
/// `merged` (optional) receives the merged angles.
DragTable MergeRepeatedAngles(const DragTable& t, std::vector<MergedAngle>* merged);

/// The table as the mode wants it: AVERAGE → MergeRepeatedAngles, KEEP → as
/// it is, REFUSE → as it is. @throws grft::Error (FirstRepeatedAngle) for
/// REFUSE and a table with a repeated angle.
DragTable ApplyRepeatedAngles(const DragTable& t, RepeatedAngles mode,
                              std::vector<MergedAngle>* merged);

/// The table as CSV (std columns only when present), metadata first.
Table ToTable(const DragTable& t);
/// Writes atomically.
void WriteDragTable(const DragTable& t, const std::filesystem::path& path);

}  // namespace grft::fit
