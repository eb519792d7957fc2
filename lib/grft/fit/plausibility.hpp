// Unit-slip plausibility of a fitted granular force law (issue 18): the
// check itself (stress scale against ρ g z) is forcelaw/plausibility.hpp,
// shared with the commands that read a parameter set; here the comparison
// comes from a drag table's metadata and the law from a fit's parameters.
// docs/fit.md.
#pragma once

#include <optional>
#include <string>

#include <vector>

#include "grft/fit/drag_table.hpp"
#include "grft/fit/models.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/forcelaw/plausibility.hpp"

namespace grft::fit {

using forcelaw::Hydrostatic;
using forcelaw::kMaxStressRatio;
using forcelaw::kMinStressRatio;
using forcelaw::kTypicalDensityHigh;
using forcelaw::kTypicalDensityLow;
using forcelaw::StressScalePa;
using forcelaw::UnitSlipWarning;

/// The comparison from a drag table's metadata: `depth_m` (required; none →
/// nullopt), `density_kg_m3` (bulk), else `medium` naming glass, plastic or
/// sand/quartz (particle density × metadata `volume_fraction`, else 0.6),
/// else the typical range. @throws grft::Error for a malformed number.
std::optional<Hydrostatic> HydrostaticFromMetadata(const DragTable& table);

/// The fitted law of an eq13 (one part; its stresses over that part's area:
/// sidewall b·d, end cap b·w from the table's rod metadata or the defaults),
/// eq11 or eq12 fit, for UnitSlipWarning; nullopt for eq10.
std::optional<forcelaw::ForceLaw> FittedLaw(FitModel model, RodPart part, const std::vector<double>& p,
                                            const DragTable& table, double cylinder_radius_m);

}  // namespace grft::fit
