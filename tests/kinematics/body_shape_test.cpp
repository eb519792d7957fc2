// Body shapes (Eq. 1 by arc length, Eq. 31, Eq. 32) against geometry that
// does not use the shape code: the chord and amplitude of one period of a
// sinusoid, finite differences of positions, the formulas of Eq. 31-32 and
// the serpenoid's Struve/Bessel amplitude.
#include "grft/kinematics/body_shape.hpp"
#include "grft/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::kinematics {
namespace {


// Chord direction (tail to head) and the lateral extent across it of the
// joint points of a state.
struct ChordExtent {
  double chord, lateral_pp;
};
ChordExtent Measure(const ShapeState& st) {
  const std::size_t n = st.joint_x.size();
  const double dx = st.joint_x[0] - st.joint_x[n - 1], dy = st.joint_y[0] - st.joint_y[n - 1];
  const double c = std::hypot(dx, dy);
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const double lat = (-(st.joint_x[i] - st.joint_x[n - 1]) * dy + (st.joint_y[i] - st.joint_y[n - 1]) * dx) / c;
    lo = std::min(lo, lat);
    hi = std::max(hi, lat);
  }
  return {c, hi - lo};
}

TEST(BodyShape, SinusoidOnePeriodHasChordLambdaAndAmplitudeA) {
  // One arc-wavelength of y = A sin(2πx/λ) spans exactly λ in x and 2A in y
  // at any phase, whatever the starting point: a check of the arc-length
  // inversion (Eq. 1 parametrised by arc length) at several times.
  for (double q : {0.05, 0.2, 0.5}) {
    BodyShapeOptions o;
    o.amplitude_ratio = q;
    o.periods = 1.0;
    o.elements = 4000;
    const BodyShape shape(o);
    ShapeState st;
    shape.Prepare(&st);
    const double lambda = WavelengthForBody(o.body_length_m, 1.0, q);
    for (double tau : {0.0, 0.13, 0.61}) {
      shape.Evaluate(tau, &st);
      const ChordExtent m = Measure(st);
      // The chain of links is inscribed in the curve: O(ds²) errors.
      EXPECT_NEAR(m.chord / lambda, 1.0, 2e-6) << "A/lambda " << q << " tau " << tau;
      // The lateral extent is 2A when a crest and a trough are on the body:
      // always true for one full period.
      EXPECT_NEAR(m.lateral_pp / (2 * q * lambda), 1.0, 1e-5) << "A/lambda " << q << " tau " << tau;
    }
  }
}

TEST(BodyShape, FrameIsCentroidAndMeanAngle) {
  BodyShapeOptions o;
  o.amplitude_ratio = 0.3;
  o.periods = 0.7;
  o.elements = 50;
  const BodyShape shape(o);
  ShapeState st;
  shape.Prepare(&st);
  shape.Evaluate(0.37, &st);
  double cx = 0, cy = 0, mean = 0;
  for (int m = 0; m < shape.links(); ++m) {
    cx += 0.5 * (st.joint_x[m] + st.joint_x[m + 1]);
    cy += 0.5 * (st.joint_y[m] + st.joint_y[m + 1]);
    mean += st.link_angle[m];
  }
  EXPECT_NEAR(cx, 0.0, 1e-15);
  EXPECT_NEAR(cy, 0.0, 1e-15);
  EXPECT_NEAR(mean, 0.0, 1e-13);
  // Links have the prescribed length.
  for (int m = 0; m < shape.links(); ++m)
    EXPECT_NEAR(std::hypot(st.joint_x[m + 1] - st.joint_x[m], st.joint_y[m + 1] - st.joint_y[m]),
                shape.link_length_m(), 1e-15);
}

TEST(BodyShape, VelocitiesAreTimeDerivativesOfPositions) {
  // B-frame velocities (frame translation and rotation included) against
  // central differences of B-frame positions, for all three bodies.
  for (BodyKind kind : {BodyKind::SINUSOID, BodyKind::SEGMENTED_EQ31, BodyKind::ROBOT_EQ32}) {
    BodyShapeOptions o;
    o.kind = kind;
    o.amplitude_ratio = 0.25;
    o.periods = 0.8;
    o.segments = kind == BodyKind::ROBOT_EQ32 ? 7 : 12;
    o.elements = 30;
    const BodyShape shape(o);
    ShapeState a, b, c;
    shape.Prepare(&a);
    shape.Prepare(&b);
    shape.Prepare(&c);
    const double tau = 0.29, h = 1e-5;
    shape.Evaluate(tau, &a);
    shape.Evaluate(tau - h, &b);
    shape.Evaluate(tau + h, &c);
    double worst = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const double fdx = (c.points[i].x - b.points[i].x) / (2 * h);
      const double fdy = (c.points[i].y - b.points[i].y) / (2 * h);
      worst = std::max({worst, std::fabs(fdx - a.points[i].vx), std::fabs(fdy - a.points[i].vy)});
    }
    const double fdhx = (c.head.x - b.head.x) / (2 * h);
    worst = std::max(worst, std::fabs(fdhx - a.head.vx));
    EXPECT_LT(worst / o.body_length_m, 1e-7) << EnumName(kind);
    for (std::size_t m = 0; m < a.link_angle.size(); ++m)
      EXPECT_NEAR((c.link_angle[m] - b.link_angle[m]) / (2 * h), a.link_rate[m], 1e-6);
  }
}

