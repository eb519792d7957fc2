#include "grft/rft/cycle_averaged.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/roots.hpp"
#include "grft/core/units.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {


bool Options::IsValid(std::string* error) const {
  if (!InRange(head_scale, 0.0, 1e3)) return ValidationFail(error, OutsideRange("head_scale", head_scale, "[0, 1000]"));
  if (!schema::CheckRanges(body_force, error)) return false;
  if (!InRange(wave_speed_m_s, 1e-9, 1e3))
    return ValidationFail(error, OutsideRange("wave_speed_m_s", wave_speed_m_s, "(0, 1000]"));
  if (points_per_panel < 2 || points_per_panel > 200)
    return ValidationFail(error, "points_per_panel = " + std::to_string(points_per_panel) +
                           " is outside [2, 200]");
  if (!InRange(rel_tol, 1e-15, 1e-2)) return ValidationFail(error, OutsideRange("rel_tol", rel_tol, "[1e-15, 1e-2]"));
  if (max_iterations < 1) return ValidationFail(error, "max_iterations must be >= 1");
  return true;
}

bool IsValid(const Waveform& w, std::string* error) {
  if (!InRange(w.amplitude_ratio, kinematics::kMinAmplitudeRatio, kinematics::kMaxAmplitudeRatio))
    return ValidationFail(error, OutsideRange("amplitude_ratio", w.amplitude_ratio,
                                              "[" + FormatNumber(kinematics::kMinAmplitudeRatio) +
                                                  ", " + FormatNumber(kinematics::kMaxAmplitudeRatio) +
                                                  "]"));
  if (!InRange(w.periods, 1e-6, 1000.0) || !(w.periods > 0))
    return ValidationFail(error, OutsideRange("periods", w.periods, "(0, 1000]"));
  if (!InRange(w.body_length_m, 1e-6, 100.0))
    return ValidationFail(error, OutsideRange("body_length_m", w.body_length_m, "(0, 100]"));
  if (!InRange(w.body_height_m, 1e-6, 100.0))
    return ValidationFail(error, OutsideRange("body_height_m", w.body_height_m, "(0, 100]"));
  return true;
}

