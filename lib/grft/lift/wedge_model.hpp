// The Coulomb wedge force-balance model of the normal stress on a plate
// dragged horizontally through grains (thesis Sec. 4.5, Fig. 47).
//
// Grains in front of the plate flow upward in a band A bounded below by a
// slip plane at angle ψ̄ to the horizontal; the band's weight is
// W = c sin α (Fig. 47C; W = ρ_e g l A). Friction inside the medium is
// tan γ (γ: angle of repose), on the plate μ_peff(α) = tan β(α) (Fig. 44B).
// Neglecting the force on the top of the band (F_t), the force balance gives
//
//  (P)  α >= α_vp:  σ(α) = (W / l w) cos β sin(ψ̄+γ) / sin(α − β − ψ̄ − γ)
//  (VP) α <  α_vp:  σ(α) = (W / l w) cos β sin(ψ̄+γ) / sin(α_vp − β′ − ψ̄ − γ)
//                          · sin(α_vp − β′ − γ) / sin(α − β − γ),
//       β′ = β(α_vp): the band now rests on a virtual plane through the top
//       of the plate at α_vp, and the wedge between plate, virtual plane and
//       a horizontal bottom carries its thrust to the plate.
//
// (Both follow from Lami's theorem on three forces: docs/lift.md derives
// them.) The two regimes join continuously at α = α_vp. Each sine is the
// sine of an angle between two forces, which must lie in (0, π) for the
// forces to be compressive; where one leaves that interval the model has no
// solution (σ → ∞ or < 0) and Evaluate reports which one, instead of
// returning a number.
//
// Thesis defaults (Sec. 4.5): c = 5.7 N, ψ̄ = 44°, γ = 13°, α_vp = 97°,
// ρ_e = 1.53 g/cm³, for the DEM plate of l = 31.3 PD by w = 7.94 PD at a
// depth of 12.5 PD (Sec. 4.4), PD = 0.32 cm: l = 0.1002 m, w = 0.0254 m,
// depth 0.04 m. Approximation: quasi-static, planar flow boundaries,
// constant ψ̄ and α_vp, W = c sin α.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/units.hpp"
#include "grft/lift/monotone_cubic.hpp"
#include "grft/lift/plate_law.hpp"

namespace grft::lift {

/// The effective plate friction μ_peff(α) = τ/σ = tan β(α) (Fig. 44B), as a
/// monotone cubic in α [rad].
class FrictionProfile {
 public:
  /// The documented default shaped as Fig. 44B describes: −μ_pi at α = 0,
  /// zero at 60°, +μ_pi from 135° to 180°, Steffen-interpolated between
  /// these knots (monotone, no overshoot). μ_pi = 0.27 is the thesis's DEM
  /// particle-intruder friction (Sec. 4.2).
  static FrictionProfile Default(double mu_pi = 0.27);
  /// μ = τ/σ from a plate table (rows with σ > 0 only).
  /// @throws grft::Error when fewer than 2 rows have σ > 0.
  static FrictionProfile FromTable(const PlateTable& table);
  /// Any knots (α in rad, increasing within [0, π]).
  FrictionProfile(std::vector<double> alpha_rad, std::vector<double> mu, std::string description);

  /// μ_peff at α; held at the end values outside the knots.
  template <class T>
  T Mu(const T& alpha_rad) const {
    const double a = ScalarValue(alpha_rad);
    if (a <= spline_.x_min()) return T(spline_.values().front());
    if (a >= spline_.x_max()) return T(spline_.values().back());
    return spline_(alpha_rad);
  }
  template <class T>
  T Beta(const T& alpha_rad) const {
    using std::atan;
    return atan(Mu(alpha_rad));
  }
  const std::string& description() const { return description_; }
  const std::vector<double>& knots() const { return spline_.knots(); }

 private:
  FrictionProfile() = default;
  MonotoneCubic spline_;
  std::string description_;
};

struct WedgeParameters {
  double c_N = 5.7;                                      ///< W = c sin α (Fig. 47C)
  double psi_bar_rad = 44.0 * kPi / 180.0;  ///< slip-plane angle ψ̄
  double gamma_rad = 13.0 * kPi / 180.0;    ///< internal friction (repose) angle γ
  double alpha_vp_rad = 97.0 * kPi / 180.0; ///< regime boundary α_vp
  double plate_length_m = 31.3 * 0.0032;  ///< l, along the plate's long axis
  double plate_width_m = 7.94 * 0.0032;   ///< w, across (the plate's height)
  double effective_density_kg_m3 = 1530;  ///< ρ_e: W = ρ_e g l A gives the flow area A
  double reference_depth_m = 12.5 * 0.0032;  ///< depth of the plate centre for W = c sin α