TEST(BodyShape, SegmentedJointAnglesAreEq31) {
  BodyShapeOptions o;
  o.kind = BodyKind::SEGMENTED_EQ31;
  o.amplitude_ratio = 0.22;
  o.periods = 1.0;
  o.segments = 10;
  const BodyShape shape(o);
  std::vector<double> ang(10), rate(10);
  const double tau = 0.2, a = 2 * kPi * 0.22, N = 10;
  shape.LinkAngles(tau, ang.data(), rate.data());
  for (int i = 0; i + 1 < 10; ++i) {
    // Eq. 31 with x_i = −(i + ½)ξλ/N: 2πx_i/λ = −2πξ(i+½)/N.
    const double xi1 = -2 * kPi * (i + 1.5) / N, xi0 = -2 * kPi * (i + 0.5) / N;
    const double beta = std::atan(a * std::cos(xi1 + 2 * kPi * tau)) -
                        std::atan(a * std::cos(xi0 + 2 * kPi * tau));
    EXPECT_NEAR(ang[i + 1] - ang[i], beta, 1e-15);
  }
}

TEST(BodyShape, RobotOfNSegmentsDrivesEvery48OverNMinus1thActuatorWithEq32) {
  // The thesis's "7-segment" robot drives every 8th actuator (Fig. 23D):
  // N = 7 segments, N − 1 = 6 driven joints, actuators 8, 16, ..., 48.
  BodyShapeOptions o;
  o.kind = BodyKind::ROBOT_EQ32;
  o.periods = 1.0;
  o.segments = 7;
  o.joint_amplitude_rad = 0.3;
  const BodyShape shape(o);
  EXPECT_EQ(shape.links(), 49);
  int driven = 0;
  for (int j = 0; j < shape.joints(); ++j) {
    const bool expect = (j + 1) % 8 == 0;  // actuators 8, 16, ..., 48
    EXPECT_EQ(shape.joint_driven(j), expect) << "actuator " << j + 1;
    driven += shape.joint_driven(j);
  }
  EXPECT_EQ(driven, 6);
  std::vector<double> ang(49), rate(49);
  const double tau = 0.4;
  shape.LinkAngles(tau, ang.data(), rate.data());
  for (int j = 0; j < 48; ++j) {
    const double beta = ang[j + 1] - ang[j];
    if ((j + 1) % 8 == 0) {
      const int k = (j + 1) / 8;
      EXPECT_NEAR(beta, 0.3 * std::sin(2 * kPi * k / 6.0 - 2 * kPi * tau), 1e-15);  // Eq. 32
    } else {
      EXPECT_EQ(beta, 0.0);
    }
  }
  // Every allowed N: N − 1 joints, evenly 48/(N − 1) actuators apart (ξ =
  // 0.8: at ξ = 1 the single joint of N = 2 is a standing wave).
  o.periods = 0.8;
  EXPECT_EQ(RobotSegmentCounts(49), (std::vector<int>{2, 3, 4, 5, 7, 9, 13, 17, 25, 49}));
  for (int n : RobotSegmentCounts(49)) {
    o.segments = n;
    const BodyShape s(o);
    int count = 0;
    for (int j = 0; j < s.joints(); ++j) {
      EXPECT_EQ(s.joint_driven(j), (j + 1) % (48 / (n - 1)) == 0) << "N " << n << " actuator " << j + 1;
      count += s.joint_driven(j);
    }
    EXPECT_EQ(count, n - 1) << "N " << n;
  }
}

