// The fit as `grft fit` and the Python module's grft.fit run it: the
// options checked, an unusable fit refused with one message, the warnings a
// reader of the numbers must see (a cell orders of magnitude off the rest,
// a reduced χ² that contradicts the std columns), the eq13 base set
// checked, and the parameter set written the way the command writes it.
#pragma once

#include <string>
#include <vector>

#include "grft/fit/drag_table.hpp"
#include "grft/fit/fit.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {

/// A force cell more than 1000 times the table's median |F| (a typing or
/// unit error), as "WHERE:LINE: F_perp_N = ... is ... times the table's
/// median |F| (... N): a typing or unit error?" for the worst one; "" when
/// none (or fewer than 4 non-zero cells). `where` names the data (the file).
std::string ExtremeCell(const DragTable& table, const std::string& where);

struct CheckedFit {
  Result result;
  std::string extreme;                ///< ExtremeCell ("" when none)
  /// The extreme cell, a χ² at odds with the std columns, a stress scale
  /// orders of magnitude off ρ g z at the table's depth_m (UnitSlipWarning).
  std::vector<std::string> warnings;
};

/// Fit(table, options) with the command's refusals. @throws grft::Error for
/// invalid options, and for a fit that is not usable: "fit refused
/// (STATUS): why" (too few points, narrow angles, ...) or "fit failed
/// (NOT_CONVERGED): why", naming the extreme cell first when there is one.
CheckedFit FitChecked(const DragTable& table, const Options& options, const std::string& where);

/// An eq13 fit's base set (the other rod part): refused for a model other
/// than eq13, or (when `base` is given: call it before and after loading the
/// set) a base whose model is not eq13. `base_name` names it.
void CheckBase(const Options& options, const forcelaw::ParameterSet* base, const std::string& base_name);

/// The written set's parameters that come from the base, not the data: the
/// other part's C_S_N, C_F_N, C_L_N, gamma, and for an end-cap fit the rod
/// geometry.
std::vector<std::string> ParametersFromBase(const Options& options);

/// "fit of eq13 sidewall to DATA" (the default description of a written set).
std::string DefaultDescription(const Options& options, const std::string& data_name);

/// The set as the command writes it (a header comment, then the TOML),
/// checked to load back. @throws grft::Error naming `where` otherwise.
std::string WrittenSetToml(const forcelaw::ParameterSet& set, const std::string& where);

}  // namespace grft::fit
