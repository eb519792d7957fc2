#include "grft/forcelaw/force_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::forcelaw {

std::string NonDissipativeReason(const ForceLaw& law) {
  // Relative floor: rounding of C_F cos ψ + C_L (1 − sin ψ) at C_F = −C_L.
  double body_scale = 0, cap_scale = 0;
  for (int k = 0; k <= 360; ++k) {
    const auto b = law.BodyStress(k * 0.25 * kDeg, 1.0);
    const auto c = law.HeadCapForce(k * 0.25 * kDeg, 1.0);
    body_scale = std::max({body_scale, std::fabs(b.perp), std::fabs(b.par)});
    cap_scale = std::max({cap_scale, std::fabs(c.perp), std::fabs(c.par)});
  }
  const double tol = 1e-12 * body_scale, cap_tol = 1e-12 * cap_scale;
  for (int k = 0; k <= 360; ++k) {
    const double psi = k * 0.25 * kDeg;
    const auto b = law.BodyStress(psi, 1.0);
    const auto c = law.HeadCapForce(psi, 1.0);
    struct Part {
      const char* what;
      double value, tol;
      const char* unit;
    };
    const Part parts[] = {{"body normal stress P_perp", b.perp, tol, "Pa"},
                          {"body parallel stress P_par", b.par, tol, "Pa"},
                          {"head-cap force across the axis", c.perp, cap_tol, "N"},
                          {"head-cap force along the axis", c.par, cap_tol, "N"}};
    const Part* bad = nullptr;
    for (const Part& p : parts)
      if (!bad && p.value < -p.tol) bad = &p;
    if (!bad) continue;
    const char* what = bad->what;
    const double v = bad->value;
    const char* unit = bad->unit;
    std::string out = std::string(what) + " = " + FormatNumber(v) + " " + unit + " < 0 at psi = " +
                      FormatNumber(k * 0.25) +
                      " deg: the medium would push the body along its motion (negative "
                      "dissipation)";
    if (law.model() == Model::ROD_EQ13) {
      const bool cap = b.perp >= -tol && b.par >= -tol;
      const RodParams<double>& r = cap ? law.rod_endcap() : law.rod_sidewall();
      out += "; Eq. 13 needs C_F + C_L >= 0, [" + std::string(cap ? "endcap" : "sidewall") +
             "] has " + FormatNumber(r.C_F) + " + (" + FormatNumber(r.C_L) + ")";
    }
    return out;
  }
  return "";
}

ForceLaw ForceLaw::Rod(const RodParams<double>& sidewall, const RodParams<double>& endcap,
                       const ReferenceGeometry& geometry) {
  ForceLaw f;
  f.model_ = Model::ROD_EQ13;
  f.rod_side_ = sidewall;
  f.rod_cap_ = endcap;
  f.geometry_ = geometry;
  return f;
}

ForceLaw ForceLaw::Cylinder(const CylinderParams<double>& params, double radius_m,
                            double length_m) {
  ForceLaw f;
  f.model_ = Model::CYLINDER_EQ12;
  f.cyl_ = params;
  f.cot_gamma0_ = 1.0 / std::tan(params.gamma0);
  f.geometry_.cylinder_radius_m = radius_m;
  f.geometry_.cylinder_length_m = length_m;
  return f;
}

ForceLaw ForceLaw::Viscous(const ViscousParams<double>& params) {
  ForceLaw f;
  f.model_ = Model::VISCOUS_EQ10;
  f.visc_ = params;
  return f;
}

Components<double> ForceLaw::BodyStress(double psi, double speed) const {
  return BodyStressSC(std::sin(psi), std::cos(psi), speed);
}

Components<double> ForceLaw::BodyStressSC(double s, double c, double speed) const {
  switch (model_) {
    case Model::ROD_EQ13: {
      const auto F = RodSidewallSC(rod_side_, s, c);  // N on the b × d sidewall
      const double area = geometry_.rod_height_m * geometry_.rod_length_m;
      return {F.perp / area, F.par / area};
    }
    case Model::CYLINDER_EQ12: return CylinderSidewallStressSC(cyl_, s, c, cot_gamma0_);
    case Model::VISCOUS_EQ10: return ViscousStressSC(visc_, s, c, speed);
  }
  return {0, 0};
}

