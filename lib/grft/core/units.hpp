// π, degree conversion and standard gravity: one definition for the whole
// library (SI inside, degrees only at the edges; DESIGN.md "Conventions").
#pragma once

#include <numbers>

namespace grft {

inline constexpr double kPi = std::numbers::pi;
/// Radians per degree: x_deg * kDeg is in radians.
inline constexpr double kDeg = std::numbers::pi / 180.0;
/// Standard gravity g [m/s²] (the DEM's media and the cost of transport).
inline constexpr double kStandardGravity = 9.81;

constexpr double DegToRad(double deg) { return deg * kDeg; }
/// Written (rad * 180) / π, the form the library used before this header.
constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace grft
