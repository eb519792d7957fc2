// grft::forcelaw::ForceLaw: one element force law with its reference
// geometry, as RFT consumes it: body stresses P⊥(ψ), P∥(ψ) per unit area of
// the body's longitudinal section, and forces on the head cap.
#pragma once

#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/forcelaw/laws.hpp"

namespace grft::forcelaw {

enum class Model {
  ROD_EQ13,       ///< Eq. 13, Table 2 (3 mm glass, 6 mm plastic; DEM)
  CYLINDER_EQ12,  ///< Eq. 11-12, Table 1 (0.3 mm glass; experiment)
  VISCOUS_EQ10,   ///< Eq. 10, low-Re fluid
};

/// The `model` key of a parameter set: "eq13" | "eq12" | "eq10".
inline constexpr EnumTable<Model, 3> kModelNames{{{{Model::ROD_EQ13, "eq13"},
                                                   {Model::CYLINDER_EQ12, "eq12"},
                                                   {Model::VISCOUS_EQ10, "eq10"}}}};
constexpr const auto& EnumNames(Model) { return kModelNames; }
/// EnumName(m) as a std::string (kept for its many callers in messages).
inline std::string ModelToString(Model m) { return std::string(EnumName(m)); }

/// The geometry the law's forces refer to (Table 2: a square rod; Table 1: a
/// cylinder of radius r).
struct ReferenceGeometry {
  double rod_width_m = 0.016;   ///< eq13: rod width (in the plane of motion)
  double rod_height_m = 0.016;  ///< eq13: rod height b (sidewall area b·d)
  double rod_length_m = 0.04;   ///< eq13: rod length d
  double cylinder_radius_m = 0.0079;  ///< eq12: r (body height 2r, cap πr²)
  /// eq12: length l of the measured cylinder whose total forces Eq. 11
  /// fits (4 cm: Fig. 8, Fig. 20); only the `cylinder` head readings use it.
  double cylinder_length_m = 0.04;
};

/// A named scalar parameter, e.g. {"sidewall.C_S_N", 5.57}.
struct NamedValue {
  std::string name;
  double value;
};

class ForceLaw {
 public:
  /// Eq. 13 with sidewall and end-cap parameter sets, forces in N on the
  /// reference rod.
  static ForceLaw Rod(const RodParams<double>& sidewall, const RodParams<double>& endcap,
                      const ReferenceGeometry& geometry);
  /// Eq. 12 (body) and the end-cap terms of Eq. 11 (head disk of area πr²);
  /// `length_m` is the measured cylinder's l of Eq. 11 (CylinderTotalForce).
  static ForceLaw Cylinder(const CylinderParams<double>& params, double radius_m,
                           double length_m = 0.04);
  /// Eq. 10. Has no head-cap forces.
  static ForceLaw Viscous(const ViscousParams<double>& params);

  Model model() const { return model_; }
  const ReferenceGeometry& geometry() const { return geometry_; }
  const RodParams<double>& rod_sidewall() const { return rod_side_; }
  const RodParams<double>& rod_endcap() const { return rod_cap_; }
  const CylinderParams<double>& cylinder() const { return cyl_; }
  const ViscousParams<double>& viscous() const { return visc_; }

  /// Body stresses {P⊥, P∥} [Pa] at angle ψ [rad]; `speed_m_s` matters only
  /// for the viscous law. For eq13, P = F/(b·d) (Sec. 2.3.2, Table 2).
  Components<double> BodyStress(double psi, double speed_m_s) const;
  /// The same from sin ψ and cos ψ (no trigonometric calls; the RFT loop).
  Components<double> BodyStressSC(double sin_psi, double cos_psi, double speed_m_s) const;

  bool has_head_cap() const { return model_ != Model::VISCOUS_EQ10; }
  /// Area of the head cap that HeadCapForce refers to [m²]: eq13 the rod's
  /// end b × w, eq12 the disk πr², eq10 0.
  double head_cap_area_m2() const;

  /// Head-cap forces [N]: `perp` across the body axis, `par` along it, for
  /// the cap of the reference geometry (eq13: the b × b rod end; eq12: a disk
  /// of radius r). Zero for the viscous law.
  Components<double> HeadCapForce(double psi, double speed_m_s) const;
  Components<double> HeadCapForceSC(double sin_psi, double cos_psi, double speed_m_s) const;

  /// eq12 only: whether CylinderTotalForce applies.
  bool has_cylinder_total() const { return model_ == Model::CYLINDER_EQ12; }
  /// Eq. 11: the total forces {F⊥ᵀ, F∥ᵀ} [N] on the whole measured cylinder
  /// (sidewall 2lr plus the leading end cap πr², l = cylinder_length_m), in
  /// the cylinder's frame as HeadCapForce. The `cylinder` head readings
  /// (rft::HeadModel) use it as the head's drag. {0, 0} for eq13 and eq10.
  Components<double> CylinderTotalForce(double psi) const;
  Components<double> CylinderTotalForceSC(double sin_psi, double cos_psi) const;

  /// Parameters as a flat list with unit-suffixed names, in a fixed order
  /// (used by covariance propagation and fitting).
  std::vector<NamedValue> Parameters() const;
  /// A copy with parameters replaced (same order and size as Parameters()).
  /// @throws grft::Error on a size mismatch.
  ForceLaw WithParameters(const std::vector<double>& values) const;

 private:
  Model model_ = Model::ROD_EQ13;
  ReferenceGeometry geometry_{};
  RodParams<double> rod_side_{0, 0, 0, 0};
  RodParams<double> rod_cap_{0, 0, 0, 0};
  CylinderParams<double> cyl_{0, 0, 0.1};
  ViscousParams<double> visc_{0, 0};
  double cot_gamma0_ = 0.0;  // cached cot γ₀ of the cylinder law
};

/// Why a law is not dissipative, or "" when it is. Granular and viscous
/// resistance oppose the motion (Sec. 2.3): every element force of Eq. 10-13
/// is applied against the velocity components (rft/cycle_averaged.hpp), so
/// the power −f·u = h ds (P⊥|u_n| + P∥|u_t|) a point dissipates is >= 0 for
/// every motion exactly when P⊥(ψ), P∥(ψ) and the head-cap forces are >= 0
/// for all ψ ∈ [0, π/2]. A law with a negative component makes the medium
/// push a body along its own motion: a time-resolved swimmer then reports
/// negative actuator power and cost of transport (issue 18, docs/swim.md).
/// For eq13 the condition is C_F + C_L >= 0 on each part (C_S, γ >= 0;
/// cos ψ >= 1 − sin ψ). Checked on ψ every 0.25° and at unit speed; the
/// reason names the part, the component, its value and ψ.
std::string NonDissipativeReason(const ForceLaw& law);

}  // namespace grft::forcelaw
