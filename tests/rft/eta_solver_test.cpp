// The cycle-averaged η solve (issue 21 item 4) against a frozen copy of the
// solver it replaced: the quadrature of Eq. 9 as it stood before the Newton
// solver (panels graded from s = |u_x(θ = 0)|/a, clamped at 1e-12, for every
// η including 0), its root found here by plain bisection to 1e-13 relative,
// a second method independent of the library's root finder and of its dual
// numbers. Every shipped parameter set × head model × A/λ × ξ × kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "grft/core/quadrature.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/sinusoid.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace grft::rft {
namespace {

// ---- the previous evaluation of Eq. 9 (cycle_averaged.cpp before the
// Newton solver), kept verbatim in its arithmetic ----------------------------
struct Frozen {
  const forcelaw::ForceLaw& law;
  const Options& opt;
  double a, q, lambda, xi, h;
  GaussLegendre rule;

  Frozen(const forcelaw::ForceLaw& l, const Waveform& w, const Options& o)
      : law(l),
        opt(o),
        a(kinematics::MaxSlope(w.amplitude_ratio)),
        q(kinematics::ArcLengthPerWavelength(w.amplitude_ratio)),
        lambda(w.body_length_m / (w.periods * q)),
        xi(w.periods),
        h(w.body_height_m),
        rule(o.points_per_panel) {}

  static double Sgn(double v) { return (v > 0) - (v < 0); }

  forcelaw::Components<double> Head(double s, double c) const {
    if (IsCylinderHead(opt.head)) return {0.0, law.CylinderTotalForceSC(s, c).par};
    const double k = HeadCapAreaFactor(opt.head, law.head_cap_area_m2());
    const auto F = law.HeadCapForceSC(s, c, 0.0);
    return {k * F.perp, k * F.par};
  }

  double Net(double eta) const {
    double body_drag = 0, thrust_N = 0, head_N = 0;
    if (a == 0.0) {
      const auto P = law.BodyStressSC(0.0, 1.0, eta * opt.wave_speed_m_s);
      double drag = (eta > 0 ? 1.0 : 0.0) * P.par * xi * lambda * h;
      if (opt.body_force.mode == ThrustScaleMode::ELEMENT_FORCE) drag *= opt.body_force.scale;
      body_drag = drag;
    }
    double bp[40];
    int nb = 0;
    if (a != 0.0) {
      const double ux0 = opt.kinematics == Kinematics::LATERAL ? eta : eta - 1.0 + q;
      double delta = std::clamp(std::fabs(ux0) / std::max(a, 1e-300), 1e-12, kPi / 2);
      bp[nb++] = 0.0;
      while (delta < kPi / 2 / 1.5 && nb < 38) {
        bp[nb++] = delta;
        delta *= 4.0;
      }
      bp[nb++] = kPi / 2;
    }
    double thrust = 0, drag = 0, head = 0, head_w = 0;
    const bool has_head = opt.head != HeadModel::NONE && law.has_head_cap();
    const bool follows = has_head && !IsConstantHead(opt.head);
    const auto& x = rule.nodes();
    const auto& w = rule.weights();
    for (int p = 0; p + 1 < nb; ++p) {
      const double half = 0.5 * (bp[p + 1] - bp[p]), mid = 0.5 * (bp[p + 1] + bp[p]);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double s = mid + half * x[i], wi = half * w[i];
        const double tan_t = a * std::sin(s);
        const double cos_t = 1.0 / std::sqrt(1.0 + tan_t * tan_t), sin_t = tan_t * cos_t;
        double ux, uy;
        if (opt.kinematics == Kinematics::LATERAL) {
          ux = eta;
          uy = tan_t;
        } else {
          ux = eta - 1.0 + q * cos_t;
          uy = q * sin_t;
        }
        const double ut = ux * cos_t + uy * sin_t, un = -ux * sin_t + uy * cos_t;
        const double umag = std::sqrt(ux * ux + uy * uy);
        const double sp = umag > 0 ? std::fabs(un) / umag : 0.0;
        const double cp = umag > 0 ? std::fabs(ut) / umag : 1.0;
        const double speed = umag * opt.wave_speed_m_s;
        const auto P = law.BodyStressSC(sp, cp, speed);
        const double sec = 1.0 / cos_t;
        thrust += wi * P.perp * Sgn(un) * sin_t * sec;
        drag += wi * P.par * Sgn(ut) * cos_t * sec;
        if (follows) {
          const auto F = Head(sp, cp);
          const double fx = F.perp * Sgn(un) * sin_t - F.par * Sgn(ut) * cos_t;
          const double hw = opt.kinematics == Kinematics::LATERAL ? 1.0 : sec;
          head += wi * fx * hw;
          head_w += wi * hw;
        }
      }
    }
    if (nb > 0) {
      const double body = (2.0 / kPi) * xi * lambda * h;
      thrust_N = body * thrust * opt.body_force.normal_factor();
      body_drag = body * drag * opt.body_force.parallel_factor();
    }
    if (follows && nb > 0) head_N = opt.head_scale * head / head_w;
    if (follows && nb == 0) head_N = -opt.head_scale * Head(0.0, 1.0).par * (eta > 0 ? 1.0 : 0.0);
    if (has_head && IsConstantHead(opt.head)) head_N = -opt.head_scale * Head(0.0, 1.0).par;
    return thrust_N - body_drag + head_N;
  }
};

