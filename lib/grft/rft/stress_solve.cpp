#include "grft/rft/stress_solve.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/units.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {


StressFunction BodyStressOf(const forcelaw::ForceLaw& law) {
  if (law.model() == forcelaw::Model::VISCOUS_EQ10) {
    throw Error("force law eq10 (viscous) has speed-dependent stresses; the analytic region "
                "solutions need a speed-independent (granular) law: eq13 or eq12");
  }
  return [law](double psi) { return law.BodyStress(psi, 0.0); };
}

bool StressSolveOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (points_per_panel < 2 || points_per_panel > 200)
    return fail("points_per_panel = " + std::to_string(points_per_panel) + " is outside [2, 200]");
  if (!(rel_tol >= 1e-15 && rel_tol <= 1e-2))
    return fail("rel_tol = " + FormatNumber(rel_tol) + " is outside [1e-15, 1e-2]");
  if (max_iterations < 1) return fail("max_iterations = " + std::to_string(max_iterations) +
                                      " must be >= 1");
  return true;
}

namespace {

const GaussLegendre& Rule(int n) {
  thread_local int cached = -1;
  thread_local GaussLegendre rule(2);
  if (cached != n) {
    rule = GaussLegendre(n);
    cached = n;
  }
  return rule;
}

// Phase s = π/2 − φ ∈ [0, π/2], T = a sin s. Panels graded geometrically
// (factor 3) from s ~ η/a, the width over which ψ swings from 0 to ~π/2
// near θ = 0, up to π/2.
std::vector<double> Breakpoints(double a, double eta) {
  std::vector<double> b{0.0};
  double d = std::clamp(std::max(eta, 1e-300) / a, 1e-14, kPi / 2);
  // Also resolve the scale s ~ 1/a where T ~ 1 when η is tiny.
  d = std::min(d, std::max(1e-14, 0.25 / a));
  while (d < kPi / 2 / 1.5) {
    b.push_back(d);
    d *= 3.0;
  }
  b.push_back(kPi / 2);
  return b;
}

// Attack angle of Eq. 4 in the form tan ψ = T(1−η)/(η+T²) (lateral
// kinematics, 0 <= η < 1).
double Psi(double T, double eta) { return std::atan2(T * (1.0 - eta), eta + T * T); }

template <class F>
double PhaseIntegral(double a, double eta, int n, F&& f) {
  const GaussLegendre& rule = Rule(n);
  const auto bp = Breakpoints(a, eta);
  double sum = 0.0;
  for (std::size_t p = 0; p + 1 < bp.size(); ++p) {
    sum += rule.Integrate([&](double s) { return f(a * std::sin(s)); }, bp[p], bp[p + 1]);
  }
  return sum;
}

void CheckRatio(double q) {
  RequireInRange(q, 1e-12, 10.0, "amplitude_ratio");
}

}  // namespace

namespace {
// One wavelength (λ = 1 m) of unit height (h = 1 m): Eq. 9's mean forward
// force then equals the mean forward stress ⟨P⊥ T − P∥⟩ [Pa].
Waveform UnitWave(double q) {
  Waveform w;
  w.amplitude_ratio = q;
  w.periods = 1.0;
  w.body_length_m = kinematics::ArcLengthPerWavelength(q);
  w.body_height_m = 1.0;
  return w;
}
}  // namespace

double MeanForwardStress(const StressFunction& law, double q, double eta, int n) {
  CheckRatio(q);
  RequireInRange(eta, 0.0, 1.0, "wave_efficiency");
  Options o;
  o.points_per_panel = n;
  return MeanForwardForce(law, UnitWave(q), o, eta).net();
}

double MeanAbsAttackAngle(double q, double eta, int n) {
  CheckRatio(q);
  RequireInRange(eta, 0.0, 1.0, "wave_efficiency");
  if (eta >= 1.0) return 0.0;
  const double a = kinematics::MaxSlope(q);
  const double num =
      PhaseIntegral(a, eta, n, [&](double T) { return Psi(T, eta) * std::sqrt(1 + T * T); });
  const double den = PhaseIntegral(a, eta, n, [&](double T) { return std::sqrt(1 + T * T); });
  return num / den;
}

StressSolveResult SolveStress(const StressFunction& law, double q, const StressSolveOptions& opt) {
  CheckRatio(q);
  std::string err;
  if (!opt.IsValid(&err)) throw Error(err);
  Options o;
  o.points_per_panel = opt.points_per_panel;
  o.rel_tol = opt.rel_tol;
  o.max_iterations = opt.max_iterations;
  const Result s = Solve(law, UnitWave(q), o);
  StressSolveResult r;
  r.status = s.status;
  r.message = s.message;
  r.wave_efficiency = s.wave_efficiency;
  r.iterations = s.iterations;
  r.force_evaluations = s.force_evaluations;
  if (s.IsUsable() || s.status == Status::NOT_CONVERGED)
    r.mean_abs_psi = MeanAbsAttackAngle(q, std::min(s.wave_efficiency, 1.0), opt.points_per_panel);
  return r;
}

}  // namespace grft::rft
