#include "grft/fit/plausibility.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::fit {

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
}  // namespace

std::optional<Hydrostatic> HydrostaticFromMetadata(const DragTable& t) {
  if (!t.HasMeta("depth_m")) return std::nullopt;
  Hydrostatic h;
  h.depth_m = t.MetaNumberOr("depth_m", 0, 1e-6, 1e3);
  if (t.HasMeta("density_kg_m3")) {
    h.density_kg_m3 = t.MetaNumberOr("density_kg_m3", 0, 1, 1e5);
    h.density_from = "metadata density_kg_m3";
    return h;
  }
  const std::string medium = Lower(t.Meta("medium"));
  struct Known {
    const char* word;
    double particle_kg_m3;
  };
  // Particle densities (data/media/*.toml for glass and plastic).
  static const Known kKnown[] = {{"glass", 2470}, {"plastic", 1060}, {"sand", 2650}, {"quartz", 2650}};
  for (const Known& k : kKnown) {
    if (medium.find(k.word) == std::string::npos) continue;
    const double phi = t.MetaNumberOr("volume_fraction", 0.6, 0.01, 1.0);
    h.density_kg_m3 = k.particle_kg_m3 * phi;
    h.density_from = "medium " + std::string(k.word) + ": " + Num(k.particle_kg_m3) + " kg/m^3 x volume fraction " + Num(phi);
    return h;
  }
  h.density_from = "typical granular " + Num(kTypicalDensityLow) + "-" + Num(kTypicalDensityHigh) +
                   " kg/m^3 (no density_kg_m3 or known medium in the metadata)";
  return h;
}

double StressScalePa(const forcelaw::ForceLaw& law) {
  if (law.model() == forcelaw::Model::VISCOUS_EQ10) return std::nan("");
  double m = 0;
  for (int k = 0; k <= 90; ++k) {
    const auto p = law.BodyStress(k * kDeg, 0.0);
    m = std::max(m, std::hypot(p.perp, p.par));
  }
  return m;
}

std::string UnitSlipWarning(const forcelaw::ForceLaw& law, const Hydrostatic& h, const std::string& what) {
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

std::optional<forcelaw::ForceLaw> FittedLaw(FitModel model, RodPart part, const std::vector<double>& p,
                                            const DragTable& t, double cylinder_radius_m) {
  if (model == FitModel::EQ13 && p.size() == 4) {
    forcelaw::ReferenceGeometry g;
    g.rod_width_m = t.MetaNumberOr("rod_width_m", g.rod_width_m, 1e-9, 1e6);
    g.rod_height_m = t.MetaNumberOr("rod_height_m", g.rod_height_m, 1e-9, 1e6);
    g.rod_length_m = t.MetaNumberOr("rod_length_m", g.rod_length_m, 1e-9, 1e6);
    // BodyStress divides the sidewall forces by b·d; an end cap's by b·w.
    if (part == RodPart::ENDCAP) g.rod_length_m = g.rod_width_m;
    const forcelaw::RodParams<double> r{p[0], p[1], p[2], p[3]};
    return forcelaw::ForceLaw::Rod(r, r, g);
  }
  if ((model == FitModel::EQ11 || model == FitModel::EQ12) && p.size() == 3 && cylinder_radius_m > 0)
    return forcelaw::ForceLaw::Cylinder({p[0], p[1], p[2] * kDeg}, cylinder_radius_m);
  return std::nullopt;
}

}  // namespace grft::fit
