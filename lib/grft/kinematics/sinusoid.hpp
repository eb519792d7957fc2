// The traveling sinusoid of the thesis (Eq. 1-4) and a body of fixed arc
// length carrying ξ periods of it.
//
// Conventions (docs/models.md): the body moves in +x, the wave travels in -x
// relative to the body; a = 2πA/λ is the maximum slope; the wave phase is
// φ = 2π(x + v_w t)/λ.
#pragma once

namespace grft::kinematics {

/// The range of the amplitude ratio A/λ accepted by every model and
/// command (the cycle-averaged waveform, the time-resolved bodies, the
/// gait bounds, the flags): [0, 10]. Beyond A/λ ~ 1 a body is a tight zigzag
/// (Λ/λ ≈ 4A/λ); the upper end only keeps inputs finite. The robot body
/// reaches less (SerpenoidMaxAmplitudeRatio, body_shape.hpp).
inline constexpr double kMinAmplitudeRatio = 0.0;
inline constexpr double kMaxAmplitudeRatio = 10.0;

/// A traveling sinusoid y = A sin(2π(x + v_w t)/λ) (Eq. 1).
struct TravelingWave {
  double amplitude_m = 0.0;     ///< A
  double wavelength_m = 1.0;    ///< λ
  double wave_speed_m_s = 1.0;  ///< v_w = f λ

  /// Eq. 1: lateral displacement y(x, t) [m].
  double Displacement(double x_m, double t_s) const;
  /// Eq. 2: v_y = dy/dt [m/s] at fixed x.
  double LateralVelocity(double x_m, double t_s) const;
  /// Eq. 3: tan θ = dy/dx.
  double Slope(double x_m, double t_s) const;
  /// Eq. 4 in vector form: the angle ψ ∈ [0, π/2] between the element axis
  /// and its velocity (v_x, v_y) relative to the medium, for a body moving
  /// at v_x [m/s] with elements at fixed body x (the thesis's kinematics).
  double AttackAngle(double x_m, double t_s, double v_x_m_s) const;
};

/// Maximum slope a = 2πA/λ for an amplitude ratio A/λ.
double MaxSlope(double amplitude_ratio);

/// Arc length of one wavelength divided by the wavelength, Λ/λ, for
/// amplitude ratio A/λ, in closed form through the complete elliptic
/// integral of the second kind (GSL):
///   Λ/λ = (2/π) √(1+a²) E(m),  m = a²/(1+a²),  a = 2πA/λ.
double ArcLengthPerWavelength(double amplitude_ratio);

/// The same by adaptive quadrature of √(1 + a² cos² φ) (independent check).
double ArcLengthPerWavelengthByQuadrature(double amplitude_ratio);

/// Wavelength λ [m] of a body of arc length L [m] carrying ξ periods at
/// amplitude ratio A/λ: λ = L / (ξ Λ/λ).
/// @throws grft::Error for L <= 0, ξ <= 0 or A/λ outside
/// [kMinAmplitudeRatio, kMaxAmplitudeRatio].
double WavelengthForBody(double body_length_m, double periods, double amplitude_ratio);

}  // namespace grft::kinematics
