#include "grft/forcelaw/plausibility.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "grft/core/units.hpp"

namespace grft::forcelaw {

namespace {
constexpr double kG = 9.81;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

// The first of `keys` present in the set's provenance.
const std::string* Provenance(const ParameterSet& set, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    for (const auto& [name, value] : set.provenance)
      if (name == k) return &value;
  return nullptr;
}

// A provenance number in [lo, hi]; nullopt when absent or not such a number
// (provenance is informational: a malformed value skips the check).
std::optional<double> ProvenanceNumber(const ParameterSet& set, std::initializer_list<const char*> keys,
                                       double lo, double hi) {
  const std::string* s = Provenance(set, keys);
  if (!s) return std::nullopt;
  double v = 0;
  const char* b = s->data();
  const char* e = b + s->size();
  while (b < e && std::isspace(static_cast<unsigned char>(*b))) ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p == b || !std::isfinite(v) || v < lo || v > hi) return std::nullopt;
  return v;
}
}  // namespace

std::optional<double> ParticleDensityOfMedium(const std::string& medium, std::string* word) {
  struct Known {
    const char* word;
    double particle_kg_m3;
  };
  // Particle densities (data/media/*.toml for glass and plastic).
  static const Known kKnown[] = {{"glass", 2470}, {"plastic", 1060}, {"sand", 2650}, {"quartz", 2650}};
  const std::string m = Lower(medium);
  for (const Known& k : kKnown) {
    if (m.find(k.word) == std::string::npos) continue;
    if (word) *word = k.word;
    return k.particle_kg_m3;
  }
  return std::nullopt;
}

Hydrostatic HydrostaticFor(double depth_m, std::optional<double> density_kg_m3, const std::string& medium,
                           double volume_fraction, const std::string& source) {
  Hydrostatic h;
  h.depth_m = depth_m;
  if (density_kg_m3) {
    h.density_kg_m3 = density_kg_m3;
    h.density_from = source + " density_kg_m3";
    return h;
  }
  std::string word;
  if (const auto rho_p = ParticleDensityOfMedium(medium, &word)) {
    h.density_kg_m3 = *rho_p * volume_fraction;
    h.density_from = "medium " + word + ": " + Num(*rho_p) + " kg/m^3 x volume fraction " + Num(volume_fraction);
    return h;
  }
  h.density_from = "typical granular " + Num(kTypicalDensityLow) + "-" + Num(kTypicalDensityHigh) +
                   " kg/m^3 (no density_kg_m3 or known medium in the " + source + ")";
  return h;
}

std::optional<Hydrostatic> HydrostaticFromProvenance(const ParameterSet& set) {
  const auto depth = ProvenanceNumber(set, {"depth_m", "data_depth_m"}, 1e-6, 1e3);
  if (!depth) return std::nullopt;
  const auto rho = ProvenanceNumber(set, {"density_kg_m3", "data_density_kg_m3"}, 1, 1e5);
  const std::string* medium = Provenance(set, {"medium", "data_medium"});
  const double phi =
      ProvenanceNumber(set, {"volume_fraction", "data_volume_fraction"}, 0.01, 1.0).value_or(0.6);
  return HydrostaticFor(*depth, rho, medium ? *medium : std::string(), phi, "provenance");
}

double StressScalePa(const ForceLaw& law) {
  if (law.model() == Model::VISCOUS_EQ10) return std::nan("");
  double m = 0;
  for (int k = 0; k <= 90; ++k) {
    const auto p = law.BodyStress(k * kDeg, 0.0);
    m = std::max(m, std::hypot(p.perp, p.par));
  }
  return m;
}

std::string UnitSlipWarning(const ForceLaw& law, const Hydrostatic& h, const std::string& what) {
  const double sigma = StressScalePa(law);
  if (!std::isfinite(sigma) || !(sigma > 0) || !(h.depth_m > 0)) return "";
  const double rho_lo = h.density_kg_m3.value_or(kTypicalDensityLow);
  const double rho_hi = h.density_kg_m3.value_or(kTypicalDensityHigh);
  // The least favourable end of the density range for each direction.
  const double ratio_hi = sigma / (rho_hi * kG * h.depth_m);  // smallest ratio
  const double ratio_lo = sigma / (rho_lo * kG * h.depth_m);  // largest ratio
  double ratio = 0;
  bool large = false;
  if (ratio_hi > kMaxStressRatio) {
    ratio = ratio_hi;
    large = true;
  } else if (ratio_lo < kMinStressRatio) {
    ratio = ratio_lo;
  } else {
    return "";
  }
  // The factor off a typical ratio of 3-30, as a power of ten, and the unit
  // slip that a power of 1000 suggests.
  const double typical = 10.0;
  const int decades = static_cast<int>(std::lround(std::log10(ratio / typical)));
  const int thousands = static_cast<int>(std::lround(decades / 3.0));
  std::string slip;
  if (large && thousands == 1) slip = ": mN entered as N?";
  else if (large && thousands == 2) slip = ": uN entered as N?";
  else if (!large && thousands == -1) slip = ": kN entered as N, or N as mN?";
  else slip = ": check the units of the force columns";
  const double factor = std::pow(10.0, std::abs(decades));
  const double rgz = (large ? rho_hi : rho_lo) * kG * h.depth_m;
  std::ostringstream os;
  os << (what.empty() ? "" : what + ": ") << "forces look ~" << static_cast<long long>(factor) << "x too "
     << (large ? "large" : "small") << slip << " (largest stress " << Num(sigma) << " Pa is "
     << Num(ratio) << " x rho g z = " << Num(rgz) << " Pa at depth " << Num(h.depth_m) << " m, density "
     << (h.density_kg_m3 ? Num(*h.density_kg_m3) + " kg/m^3 from " + h.density_from : h.density_from)
     << "; granular stresses are 1-100 x rho g z)";
  return os.str();
}

std::string ParameterSetUnitSlipWarning(const ParameterSet& set, const std::string& what) {
  const auto h = HydrostaticFromProvenance(set);
  return h ? UnitSlipWarning(set.law, *h, what) : "";
}

}  // namespace grft::forcelaw
