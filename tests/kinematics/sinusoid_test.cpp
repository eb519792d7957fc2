#include "grft/kinematics/sinusoid.hpp"
#include "grft/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grft/core/error.hpp"

namespace grft::kinematics {
namespace {

TEST(ArcLength, EllipticClosedFormMatchesQuadrature) {
  for (double q : {0.0, 0.01, 0.05, 0.1, 0.2, 0.25, 0.4, 0.8, 2.0}) {
    EXPECT_NEAR(ArcLengthPerWavelength(q), ArcLengthPerWavelengthByQuadrature(q), 1e-12)
        << "A/lambda = " << q;
  }
}

TEST(ArcLength, SmallAmplitudeExpansion) {
  // Λ/λ = 1 + a²/4 − 3a⁴/64 + O(a⁶), a = 2πA/λ.
  const double q = 0.005, a = 2 * kPi * q;
  EXPECT_NEAR(ArcLengthPerWavelength(q), 1 + a * a / 4 - 3 * std::pow(a, 4) / 64, 1e-10);
}

TEST(ArcLength, LargeAmplitudeTendsToFourAmplitudes) {
  // For A >> λ the curve is nearly a zig-zag of length 4A per wavelength.
  const double q = 10.0;
  EXPECT_NEAR(ArcLengthPerWavelength(q) / (4 * q), 1.0, 1e-2);
}

TEST(WavelengthForBody, BodyHoldsXiArcWavelengths) {
  const double L = 0.12, xi = 1.5, q = 0.2;
  const double lambda = WavelengthForBody(L, xi, q);
  EXPECT_NEAR(xi * lambda * ArcLengthPerWavelengthByQuadrature(q), L, 1e-13);
}

TEST(WavelengthForBody, RejectsBadInputNamingTheField) {
  try {
    WavelengthForBody(0.12, 1.0, -0.1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "amplitude_ratio = -0.1 is outside [0, 10]");
  }
  EXPECT_THROW(WavelengthForBody(0.12, 0.0, 0.2), Error);
  EXPECT_THROW(WavelengthForBody(std::nan(""), 1.0, 0.2), Error);
}

TEST(TravelingWave, Equations1To4AreConsistent) {
  const TravelingWave w{0.01, 0.05, 0.2};
  const double x = 0.002, t = 0.01, h = 1e-6;
  // Eq. 2 is dy/dt and Eq. 3 is dy/dx of Eq. 1 (central differences).
  EXPECT_NEAR(w.LateralVelocity(x, t),
              (w.Displacement(x, t + h) - w.Displacement(x, t - h)) / (2 * h), 1e-7);
  EXPECT_NEAR(w.Slope(x, t), (w.Displacement(x + h, t) - w.Displacement(x - h, t)) / (2 * h),
              1e-7);
  // Eq. 4: ψ = arctan(v_y/v_x) − θ when both angles lie in (0, π/2).
  const double vx = 0.05;
  const double theta = std::atan(w.Slope(x, t));
  const double psi = std::atan(w.LateralVelocity(x, t) / vx) - theta;
  ASSERT_GT(theta, 0);
  ASSERT_GT(psi, 0);
  EXPECT_NEAR(w.AttackAngle(x, t, vx), psi, 1e-14);
}

}  // namespace
}  // namespace grft::kinematics