// Bisection of the frozen F̄_x on [0, 1] to a bracket of 1e-13 relative.
double BisectEta(const Frozen& fz) {
  double lo = 0, hi = 1;
  double flo = fz.Net(lo);
  while (hi - lo > 1e-13 * lo || lo == 0) {
    const double mid = 0.5 * (lo + hi);
    const double fm = fz.Net(mid);
    if (fm == 0) return mid;
    if ((fm > 0) == (flo > 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
    if (hi - lo < 1e-300) break;
  }
  return 0.5 * (lo + hi);
}

std::vector<std::string> ShippedSets() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GRFT_SOURCE_DIR) + "/fits")) {
    if (e.path().extension() != ".toml") continue;
    // The 3D RFT sets (model = "li2013") are not element force laws.
    if (e.path().filename().string().find("rft3d") != std::string::npos) continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(EtaSolver, AgreesWithTheFrozenSolverOnEveryShippedSetHeadAndWaveform) {
  const auto sets = ShippedSets();
  ASSERT_GE(sets.size(), 6u);
  int cases = 0, no_thrust = 0, max_evals = 0, sum_evals = 0, converged = 0;
  double worst = 0;
  for (const auto& file : sets) {
    const auto p = forcelaw::LoadParameterSet(file);
    for (const auto& row : kHeadModelNames.rows) {
      const HeadModel head = row.value;
      const std::string name(row.name);
      if (head != HeadModel::NONE && !p.law.has_head_cap()) continue;
      if (IsCylinderHead(head) && !p.law.has_cylinder_total()) continue;
      for (double q : {0.05, 0.2, 0.5, 1.0, 2.0}) {
        for (double xi : {0.5, 1.0, 2.0}) {
          for (auto kin : {Kinematics::LATERAL, Kinematics::INEXTENSIBLE}) {
            Waveform w;
            w.amplitude_ratio = q;
            w.periods = xi;
            w.body_length_m = p.body.length_m;
            w.body_height_m = p.body.height_m;
            Options o;
            o.head = head;
            o.kinematics = kin;
            const std::string what = file + " head " + name + " A/lambda " +
                                     std::to_string(q) + " xi " + std::to_string(xi) + " " +
                                     std::string(EnumName(kin));
            const Frozen fz(p.law, w, o);
            const Result r = Solve(p.law, w, o);
            ++cases;
            // F̄_x(0) with the panels for η = 0 exactly: no further from the
            // converged quadrature (frozen, 40 points per panel) than the
            // frozen one at 14 points was (or within 1e-12 of the thrust).
            Options fine = o;
            fine.points_per_panel = 40;
            const double f0 = Frozen(p.law, w, fine).Net(0.0), f1 = fz.Net(1.0);
            const double scale = MeanForwardForce(p.law, w, o, 0.0).thrust_N;
            EXPECT_LE(std::fabs(MeanForwardForce(p.law, w, o, 0.0).net() - f0),
                      std::max(2 * std::fabs(fz.Net(0.0) - f0), 1e-12 * scale))
                << what;
            EXPECT_NEAR(MeanForwardForce(p.law, w, o, 1.0).net(), f1, 1e-12 * std::fabs(f1)) << what;
            if (!(fz.Net(0.0) > 0)) {
              EXPECT_EQ(r.status, Status::NO_THRUST) << what << ": " << r.message;
              EXPECT_EQ(r.wave_efficiency, 0.0) << what;
              ++no_thrust;
              continue;
            }
            ASSERT_GT(fz.Net(0.0), 0.0);
            ASSERT_LT(fz.Net(1.0), 0.0) << what;
            ASSERT_EQ(r.status, Status::CONVERGED) << what << ": " << r.message;
            const double ref = BisectEta(fz);
            const double rel = std::fabs(r.wave_efficiency / ref - 1);
            worst = std::max(worst, rel);
            EXPECT_LT(rel, 1e-9) << what << ": eta " << r.wave_efficiency << " vs " << ref;
            // The reported breakdown is at the reported η, and balances.
            const auto fb = MeanForwardForce(p.law, w, o, r.wave_efficiency);
            EXPECT_NEAR(r.thrust_N, fb.thrust_N, 1e-12 * fb.thrust_N) << what;
            EXPECT_NEAR(r.net_force_N, fb.net(), 1e-12 * fb.thrust_N) << what;
            EXPECT_LT(std::fabs(r.net_force_N), 1e-9 * r.thrust_N) << what;
            // F̄_x(0), then one evaluation per iteration (F̄_x(1) needs none
            // when the drag at ψ = 0 is positive, as in every shipped set).
            EXPECT_EQ(r.force_evaluations, r.iterations + 1) << what;
            max_evals = std::max(max_evals, r.force_evaluations);
            sum_evals += r.force_evaluations;
            ++converged;
          }
        }
      }
    }
  }
  EXPECT_GT(cases, 500);
  // Newton's convergence checks dF̄/dη from the dual pass: with a wrong
  // derivative the safeguard bisects (~30 evaluations for 1e-9).
  EXPECT_LT(double(sum_evals) / converged, 6.0);
  EXPECT_LE(max_evals, 12);
  std::printf("%d cases (%d NO_THRUST), worst |eta/eta_frozen - 1| = %.2e, force evaluations "
              "per solve %.2f on average, at most %d\n",
              cases, no_thrust, worst, double(sum_evals) / std::max(converged, 1), max_evals);
}

TEST(EtaSolver, NoThrustWaveformsStayNoThrust) {
  // A head far heavier than the body's thrust: F̄_x(0) < 0 in the frozen
  // solver, so the waveform cannot swim; and a straight body (A/λ = 0).
  const auto p = forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  for (auto head : {HeadModel::FLAT, HeadModel::FLAT_CONSTANT, HeadModel::BLOCK}) {
    for (double q : {0.0, 0.02, 0.2}) {
      Waveform w;
      w.amplitude_ratio = q;
      w.body_length_m = p.body.length_m;
      w.body_height_m = p.body.height_m;
      Options o;
      o.head = head;
      o.head_scale = 1000;
      ASSERT_FALSE(Frozen(p.law, w, o).Net(0.0) > 0);
      const Result r = Solve(p.law, w, o);
      EXPECT_EQ(r.status, Status::NO_THRUST) << r.message;
      EXPECT_EQ(r.wave_efficiency, 0.0);
    }
  }
}

TEST(EtaSolver, StressFunctionSolveKeepsTheBracketingSolver) {
  // A law given as a callable has no derivative: TOMS 748 on [0, 1]. It
  // agrees with the ForceLaw (Newton) path for the same equations.
  const auto p = forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  const StressFunction f = [&](double psi) { return p.law.BodyStress(psi, 1.0); };
  for (double q : {0.05, 0.2, 1.0}) {
    Waveform w;
    w.amplitude_ratio = q;
    const Result a = Solve(f, w, Options{});
    const Result b = Solve(p.law, w, Options{});
    ASSERT_EQ(a.status, Status::CONVERGED) << a.message;
    ASSERT_EQ(b.status, Status::CONVERGED) << b.message;
    EXPECT_NEAR(a.wave_efficiency / b.wave_efficiency, 1.0, 1e-9) << q;
  }
}


TEST(EtaSolver, NegativeDragAtEtaOneIsIntegratedAsBefore) {
  // P∥(0) = C_F + C_L < 0 (a non-dissipative sidewall): F̄_x(1) is not
  // decided from the drag's sign but integrated, > 0 as in the frozen
  // solver, so the status is NOT_CONVERGED, at η = 1.
  const auto p = forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  auto side = p.law.rod_sidewall();
  side.C_F = -side.C_L - 0.5 * std::fabs(side.C_F);
  const auto law = forcelaw::ForceLaw::Rod(side, p.law.rod_endcap(), p.law.geometry());
  ASSERT_LT(law.BodyStress(0.0, 1.0).par, 0.0);
  Waveform w;
  w.amplitude_ratio = 0.2;
  const Options o;
  const Frozen fz(law, w, o);
  ASSERT_GT(fz.Net(0.0), 0.0);
  ASSERT_GT(fz.Net(1.0), 0.0);
  const Result r = Solve(law, w, o);
  EXPECT_EQ(r.status, Status::NOT_CONVERGED) << r.message;
  EXPECT_EQ(r.wave_efficiency, 1.0);
  EXPECT_NEAR(r.net_force_N, fz.Net(1.0), 1e-12 * r.thrust_N);
  EXPECT_EQ(r.force_evaluations, 3);  // F̄_x(0), F̄_x(1), and the breakdown at 1
}

TEST(EtaSolver, IterationLimitReportsTheBreakdownAtTheReportedEta) {
  const auto p = forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml");
  Waveform w;
  w.amplitude_ratio = 0.2;
  Options o;
  o.head = HeadModel::FLAT;
  o.max_iterations = 1;
  const Result r = Solve(p.law, w, o);
  EXPECT_EQ(r.status, Status::NOT_CONVERGED) << r.message;
  EXPECT_EQ(r.iterations, 1);
  const auto fb = MeanForwardForce(p.law, w, o, r.wave_efficiency);
  EXPECT_EQ(r.thrust_N, fb.thrust_N);
  EXPECT_EQ(r.net_force_N, fb.net());
  o.max_iterations = 100;
  const Result full = Solve(p.law, w, o);
  EXPECT_EQ(full.status, Status::CONVERGED);
  EXPECT_GT(std::fabs(r.wave_efficiency / full.wave_efficiency - 1), 1e-6);  // one step is not enough
}

}  // namespace
}  // namespace grft::rft
