#include "grft/kinematics/body_shape.hpp"

#include <gsl/gsl_sf_bessel.h>

#include <algorithm>
#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/roots.hpp"
#include "grft/core/units.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::kinematics {


namespace {
std::string IntRangeMsg(const char* field, int v, int lo, int hi) {
  return std::string(field) + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
         ", " + std::to_string(hi) + "]";
}

constexpr int kTableSize = 1024;  // arc-phase table intervals per period

const GaussLegendre& Rule4() {
  static const GaussLegendre rule(4);
  return rule;
}
}  // namespace

bool BodyShapeOptions::IsValid(std::string* error) const {
  const bool beta_given = !std::isnan(joint_amplitude_rad);
  if (!(kind == BodyKind::ROBOT_EQ32 && beta_given)) {
    if (!InRange(amplitude_ratio, kMinAmplitudeRatio, kMaxAmplitudeRatio))
      return ValidationFail(error, OutsideRange("amplitude_ratio", amplitude_ratio,
                                                "[" + FormatNumber(kMinAmplitudeRatio) + ", " +
                                                    FormatNumber(kMaxAmplitudeRatio) + "]"));
    if (kind == BodyKind::ROBOT_EQ32 && !(amplitude_ratio <= SerpenoidMaxAmplitudeRatio()))
      return ValidationFail(error, OutsideRange("amplitude_ratio", amplitude_ratio,
                                                "[0, " + FormatNumber(SerpenoidMaxAmplitudeRatio()) +
                                                    "] (the robot's serpenoid: tangent-angle "
                                                    "amplitude below 2.35 rad)"));
  }
  if (!InRange(periods, 0.05, 20.0)) return ValidationFail(error, OutsideRange("periods", periods, "[0.05, 20]"));
  if (!InRange(body_length_m, 1e-6, 100.0))
    return ValidationFail(error, OutsideRange("body_length_m", body_length_m, "(0, 100]"));
  if (elements < 2 || elements > 5000) return ValidationFail(error, IntRangeMsg("elements", elements, 2, 5000));
  if (kind == BodyKind::SEGMENTED_EQ31 && (segments < 2 || segments > 1000))
    return ValidationFail(error, IntRangeMsg("segments", segments, 2, 1000));
  if (kind == BodyKind::ROBOT_EQ32) {
    if (robot_elements < 3 || robot_elements > 1000)
      return ValidationFail(error, IntRangeMsg("robot_elements", robot_elements, 3, 1000));
    const int act = robot_elements - 1;
    if (segments < 2 || segments > robot_elements || act % (segments - 1) != 0) {
      std::string allowed;
      for (int n : RobotSegmentCounts(robot_elements))
        allowed += (allowed.empty() ? "" : ", ") + std::to_string(n);
      return ValidationFail(error, "segments = " + std::to_string(segments) +
                                       " (robot): the N - 1 = " + std::to_string(segments - 1) +
                                       " driven actuators must divide the " + std::to_string(act) +
                                       " actuators of " + std::to_string(robot_elements) +
                                       " elements evenly (allowed N: " + allowed + ")");
    }
    if (beta_given && !InRange(joint_amplitude_rad, 0.0, kPi / 2))
      return ValidationFail(error, OutsideRange("joint_amplitude_rad", joint_amplitude_rad, "[0, pi/2]"));
  }
  return true;
}

double SerpenoidAmplitudeRatio(double theta_m) {
  // A = (Λ/2π)∫_0^{π/2} sin(θ_m cos u) du = (Λ/2π)(π/2) H₀(θ_m), λ = Λ J₀(θ_m).
  const double h0_quarter =
      GaussLegendre(24).Integrate([theta_m](double u) { return std::sin(theta_m * std::cos(u)); },
                                  0.0, kPi / 2);  // = (π/2) H₀(θ_m)
  return h0_quarter / (2 * kPi * gsl_sf_bessel_J0(theta_m));
}

double SerpenoidArcLengthPerWavelength(double theta_m) { return 1.0 / gsl_sf_bessel_J0(theta_m); }

double SerpenoidMaxAmplitudeRatio() {
  static const double q = SerpenoidAmplitudeRatio(kSerpenoidMaxAngleAmplitude);
  return q;
}

double SerpenoidAngleAmplitude(double q) {
  RequireInRange(q, 0.0, SerpenoidMaxAmplitudeRatio(), "amplitude_ratio");
  if (q == 0.0) return 0.0;
  auto f = [q](double t) { return SerpenoidAmplitudeRatio(t) - q; };
  const double lo = 0.0, hi = kSerpenoidMaxAngleAmplitude;
  const RootResult r = FindRootBracketed(f, lo, hi, f(lo), f(hi), 1e-14, 200);
  return r.root;
}

