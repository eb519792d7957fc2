// Unit-slip plausibility of a granular force law (issue 18): a law's stress
// scale against the hydrostatic ρ g z of the medium at the stated depth.
// Shared by `grft fit` (a fitted law against its drag table's metadata,
// fit/plausibility.hpp) and by every command that reads a parameter set
// (predict, sweep, swim, optimize: the set's [provenance] depth).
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

#include "grft/forcelaw/force_law.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::forcelaw {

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

/// The particle density [kg/m³] of a medium named in free text (glass 2470,
/// plastic 1060, sand or quartz 2650; data/media/*.toml), and the word
/// matched in *word; nullopt when none is named.
std::optional<double> ParticleDensityOfMedium(const std::string& medium, std::string* word);

/// The bulk density from a medium's free-text name and a volume fraction
/// (default 0.6), else the typical range; `source` names where the values
/// came from in density_from ("metadata", "provenance").
Hydrostatic HydrostaticFor(double depth_m, std::optional<double> density_kg_m3, const std::string& medium,
                           double volume_fraction, const std::string& source);

/// The comparison a parameter set states in its [provenance]: `depth_m`
/// (or `data_depth_m`, which `grft fit` copies from its table), with
/// `density_kg_m3` / `data_density_kg_m3`, `medium` / `data_medium` and
/// `volume_fraction` / `data_volume_fraction`; nullopt when no depth is
/// stated (none of the shipped sets in fits/ states one) or it is not a
/// number in (0, 1000] m.
std::optional<Hydrostatic> HydrostaticFromProvenance(const ParameterSet& set);

/// The largest body stress of the law [Pa] over ψ ∈ [0°, 90°] (NaN for eq10).
double StressScalePa(const ForceLaw& law);

/// "" when plausible; else one line: "forces look ~1000x too large: mN
/// entered as N? (largest stress 4.8e+06 Pa is 3300 x rho g z = 1470 Pa at
/// depth 0.1 m, density ...)". `what` names the law (a file).
std::string UnitSlipWarning(const ForceLaw& law, const Hydrostatic& h, const std::string& what);

/// UnitSlipWarning for a parameter set read by a command, against the depth
/// its provenance states; "" when it states none or the law is plausible.
std::string ParameterSetUnitSlipWarning(const ParameterSet& set, const std::string& what);

}  // namespace grft::forcelaw
