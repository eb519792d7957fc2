#include "grft/rft/analytic_regions.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <gsl/gsl_sf_ellint.h>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/roots.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {


namespace {

const GaussLegendre& Rule20() {
  static const GaussLegendre rule(20);
  return rule;
}

// ∫_lo^hi f over 16 equal panels of a 20-point rule: exact for the
// polynomial normal equations, ~1e-15 for the smooth laws of Eq. 11-13.
template <class F>
double Integrate(F&& f, double lo, double hi) {
  const int panels = 16;
  const double w = (hi - lo) / panels;
  double s = 0;
  for (int p = 0; p < panels; ++p) s += Rule20().Integrate(f, lo + p * w, lo + (p + 1) * w);
  return s;
}

void CheckPsiRange(double lo, double hi) {
  if (!(lo >= 0.0 && hi <= kPi / 2 + 1e-15 && lo < hi)) {
    throw Error("psi range [" + FormatNumber(lo) + ", " + FormatNumber(hi) +
                "] rad must satisfy 0 <= lo < hi <= pi/2");
  }
}

// Solves the 2×2 least-squares normal equations for y ≈ c0 + c1 x.
void Line(double n, double sx, double sxx, double sy, double sxy, double* c0, double* c1) {
  const double det = n * sxx - sx * sx;
  *c0 = (sxx * sy - sx * sxy) / det;
  *c1 = (n * sxy - sx * sy) / det;
}

}  // namespace

// Eq. 15 on [lo, hi]: P⊥ ≈ C¹_S⊥ (mean), P∥ ≈ C¹_∥ χ, χ = π/2 − ψ (a line
// through P∥(π/2) = 0).
FitResidual FitRegion1(const StressFunction& law, double lo, double hi, RegionCoefficients* c) {
  CheckPsiRange(lo, hi);
  const double len = hi - lo;
  const double mean_perp = Integrate([&](double p) { return law(p).perp; }, lo, hi) / len;
  const double s_par_chi = Integrate([&](double p) { return law(p).par * (kPi / 2 - p); }, lo, hi);
  const double s_chi2 = Integrate([&](double p) { return (kPi / 2 - p) * (kPi / 2 - p); }, lo, hi);
  c->C1_S_perp = mean_perp;
  c->C1_par = s_par_chi / s_chi2;
  FitResidual r;
  r.rms_perp_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).perp - c->C1_S_perp, 2); }, lo, hi) / len);
  r.rms_par_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).par - c->C1_par * (kPi / 2 - p), 2); }, lo,
                hi) /
      len);
  return r;
}

// Eq. 19 on [lo, hi]: P⊥ ≈ C²_S⊥ + C²_⊥ ψ, P∥ ≈ C²_S∥ (mean).
FitResidual FitRegion2(const StressFunction& law, double lo, double hi, RegionCoefficients* c) {
  CheckPsiRange(lo, hi);
  const double len = hi - lo;
  const double sx = Integrate([](double p) { return p; }, lo, hi);
  const double sxx = Integrate([](double p) { return p * p; }, lo, hi);
  const double sy = Integrate([&](double p) { return law(p).perp; }, lo, hi);
  const double sxy = Integrate([&](double p) { return law(p).perp * p; }, lo, hi);
  Line(len, sx, sxx, sy, sxy, &c->C2_S_perp, &c->C2_perp);
  c->C2_S_par = Integrate([&](double p) { return law(p).par; }, lo, hi) / len;
  FitResidual r;
  r.rms_perp_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).perp - c->C2_S_perp - c->C2_perp * p, 2); },
                lo, hi) /
      len);
  r.rms_par_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).par - c->C2_S_par, 2); }, lo, hi) / len);
  return r;
}