std::vector<int> RobotSegmentCounts(int robot_elements) {
  std::vector<int> out;
  const int act = robot_elements - 1;
  for (int j = 1; j <= act; ++j)
    if (act % j == 0) out.push_back(j + 1);
  return out;
}

BodyShape::BodyShape(const BodyShapeOptions& o) : opt_(o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  const double L = o.body_length_m;
  switch (o.kind) {
    case BodyKind::SINUSOID:
      links_ = o.elements;
      points_per_link_ = 1;
      break;
    case BodyKind::SEGMENTED_EQ31:
      links_ = o.segments;
      points_per_link_ = (o.elements + o.segments - 1) / o.segments;
      break;
    case BodyKind::ROBOT_EQ32:
      links_ = o.robot_elements;
      points_per_link_ = std::max(1, static_cast<int>(std::lround(
                                         static_cast<double>(o.elements) / o.robot_elements)));
      break;
  }
  link_length_ = L / links_;
  driven_.assign(static_cast<std::size_t>(links_ - 1), 1);

  wave_span_ = L;
  if (o.kind == BodyKind::ROBOT_EQ32) {
    // N segments: J = N − 1 driven actuators, every (M/J)-th of M = 48.
    const int act = links_ - 1, J = o.segments - 1, step = act / J;
    robot_joints_ = J;
    double theta_m;
    if (std::isnan(o.joint_amplitude_rad)) {
      theta_m = SerpenoidAngleAmplitude(o.amplitude_ratio);
      beta0_ = 2 * std::sin(kPi * o.periods / J) * theta_m / o.periods;
    } else {
      beta0_ = o.joint_amplitude_rad;
      theta_m = beta0_ * o.periods / (2 * std::fabs(std::sin(kPi * o.periods / J)));
      if (!(theta_m < kSerpenoidMaxAngleAmplitude))
        throw Error("joint_amplitude_rad = " + FormatNumber(beta0_) +
                    " gives a tangent-angle amplitude beyond 2.35 rad (J0 <= 0: no wavelength)");
      opt_.amplitude_ratio = SerpenoidAmplitudeRatio(theta_m);
    }
    q_ = SerpenoidArcLengthPerWavelength(theta_m);
    // The wave spans the J driven segments, M of the M + 1 elements; the
    // last element trails undriven (λ from the driven span, issue 19).
    wave_span_ = L * act / links_;
    wavelength_ = wave_span_ / (o.periods * q_);
    driven_.assign(static_cast<std::size_t>(act), 0);
    robot_wave_index_.assign(static_cast<std::size_t>(act), 0);
    for (int k = 1; k <= J; ++k) {
      // Actuator k·M/J (1-based, 1 next to the head) is the joint between
      // elements k·M/J and k·M/J + 1, i.e. internal joint k·M/J − 1 here.
      const int idx = k * step - 1;
      driven_[idx] = 1;
      robot_wave_index_[idx] = k;
    }
  } else {
    slope_ = MaxSlope(o.amplitude_ratio);
    q_ = ArcLengthPerWavelength(o.amplitude_ratio);
    wavelength_ = L / (o.periods * q_);
  }

  if (o.kind == BodyKind::SINUSOID) {
    // σ̂(φ) = S(φ)/Λ, tabulated on a uniform φ grid by 4-point Gauss-Legendre
    // per interval (interval 2π/1024: exact to rounding for this analytic
    // integrand), normalised so that σ̂(2π) = 1 exactly, with the exact
    // slopes dφ/dσ̂ = 2π q / √(1 + a² cos² φ) at the nodes.
    table_sigma_.assign(kTableSize + 1, 0.0);
    table_slope_.assign(kTableSize + 1, 0.0);
    const double a2 = slope_ * slope_;
    const double h = 2 * kPi / kTableSize;
    auto g = [a2](double u) { return std::sqrt(1 + a2 * std::cos(u) * std::cos(u)); };
    for (int j = 0; j < kTableSize; ++j)
      table_sigma_[j + 1] = table_sigma_[j] + Rule4().Integrate(g, j * h, (j + 1) * h);
    const double total = table_sigma_[kTableSize];
    for (double& v : table_sigma_) v /= total;
    for (int j = 0; j <= kTableSize; ++j) table_slope_[j] = total / g(j * h);
    table_index_.assign(kTableSize + 1, 0);
    int j = 0;
    for (int u = 0; u <= kTableSize; ++u) {
      const double target = static_cast<double>(u) / kTableSize;
      while (j < kTableSize - 1 && table_sigma_[j + 1] <= target) ++j;
      table_index_[u] = j;
    }
  }

}

