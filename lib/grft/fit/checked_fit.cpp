#include "grft/fit/checked_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "grft/core/error.hpp"
#include "grft/fit/plausibility.hpp"

namespace grft::fit {

std::string ExtremeCell(const DragTable& table, const std::string& where) {
  std::string extreme;
  std::vector<double> mags;
  for (std::size_t i = 0; i < table.size(); ++i)
    for (double v : {table.F_perp_N[i], table.F_par_N[i]})
      if (v != 0) mags.push_back(std::fabs(v));
  if (mags.size() < 4) return extreme;
  std::vector<double> sorted = mags;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  double worst = 0;
  for (std::size_t i = 0; i < table.size(); ++i)
    for (auto [v, col] : {std::pair{table.F_perp_N[i], "F_perp_N"}, {table.F_par_N[i], "F_par_N"}})
      if (std::fabs(v) / median > std::max(worst, 1e3)) {
        worst = std::fabs(v) / median;
        std::ostringstream e;
        e.precision(3);
        e << where << ":" << (i < table.lines.size() ? table.lines[i] : 0) << ": " << col << " = " << v << " is "
          << worst << " times the table's median |F| (" << median << " N): a typing or unit error?";
        extreme = e.str();
      }
  return extreme;
}

CheckedFit FitChecked(const DragTable& table, const Options& o, const std::string& where) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  CheckedFit c;
  c.extreme = ExtremeCell(table, where);
  c.result = Fit(table, o);
  const Result& r = c.result;
  if (!r.IsUsable()) {
    const bool refused = r.status != Status::NOT_CONVERGED;
    throw Error(std::string(refused ? "fit refused (" : "fit failed (") + std::string(EnumName(r.status)) +
                "): " + (c.extreme.empty() ? r.message : c.extreme + " (check that cell first)"));
  }
  if (!c.extreme.empty()) c.warnings.push_back(c.extreme);
  if (r.covariance_scaling_used == CovarianceScaling::ABSOLUTE && std::isfinite(r.reduced_chi2) &&
      (r.reduced_chi2 > 3.0 || r.reduced_chi2 < 1.0 / 3.0)) {
    std::ostringstream w;
    w.precision(3);
    w << "reduced chi2 = " << r.reduced_chi2 << " with absolute covariance scaling: the std columns "
      << (r.reduced_chi2 > 1 ? "understate" : "overstate") << " the scatter about the fit; "
      << "--covariance-scaling residual would give standard errors " << std::sqrt(r.reduced_chi2)
      << "x these";
    c.warnings.push_back(w.str());
  }
  // Forces in mN under _N headers (issue 18): the fitted stress scale
  // against rho g z at the table's depth (fit/plausibility.hpp).
  // A malformed depth or density is informational metadata: the fit
  // stands, the check is skipped with a warning that says why.
  std::optional<Hydrostatic> hydro;
  try {
    hydro = HydrostaticFromMetadata(table);
  } catch (const Error& e) {
    c.warnings.push_back(std::string(e.what()) + " (unit-slip check skipped)");
  }
  if (const auto& h = hydro) {
    const auto law = FittedLaw(o.model, o.part, r.Values(), table, r.options.cylinder_radius_m.value_or(0));
    if (law) {
      const std::string w = UnitSlipWarning(*law, *h, where);
      if (!w.empty()) c.warnings.push_back(w);
    }
  }
  return c;
}

void CheckBase(const Options& o, const forcelaw::ParameterSet* base, const std::string& base_name) {
  if (o.model != FitModel::EQ13)
    throw Error("--base is only used with --model eq13 (it supplies the other rod part)");
  if (base && base->law.model() != forcelaw::Model::ROD_EQ13)
    throw Error("--base " + base_name + ": model " + forcelaw::ModelToString(base->law.model()) +
                ", an eq13 set is needed");
}

std::vector<std::string> ParametersFromBase(const Options& o) {
  std::vector<std::string> out;
  const bool endcap = o.part == RodPart::ENDCAP;
  const std::string other = endcap ? "sidewall" : "endcap";
  for (const char* k : {"C_S_N", "C_F_N", "C_L_N", "gamma"}) out.push_back(other + "." + k);
  if (endcap)
    for (const char* k : {"rod_width_m", "rod_height_m", "rod_length_m"}) out.push_back(std::string("geometry.") + k);
  return out;
}

std::string DefaultDescription(const Options& o, const std::string& data_name) {
  return "fit of " + std::string(EnumName(o.model)) +
         (o.model == FitModel::EQ13 ? " " + std::string(EnumName(o.part)) : "") + " to " + data_name;
}

std::string WrittenSetToml(const forcelaw::ParameterSet& set, const std::string& where) {
  const std::string toml = "# Written by grft fit; see [provenance].\n" + forcelaw::ToToml(set);
  forcelaw::ParseParameterSet(toml, where);  // never write a set that would not load
  return toml;
}

}  // namespace grft::fit