// Eq. 23 on [lo, hi]: P⊥ ≈ C³_⊥ ψ (through P⊥(0) = 0), P∥ ≈ C³_S∥ + C³_∥ ψ.
FitResidual FitRegion3(const StressFunction& law, double lo, double hi, RegionCoefficients* c) {
  CheckPsiRange(lo, hi);
  const double len = hi - lo;
  const double sx = Integrate([](double p) { return p; }, lo, hi);
  const double sxx = Integrate([](double p) { return p * p; }, lo, hi);
  c->C3_perp = Integrate([&](double p) { return law(p).perp * p; }, lo, hi) / sxx;
  const double sy = Integrate([&](double p) { return law(p).par; }, lo, hi);
  const double sxy = Integrate([&](double p) { return law(p).par * p; }, lo, hi);
  Line(len, sx, sxx, sy, sxy, &c->C3_S_par, &c->C3_par);
  FitResidual r;
  r.rms_perp_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).perp - c->C3_perp * p, 2); }, lo, hi) /
      len);
  r.rms_par_Pa = std::sqrt(
      Integrate([&](double p) { return std::pow(law(p).par - c->C3_S_par - c->C3_par * p, 2); }, lo,
                hi) /
      len);
  return r;
}

// Eq. 18.
double EtaEq18(const RegionCoefficients& c, double q) {
  return 2 * kPi * kPi * (c.C1_S_perp / c.C1_par - 1.0) * q * q;
}

// Eq. 22.
double EtaEq22(const RegionCoefficients& c, double q) {
  return 1.0 / ((c.C2_S_par - 4 * c.C2_S_perp * q) / (16 * c.C2_perp * q * q) + 1.0);
}

// Eq. 28.
double EtaEq28(const RegionCoefficients& c, double q) {
  return 1.0 - 4 * c.C3_S_par / (4 * c.C3_perp - c.C3_par / q);
}

forcelaw::Components<double> PiecewiseLinearStress(const RegionCoefficients& c, double psi_12,
                                                   double psi_23, double psi) {
  if (psi < psi_23) return {c.C3_perp * psi, c.C3_S_par + c.C3_par * psi};  // Eq. 23
  if (psi < psi_12) return {c.C2_S_perp + c.C2_perp * psi, c.C2_S_par};     // Eq. 19
  return {c.C1_S_perp, c.C1_par * (kPi / 2 - psi)};                           // Eq. 15
}

StressFunction PiecewiseLinearLaw(const RegionCoefficients& c, double psi_12, double psi_23) {
  return [c, psi_12, psi_23](double psi) { return PiecewiseLinearStress(c, psi_12, psi_23, psi); };
}

// ---------------------------------------------------------------------------
// Small amplitude (docs/analytic.md): k [ln(2/(a k)) + J/D] = P⊥(π/2)/D − 1.

namespace {
// One-sided derivatives, fourth-order (first) and fourth-order (second)
// finite differences, stepping from x0 in direction dir (±1).
template <class F>
double D1(F&& f, double x0, double h, double dir) {
  const double hd = h * dir;
  return (-25 * f(x0) + 48 * f(x0 + hd) - 36 * f(x0 + 2 * hd) + 16 * f(x0 + 3 * hd) -
          3 * f(x0 + 4 * hd)) /
         (12 * hd);
}
template <class F>
double D2(F&& f, double x0, double h, double dir) {
  const double hd = h * dir;
  return (45 * f(x0) - 154 * f(x0 + hd) + 214 * f(x0 + 2 * hd) - 156 * f(x0 + 3 * hd) +
          61 * f(x0 + 4 * hd) - 10 * f(x0 + 5 * hd)) /
         (12 * hd * hd);
}

// Geometric panels on [0, top] from `first`, factor 2, 16-point rule.
template <class F>
double IntegrateGraded(F&& f, double first, double top) {
  static const GaussLegendre rule(16);
  double s = rule.Integrate(f, 0.0, first);
  for (double lo = first; lo < top; lo *= 2) s += rule.Integrate(f, lo, std::min(2 * lo, top));
  return s;
}
}  // namespace