double BodyShape::MaxJointAngle(int samples) const {
  std::vector<double> ang(static_cast<std::size_t>(links_)), rate(ang.size());
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    LinkAngles(static_cast<double>(i) / samples, ang.data(), rate.data());
    for (int j = 0; j + 1 < links_; ++j) worst = std::max(worst, std::fabs(ang[j + 1] - ang[j]));
  }
  return worst;
}

double BodyShape::InversePhase(double sigma, double* dphi_dsigma) const {
  // φ(σ̂) by cubic Hermite interpolation of the inverse of the table with the
  // exact node slopes: error ~ h⁴ max|d⁴φ/dσ̂⁴| / 384, below 1e-11 rad for
  // A/λ <= 0.5 (tested against the chord and amplitude of one period).
  const double period = std::floor(sigma);
  const double s = sigma - period;
  int u = static_cast<int>(s * kTableSize);
  u = std::clamp(u, 0, kTableSize - 1);
  int j = table_index_[u];
  while (j < kTableSize - 1 && table_sigma_[j + 1] <= s) ++j;
  while (j > 0 && table_sigma_[j] > s) --j;
  const double h = 2 * kPi / kTableSize;
  const double s0 = table_sigma_[j], s1 = table_sigma_[j + 1];
  const double p0 = j * h, p1 = (j + 1) * h;
  const double d = s1 - s0;
  const double t = (s - s0) / d;
  const double m0 = table_slope_[j] * d, m1 = table_slope_[j + 1] * d;
  const double t2 = t * t, t3 = t2 * t;
  const double phi = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 +
                     (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1;
  if (dphi_dsigma) {
    // The derivative of the interpolant, consistent with φ to the same order.
    *dphi_dsigma = ((6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * p1 +
                    (3 * t2 - 2 * t) * m1) / d;
  }
  return phi + 2 * kPi * period;
}

void BodyShape::LinkAngles(double tau, double* angle, double* rate) const {
  const double xi = opt_.periods;
  switch (opt_.kind) {
    case BodyKind::SINUSOID: {
      // θ(s, τ) = atan(a cos φ), σ̂(φ) = τ − ξ s/L at the link midpoints.
      const double a = slope_;
      for (int m = 0; m < links_; ++m) {
        double dphi;
        const double phi = InversePhase(tau - xi * (m + 0.5) / links_, &dphi);
        const double c = std::cos(phi);
        angle[m] = std::atan(a * c);
        rate[m] = -a * std::sin(phi) * dphi / (1 + a * a * c * c);
      }
      break;
    }
    case BodyKind::SEGMENTED_EQ31: {
      // Eq. 31: link i at phase 2π(τ − ξ(i+½)/N); β_i = θ_{i+1} − θ_i.
      const double a = slope_;
      for (int m = 0; m < links_; ++m) {
        const double phi = 2 * kPi * (tau - xi * (m + 0.5) / links_);
        const double c = std::cos(phi);
        angle[m] = std::atan(a * c);
        rate[m] = -a * std::sin(phi) * 2 * kPi / (1 + a * a * c * c);
      }
      break;
    }
    case BodyKind::ROBOT_EQ32: {
      // Eq. 32: β_k = β₀ ξ sin(2πξk/J − 2πτ) at the J = N − 1 driven actuators.
      // The head element's angle puts the construction frame on the wave's
      // axis: Σ_{k'<=k} sin(k'δ − 2πτ) = [cos(δ/2 − 2πτ) − cos((k+½)δ − 2πτ)] / (2 sin(δ/2)),
      // δ = 2πξ/J, so θ_0 = −β₀ξ cos(δ/2 − 2πτ)/(2 sin(δ/2)) leaves the pure wave.
      const int J = robot_joints_;
      const double half = kPi * xi / J, sh = std::sin(half);
      angle[0] = 0.0;
      rate[0] = 0.0;
      if (std::fabs(sh) > 1e-9) {
        angle[0] = -beta0_ * xi * std::cos(half - 2 * kPi * tau) / (2 * sh);
        rate[0] = -beta0_ * xi * 2 * kPi * std::sin(half - 2 * kPi * tau) / (2 * sh);
      }
      for (int m = 1; m < links_; ++m) {
        const int k = robot_wave_index_[m - 1];
        double beta = 0, dbeta = 0;
        if (k > 0) {
          const double arg = 2 * kPi * xi * k / J - 2 * kPi * tau;
          beta = beta0_ * xi * std::sin(arg);
          dbeta = -2 * kPi * beta0_ * xi * std::cos(arg);
        }
        angle[m] = angle[m - 1] + beta;
        rate[m] = rate[m - 1] + dbeta;
      }
      break;
    }
  }
}

void BodyShape::Prepare(ShapeState* st) const {
  const auto M = static_cast<std::size_t>(links_);
  st->link_angle.assign(M, 0.0);
  st->link_rate.assign(M, 0.0);
  st->joint_x.assign(M + 1, 0.0);
  st->joint_y.assign(M + 1, 0.0);
  st->joint_vx.assign(M + 1, 0.0);
  st->joint_vy.assign(M + 1, 0.0);
  st->points.assign(static_cast<std::size_t>(points()), ShapePoint{});
}

void BodyShape::Evaluate(double tau, ShapeState* st) const {
  st->tau = tau;
  double* ang = st->link_angle.data();
  double* rate = st->link_rate.data();
  LinkAngles(tau, ang, rate);
  // Frame B: mean link angle (all links have equal length).
  double mean = 0, mean_rate = 0;
  for (int m = 0; m < links_; ++m) {
    mean += ang[m];
    mean_rate += rate[m];
  }
  mean /= links_;
  mean_rate /= links_;
  st->frame_angle = mean;
  st->frame_rate = mean_rate;
  // Chain from the head tip, already in B's orientation: p_{m+1} = p_m − ℓ t̂_m,
  // ṗ_{m+1} = ṗ_m − ℓ θ̇_m n̂_m (θ and θ̇ relative to B).
  const double l = link_length_;
  double px = 0, py = 0, vx = 0, vy = 0, cx = 0, cy = 0, cvx = 0, cvy = 0;
  st->joint_x[0] = st->joint_y[0] = st->joint_vx[0] = st->joint_vy[0] = 0.0;
  for (int m = 0; m < links_; ++m) {
    ang[m] -= mean;
    rate[m] -= mean_rate;
    const double c = std::cos(ang[m]), s = std::sin(ang[m]);
    // midpoint for the centroid
    cx += px - 0.5 * l * c;
    cy += py - 0.5 * l * s;
    cvx += vx + 0.5 * l * rate[m] * s;
    cvy += vy - 0.5 * l * rate[m] * c;
    px -= l * c;
    py -= l * s;
    vx += l * rate[m] * s;  // −ℓθ̇ n̂, n̂ = (−s, c)
    vy -= l * rate[m] * c;
    st->joint_x[m + 1] = px;
    st->joint_y[m + 1] = py;
    st->joint_vx[m + 1] = vx;
    st->joint_vy[m + 1] = vy;
  }
  cx /= links_;
  cy /= links_;
  cvx /= links_;
  cvy /= links_;
  for (int m = 0; m <= links_; ++m) {
    st->joint_x[m] -= cx;
    st->joint_y[m] -= cy;
    st->joint_vx[m] -= cvx;
    st->joint_vy[m] -= cvy;
  }
  const int q = points_per_link_;
  for (int m = 0; m < links_; ++m) {
    const double c = std::cos(ang[m]), s = std::sin(ang[m]);
    for (int k = 0; k < q; ++k) {
      const double frac = (k + 0.5) / q * l;
      ShapePoint& p = st->points[static_cast<std::size_t>(m * q + k)];
      p.x = st->joint_x[m] - frac * c;
      p.y = st->joint_y[m] - frac * s;
      p.tx = c;
      p.ty = s;
      p.vx = st->joint_vx[m] + frac * rate[m] * s;
      p.vy = st->joint_vy[m] - frac * rate[m] * c;
    }
  }
  st->head = {st->joint_x[0], st->joint_y[0], std::cos(ang[0]), std::sin(ang[0]),
              st->joint_vx[0], st->joint_vy[0]};
}

ShapePoint BodyShape::PointAt(const ShapeState& st, double u) const {
  const double pos = std::clamp(u, 0.0, 1.0) * links_;
  const int m = std::min(static_cast<int>(pos), links_ - 1);
  const double frac = (pos - m) * link_length_;
  const double c = std::cos(st.link_angle[m]), s = std::sin(st.link_angle[m]);
  const double r = st.link_rate[m];
  return {st.joint_x[m] - frac * c, st.joint_y[m] - frac * s, c, s,
          st.joint_vx[m] + frac * r * s, st.joint_vy[m] - frac * r * c};
}

}  // namespace grft::kinematics
