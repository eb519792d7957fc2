// Unit-slip plausibility of a granular force law (issue 18): a law's stress
// scale against the hydrostatic ρ g z of the medium at the stated depth.
//
// The stress scale σ is the largest body stress |(P⊥, P∥)| of the law over
// ψ ∈ [0°, 90°] (ForceLaw::BodyStress: eq13 forces over the sidewall area
// b·d, eq12 stresses as they are). Granular resistive stresses are
// K ρ g z with K of order 1-100 (the shipped tables and sets at 2-10 cm:
// K ≈ 0.9-45);
// σ/(ρ g z) above kMaxStressRatio or below kMinStressRatio is orders of
// magnitude off and named as a unit slip (mN entered as N: ~1000x). The
// viscous law (eq10) is not checked. docs/fit.md.
#pragma once

#include <optional>
#include <string>

#include <vector>

#include "grft/fit/drag_table.hpp"
#include "grft/fit/models.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {

/// What the stress is compared with.
struct Hydrostatic {
  double depth_m = 0;
  /// Bulk density [kg/m³]; unset → the typical granular range
  /// [kTypicalDensityLow, kTypicalDensityHigh] (the check then uses its
  /// least favourable end).
  std::optional<double> density_kg_m3;
  std::string density_from;  ///< "metadata density_kg_m3", "medium glass (2470 kg/m^3 x 0.6)", ...
};

inline constexpr double kTypicalDensityLow = 1500.0;   ///< kg/m³, loose glass beads, dry sand
inline constexpr double kTypicalDensityHigh = 2600.0;  ///< kg/m³, dense sand, solid quartz
inline constexpr double kMaxStressRatio = 1000.0;       ///< σ/(ρgz) above: too large
inline constexpr double kMinStressRatio = 0.01;         ///< σ/(ρgz) below: too small

/// The comparison from a drag table's metadata: `depth_m` (required; none →
/// nullopt), `density_kg_m3` (bulk), else `medium` naming glass, plastic or
/// sand/quartz (particle density × metadata `volume_fraction`, else 0.6),
/// else the typical range. @throws grft::Error for a malformed number.
std::optional<Hydrostatic> HydrostaticFromMetadata(const DragTable& table);

/// The largest body stress of the law [Pa] over ψ ∈ [0°, 90°] (NaN for eq10).
double StressScalePa(const forcelaw::ForceLaw& law);

/// "" when plausible; else one line: "forces look ~1000x too large: mN
/// entered as N? (largest stress 4.8e+06 Pa is 3300 x rho g z = 1470 Pa at
/// depth 0.1 m, density ...)". `what` names the law (a file).
std::string UnitSlipWarning(const forcelaw::ForceLaw& law, const Hydrostatic& h, const std::string& what);

/// The fitted law of an eq13 (one part; its stresses over that part's area:
/// sidewall b·d, end cap b·w from the table's rod metadata or the defaults),
/// eq11 or eq12 fit, for UnitSlipWarning; nullopt for eq10.
std::optional<forcelaw::ForceLaw> FittedLaw(FitModel model, RodPart part, const std::vector<double>& p,
                                            const DragTable& table, double cylinder_radius_m);

}  // namespace grft::fit