  /// c in (0, 1e6] N, ψ̄ in (0°, 90°), γ in (0°, 90°), α_vp in (0°, 180°),
  /// l, w, depth in (0, 100] m, ρ_e in (0, 1e5].
  bool IsValid(std::string* error) const;
  double plate_area_m2() const { return plate_length_m * plate_width_m; }
};

/// The wedge model at the edges (the command's flags, the Python module):
/// angles in degrees and the default friction profile's plateau μ_pi, with
/// the thesis's values (Sec. 4.5) as defaults. Parameters() is the model's
/// own WedgeParameters (angles in rad).
struct WedgeModelOptions {
  double c_N = 5.7;
  double psi_deg = 44;
  double gamma_deg = 13;
  double alpha_vp_deg = 97;
  double mu_pi = 0.27;
  double plate_length_m = 31.3 * 0.0032;
  double plate_width_m = 7.94 * 0.0032;
  double depth_m = 0.04;

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("c_N", c_N, Doc("wedge model: W = c sin(alpha) [N]").Range(0, 1e6));
    a.Visit("psi_deg", psi_deg, Doc("wedge model: slip-plane angle psi_bar [deg]").Range(0, 90));
    a.Visit("gamma_deg", gamma_deg, Doc("wedge model: internal friction angle gamma [deg]").Range(0, 90));
    a.Visit("alpha_vp_deg", alpha_vp_deg, Doc("wedge model: regime boundary alpha_vp [deg]").Range(0, 180));
    a.Visit("mu_pi", mu_pi, Doc("wedge model: |mu_peff| plateau of the default profile").Range(0, 2));
    a.Visit("plate_length_m", plate_length_m, Doc("wedge model: plate length l [m]").Range(0, 100));
    a.Visit("plate_width_m", plate_width_m, Doc("wedge model: plate width w [m]").Range(0, 100));
    a.Visit("depth_m", depth_m, Doc("wedge model: depth where W = c sin(alpha) holds [m]").Range(0, 100));
  }
  /// psi_deg · kDeg etc.; ρ_e keeps its default.
  WedgeParameters Parameters() const;
};

enum class WedgeRegime { PLATE, VIRTUAL_PLANE };
inline constexpr EnumTable<WedgeRegime, 2> kWedgeRegimeNames{
    {{{WedgeRegime::PLATE, "P"}, {WedgeRegime::VIRTUAL_PLANE, "VP"}}}};
constexpr const auto& EnumNames(WedgeRegime) { return kWedgeRegimeNames; }

enum class WedgeStatus {
  OK,
  BAND_SINGULAR,           ///< (P): α − β − ψ̄ − γ outside (0°, 180°)
  VIRTUAL_PLANE_SINGULAR,  ///< (VP): α_vp − β′ − ψ̄ − γ or α_vp − β′ − γ outside (0°, 180°)
  WEDGE_SINGULAR,          ///< (VP): α − β − γ outside (0°, 180°)
  ALPHA_OUT_OF_RANGE,      ///< α outside [0°, 180°]
};
inline constexpr EnumTable<WedgeStatus, 5> kWedgeStatusNames{
    {{{WedgeStatus::OK, "ok"},
      {WedgeStatus::BAND_SINGULAR, "band_singular"},
      {WedgeStatus::VIRTUAL_PLANE_SINGULAR, "virtual_plane_singular"},
      {WedgeStatus::WEDGE_SINGULAR, "wedge_singular"},
      {WedgeStatus::ALPHA_OUT_OF_RANGE, "alpha_out_of_range"}}}};
constexpr const auto& EnumNames(WedgeStatus) { return kWedgeStatusNames; }

namespace internal {
inline bool InOpenHalfTurn(double angle_rad) { return angle_rad > 0.0 && angle_rad < kPi; }
}  // namespace internal

