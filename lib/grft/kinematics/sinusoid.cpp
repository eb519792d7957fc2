#include "grft/kinematics/sinusoid.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_ellint.h>

#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/units.hpp"

namespace grft::kinematics {


double TravelingWave::Displacement(double x, double t) const {
  return amplitude_m * std::sin(2 * kPi / wavelength_m * (x + wave_speed_m_s * t));  // Eq. 1
}

double TravelingWave::LateralVelocity(double x, double t) const {
  return 2 * amplitude_m * kPi * wave_speed_m_s / wavelength_m *
         std::cos(2 * kPi / wavelength_m * (x + wave_speed_m_s * t));  // Eq. 2
}

double TravelingWave::Slope(double x, double t) const {
  return 2 * amplitude_m * kPi / wavelength_m *
         std::cos(2 * kPi / wavelength_m * (x + wave_speed_m_s * t));  // Eq. 3
}

double TravelingWave::AttackAngle(double x, double t, double v_x) const {
  // Eq. 4, ψ = arctan(v_y/v_x) − θ, written as the unsigned angle between
  // the unit tangent t̂ = (cos θ, sin θ) and u = (v_x, v_y).
  const double theta = std::atan(Slope(x, t));
  const double vy = LateralVelocity(x, t);
  const double ut = v_x * std::cos(theta) + vy * std::sin(theta);
  const double un = -v_x * std::sin(theta) + vy * std::cos(theta);
  return std::atan2(std::fabs(un), std::fabs(ut));
}

double MaxSlope(double amplitude_ratio) { return 2 * kPi * amplitude_ratio; }

double ArcLengthPerWavelength(double q) {
  RequireInRange(q, kMinAmplitudeRatio, kMaxAmplitudeRatio, "amplitude_ratio");
  const double a = MaxSlope(q);
  const double k = a / std::sqrt(1 + a * a);  // modulus, k² = m
  return 2 / kPi * std::sqrt(1 + a * a) * gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);
}

double ArcLengthPerWavelengthByQuadrature(double q) {
  RequireInRange(q, kMinAmplitudeRatio, kMaxAmplitudeRatio, "amplitude_ratio");
  const double a = MaxSlope(q);
  auto r = IntegrateAdaptive(
      [a](double phi) { return std::sqrt(1 + a * a * std::cos(phi) * std::cos(phi)); }, 0.0,
      2 * kPi, 1e-14, 1e-13);
  return r.value / (2 * kPi);
}

double WavelengthForBody(double L, double xi, double q) {
  RequireInRange(L, 1e-9, 1e3, "body_length_m");
  RequireInRange(xi, 1e-6, 1e3, "periods");
  return L / (xi * ArcLengthPerWavelength(q));
}

}  // namespace grft::kinematics
