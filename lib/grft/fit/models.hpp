// The fit models: which equation of Sec. 2.3 predicts a drag table, its
// parameter vector (in the units written to parameter sets), bounds, and the
// templated forward model that Ceres differentiates with ceres::Jet.
//
// The forward model only dispatches to the templates of
// forcelaw/laws.hpp (one definition of each equation); it converts units
// (γ₀ in degrees → rad) and areas (stress → force) and nothing else.
#pragma once

#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/laws.hpp"

namespace grft::fit {

/// Which law a table is fitted to.
enum class FitModel {
  EQ10,  ///< viscous, F = A·(C_N v sin ψ, C_L v cos ψ), Eq. 10 (linear; checks the machinery)
  EQ11,  ///< cylinder totals F⊥ᵀ, F∥ᵀ (sidewall 2lr + one end cap πr²), Eq. 11 — Table 1
  EQ12,  ///< cylinder sidewall forces only, 2lr·(P⊥, P∥), Eq. 12
  EQ13,  ///< rod sidewall or end-cap forces in N, Eq. 13 — Table 2
};
inline constexpr EnumTable<FitModel, 4> kFitModelNames{{{{FitModel::EQ10, "eq10"},
                                                         {FitModel::EQ11, "eq11"},
                                                         {FitModel::EQ12, "eq12"},
                                                         {FitModel::EQ13, "eq13"}}}};
constexpr const auto& EnumNames(FitModel) { return kFitModelNames; }

/// Eq. 13 only: which surface of the rod the table measures.
enum class RodPart {
  SIDEWALL,  ///< F⊥ across, F∥ along the rod axis, on the sidewalls (Eq. 13)
  ENDCAP,    ///< one end cap: Eq. 13 with ψ → π/2 − ψ, forces in the rod frame
};
inline constexpr EnumTable<RodPart, 2> kRodPartNames{{{{RodPart::SIDEWALL, "sidewall"},
                                                       {RodPart::ENDCAP, "endcap"}}}};
constexpr const auto& EnumNames(RodPart) { return kRodPartNames; }

/// Everything the forward model needs besides the parameters.
struct ModelSetup {
  FitModel model = FitModel::EQ13;
  RodPart part = RodPart::SIDEWALL;
  double cylinder_length_m = 0.04;   ///< eq11, eq12: l
  double cylinder_radius_m = 0.0079; ///< eq11, eq12: r
  double speed_m_s = 1.0;            ///< eq10: |u|
  double area_m2 = 1.0;              ///< eq10: area the stresses act on (1 → table holds stresses)
};

/// Description of one fitted parameter.
struct ParameterInfo {
  std::string name;        ///< unit-suffixed, as in the parameter set: "C_S_N", "gamma0_deg"
  double lower;            ///< bound used in the fit
  double upper;
  bool linear;             ///< the model is linear in it (used for starting values)
};

/// The parameters of a model, in the order of the parameter vector:
///   eq13: C_S_N, C_F_N, C_L_N, gamma;  eq11/eq12: C_S_Pa, C_F_Pa, gamma0_deg;
///   eq10: C_N_Pa_s_per_m, C_L_Pa_s_per_m.
/// Bounds: C_S, C_F, C_N ≥ 0 (and ≤ the parameter-set limits), γ ∈ [1e-9, 1e4],
/// γ₀ ∈ [0.01°, 89.99°], C_L free for eq13 and ≥ 0 for eq10.
std::vector<ParameterInfo> ModelParameters(FitModel m);

/// The section of a parameter set a model's parameters go to: "sidewall" /
/// "endcap" (eq13), "parameters" (others).
std::string ParameterSection(FitModel m, RodPart part);

/// Forward model: {F⊥, F∥} [N] at angle ψ [rad] for parameter vector p.
/// Calls the force-law templates of forcelaw/laws.hpp (Eq. 10-13).
template <class T>
forcelaw::Components<T> ModelForces(const ModelSetup& s, const T* p, const T& psi) {
  switch (s.model) {
    case FitModel::EQ13: {
      const forcelaw::RodParams<T> r{p[0], p[1], p[2], p[3]};
      return s.part == RodPart::SIDEWALL ? forcelaw::RodSidewall(r, psi)  // Eq. 13
                                         : forcelaw::RodEndCap(r, psi);   // Eq. 13, ψ → π/2 − ψ
    }
    case FitModel::EQ11: {
      const forcelaw::CylinderParams<T> c{p[0], p[1], p[2] * T(kDeg)};
      return forcelaw::CylinderTotal(c, psi, s.cylinder_length_m, s.cylinder_radius_m);  // Eq. 11
    }
    case FitModel::EQ12: {
      const forcelaw::CylinderParams<T> c{p[0], p[1], p[2] * T(kDeg)};
      const forcelaw::Components<T> P = forcelaw::CylinderSidewallStress(c, psi);  // Eq. 12
      const T side(2.0 * s.cylinder_length_m * s.cylinder_radius_m);
      return {side * P.perp, side * P.par};
    }
    case FitModel::EQ10: {
      const forcelaw::ViscousParams<T> v{p[0], p[1]};
      const forcelaw::Components<T> P = forcelaw::ViscousStress(v, psi, T(s.speed_m_s));  // Eq. 10
      return {T(s.area_m2) * P.perp, T(s.area_m2) * P.par};
    }
  }
  return {T(0), T(0)};
}

}  // namespace grft::fit