/// σ(α) of the wedge model [Pa] at the parameters' reference depth, templated
/// so Ceres can differentiate it (wedge_fit.hpp). Returns the status; *sigma
/// is set only when OK. `plate_area_m2` = l w.
template <class T>
WedgeStatus WedgeSigma(const T& alpha, const T& c_N, const T& psi, const T& gam, const T& alpha_vp,
                       const FrictionProfile& mu, double plate_area_m2, T* sigma,
                       WedgeRegime* regime = nullptr) {
  using std::cos;
  using std::sin;
  const double a = ScalarValue(alpha);
  if (!(a >= -1e-12 && a <= kPi + 1e-12)) return WedgeStatus::ALPHA_OUT_OF_RANGE;
  const T beta = mu.Beta(alpha);
  const T weight_stress = c_N * sin(alpha) / plate_area_m2;  // W / (l w), W = c sin α
  const T band = sin(psi + gam);
  if (ScalarValue(alpha) >= ScalarValue(alpha_vp)) {
    // Regime (P): force balance on the band bounded by the plate.
    const T d = alpha - beta - psi - gam;
    if (!internal::InOpenHalfTurn(ScalarValue(d))) return WedgeStatus::BAND_SINGULAR;
    *sigma = weight_stress * cos(beta) * band / sin(d);
    if (regime) *regime = WedgeRegime::PLATE;
    return WedgeStatus::OK;
  }
  // Regime (VP): band on the virtual plane at α_vp (β′ = β(α_vp)), then the
  // wedge between plate, virtual plane and a horizontal bottom.
  const T beta_vp = mu.Beta(alpha_vp);
  const T d_vp = alpha_vp - beta_vp - psi - gam;
  const T n_vp = alpha_vp - beta_vp - gam;
  if (!internal::InOpenHalfTurn(ScalarValue(d_vp)) || !internal::InOpenHalfTurn(ScalarValue(n_vp)))
    return WedgeStatus::VIRTUAL_PLANE_SINGULAR;
  const T d_w = alpha - beta - gam;
  if (!internal::InOpenHalfTurn(ScalarValue(d_w))) return WedgeStatus::WEDGE_SINGULAR;
  *sigma = weight_stress * cos(beta) * band / sin(d_vp) * sin(n_vp) / sin(d_w);
  if (regime) *regime = WedgeRegime::VIRTUAL_PLANE;
  return WedgeStatus::OK;
}

/// One evaluation of the model at the reference depth.
struct WedgeEvaluation {
  WedgeStatus status = WedgeStatus::OK;
  WedgeRegime regime = WedgeRegime::PLATE;
  std::string message;  ///< empty when OK
  double sigma_Pa = std::nan("");
  double tau_Pa = std::nan("");    ///< μ_peff(α) σ
  double beta_rad = std::nan("");  ///< atan μ_peff(α)
  double weight_N = std::nan("");  ///< W = c sin α
  double flow_area_m2 = std::nan("");  ///< A = W / (ρ_e g l)
  bool ok() const { return status == WedgeStatus::OK; }
};

class WedgeModel {
 public:
  explicit WedgeModel(WedgeParameters p = {}, FrictionProfile mu = FrictionProfile::Default());
  WedgeEvaluation Evaluate(double alpha_rad) const;
  const WedgeParameters& parameters() const { return p_; }
  const FrictionProfile& friction() const { return mu_; }
  /// The sub-intervals of [0, π] where the model is valid, found by sampling
  /// `samples` points and bisecting each status change to 1e-10 rad.
  std::vector<std::pair<double, double>> ValidIntervals(int samples = 721) const;

 private:
  WedgeParameters p_;
  FrictionProfile mu_;
};

/// The wedge model as a plate law: σ(α) and τ = μ_peff σ at the reference
/// depth, scaled linearly by depth / reference depth (Sec. 4.4, 4.5: "the
/// model assumes the up-flow area A(W) increases with depth").
class WedgePlateLaw final : public PlateLaw {
 public:
  explicit WedgePlateLaw(WedgeModel model) : model_(std::move(model)) {}
  PlateTraction Evaluate(double alpha_rad, double depth_m) const override;
  std::vector<double> BreakpointsRad() const override;
  std::string Describe() const override;
  const WedgeModel& model() const { return model_; }

 private:
  WedgeModel model_;
};

}  // namespace grft::lift