Components<double> ForceLaw::HeadCapForce(double psi, double speed) const {
  return HeadCapForceSC(std::sin(psi), std::cos(psi), speed);
}

Components<double> ForceLaw::HeadCapForceSC(double s, double c, double /*speed*/) const {
  switch (model_) {
    case Model::ROD_EQ13: return RodEndCapSC(rod_cap_, s, c);
    case Model::CYLINDER_EQ12: {
      const double r = geometry_.cylinder_radius_m;
      const double area = kPi * r * r;
      const auto P = CylinderEndCapStressSC(cyl_, s, c, cot_gamma0_);
      return {area * P.perp, area * P.par};
    }
    case Model::VISCOUS_EQ10: return {0, 0};
  }
  return {0, 0};
}

double ForceLaw::head_cap_area_m2() const {
  switch (model_) {
    case Model::ROD_EQ13: return geometry_.rod_height_m * geometry_.rod_width_m;
    case Model::CYLINDER_EQ12: return kPi * geometry_.cylinder_radius_m * geometry_.cylinder_radius_m;
    case Model::VISCOUS_EQ10: return 0.0;
  }
  return 0.0;
}

Components<double> ForceLaw::CylinderTotalForce(double psi) const {
  return CylinderTotalForceSC(std::sin(psi), std::cos(psi));
}

Components<double> ForceLaw::CylinderTotalForceSC(double s, double c) const {
  if (model_ != Model::CYLINDER_EQ12) return {0, 0};
  // Eq. 11: F⊥ᵀ = 2lr(C_S sin β₀ + C_F sin ψ) + πr² C_F sin ψ,
  //         F∥ᵀ = 2lr C_F cos ψ + πr² C_S sin β₀'  (sidewall + leading cap).
  const double r = geometry_.cylinder_radius_m, l = geometry_.cylinder_length_m;
  const double side = 2 * l * r, cap = kPi * r * r;
  const auto S = CylinderSidewallStressSC(cyl_, s, c, cot_gamma0_);
  const auto C = CylinderEndCapStressSC(cyl_, s, c, cot_gamma0_);
  return {side * S.perp + cap * C.perp, side * S.par + cap * C.par};
}

std::vector<NamedValue> ForceLaw::Parameters() const {
  switch (model_) {
    case Model::ROD_EQ13:
      return {{"sidewall.C_S_N", rod_side_.C_S}, {"sidewall.C_F_N", rod_side_.C_F},
              {"sidewall.C_L_N", rod_side_.C_L}, {"sidewall.gamma", rod_side_.gamma},
              {"endcap.C_S_N", rod_cap_.C_S},    {"endcap.C_F_N", rod_cap_.C_F},
              {"endcap.C_L_N", rod_cap_.C_L},    {"endcap.gamma", rod_cap_.gamma}};
    case Model::CYLINDER_EQ12:
      return {{"parameters.C_S_Pa", cyl_.C_S},
              {"parameters.C_F_Pa", cyl_.C_F},
              {"parameters.gamma0_deg", RadToDeg(cyl_.gamma0)}};
    case Model::VISCOUS_EQ10:
      return {{"parameters.C_N_Pa_s_per_m", visc_.C_N}, {"parameters.C_L_Pa_s_per_m", visc_.C_L}};
  }
  return {};
}

ForceLaw ForceLaw::WithParameters(const std::vector<double>& v) const {
  const std::size_t n = Parameters().size();
  if (v.size() != n) {
    throw Error("force law " + ModelToString(model_) + " has " + std::to_string(n) +
                " parameters, got " + std::to_string(v.size()));
  }
  ForceLaw f = *this;
  switch (model_) {
    case Model::ROD_EQ13:
      f.rod_side_ = {v[0], v[1], v[2], v[3]};
      f.rod_cap_ = {v[4], v[5], v[6], v[7]};
      break;
    case Model::CYLINDER_EQ12:
      f.cyl_ = {v[0], v[1], v[2] * kPi / 180.0};
      f.cot_gamma0_ = 1.0 / std::tan(f.cyl_.gamma0);
      break;
    case Model::VISCOUS_EQ10: f.visc_ = {v[0], v[1]}; break;
  }
  return f;
}

}  // namespace grft::forcelaw