TEST(BodyShape, RobotWavelengthComesFromTheDrivenSpan) {
  // λ = Λ J₀(θ_m) with Λ = (48/49) L / ξ, the driven span of 48 of the 49
  // elements, and θ_m = β₀ξ / (2 sin(πξ/(N − 1))) (std::cyl_bessel_j, not
  // the GSL Bessel function the code uses).
  for (double xi : {0.8, 1.0, 1.3}) {
    BodyShapeOptions o;
    o.kind = BodyKind::ROBOT_EQ32;
    o.periods = xi;
    o.segments = 13;
    o.body_length_m = 0.49;
    o.joint_amplitude_rad = 0.2;
    const BodyShape shape(o);
    const double theta_m = 0.2 * xi / (2 * std::sin(kPi * xi / 12));
    const double expect = 0.48 / xi * std::cyl_bessel_j(0.0, theta_m);
    EXPECT_NEAR(shape.wavelength_m(), expect, 1e-13) << "xi " << xi;
    EXPECT_NEAR(shape.wave_span_m(), 0.48, 1e-15);
  }
  // All 48 actuators driven (N = 49), one period: the head-to-last-joint
  // chord of the driven span is λ (the midpoint sums of a periodic wave
  // converge fast), and the trailing 49th element is not part of it.
  BodyShapeOptions o;
  o.kind = BodyKind::ROBOT_EQ32;
  o.amplitude_ratio = 0.2;
  o.segments = 49;
  o.body_length_m = 0.49;
  const BodyShape shape(o);
  ShapeState st;
  shape.Prepare(&st);
  for (double tau : {0.0, 0.3}) {
    shape.Evaluate(tau, &st);
    const double chord = std::hypot(st.joint_x[0] - st.joint_x[48], st.joint_y[0] - st.joint_y[48]);
    EXPECT_NEAR(chord / shape.wavelength_m(), 1.0, 1e-9) << "tau " << tau;
  }
}

TEST(BodyShape, RobotRefusesSegmentCountsThatDoNotDivideTheActuators) {
  BodyShapeOptions o;
  o.kind = BodyKind::ROBOT_EQ32;
  std::string err;
  for (int n : {1, 6, 8, 15, 48, 50}) {
    o.segments = n;
    EXPECT_FALSE(o.IsValid(&err)) << n;
  }
  o.segments = 15;
  o.IsValid(&err);
  EXPECT_EQ(err, "segments = 15 (robot): the N - 1 = 14 driven actuators must divide the 48 actuators "
                 "of 49 elements evenly (allowed N: 2, 3, 4, 5, 7, 9, 13, 17, 25, 49)");
}

TEST(BodyShape, SerpenoidAmplitudeMatchesStruveAndManyActuatorRobot) {
  // Small angles: A/λ → θ_m/(2π) (the sinusoid limit).
  EXPECT_NEAR(SerpenoidAmplitudeRatio(1e-4) / (1e-4 / (2 * kPi)), 1.0, 1e-8);
  // H₀(1) = 0.5686566270482879 (Abramowitz & Stegun Table 12.1), J₀(1) = 0.7651976865579666.
  EXPECT_NEAR(SerpenoidAmplitudeRatio(1.0), 0.5686566270482879 / (4 * 0.7651976865579666), 1e-13);
  EXPECT_NEAR(SerpenoidAngleAmplitude(SerpenoidAmplitudeRatio(0.8)), 0.8, 1e-12);
  // A robot with 960 driven actuators is a continuous serpenoid: its chord
  // per period is λ and its lateral extent 2A for the requested A/λ. The
  // robot carries one undriven tail element beyond the 960 driven elements
  // of Eq. 32, so the body spans 961/960 periods: tolerance ~1/N.
  BodyShapeOptions o;
  o.kind = BodyKind::ROBOT_EQ32;
  o.amplitude_ratio = 0.2;
  o.periods = 1.0;
  o.robot_elements = 961;
  o.segments = 961;
  o.elements = 961;
  const BodyShape shape(o);
  ShapeState st;
  shape.Prepare(&st);
  shape.Evaluate(0.0, &st);
  const ChordExtent m = Measure(st);
  EXPECT_NEAR(m.chord / shape.wavelength_m(), 1.0, 2e-3);
  EXPECT_NEAR(m.lateral_pp / (2 * shape.amplitude_m()), 1.0, 2e-3);
}

TEST(BodyShape, InvalidOptionsNameFieldAndRange) {
  BodyShapeOptions o;
  std::string err;
  o.periods = 0.0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "periods = 0 is outside [0.05, 20]");
  o = {};
  o.kind = BodyKind::ROBOT_EQ32;
  o.segments = 50;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err.substr(0, 39), "segments = 50 (robot): the N - 1 = 49 d");
  o = {};
  o.amplitude_ratio = 11;
  try {
    BodyShape s(o);
    FAIL() << "expected grft::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "amplitude_ratio = 11 is outside [0, 10]");
  }
  EXPECT_THROW(ParseEnum<BodyKind>("snake", "body"), Error);
  EXPECT_EQ(ParseEnum<BodyKind>("segmented", "body"), BodyKind::SEGMENTED_EQ31);
}

}  // namespace
}  // namespace grft::kinematics