SmallAmplitudeAsymptote ComputeSmallAmplitudeAsymptote(const StressFunction& law) {
  SmallAmplitudeAsymptote s;
  const auto P90 = law(kPi / 2);
  s.perp_at_90_Pa = P90.perp;
  auto par = [&](double p) { return law(p).par; };
  s.par_slope_at_90_Pa = -D1(par, kPi / 2, 1e-3, -1.0);
  s.perp_slope_at_90_Pa = D1([&](double p) { return law(p).perp; }, kPi / 2, 1e-3, -1.0);
  s.par_curvature_at_90_Pa = D2(par, kPi / 2, 5e-3, -1.0);
  const double scale = std::max(std::fabs(P90.perp), 1e-300);
  if (std::fabs(P90.par) > 1e-9 * scale) {
    s.reason = "P_par(pi/2) = " + FormatNumber(P90.par) +
               " Pa is not 0: a body moving broadside still feels drag, so eta = 0 at small A/lambda";
    return s;
  }
  const double D = s.par_slope_at_90_Pa;
  if (!(D > 0)) {
    s.reason = "-dP_par/dpsi at pi/2 = " + FormatNumber(D) + " Pa/rad is not > 0";
    return s;
  }
  if (!(P90.perp > D)) {
    s.reason = "P_perp(pi/2) = " + FormatNumber(P90.perp) + " Pa <= -dP_par/dpsi(pi/2) = " +
               FormatNumber(D) + " Pa/rad: no thrust at small A/lambda";
    return s;
  }
  // J = ∫_0^{π/2} [P∥(ψ) sec²ψ − D tan ψ] dψ, written in χ = π/2 − ψ as
  // ∫_0^{π/2} [P∥(π/2 − χ)/sin²χ − D cos χ / sin χ] dχ, panels graded to χ = 0.
  // The integrand tends to ½P∥''(π/2); it is not sampled below χ ~ 1e-6,
  // where π/2 − χ loses the digits of χ.
  s.inner_integral_Pa = IntegrateGraded(
      [&](double chi) {
        const double sn = std::sin(chi);
        return law(kPi / 2 - chi).par / (sn * sn) - D * std::cos(chi) / sn;
      },
      1e-4, kPi / 2);
  s.applicable = true;
  return s;
}

namespace {
// Root k of  k (L − ln k) + α k + β = R  on (0, k*), k* the maximum of the
// left side; NaN when there is none (q beyond the asymptotic range).
double SolveK(double L, double alpha, double beta, double R) {
  auto g = [&](double k) { return k * (L - std::log(k)) + alpha * k + beta - R; };
  const double kmax = std::exp(L - 1.0 + alpha);
  const double gmax = g(kmax);
  const double klo = 1e-300;
  const double glo = g(klo);
  if (!(gmax > 0) || !(glo < 0)) return std::numeric_limits<double>::quiet_NaN();
  return FindRootBracketed(g, klo, kmax, glo, gmax, 1e-14, 300).root;
}
}  // namespace

