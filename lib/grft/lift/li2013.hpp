// The 3D granular resistive force theory of C. Li, T. Zhang and D. I.
// Goldman, "A terradynamics of legged locomotion on granular media",
// Science 339, 1408 (2013), as a second plate law.
//
// A plate element at depth |z| with attack angle β and intrusion angle γ
// (both in [−π/2, π/2]) feels the stress per unit area
//
//   σ_z = ζ α_z^gen(β, γ) |z|,   σ_x = ζ α_x^gen(β, γ) |z|,
//
// with the generic fit (their Eq. 2 and Table S2, first-order Fourier series
// in 2β and γ)
//
//   α_z = A00 + A10 cos 2β + B11 sin(2β + γ) + B01 sin γ + B−11 sin(−2β + γ)
//   α_x = C11 cos(2β + γ) + C01 cos γ + C−11 cos(−2β + γ) + D10 sin 2β
//
// A00 = 0.206, A10 = 0.169, B11 = 0.212, B01 = 0.358, B−11 = 0.055,
// C11 = −0.124, C01 = 0.253, C−11 = 0.007, D10 = 0.088. The generic
// functions are dimensionless: their coefficients are normalised so that
// α_z(0, π/2) = A00 + A10 + B11 + B01 + B−11 = 1, so ζ [N/m³] is the
// vertical stress per depth on a horizontal plate pushed straight down, a
// one-number scale of the medium. α_x(0, ±π/2) = 0 (C11 + C01 + C−11
// multiply cos(±π/2)).
//
// Conventions (docs/lift.md): Li's α_z is up, and α_x is the horizontal
// stress opposing the horizontal motion. For the thesis's horizontal drag
// (motion along +x, γ = 0) a leading face at tangent angle α ∈ [0, π] has
// β = α for α <= π/2 and β = α − π for α > π/2 (β > 0: leading face looking
// down, where Li's generic α_z and α_x are largest, as the thesis finds
// downward-facing plates lift more). Then f_x = −ζ α_x |z|, f_z = ζ α_z |z|.
#pragma once

#include <string>

#include "grft/core/schema.hpp"
#include "grft/lift/plate_law.hpp"

namespace grft::lift {

struct Li2013Coefficients {
  double A00 = 0.206, A10 = 0.169, B11 = 0.212, B01 = 0.358, Bm11 = 0.055;
  double C11 = -0.124, C01 = 0.253, Cm11 = 0.007, D10 = 0.088;
  /// The generic coefficients of Li et al. (2013), Table S2.
  static Li2013Coefficients Generic() { return {}; }
};

struct Li2013Alpha {
  double alpha_x = 0.0;  ///< horizontal, opposing the horizontal motion (dimensionless)
  double alpha_z = 0.0;  ///< vertical, up (dimensionless)
};

/// The generic Fourier series at attack angle β and intrusion angle γ [rad],
/// both in [−π/2, π/2] (Li et al. 2013, Eq. 2). Not scaled by ζ.
Li2013Alpha Li2013Generic(double beta_rad, double gamma_rad,
                          const Li2013Coefficients& k = Li2013Coefficients::Generic());

/// β of Li et al. for the thesis's tangent angle α ∈ [0, π] (see above).
double Li2013BetaFromThesisAlpha(double alpha_rad);

/// The Li 2013 plate law as the command and the Python module set it.
struct Li2013Options {
  double zeta_N_m3 = 1e6;  ///< 1 N/cm³
  template <class A>
  void Describe(A& a) {
    a.Visit("zeta_N_m3", zeta_N_m3, schema::Doc("li2013: medium scale zeta [N/m^3]").Range(1e-9, 1e12));
  }
};

/// Li 2013 RFT for horizontal motion (γ = 0) as a plate law.
class Li2013PlateLaw final : public PlateLaw {
 public:
  /// ζ > 0 [N/m³] (1 N/cm³ = 1e6 N/m³).
  explicit Li2013PlateLaw(double zeta_N_m3,
                          Li2013Coefficients k = Li2013Coefficients::Generic());
  PlateTraction Evaluate(double alpha_rad, double depth_m) const override;
  std::vector<double> BreakpointsRad() const override;
  std::string Describe() const override;
  double zeta_N_m3() const { return zeta_; }

 private:
  double zeta_;
  Li2013Coefficients k_;
};

}  // namespace grft::lift