namespace {

// A forward-mode dual number v + d ε (ε² = 0): η carried with dη/dη = 1
// through one evaluation of Eq. 9 gives F̄_x and dF̄_x/dη together (the
// Newton step of SolveImpl). Only the operations the force laws of
// forcelaw/laws.hpp and the element kinematics use.
struct Dual {
  double v = 0, d = 0;
  Dual() = default;
  Dual(double value, double deriv = 0) : v(value), d(deriv) {}  // NOLINT: T(1) in laws.hpp
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
// One division per quotient: the evaluation is bound by divisions.
inline Dual operator/(Dual a, Dual b) {
  const double inv = 1.0 / b.v;
  const double q = a.v * inv;
  return {q, (a.d - q * b.d) * inv};
}
inline Dual operator/(Dual a, double b) {
  const double inv = 1.0 / b;
  return {a.v * inv, a.d * inv};
}
inline Dual operator*(Dual a, double b) { return {a.v * b, a.d * b}; }
inline Dual operator*(double a, Dual b) { return {a * b.v, a * b.d}; }
inline Dual& operator+=(Dual& a, Dual b) { return a = a + b; }
inline Dual sqrt(Dual a) {
  const double r = std::sqrt(a.v);
  return {r, r > 0 ? a.d * (0.5 / r) : 0.0};
}
inline Dual fabs(Dual a) { return a.v < 0 ? -a : a; }
inline double Value(double x) { return x; }
inline double Value(Dual x) { return x.v; }

// A StressFunction seen through the interface the solver uses.
struct StressFunctionLaw {
  const StressFunction& f;
  forcelaw::Components<double> BodyStressSC(double s, double c, double /*speed*/) const {
    return f(std::atan2(s, c));
  }
  forcelaw::Components<double> HeadCapForceSC(double, double, double) const { return {0, 0}; }
  forcelaw::Components<double> CylinderTotalForceSC(double, double) const { return {0, 0}; }
  bool has_head_cap() const { return false; }
  bool has_cylinder_total() const { return false; }
  double head_cap_area_m2() const { return 0.0; }
  std::string name() const { return "stress function"; }
};

// forcelaw::ForceLaw through the same interface. The double calls are the
// law's own; the Dual overloads evaluate the same templated equations of
// forcelaw/laws.hpp (ForceLaw's dispatch, repeated for the scalar type;
// EtaSolver.AgreesWithTheFrozenSolverOnEveryShippedSetHeadAndWaveform checks
// the breakdown from the dual pass against MeanForwardForce's plain one, and
// the evaluation count the derivative).
struct ForceLawRef {
  const forcelaw::ForceLaw& law;
  double cot_gamma0 = law.model() == forcelaw::Model::CYLINDER_EQ12
                          ? 1.0 / std::tan(law.cylinder().gamma0)
                          : 0.0;
  forcelaw::Components<double> BodyStressSC(double s, double c, double v) const {
    return law.BodyStressSC(s, c, v);
  }
  forcelaw::Components<double> HeadCapForceSC(double s, double c, double v) const {
    return law.HeadCapForceSC(s, c, v);
  }
  forcelaw::Components<double> CylinderTotalForceSC(double s, double c) const {
    return law.CylinderTotalForceSC(s, c);
  }
  forcelaw::Components<Dual> BodyStressSC(Dual s, Dual c, Dual v) const {
    const auto& g = law.geometry();
    switch (law.model()) {
      case forcelaw::Model::ROD_EQ13: {
        const auto F = forcelaw::RodSidewallSC(law.rod_sidewall(), s, c);
        const double area = g.rod_height_m * g.rod_length_m;
        return {F.perp / area, F.par / area};
      }
      case forcelaw::Model::CYLINDER_EQ12:
        return forcelaw::CylinderSidewallStressSC(law.cylinder(), s, c, Dual(cot_gamma0));
      case forcelaw::Model::VISCOUS_EQ10: return forcelaw::ViscousStressSC(law.viscous(), s, c, v);
    }
    return {0, 0};
  }
  forcelaw::Components<Dual> HeadCapForceSC(Dual s, Dual c, Dual /*speed*/) const {
    const auto& g = law.geometry();
    switch (law.model()) {
      case forcelaw::Model::ROD_EQ13: return forcelaw::RodEndCapSC(law.rod_endcap(), s, c);
      case forcelaw::Model::CYLINDER_EQ12: {
        const double area = kPi * g.cylinder_radius_m * g.cylinder_radius_m;
        const auto P = forcelaw::CylinderEndCapStressSC(law.cylinder(), s, c, Dual(cot_gamma0));
        return {area * P.perp, area * P.par};
      }
      case forcelaw::Model::VISCOUS_EQ10: return {0, 0};
    }
    return {0, 0};
  }
  forcelaw::Components<Dual> CylinderTotalForceSC(Dual s, Dual c) const {
    if (law.model() != forcelaw::Model::CYLINDER_EQ12) return {0, 0};
    const auto& g = law.geometry();
    const double r = g.cylinder_radius_m, l = g.cylinder_length_m;
    const double side = 2 * l * r, cap = kPi * r * r;
    const auto S = forcelaw::CylinderSidewallStressSC(law.cylinder(), s, c, Dual(cot_gamma0));
    const auto C = forcelaw::CylinderEndCapStressSC(law.cylinder(), s, c, Dual(cot_gamma0));
    return {side * S.perp + cap * C.perp, side * S.par + cap * C.par};
  }
  bool has_head_cap() const { return law.has_head_cap(); }
  bool has_cylinder_total() const { return law.has_cylinder_total(); }
  double head_cap_area_m2() const { return law.head_cap_area_m2(); }
  std::string name() const { return forcelaw::ModelToString(law.model()); }
};

// One evaluation context: the waveform's fixed numbers and the rule.
template <class Law>
struct Context {
  const Law& law;
  const Options& opt;
  double a;        // max slope 2πA/λ
  double q;        // Λ/λ
  double lambda;   // λ [m]
  double xi;       // ξ
  double h;        // body height [m]
  const GaussLegendre& rule;
};

// E is double, or Dual for dF̄/dη; the geometry (θ) does not depend on η.
template <class E>
struct Element {
  double sin_t, cos_t;      // θ
  E un, ut;                 // velocity components (units of v_w)
  E sin_psi, cos_psi;       // ψ = atan2(|u·n̂|, |u·t̂|) ∈ [0, π/2]
  E speed;                  // |u| [m/s]
};

// Element at phase distance s = π/2 − φ from the zero-slope point, for wave
// efficiency η. tan θ = a cos φ = a sin s ≥ 0 (the other quarter-periods are
// mirror images with the same x-force, so [0, π/2] suffices).
template <class E, class Law>
Element<E> ElementAt(const Context<Law>& c, double s, E eta) {
  using std::fabs;
  using std::sqrt;
  const double tan_t = c.a * std::sin(s);
  Element<E> e;
  e.cos_t = 1.0 / std::sqrt(1.0 + tan_t * tan_t);
  e.sin_t = tan_t * e.cos_t;
  E ux;
  double uy;
  if (c.opt.kinematics == Kinematics::LATERAL) {
    ux = eta;    // Eq. 2-4: body speed v_x = η v_w
    uy = tan_t;  // v_y / v_w = tan θ at fixed body x (Eq. 2, 3)
  } else {
    // Material points travel along the curve at arc speed q v_w in the frame
    // of the wave, which moves at −v_w relative to the body.
    ux = eta - 1.0 + c.q * e.cos_t;
    uy = c.q * e.sin_t;
  }
  e.ut = ux * e.cos_t + uy * e.sin_t;
  e.un = -ux * e.sin_t + uy * e.cos_t;
  const E umag = sqrt(ux * ux + uy * uy);  // = hypot(u·t̂, u·n̂)
  if (Value(umag) > 0) {
    if constexpr (std::is_same_v<E, Dual>) {
      const E inv = 1.0 / umag;
      e.sin_psi = fabs(e.un) * inv;
      e.cos_psi = fabs(e.ut) * inv;
    } else {
      e.sin_psi = fabs(e.un) / umag;
      e.cos_psi = fabs(e.ut) / umag;
    }
  } else {
    e.sin_psi = 0.0;  // at rest relative to the medium: no force either way
    e.cos_psi = 1.0;
  }
  e.speed = umag * c.opt.wave_speed_m_s;
  return e;
}

double Sgn(double v) { return (v > 0) - (v < 0); }

// The head's forces {across, along its axis} [N] for the head model: the
// law's end cap (flat readings; scaled to the block head's area for block)
// or the whole Eq. 11 cylinder's axial force (cylinder readings), at angle
// of attack ψ given as sin ψ, cos ψ.
template <class E, class Law>
forcelaw::Components<E> HeadForceSC(const Law& law, HeadModel head, E s, E c, E speed) {
  // The cylinder readings: the whole cylinder's axial force F∥ᵀ(ψ) of
  // Eq. 11 alone. Eq. 7 as printed, F_hx = F⊥ᵀ sin θ − F∥ᵀ cos θ with a
  // signed sin θ, has a F⊥ᵀ term whose cycle average (Eq. 8) vanishes; read
  // as a resistive vector force instead, the sidewall's F⊥ᵀ would act as
  // 4 cm more body and give thrust, not the "maximum drag" of Sec. 2.2.
  if (IsCylinderHead(head)) return {E(0.0), law.CylinderTotalForceSC(s, c).par};
  const double k = HeadCapAreaFactor(head, law.head_cap_area_m2());
  const auto F = law.HeadCapForceSC(s, c, speed);
  return {k * F.perp, k * F.par};
}

// Panel breakpoints in s ∈ [0, π/2], graded toward s = 0 where ψ varies on
// the scale s ~ (u_x at θ = 0)/a.
template <class Law>
int Breakpoints(const Context<Law>& c, double eta, double* out /*size >= 40*/) {
  const double ux0 = c.opt.kinematics == Kinematics::LATERAL ? eta : eta - 1.0 + c.q;
  const double a = std::max(c.a, 1e-300);
  // ux0 = 0 exactly (lateral, η = 0): ψ = π/2 − θ, no layer at s = 0
  // (F̄_x(η) → F̄_x(0) as η → 0+). Left to grade for: the branch points of
  // cos θ = 1/√(1 + a² sin² s), at distance asinh(1/a) <= 1/a from the
  // real axis, and the closer ones of the laws' atan terms in cos ψ = sin θ;
  // from 1/(4a) the quadrature is as accurate as the grading down to 1e-12
  // it replaces, with 3-4 panels instead of ~20 (test_rft_eta_solver).
  double delta = std::clamp(ux0 == 0.0 ? 0.25 / a : std::fabs(ux0) / a, 1e-12, kPi / 2);
  int n = 0;
  out[n++] = 0.0;
  while (delta < kPi / 2 / 1.5 && n < 38) {
    out[n++] = delta;
    delta *= 4.0;
  }
  out[n++] = kPi / 2;
  return n;
}

// The parts of Eq. 9 at η, with their η-derivatives when E is Dual (the
// derivative at fixed quadrature nodes: the panels follow η only through
// the grading of Breakpoints).
template <class E>
struct Breakdown {
  E thrust_N = 0.0, body_drag_N = 0.0, head_N = 0.0;
  E net() const { return thrust_N - body_drag_N + head_N; }
};

template <class E, class Law>
Breakdown<E> Evaluate(const Context<Law>& c, E eta) {
  Breakdown<E> fb;
  if (c.a == 0.0) {
    // Straight body sliding along its axis: ψ = 0 everywhere.
    const auto P = c.law.BodyStressSC(E(0.0), E(1.0), eta * c.opt.wave_speed_m_s);
    E drag = (Value(eta) > 0 ? 1.0 : 0.0) * P.par * c.xi * c.lambda * c.h;
    if (c.opt.body_force.mode == ThrustScaleMode::ELEMENT_FORCE) drag = drag * c.opt.body_force.scale;
    fb.body_drag_N = drag;
  }
  double bp[40];
  const int nb = c.a == 0.0 ? 0 : Breakpoints(c, Value(eta), bp);
  E thrust = 0.0, drag = 0.0, head = 0.0;
  double head_w = 0;
  const HeadModel hm = c.opt.head;
  const bool has_head = hm != HeadModel::NONE && c.law.has_head_cap();
  // The head's axis follows θ (flat, cylinder): Eq. 7 averaged as Eq. 8.
  const bool follows = has_head && !IsConstantHead(hm);
  const auto& x = c.rule.nodes();
  const auto& w = c.rule.weights();
  for (int p = 0; p + 1 < nb; ++p) {
    const double lo = bp[p], hi = bp[p + 1];
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double s = mid + half * x[i];
      const double wi = half * w[i];
      const Element<E> e = ElementAt(c, s, eta);
      const auto P = c.law.BodyStressSC(e.sin_psi, e.cos_psi, e.speed);
      const double sec = 1.0 / e.cos_t;
      const double sgn_n = Sgn(Value(e.un)), sgn_t = Sgn(Value(e.ut));
      // f_x = −[P⊥ sgn(u·n̂) n̂_x + P∥ sgn(u·t̂) t̂_x], n̂ = (−sin θ, cos θ).
      thrust += wi * P.perp * sgn_n * e.sin_t * sec;
      drag += wi * P.par * sgn_t * e.cos_t * sec;
      if (follows) {
        const auto F = HeadForceSC(c.law, hm, e.sin_psi, e.cos_psi, e.speed);
        const E fx = F.perp * sgn_n * e.sin_t - F.par * sgn_t * e.cos_t;  // Eq. 7
        // Eq. 8: uniform in x (lateral); uniform in arc length (inextensible).
        const double hw = c.opt.kinematics == Kinematics::LATERAL ? 1.0 : sec;
        head += wi * fx * hw;
        head_w += wi * hw;
      }
    }
  }
  if (nb > 0) {
    // Phase average (2/π)∫_0^{π/2}; body integral over ξ wavelengths of
    // length λ and height h (Eq. 6, 9).
    const double body = (2.0 / kPi) * c.xi * c.lambda * c.h;
    fb.thrust_N = body * thrust * c.opt.body_force.normal_factor();
    fb.body_drag_N = body * drag * c.opt.body_force.parallel_factor();
  }
  if (follows && nb > 0) fb.head_N = c.opt.head_scale * head / head_w;
  // Straight body (a = 0): the head moves along its axis, ψ = 0.
  if (follows && nb == 0)
    fb.head_N = -c.opt.head_scale * HeadForceSC(c.law, hm, 0.0, 1.0, 0.0).par *
                (Value(eta) > 0 ? 1.0 : 0.0);
  // Always face-on: the axial force at ψ = 0, whatever the body does.
  if (has_head && IsConstantHead(hm))
    fb.head_N = -c.opt.head_scale * HeadForceSC(c.law, hm, 0.0, 1.0, 0.0).par;
  return fb;
}

ForceBreakdown ToBreakdown(const Breakdown<double>& b) { return {b.thrust_N, b.body_drag_N, b.head_N}; }

template <class Law>
void CheckInputs(const Law& law, const Waveform& wave, const Options& opt) {
  std::string err;
  if (!IsValid(wave, &err)) throw Error(err);
  if (!opt.IsValid(&err)) throw Error(err);
  if (opt.head != HeadModel::NONE && !law.has_head_cap()) {
    throw Error("head = " + std::string(EnumName(opt.head)) + " needs head-cap forces, but force law " +
                law.name() + " has none (use head = none)");
  }
  if (IsCylinderHead(opt.head) && !law.has_cylinder_total()) {
    throw Error("head = " + std::string(EnumName(opt.head)) +
                " is the whole measured cylinder of Eq. 11 and needs an eq12 law, but the law is " +
                law.name() + " (use head = flat or flat-constant)");
  }
}

const GaussLegendre& RuleFor(int n) {
  thread_local int cached_n = -1;
  thread_local GaussLegendre rule(2);
  if (cached_n != n) {
    rule = GaussLegendre(n);
    cached_n = n;
  }
  return rule;
}


template <class Law>
ForceBreakdown MeanForwardForceImpl(const Law& law, const Waveform& wave, const Options& opt,
                                    double eta) {
  CheckInputs(law, wave, opt);
  const double lambda =
      kinematics::WavelengthForBody(wave.body_length_m, wave.periods, wave.amplitude_ratio);
  Context<Law> c{law,
            opt,
            kinematics::MaxSlope(wave.amplitude_ratio),
            kinematics::ArcLengthPerWavelength(wave.amplitude_ratio),
            lambda,
            wave.periods,
            wave.body_height_m,
            RuleFor(opt.points_per_panel)};
  return ToBreakdown(Evaluate(c, eta));
}

template <class Law>
Result SolveImpl(const Law& law, const Waveform& wave, const Options& opt) {
  CheckInputs(law, wave, opt);
  Result r;
  const double q = kinematics::ArcLengthPerWavelength(wave.amplitude_ratio);
  const double lambda = wave.body_length_m / (wave.periods * q);
  r.wavelength_m = lambda;
  r.wavelength_over_length = lambda / wave.body_length_m;
  r.amplitude_m = wave.amplitude_ratio * lambda;
  Context<Law> c{law, opt, kinematics::MaxSlope(wave.amplitude_ratio), q, lambda, wave.periods,
            wave.body_height_m, RuleFor(opt.points_per_panel)};
  int evals = 0;
  auto f = [&](double eta) {
    ++evals;
    return Evaluate(c, eta).net();
  };
  auto finish = [&](double eta, const Breakdown<double>& fb) {
    r.wave_efficiency = eta;
    r.speed_per_cycle = eta * r.wavelength_over_length;  // Eq. 14
    r.thrust_N = fb.thrust_N;
    r.body_drag_N = fb.body_drag_N;
    r.head_force_N = fb.head_N;
    r.net_force_N = fb.net();
    r.force_evaluations = evals;
  };
  auto finish_at = [&](double eta) {
    ++evals;
    finish(eta, Evaluate(c, eta));
  };
  const double f0 = f(0.0);
  if (!(f0 > 0.0)) {
    finish_at(0.0);
    r.status = Status::NO_THRUST;
    r.message = "mean forward force at zero speed is " + FormatNumber(f0) +
                " N <= 0: no forward swimming (eta = 0)";
    return r;
  }
  // F̄_x(1): at η = 1 every element and the head move along their own axis
  // (u·n̂ = 0, ψ = 0, sgn(u·t̂) = 1 for both kinematics), so the body feels
  // only −P∥(0) per unit length and the head −F∥(0) cos θ: F̄_x(1) < 0
  // whenever P∥(0) > 0 and the head's F∥(0) >= 0 (P∥ of the viscous law is
  // ∝ |u|, so its sign at v_w holds at every speed), with no quadrature.
  // (The quadrature's u·n̂ at η = 1 is zero to rounding, ~1e-16, hence the
  // margin against P⊥(π/2).) Its value here only seeds the root finder (the
  // head's ⟨cos θ⟩ is taken as 1). Otherwise the quadrature decides, as for
  // F̄_x(0).
  const auto P0 = law.BodyStressSC(0.0, 1.0, opt.wave_speed_m_s);
  const auto P90 = law.BodyStressSC(1.0, 0.0, opt.wave_speed_m_s);
  const bool has_head = opt.head != HeadModel::NONE && law.has_head_cap();
  const double head0 =
      has_head ? opt.head_scale * HeadForceSC(law, opt.head, 0.0, 1.0, opt.wave_speed_m_s).par : 0.0;
  const double drag1 = c.xi * c.lambda * c.h * opt.body_force.parallel_factor() * P0.par;
  const bool drag_only = drag1 > 0.0 && P0.par > 1e-9 * std::fabs(P90.perp) && head0 >= 0.0;
  const double f1 = drag_only ? -(drag1 + head0) : f(1.0);
  if (f1 > 0.0) {
    finish_at(1.0);
    r.status = Status::NOT_CONVERGED;
    r.message = "mean forward force is still positive at eta = 1 (" + FormatNumber(f1) +
                " N); the law gives no drag to balance thrust";
    return r;
  }
  RootResult root;
  if constexpr (std::is_same_v<Law, ForceLawRef>) {
    // Newton on the bracket [0, 1], F̄ and dF̄/dη from one dual-number pass
    // (about 1.5 plain evaluations), from the secant of the end values.
    // Quadratic convergence makes the iterate after a step <= rel_tol
    // accurate far below rel_tol; its force breakdown is the first-order
    // step from the last evaluation (error O(step²) ~ 1e-18 relative).
    Breakdown<Dual> last;
    auto fdf = [&](double eta) {
      ++evals;
      last = Evaluate(c, Dual(eta, 1.0));
      const Dual n = last.net();
      return std::pair<double, double>(n.v, n.d);
    };
    const NewtonRootResult nr = FindRootNewtonBracketed(fdf, 0.0, 1.0, f0, f1, f0 / (f0 - f1),
                                                        opt.rel_tol, opt.max_iterations);
    if (nr.converged && nr.iterations > 0) {
      const double step = nr.root - nr.last;
      auto at = [step](const Dual& v) { return v.v + v.d * step; };
      finish(nr.root, Breakdown<double>{at(last.thrust_N), at(last.body_drag_N), at(last.head_N)});
    } else {
      finish_at(nr.root);  // F̄_x(1) = 0 exactly, or the iteration limit
    }
    root = nr;
  } else {
    // Laws given as a callable (no derivative): TOMS 748.
    root = FindRootBracketed(f, 0.0, 1.0, f0, f1, opt.rel_tol, opt.max_iterations);
    finish_at(root.root);
  }
  r.iterations = root.iterations;
  if (root.converged) {
    r.status = Status::CONVERGED;
    r.message = "converged to rel_tol after " + std::to_string(root.iterations) + " iterations";
  } else {
    r.status = Status::NOT_CONVERGED;
    r.message = "iteration limit " + std::to_string(opt.max_iterations) + " reached; bracket [" +
                FormatNumber(root.lower) + ", " + FormatNumber(root.upper) + "]";
  }
  return r;
}

}  // namespace

ForceBreakdown MeanForwardForce(const forcelaw::ForceLaw& law, const Waveform& wave,
                                const Options& options, double wave_efficiency) {
  return MeanForwardForceImpl(ForceLawRef{law}, wave, options, wave_efficiency);
}

ForceBreakdown MeanForwardForce(const StressFunction& law, const Waveform& wave,
                                const Options& options, double wave_efficiency) {
  return MeanForwardForceImpl(StressFunctionLaw{law}, wave, options, wave_efficiency);
}

Result Solve(const forcelaw::ForceLaw& law, const Waveform& wave, const Options& options) {
  return SolveImpl(ForceLawRef{law}, wave, options);
}

Result Solve(const StressFunction& law, const Waveform& wave, const Options& options) {
  return SolveImpl(StressFunctionLaw{law}, wave, options);
}

std::string Result::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << EnumName(status) << ": eta = " << wave_efficiency
     << ", speed per cycle = " << speed_per_cycle << " L, lambda/L = " << wavelength_over_length
     << " (" << message << ")";
  return os.str();
}

}  // namespace grft::rft
