#include "grft/fit/plausibility.hpp"

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::fit {

std::optional<Hydrostatic> HydrostaticFromMetadata(const DragTable& t) {
  if (!t.HasMeta("depth_m")) return std::nullopt;
  const double depth = t.MetaNumberOr("depth_m", 0, 1e-6, 1e3);
  std::optional<double> rho;
  if (t.HasMeta("density_kg_m3")) rho = t.MetaNumberOr("density_kg_m3", 0, 1, 1e5);
  const std::string medium = t.Meta("medium");
  double phi = 0.6;
  if (!rho && forcelaw::ParticleDensityOfMedium(medium, nullptr))
    phi = t.MetaNumberOr("volume_fraction", 0.6, 0.01, 1.0);
  return forcelaw::HydrostaticFor(depth, rho, medium, phi, "metadata");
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
