#include "grft/rft/cycle_averaged.hpp"
#include "grft/core/units.hpp"

#include <gsl/gsl_sf_ellint.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/sinusoid.hpp"

namespace grft::rft {
namespace {

const std::string kFits = std::string(GRFT_SOURCE_DIR) + "/fits/";
const char* kGranular[] = {"glass-3mm-lp.toml", "glass-3mm-cp.toml", "plastic-6mm.toml",
                           "glass-0.3mm-lp.toml", "glass-0.3mm-cp.toml"};

forcelaw::ParameterSet Load(const std::string& f) { return forcelaw::LoadParameterSet(kFits + f); }

Waveform WaveFor(const forcelaw::ParameterSet& p, double q) {
  Waveform w;
  w.amplitude_ratio = q;
  w.body_length_m = p.body.length_m;
  w.body_height_m = p.body.height_m;
  return w;
}

// Exact η of the viscous law (Eq. 10) for the sinusoid, derived in
// docs/models.md: with a = 2πA/λ, m = a²/(1+a²), r = C_N/C_L,
//   S = <sin²θ/cosθ> = (2/π)[√(1+a²) E(m) − K(m)/√(1+a²)],
//   C = <cos θ>     = (2/π) K(m)/√(1+a²),
//   η = (r − 1) S / (r S + C),
// the same for lateral and inextensible kinematics.
double ViscousEta(double r, double q) {
  const double a = 2 * kPi * q;
  const double k = a / std::sqrt(1 + a * a);
  const double K = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
  const double E = gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);
  const double S = 2 / kPi * (std::sqrt(1 + a * a) * E - K / std::sqrt(1 + a * a));
  const double C = 2 / kPi * K / std::sqrt(1 + a * a);
  return (r - 1) * S / (r * S + C);
}

TEST(CycleAveragedRft, ViscousLawMatchesExactClosedForm) {
  const auto p = Load("viscous-ratio-2.toml");
  for (auto kin : {Kinematics::LATERAL, Kinematics::INEXTENSIBLE}) {
    Options o;
    o.kinematics = kin;
    for (double q : {0.01, 0.05, 0.1, 0.2, 0.35, 0.6, 1.0}) {
      const Result r = Solve(p.law, WaveFor(p, q), o);
      ASSERT_EQ(r.status, Status::CONVERGED) << r.message;
      EXPECT_NEAR(r.wave_efficiency / ViscousEta(2.0, q), 1.0, 1e-9)
          << "A/lambda = " << q << ", " << EnumName(kin);
    }
  }
}

TEST(CycleAveragedRft, ViscousLawTendsToGrayHancockAtSmallAmplitude) {
  // Gray & Hancock (1955), Taylor (1951): η → ½ (C_N/C_L − 1)(2πA/λ)².
  const auto p = Load("viscous-ratio-2.toml");
  double prev_dev = 1.0;
  for (double q : {0.02, 0.01, 0.005}) {
    const double eta = Solve(p.law, WaveFor(p, q), Options{}).wave_efficiency;
    const double gh = 0.5 * (2.0 - 1.0) * std::pow(2 * kPi * q, 2);
    const double dev = std::fabs(eta / gh - 1);
    EXPECT_LT(dev, 3.0 * std::pow(2 * kPi * q, 2));  // next term is O(a²)
    EXPECT_LT(dev, prev_dev / 3.5);                 // and shrinks like q²
    prev_dev = dev;
  }
}

TEST(CycleAveragedRft, EfficiencyVanishesWithAmplitude) {
  for (const char* f : kGranular) {
    const auto p = Load(f);
    const Result r0 = Solve(p.law, WaveFor(p, 0.0), Options{});
    EXPECT_EQ(r0.status, Status::NO_THRUST) << f;
    EXPECT_EQ(r0.wave_efficiency, 0.0);
    double prev = 0;
    for (double q : {1e-4, 1e-3, 1e-2}) {
      const double eta = Solve(p.law, WaveFor(p, q), Options{}).wave_efficiency;
      EXPECT_GT(eta, prev) << f << " A/lambda = " << q;
      prev = eta;
    }
    EXPECT_LT(Solve(p.law, WaveFor(p, 1e-4), Options{}).wave_efficiency, 1e-4) << f;
  }
}

TEST(CycleAveragedRft, GranularEfficiencyLiesInOpenUnitInterval) {
  for (const char* f : kGranular) {
    const auto p = Load(f);
    for (auto head : {HeadModel::NONE, HeadModel::FLAT}) {
      Options o;
      o.head = head;
      for (double q = 0.02; q <= 1.0; q += 0.07) {
        const Result r = Solve(p.law, WaveFor(p, q), o);
        ASSERT_EQ(r.status, Status::CONVERGED) << f << " " << q << ": " << r.message;
        EXPECT_GT(r.wave_efficiency, 0.0);
        EXPECT_LT(r.wave_efficiency, 1.0);
        // The root really balances the forces.
        EXPECT_LT(std::fabs(r.net_force_N), 1e-8 * r.thrust_N) << f << " " << q;
        EXPECT_NEAR(r.speed_per_cycle, r.wave_efficiency * r.wavelength_over_length, 1e-15);
      }
    }
  }
}

TEST(CycleAveragedRft, EfficiencyIsUnchangedWhenAllForcesScale) {
  // Sec. 2.4.1: "Eqn. 9 is unchanged if all forces are scaled by the same factor".
  for (const char* f : kGranular) {
    const auto p = Load(f);
    std::vector<double> v;
    for (const auto& nv : p.law.Parameters()) {
      const bool is_angle = nv.name.find("gamma") != std::string::npos;
      v.push_back(is_angle ? nv.value : 3.7 * nv.value);
    }
    const auto scaled = p.law.WithParameters(v);
    for (auto head : {HeadModel::NONE, HeadModel::FLAT, HeadModel::FLAT_CONSTANT}) {
      Options o;
      o.head = head;
      const double a = Solve(p.law, WaveFor(p, 0.23), o).wave_efficiency;
      const double b = Solve(scaled, WaveFor(p, 0.23), o).wave_efficiency;
      EXPECT_NEAR(a, b, 1e-9 * a) << f << " head " << HeadModelToString(head);
    }
  }
}

// A second, independent evaluation of Eq. 9 as printed: adaptive quadrature
// over x ∈ [0, λ] of (P⊥|sin θ| − P∥ cos θ)√(1+tan²θ) h using the Eq. 1-4
// kinematics of TravelingWave, plus the Eq. 8 head average, and a bisection
// for the root. Valid for lateral kinematics with 0 <= η < 1.
double EtaByDirectQuadrature(const forcelaw::ForceLaw& law, const Waveform& w, bool flat_head) {
  const double lambda = kinematics::WavelengthForBody(w.body_length_m, w.periods, w.amplitude_ratio);
  const kinematics::TravelingWave wave{w.amplitude_ratio * lambda, lambda, 1.0};
  auto net = [&](double eta) {
    auto integrand = [&](double x) {
      const double theta = std::atan(wave.Slope(x, 0.0));
      const double psi = wave.AttackAngle(x, 0.0, eta);
      const double speed = std::hypot(eta, wave.LateralVelocity(x, 0.0));
      const auto P = law.BodyStress(psi, speed);
      const double fx = P.perp * std::fabs(std::sin(theta)) - P.par * std::cos(theta);  // Eq. 5
      double head = 0;
      if (flat_head) {
        const auto F = law.HeadCapForce(psi, speed);
        head = (F.perp * std::fabs(std::sin(theta)) - F.par * std::cos(theta)) / lambda;  // Eq. 7-8
      }
      return w.periods * fx * std::sqrt(1 + std::pow(std::tan(theta), 2)) * w.body_height_m + head;
    };
    return IntegrateAdaptive(integrand, 0.0, lambda, 1e-15, 1e-13).value;
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(CycleAveragedRft, AgreesWithIndependentQuadratureOfEq9) {
  for (const char* f : kGranular) {
    const auto p = Load(f);
    for (double q : {0.03, 0.12, 0.25, 0.5}) {
      for (bool flat : {false, true}) {
        Options o;
        o.head = flat ? HeadModel::FLAT : HeadModel::NONE;
        const double eta = Solve(p.law, WaveFor(p, q), o).wave_efficiency;
        const double ref = EtaByDirectQuadrature(p.law, WaveFor(p, q), flat);
        EXPECT_NEAR(eta, ref, 2e-9 * ref) << f << " A/lambda = " << q << " flat = " << flat;
      }
    }
  }
}

TEST(CycleAveragedRft, QuadratureIsConvergedAtDefaultResolution) {
  for (const char* f : kGranular) {
    const auto p = Load(f);
    for (double q : {0.01, 0.1, 0.3}) {
      Options coarse, fine;
      fine.points_per_panel = 40;
      fine.rel_tol = 1e-13;
      coarse.head = fine.head = HeadModel::FLAT;
      const double a = Solve(p.law, WaveFor(p, q), coarse).wave_efficiency;
      const double b = Solve(p.law, WaveFor(p, q), fine).wave_efficiency;
      EXPECT_NEAR(a, b, 1e-9 * b) << f << " A/lambda = " << q;
    }
  }
}

TEST(CycleAveragedRft, HeadModelsOrderTheEfficiency) {
  for (const char* f : kGranular) {
    const auto p = Load(f);
    const Waveform w = WaveFor(p, 0.2);
    Options none, flat, constant, zero;
    flat.head = HeadModel::FLAT;
    constant.head = HeadModel::FLAT_CONSTANT;
    zero.head = HeadModel::FLAT;
    zero.head_scale = 0.0;
    const double e_none = Solve(p.law, w, none).wave_efficiency;
    const double e_flat = Solve(p.law, w, flat).wave_efficiency;
    const double e_const = Solve(p.law, w, constant).wave_efficiency;
    EXPECT_GT(e_none, e_flat) << f;
    EXPECT_GT(e_flat, e_const) << f;  // face-on at maximum drag is the most drag
    EXPECT_EQ(Solve(p.law, w, zero).wave_efficiency, e_none) << f;
  }
}

// Eq. 11 by hand from Table 1's numbers (not through forcelaw): the axial
// force F∥ᵀ(ψ) = 2lr C_F cos ψ + πr² C_S sin β₀', tan β₀' = cot γ₀ cos ψ, on
// the measured cylinder of Fig. 8 / Fig. 20 (2r = 1.58 cm, l = 4 cm).
double AxialCylinderForceByHand(double C_S, double C_F, double gamma0_deg, double psi) {
  const double r = 0.0079, l = 0.04;
  const double cot_g = 1 / std::tan(gamma0_deg * kPi / 180);
  return 2 * l * r * C_F * std::cos(psi) + kPi * r * r * C_S * std::sin(std::atan(cot_g * std::cos(psi)));
}

// η by direct adaptive quadrature of Eq. 9 (lateral kinematics, as
// EtaByDirectQuadrature) with a head whose mean forward force per period is
// ⟨head_fx(ψ, θ)⟩ over x (Eq. 8), and a bisection.
template <class Head>
double EtaWithHead(const forcelaw::ForceLaw& law, const Waveform& w, Head head_fx) {
  const double lambda = kinematics::WavelengthForBody(w.body_length_m, w.periods, w.amplitude_ratio);
  const kinematics::TravelingWave wave{w.amplitude_ratio * lambda, lambda, 1.0};
  auto net = [&](double eta) {
    auto integrand = [&](double x) {
      const double theta = std::atan(wave.Slope(x, 0.0));
      const double psi = wave.AttackAngle(x, 0.0, eta);
      const auto P = law.BodyStress(psi, 1.0);
      const double fx = P.perp * std::fabs(std::sin(theta)) - P.par * std::cos(theta);  // Eq. 5
      return w.periods * fx * std::sqrt(1 + std::pow(std::tan(theta), 2)) * w.body_height_m +
             head_fx(psi, theta) / lambda;
    };
    return IntegrateAdaptive(integrand, 0.0, lambda, 1e-15, 1e-13).value;
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Issue 19: the flat head read as the whole measured cylinder of Eq. 11
// recovers the thesis's 0.4 <= η <= 0.65 for the sandfish in 0.3 mm glass
// (Sec. 2.4.1, Fig. 14A). The audit's numbers at A/λ = 0.22: F∥ᵀ(0) = 2.74 N
// (LP) and 5.20 N (CP); η = 0.52 / 0.37 with the head following θ and
// 0.43 / 0.25 always face-on.
TEST(CycleAveragedRft, CylinderHeadReadingsReproduceTheAuditAndTheThesisBounds) {
  struct Case {
    const char* file;
    double C_S, C_F, gamma0_deg;  // Table 1
    double axial0_N, eta_follow, eta_constant;  // the audit's numbers
  };
  for (const Case& k : {Case{"glass-0.3mm-lp.toml", 5100, 2800, 13.84, 2.74, 0.52, 0.43},
                        Case{"glass-0.3mm-cp.toml", 7700, 5900, 12.21, 5.20, 0.37, 0.25}}) {
    const auto p = Load(k.file);
    const double f0 = AxialCylinderForceByHand(k.C_S, k.C_F, k.gamma0_deg, 0.0);
    EXPECT_NEAR(f0, k.axial0_N, 0.005) << k.file;
    for (double psi : {0.0, 0.4, 1.1, kPi / 2})
      EXPECT_NEAR(p.law.CylinderTotalForce(psi).par,
                  AxialCylinderForceByHand(k.C_S, k.C_F, k.gamma0_deg, psi), 1e-12 * f0)
          << k.file << " psi " << psi;
    const Waveform w = WaveFor(p, 0.22);
    Options follow, constant, flat, none;
    follow.head = HeadModel::CYLINDER;
    constant.head = HeadModel::CYLINDER_CONSTANT;
    flat.head = HeadModel::FLAT;
    const Result rf = Solve(p.law, w, follow), rc = Solve(p.law, w, constant);
    ASSERT_EQ(rf.status, Status::CONVERGED) << rf.message;
    ASSERT_EQ(rc.status, Status::CONVERGED) << rc.message;
    // Face-on: a constant −F∥ᵀ(0).
    EXPECT_NEAR(rc.head_force_N, -f0, 1e-12 * f0) << k.file;
    const double ref_c = EtaWithHead(p.law, w, [&](double, double) { return -f0; });
    EXPECT_NEAR(rc.wave_efficiency, ref_c, 2e-9) << k.file;
    // Following θ: Eq. 7 averaged over x (Eq. 8) with a signed sin θ, whose
    // F⊥ᵀ term vanishes on average: −⟨F∥ᵀ(ψ) cos θ⟩ (η < 1: u·t̂ > 0).
    const double ref_f = EtaWithHead(p.law, w, [&](double psi, double theta) {
      return -AxialCylinderForceByHand(k.C_S, k.C_F, k.gamma0_deg, psi) * std::cos(theta);
    });
    EXPECT_NEAR(rf.wave_efficiency, ref_f, 2e-9) << k.file;
    EXPECT_NEAR(rf.wave_efficiency, k.eta_follow, 0.005) << k.file;
    EXPECT_NEAR(rc.wave_efficiency, k.eta_constant, 0.005) << k.file;
    // More drag than the cap alone in either reading.
    EXPECT_LT(rf.wave_efficiency, Solve(p.law, w, flat).wave_efficiency) << k.file;
    EXPECT_LT(rc.wave_efficiency, rf.wave_efficiency) << k.file;
  }
  // The spread over both packings, NH of LP down to the face-on cylinder of
  // CP at A/λ = 0.22, brackets the thesis's 0.4-0.65 (the cap: 0.57-0.71).
}

TEST(CycleAveragedRft, CylinderHeadNeedsTheEq11Cylinder) {
  const auto p = Load("glass-3mm-lp.toml");
  Options o;
  o.head = HeadModel::CYLINDER;
  try {
    Solve(p.law, WaveFor(p, 0.2), o);
    FAIL() << "expected grft::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "head = cylinder is the whole measured cylinder of Eq. 11 and needs an eq12 law, but "
                 "the law is eq13 (use head = flat or flat-constant)");
  }
}

// The robot's block head (Sec. 4.6, Fig. 48A): the cap's forces scaled to
// 27.5 cm², which is the flat head with head_scale = 27.5 cm² / (b·w).
TEST(CycleAveragedRft, BlockHeadIsTheCapScaledToTheRobotsHeadArea) {
  const auto p = Load("plastic-6mm.toml");
  const Waveform w = WaveFor(p, 0.2);
  Options block, scaled;
  block.head = HeadModel::BLOCK;
  scaled.head = HeadModel::FLAT;
  scaled.head_scale = 27.5e-4 / (0.016 * 0.016);  // the 1.6 × 1.6 cm rod end (Table 2)
  const Result a = Solve(p.law, w, block), b = Solve(p.law, w, scaled);
  EXPECT_NEAR(a.wave_efficiency, b.wave_efficiency, 1e-12);
  EXPECT_NEAR(a.head_force_N, b.head_force_N, 1e-12 * std::fabs(b.head_force_N));
}

// Fig. 26's grey line, the RFT of a continuous body for the robot: plastic-
// 6mm, A/λ = 0.2, ξ = 1, flat head, L = 0.48 m, the thesis's lateral
// kinematics: 0.824 in grft and in the audit's independent solver (issue
// 19); inextensible kinematics give 0.839.
TEST(CycleAveragedRft, ContinuousRobotBodyMatchesTheAuditsIndependentSolver) {
  const auto p = Load("plastic-6mm.toml");
  Waveform w = WaveFor(p, 0.2);
  w.body_length_m = 0.48;
  Options o;
  o.head = HeadModel::FLAT;
  const double eta = Solve(p.law, w, o).wave_efficiency;
  EXPECT_NEAR(eta, 0.824, 5e-4);
  EXPECT_NEAR(eta, EtaByDirectQuadrature(p.law, w, true), 2e-9);
}

TEST(CycleAveragedRft, ThrustScaleModes) {
  const auto p = Load("glass-3mm-lp.toml");
  const Waveform w = WaveFor(p, 0.2);
  Options base, elem, normal, elem_fh, base_fh;
  elem.body_force = elem_fh.body_force = {0.5, ThrustScaleMode::ELEMENT_FORCE};
  normal.body_force = {0.5, ThrustScaleMode::NORMAL_FORCE};
  EXPECT_EQ(Options{}.body_force.mode, ThrustScaleMode::ELEMENT_FORCE);  // Fig. 15 caption
  elem_fh.head = base_fh.head = HeadModel::FLAT;
  const double e0 = Solve(p.law, w, base).wave_efficiency;
  // Scaling the whole element force without a head changes nothing...
  EXPECT_NEAR(Solve(p.law, w, elem).wave_efficiency, e0, 1e-9 * e0);
  // ...with a head it weakens the body against the head...
  EXPECT_LT(Solve(p.law, w, elem_fh).wave_efficiency, Solve(p.law, w, base_fh).wave_efficiency);
  // ...and halving only the normal force lowers η.
  EXPECT_LT(Solve(p.law, w, normal).wave_efficiency, e0 - 0.05);
}

TEST(CycleAveragedRft, RejectsBadInputWithClearMessages) {
  const auto visc = Load("viscous-ratio-2.toml");
  Options o;
  o.head = HeadModel::FLAT;
  try {
    Solve(visc.law, WaveFor(visc, 0.2), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "head = flat needs head-cap forces, but force law eq10 has none (use head = none)");
  }
  const auto p = Load("glass-3mm-lp.toml");
  Waveform w = WaveFor(p, std::nan(""));
  try {
    Solve(p.law, w, Options{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "amplitude_ratio = nan is outside [0, 10]");
  }
  Options bad;
  bad.rel_tol = 0.5;
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_EQ(err, "rel_tol = 0.5 is outside [1e-15, 1e-2]");
  try {
    ParseEnum<HeadModel>("round", "head");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "head = 'round': allowed: none | flat | flat-constant | cylinder | cylinder-constant | block");
  }
  bad = Options{};
  bad.body_force.scale = -1;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_EQ(err, "thrust_scale = -1 is outside [0, 1000]");
}

TEST(CycleAveragedRft, EfficiencyDependsOnPeriodsOnlyThroughTheHead) {
  // Without a head the body force is ξ times the per-wavelength force, so η
  // does not depend on ξ; with a head, more body per head raises η.
  const auto p = Load("glass-3mm-lp.toml");
  Waveform w1 = WaveFor(p, 0.2), w2 = w1;
  w2.periods = 2.0;
  EXPECT_NEAR(Solve(p.law, w1, Options{}).wave_efficiency,
              Solve(p.law, w2, Options{}).wave_efficiency, 1e-12);
  Options fh;
  fh.head = HeadModel::FLAT;
  // Fixed L: λ halves with ξ = 2, so body force per head is the same (ξλ = L/(Λ/λ)).
  EXPECT_NEAR(Solve(p.law, w1, fh).wave_efficiency, Solve(p.law, w2, fh).wave_efficiency, 1e-9);
  Waveform longer = w1;
  longer.body_length_m *= 2;
  EXPECT_GT(Solve(p.law, longer, fh).wave_efficiency, Solve(p.law, w1, fh).wave_efficiency);
}

}  // namespace
}  // namespace grft::rft
