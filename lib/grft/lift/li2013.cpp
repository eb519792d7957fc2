#include "grft/lift/li2013.hpp"

#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

Li2013Alpha Li2013Generic(double beta, double gamma, const Li2013Coefficients& k) {
  // Li, Zhang & Goldman (2013), Eq. 2 with the generic coefficients.
  Li2013Alpha a;
  a.alpha_z = k.A00 + k.A10 * std::cos(2 * beta) + k.B11 * std::sin(2 * beta + gamma) +
              k.B01 * std::sin(gamma) + k.Bm11 * std::sin(-2 * beta + gamma);
  a.alpha_x = k.C11 * std::cos(2 * beta + gamma) + k.C01 * std::cos(gamma) +
              k.Cm11 * std::cos(-2 * beta + gamma) + k.D10 * std::sin(2 * beta);
  return a;
}

double Li2013BetaFromThesisAlpha(double alpha_rad) {
  return alpha_rad <= kPi / 2 ? alpha_rad : alpha_rad - kPi;
}

Li2013PlateLaw::Li2013PlateLaw(double zeta_N_m3, Li2013Coefficients k) : zeta_(zeta_N_m3), k_(k) {
  if (!(zeta_N_m3 > 0 && zeta_N_m3 <= 1e12))
    throw Error("li2013 zeta_N_m3 = " + FormatNumber(zeta_N_m3) + " is outside (0, 1e12] N/m^3");
}

PlateTraction Li2013PlateLaw::Evaluate(double alpha_rad, double depth_m) const {
  PlateTraction r;
  if (!(alpha_rad >= -1e-12 && alpha_rad <= kPi + 1e-12)) {
    r.ok = false;
    r.message = "alpha = " + FormatNumber(RadToDeg(alpha_rad)) +
                " deg is outside [0, 180] deg";
    return r;
  }
  const Li2013Alpha a = Li2013Generic(Li2013BetaFromThesisAlpha(alpha_rad), 0.0, k_);
  r.f.fx_Pa = -zeta_ * a.alpha_x * depth_m;
  r.f.fz_Pa = zeta_ * a.alpha_z * depth_m;
  ResolveToPlate(alpha_rad, r.f, &r.sigma_Pa, &r.tau_Pa);
  return r;
}

std::vector<double> Li2013PlateLaw::BreakpointsRad() const { return {kPi / 2}; }

std::string Li2013PlateLaw::Describe() const {
  std::ostringstream os;
  os << "Li, Zhang & Goldman (2013) 3D RFT, generic coefficients, zeta = " << zeta_
     << " N/m^3, horizontal motion (gamma = 0)";
  return os.str();
}

}  // namespace grft::lift