double SmallAmplitudeAsymptote::EtaLeading(double q) const {
  if (!applicable || !(q > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double a = kinematics::MaxSlope(q);
  const double D = par_slope_at_90_Pa;
  const double k = SolveK(std::log(2.0 / a) + inner_integral_Pa / D, 0.0, 0.0,
                          perp_at_90_Pa / D - 1.0);
  return a * a * k;
}

double SmallAmplitudeAsymptote::Eta(double q) const {
  if (!applicable || !(q > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double a = kinematics::MaxSlope(q);
  const double D = par_slope_at_90_Pa;
  const double c = kPi * a / (2 * D);
  const double P1 = perp_slope_at_90_Pa, E = par_curvature_at_90_Pa;
  const double k = SolveK(std::log(2.0 / a) + inner_integral_Pa / D, c * (P1 + E),
                          c * (0.5 * P1 + 0.25 * E), perp_at_90_Pa / D - 1.0);
  return a * a * k;
}

// ---------------------------------------------------------------------------
// Large amplitude (docs/analytic.md).

LargeAmplitudeAsymptote ComputeLargeAmplitudeAsymptote(const StressFunction& law) {
  LargeAmplitudeAsymptote l;
  auto perp = [&](double p) { return law(p).perp; };
  auto par = [&](double p) { return law(p).par; };
  const auto P0 = law(0.0);
  l.perp_slope_at_0_Pa = D1(perp, 0.0, 1e-3, 1.0);
  l.par_at_0_Pa = P0.par;
  const double scale = std::max(std::fabs(l.perp_slope_at_0_Pa), 1e-300);
  if (std::fabs(P0.perp) > 1e-9 * scale) {
    l.reason = "P_perp(0) = " + FormatNumber(P0.perp) + " Pa is not 0";
    return l;
  }
  if (!(l.perp_slope_at_0_Pa > l.par_at_0_Pa && l.par_at_0_Pa >= 0)) {
    l.reason = "need dP_perp/dpsi(0) > P_par(0) >= 0; got " + FormatNumber(l.perp_slope_at_0_Pa) +
               " Pa/rad and " + FormatNumber(l.par_at_0_Pa) + " Pa";
    return l;
  }
  const double eta = 1.0 - l.par_at_0_Pa / l.perp_slope_at_0_Pa;
  l.eta_limit = eta;
  const double perp2 = D2(perp, 0.0, 5e-3, 1.0);
  const double par1 = D1(par, 0.0, 1e-3, 1.0);
  l.b_Pa = 0.5 * perp2 * (1 - eta) * (1 - eta) - par1 * (1 - eta);
  // M = ∫_0^∞ [h(T) − B T/(1+T²)] dT, h(T) = P⊥(ψ) T − P∥(ψ), h∞(η∞) = 0,
  // tan ψ = T(1−η)/(η+T²); integrand O(1/T²), truncated at T = 1e5.
  const double B = l.b_Pa;
  l.m_Pa = IntegrateGraded(
      [&](double T) {
        const double psi = std::atan2(T * (1 - eta), eta + T * T);
        const auto P = law(psi);
        return P.perp * T - P.par - B * T / (1 + T * T);
      },
      1e-6, 1e5);
  l.applicable = true;
  return l;
}

double LargeAmplitudeAsymptote::Eta(double q) const {
  if (!applicable || !(q > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double a = kinematics::MaxSlope(q);
  return eta_limit +
         2.0 / (kPi * perp_slope_at_0_Pa) * (b_Pa * std::asinh(a) / std::sqrt(1 + a * a) + m_Pa / a);
}

// ---------------------------------------------------------------------------

bool RegionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const double q12 = boundary_12_amplitude_ratio, q23 = boundary_23_amplitude_ratio;
  if (!(q12 >= 1e-3 && q12 <= 10))
    return fail("boundary_12_amplitude_ratio = " + FormatNumber(q12) + " is outside [0.001, 10]");
  if (!(q23 > q12 && q23 <= 10))
    return fail("boundary_23_amplitude_ratio = " + FormatNumber(q23) + " is outside (" +
                FormatNumber(q12) + ", 10] (must exceed boundary_12_amplitude_ratio)");
  const double p12 = boundary_12_psi, p23 = boundary_23_psi;
  if (!(p23 > 0 && p23 < kPi / 2))
    return fail("boundary_23_psi = " + FormatNumber(p23) + " rad is outside (0, pi/2)");
  if (!(p12 > p23 && p12 < kPi / 2))
    return fail("boundary_12_psi = " + FormatNumber(p12) + " rad is outside (" + FormatNumber(p23) +
                ", pi/2) (must exceed boundary_23_psi)");
  return solve.IsValid(error);
}

int RegionOf(const RegionBounds& b, double q) {
  if (q < b.amplitude_12) return 1;
  if (q < b.amplitude_23) return 2;
  return 3;
}

double RegionModel::EtaPrinted(int region, double q) const {
  switch (region) {
    case 1: return EtaEq18(coefficients, q);
    case 2: return EtaEq22(coefficients, q);
    default: return EtaEq28(coefficients, q);
  }
}

std::string RegionModel::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << EnumName(status) << ": regions at A/lambda " << bounds.amplitude_12 << ", "
     << bounds.amplitude_23 << " (psi " << bounds.psi_12 * 180 / kPi << ", "
     << bounds.psi_23 * 180 / kPi << " deg, " << EnumName(split) << ")";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

namespace {
// Mean |ψ| of the numerical solution at A/λ = q; NaN if the solve fails.
double MeanPsiAt(const StressFunction& law, double q, const StressSolveOptions& o) {
  const StressSolveResult r = SolveStress(law, q, o);
  return r.IsUsable() ? r.mean_abs_psi : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

RegionModel BuildRegionModel(const StressFunction& law, const RegionOptions& opt) {
  std::string err;
  if (!opt.IsValid(&err)) throw Error(err);
  RegionModel m;
  m.split = opt.split;
  m.message.clear();
  if (opt.split == RegionSplit::MEAN_PSI) {
    m.bounds.amplitude_12 = opt.boundary_12_amplitude_ratio;
    m.bounds.amplitude_23 = opt.boundary_23_amplitude_ratio;
    m.bounds.psi_12 = MeanPsiAt(law, m.bounds.amplitude_12, opt.solve);
    m.bounds.psi_23 = MeanPsiAt(law, m.bounds.amplitude_23, opt.solve);
    if (!(m.bounds.psi_12 > m.bounds.psi_23 && m.bounds.psi_23 > 0)) {
      m.status = RegionStatus::FAILED;
      m.message = "mean |psi| at the A/lambda boundaries is not decreasing (" +
                  FormatNumber(m.bounds.psi_12) + ", " + FormatNumber(m.bounds.psi_23) + " rad)";
      return m;
    }
  } else if (opt.split == RegionSplit::FIXED_BOTH) {
    m.bounds = {opt.boundary_12_amplitude_ratio, opt.boundary_23_amplitude_ratio,
                opt.boundary_12_psi, opt.boundary_23_psi};
  } else {
    m.bounds.psi_12 = opt.boundary_12_psi;
    m.bounds.psi_23 = opt.boundary_23_psi;
    // Mean |ψ| falls with A/λ (Fig. 15 inset): bracket the crossing in
    // [0.001, 10].
    auto crossing = [&](double psi_b) {
      auto f = [&](double q) { return MeanPsiAt(law, q, opt.solve) - psi_b; };
      const double lo = 1e-3, hi = 10.0;
      const double flo = f(lo), fhi = f(hi);
      if (!(flo > 0 && fhi < 0)) return std::numeric_limits<double>::quiet_NaN();
      return FindRootBracketed(f, lo, hi, flo, fhi, 1e-8, 100).root;
    };
    m.bounds.amplitude_12 = crossing(m.bounds.psi_12);
    m.bounds.amplitude_23 = crossing(m.bounds.psi_23);
    if (!(m.bounds.amplitude_12 < m.bounds.amplitude_23)) {
      m.status = RegionStatus::FAILED;
      m.message = "mean |psi| of the solution does not cross the fixed psi boundaries in "
                  "A/lambda in [0.001, 10]";
      return m;
    }
  }
  m.residuals[0] = FitRegion1(law, m.bounds.psi_12, kPi / 2, &m.coefficients);
  m.residuals[1] = FitRegion2(law, m.bounds.psi_23, m.bounds.psi_12, &m.coefficients);
  m.residuals[2] = FitRegion3(law, 0.0, m.bounds.psi_23, &m.coefficients);
  m.small = ComputeSmallAmplitudeAsymptote(law);
  m.large = ComputeLargeAmplitudeAsymptote(law);
  m.status = RegionStatus::OK;
  return m;
}

// ---------------------------------------------------------------------------

double ExpectedAbsError(AnalyticBranch branch, int region) {
  // Max |η_analytic − η_numerical| over A/λ = 0.005:0.6:0.005 inside each
  // region, over fits/glass-{3mm,0.3mm}-{lp,cp}.toml and fits/plastic-6mm.toml,
  // default RegionOptions (docs/validation.md (section 2), `grft regions`):
  //   printed: region 1 0.0342 (0.3mm-lp), 2 0.597 (0.3mm-cp), 3 0.393 (0.3mm-cp)
  //   best:    region 1 0.0108 (3mm-cp),   2 0.597 (0.3mm-cp), 3 0.304 (0.3mm-cp)
  // (region maxima sit at the region boundaries, so the grid brackets the
  // supremum), rounded up by ~10-20% (region 1 best: 40%, as its error
  // doubles within the last 0.005 below the boundary). η does not depend on
  // L, h (Eq. 9 scales with h λ). Enforced by
  // AnalyticRegions.ShippedSetsStayWithinTheirErrorBands.
  static constexpr double kPrinted[] = {0, 0.04, 0.65, 0.45};
  static constexpr double kBest[] = {0, 0.015, 0.65, 0.35};
  if (region < 1 || region > 3) return std::numeric_limits<double>::quiet_NaN();
  return branch == AnalyticBranch::PRINTED ? kPrinted[region] : kBest[region];
}

namespace {
bool IsDefaultSplit(const RegionModel& m) {
  const RegionOptions d;
  return m.split == RegionSplit::MEAN_PSI && m.bounds.amplitude_12 == d.boundary_12_amplitude_ratio &&
         m.bounds.amplitude_23 == d.boundary_23_amplitude_ratio;
}
}  // namespace

AnalyticResult PredictAnalytic(const RegionModel& model, const Waveform& wave,
                               AnalyticBranch branch) {
  std::string err;
  if (!IsValid(wave, &err)) throw Error(err);
  RequireInRange(wave.amplitude_ratio, 1e-12, 10.0, "amplitude_ratio");
  AnalyticResult r;
  r.model = model;
  r.amplitude_ratio = wave.amplitude_ratio;
  r.status = model.status;
  if (model.status != RegionStatus::OK) {
    r.message = "region model not usable: " + model.message;
    return r;
  }
  const double q = wave.amplitude_ratio;
  r.region = RegionOf(model.bounds, q);
  static const char* kPrinted[] = {"", "Eq. 18", "Eq. 22", "Eq. 28"};
  r.formula = kPrinted[r.region];
  r.wave_efficiency = model.EtaPrinted(r.region, q);
  if (branch == AnalyticBranch::BEST) {
    if (r.region == 1 && model.small.applicable && std::isfinite(model.small.Eta(q))) {
      r.wave_efficiency = model.small.Eta(q);
      r.formula = "small-amplitude asymptote";
    } else if (r.region == 3 && model.large.applicable) {
      r.wave_efficiency = model.large.Eta(q);
      r.formula = "large-amplitude asymptote";
    }
  }
  // The bands are calibrated for the default region options only.
  r.expected_abs_error = IsDefaultSplit(model) ? ExpectedAbsError(branch, r.region)
                                               : std::numeric_limits<double>::quiet_NaN();
  const double lambda_over_L =
      1.0 / (wave.periods * kinematics::ArcLengthPerWavelength(wave.amplitude_ratio));
  r.speed_per_cycle = r.wave_efficiency * lambda_over_L;  // Eq. 14
  r.message = "region " + std::to_string(r.region) + " (" + r.formula + ")";
  return r;
}

double ViscousWaveEfficiency(double C_N, double C_L, double q) {
  RequireInRange(C_N, 1e-300, 1e300, "C_N_Pa_s_per_m");
  RequireInRange(C_L, 1e-300, 1e300, "C_L_Pa_s_per_m");
  RequireInRange(q, 0.0, 10.0, "amplitude_ratio");
  const double a = kinematics::MaxSlope(q);
  const double root = std::sqrt(1 + a * a);
  // Phase averages with T = a cos φ: C = ⟨cos θ⟩, S = ⟨sin θ tan θ⟩.
  const double C = 2 / kPi * gsl_sf_ellint_Kcomp(a / root, GSL_PREC_DOUBLE) / root;
  const double S = kinematics::ArcLengthPerWavelength(q) - C;
  // Eq. 9 with u·n̂ = v_w sin θ (1−η), u·t̂ = v_w (η cos θ + sin θ tan θ):
  // ⟨C_N (1−η) sin θ tan θ − C_L (η cos θ + sin θ tan θ)⟩ = 0.
  return (C_N - C_L) * S / (C_N * S + C_L * C);
}

AnalyticResult PredictAnalytic(const forcelaw::ForceLaw& law, const Waveform& wave,
                               const AnalyticOptions& options) {
  std::string err;
  if (!IsValid(wave, &err)) throw Error(err);
  if (!options.IsValid(&err)) throw Error(err);
  if (law.model() == forcelaw::Model::VISCOUS_EQ10) {
    AnalyticResult r;
    r.status = RegionStatus::OK;
    r.amplitude_ratio = wave.amplitude_ratio;
    r.region = 0;
    r.formula = "exact viscous solution (Eq. 10)";
    r.wave_efficiency =
        std::max(0.0, ViscousWaveEfficiency(law.viscous().C_N, law.viscous().C_L, wave.amplitude_ratio));
    r.expected_abs_error = 1e-9;
    r.speed_per_cycle = r.wave_efficiency /
                        (wave.periods * kinematics::ArcLengthPerWavelength(wave.amplitude_ratio));
    r.message = "exact closed form for the viscous law (no regions)";
    return r;
  }
  const RegionModel model = BuildRegionModel(BodyStressOf(law), options.regions);
  return PredictAnalytic(model, wave, options.branch);
}

std::string AnalyticResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << EnumName(status) << ": eta = " << wave_efficiency << " +/- "
     << expected_abs_error << " at A/lambda = " << amplitude_ratio << ", " << message;
  return os.str();
}

}  // namespace grft::rft
