// Time-resolved RFT of a finite swimmer, checked against: the exact force
// law (balance residuals), virtual work (actuator = dissipated power), rigid
// invariance, the cycle-averaged solver (no-recoil limit), and the
// small-amplitude theory of a finite viscous swimmer with recoil.
#include "grft/rft/time_resolved.hpp"
#include "grft/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace grft::rft {
namespace {

using kinematics::BodyKind;
using kinematics::BodyShape;
using kinematics::BodyShapeOptions;

forcelaw::ParameterSet Load(const std::string& name) {
  return forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
}

TEST(ElementLaw, TableMatchesExactLawAndItsDerivative) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> psi_dist(0.0, kPi / 2);
  for (const char* name : {"glass-3mm-lp", "glass-3mm-cp", "plastic-6mm", "glass-0.3mm-lp"}) {
    const auto set = Load(name);
    const ElementLaw table(set.law);
    double worst = 0, worst_d = 0;
    for (int i = 0; i < 2000; ++i) {
      const double psi = psi_dist(rng);
      forcelaw::Components<double> p, dp;
      table.Body(psi, &p, &dp);
      const auto e = set.law.BodyStress(psi, 0.1);
      const double scale = std::fabs(set.law.BodyStress(kPi / 2, 0.1).perp);
      worst = std::max({worst, std::fabs(p.perp - e.perp) / scale, std::fabs(p.par - e.par) / scale});
      const double h = 1e-6;
      const auto ep = set.law.BodyStress(psi + h, 0.1), em = set.law.BodyStress(psi - h, 0.1);
      worst_d = std::max(worst_d, std::fabs(dp.perp - (ep.perp - em.perp) / (2 * h)) / scale);
      table.Cap(psi, &p, &dp);
      const auto c = set.law.HeadCapForce(psi, 0.1);
      const double cs = std::fabs(set.law.HeadCapForce(0.0, 0.1).par);
      worst = std::max({worst, std::fabs(p.perp - c.perp) / cs, std::fabs(p.par - c.par) / cs});
    }
    EXPECT_LT(worst, 1e-11) << name;
    EXPECT_LT(worst_d, 1e-7) << name;
  }
}

struct Case {
  const char* law;
  BodyKind kind;
  double q, xi;
  int segments;
  HeadModel head;
};

TEST(Swim, ForceAndTorqueBalanceAtEveryInstantWithTheExactLaw) {
  // Every instant's velocity, put back into the exact (untabulated) law,
  // leaves net force and torque below 1e-10 of Σ|f|.
  const Case cases[] = {{"glass-3mm-lp", BodyKind::SINUSOID, 0.2, 1.0, 0, HeadModel::FLAT},
                        {"glass-3mm-cp", BodyKind::SINUSOID, 0.35, 0.5, 0, HeadModel::NONE},
                        {"plastic-6mm", BodyKind::ROBOT_EQ32, 0.2, 1.0, 7, HeadModel::FLAT},
                        {"glass-3mm-lp", BodyKind::SEGMENTED_EQ31, 0.1, 1.4, 12, HeadModel::FLAT},
                        {"viscous-ratio-2", BodyKind::SINUSOID, 0.3, 1.3, 0, HeadModel::NONE}};
  for (const Case& c : cases) {
    const auto set = Load(c.law);
    BodyShapeOptions so;
    so.kind = c.kind;
    so.amplitude_ratio = c.q;
    so.periods = c.xi;
    so.segments = c.segments;
    so.elements = 40;
    const BodyShape shape(so);
    SwimOptions opt;
    opt.head = c.head;
    opt.steps_per_cycle = 40;
    const SwimResult r = Swim(ElementLaw(set.law), shape, opt);
    ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
    EXPECT_LT(r.max_residual, 1e-12);
    double worst = 0;
    for (std::size_t k = 0; k < r.history.size(); ++k) {
      const SwimStep& s = r.history[k];
      const BalanceCheck b = CheckBalance(set.law, shape, opt, static_cast<double>(k) / 40,
                                          s.vx_m_s, s.vy_m_s, s.omega_rad_s);
      const double res =
          std::max({std::fabs(b.fx_N), std::fabs(b.fy_N), std::fabs(b.mz_Nm) / (0.5 * so.body_length_m)});
      worst = std::max(worst, res / b.force_scale_N);
    }
    EXPECT_LT(worst, 1e-10) << c.law << " " << EnumName(c.kind);
  }
}

TEST(Swim, ActuatorPowerEqualsDissipatedPower) {
  // Virtual work on a chain of rigid links in force and torque balance:
  // Σ τ_j (θ̇_j − θ̇_{j+1}) = −Σ f·u at every instant, so over a cycle too.
  for (BodyKind kind : {BodyKind::SINUSOID, BodyKind::ROBOT_EQ32}) {
    const auto set = Load("glass-3mm-lp");
    BodyShapeOptions so;
    so.kind = kind;
    so.amplitude_ratio = 0.22;
    so.periods = 0.8;
    so.segments = 7;
    SwimOptions opt;
    opt.head = HeadModel::FLAT;
    opt.frequency_hz = 4.0;
    const SwimResult r = Swim(set.law, so, opt);
    ASSERT_TRUE(r.IsUsable());
    EXPECT_GT(r.dissipated_power_W, 0.0);
    EXPECT_NEAR(r.actuator_power_W / r.dissipated_power_W, 1.0, 1e-9);
    for (const SwimStep& s : r.history) {
      EXPECT_GE(s.dissipated_power_W, 0.0);  // granular forces oppose motion
      EXPECT_NEAR(s.actuator_power_W, s.dissipated_power_W, 1e-9 * r.dissipated_power_W);
    }
    // The per-joint and per-point breakdowns sum to the totals.
    double sj = 0, sp = 0;
    for (double p : r.joint_power_W) sj += p;
    for (double p : r.point_power_W) sp += p;
    EXPECT_NEAR(sj, r.actuator_power_W, 1e-12 * r.actuator_power_W);
    EXPECT_NEAR(sp + r.head_power_W, r.dissipated_power_W, 1e-12 * r.dissipated_power_W);
  }
}

TEST(Swim, GranularCostOfTransportDoesNotDependOnFrequency) {
  // Speed-independent forces (Eq. 13): power and speed both scale with f
  // (Sec. 3.4.8), so η and the CoT do not change; the viscous law's forces
  // grow with f, so its CoT does.
  BodyShapeOptions so;
  SwimOptions a, b;
  a.head = b.head = HeadModel::FLAT;
  a.record_history = b.record_history = false;
  b.frequency_hz = 4.0;
  const auto set = Load("glass-3mm-lp");
  const SwimResult ra = Swim(set.law, so, a), rb = Swim(set.law, so, b);
  EXPECT_NEAR(rb.wave_efficiency, ra.wave_efficiency, 1e-12);
  EXPECT_NEAR(rb.actuator_power_W / ra.actuator_power_W, 4.0, 1e-10);
  EXPECT_NEAR(rb.cost_of_transport_J_per_m / ra.cost_of_transport_J_per_m, 1.0, 1e-10);
  a.head = b.head = HeadModel::NONE;
  const auto visc = Load("viscous-ratio-2");
  const SwimResult va = Swim(visc.law, so, a), vb = Swim(visc.law, so, b);
  EXPECT_NEAR(vb.wave_efficiency, va.wave_efficiency, 1e-12);
  EXPECT_NEAR(vb.cost_of_transport_J_per_m / va.cost_of_transport_J_per_m, 4.0, 1e-9);
}

TEST(Swim, MirrorSymmetryShortcutEqualsTheFullSolve) {
  const auto set = Load("plastic-6mm");
  for (BodyKind kind : {BodyKind::SINUSOID, BodyKind::SEGMENTED_EQ31, BodyKind::ROBOT_EQ32}) {
    BodyShapeOptions so;
    so.kind = kind;
    so.periods = 0.7;
    so.segments = 9;
    so.elements = 40;
    SwimOptions a;
    a.head = HeadModel::FLAT;
    a.steps_per_cycle = 40;
    SwimOptions b = a;
    b.use_symmetry = false;
    const SwimResult ra = Swim(set.law, so, a), rb = Swim(set.law, so, b);
    const std::string k(EnumName(kind));
    EXPECT_NEAR(ra.speed_per_cycle, rb.speed_per_cycle, 1e-9 * rb.speed_per_cycle) << k;
    EXPECT_NEAR(ra.yaw_amplitude_deg, rb.yaw_amplitude_deg, 1e-7) << k;
    EXPECT_NEAR(ra.wave_axis_yaw_amplitude_deg, rb.wave_axis_yaw_amplitude_deg, 1e-7) << k;
    EXPECT_NEAR(ra.actuator_power_W, rb.actuator_power_W, 1e-9 * rb.actuator_power_W) << k;
    for (std::size_t j = 0; j < ra.joint_torque_rms_Nm.size(); ++j)
      EXPECT_NEAR(ra.joint_torque_rms_Nm[j], rb.joint_torque_rms_Nm[j], 1e-9 * rb.peak_joint_torque_Nm);
    for (std::size_t i = 0; i < ra.history.size(); ++i) {
      EXPECT_NEAR(ra.history[i].omega_rad_s, rb.history[i].omega_rad_s, 1e-8) << k << " step " << i;
      for (std::size_t p = 0; p < ra.point_force_y_N[i].size(); p += 7)
        EXPECT_NEAR(ra.point_force_y_N[i][p], rb.point_force_y_N[i][p], 1e-8) << k << " step " << i;
    }
  }
}

TEST(Swim, StartingPoseChangesNothing) {
  const auto set = Load("glass-3mm-lp");
  BodyShapeOptions so;
  so.periods = 0.7;
  SwimOptions a;
  a.head = HeadModel::FLAT;
  SwimOptions b = a;
  b.initial_x_m = 0.31;
  b.initial_y_m = -0.2;
  b.initial_heading_rad = 2.1;
  const SwimResult ra = Swim(set.law, so, a), rb = Swim(set.law, so, b);
  EXPECT_NEAR(ra.speed_per_cycle, rb.speed_per_cycle, 1e-12);
  EXPECT_NEAR(ra.yaw_amplitude_deg, rb.yaw_amplitude_deg, 1e-9);
  EXPECT_NEAR(ra.lateral_amplitude, rb.lateral_amplitude, 1e-12);
  EXPECT_NEAR(ra.cost_of_transport_J_per_m, rb.cost_of_transport_J_per_m,
              1e-12 * ra.cost_of_transport_J_per_m);
  EXPECT_NEAR(ra.travel_direction_deg, rb.travel_direction_deg, 1e-9);
  // Trajectories differ by the rigid motion of the starting pose.
  const double c = std::cos(2.1), s = std::sin(2.1);
  for (std::size_t t = 0; t < ra.tracked_points.size(); ++t) {
    for (std::size_t k = 0; k < ra.history.size(); k += 17) {
      const double x = ra.tracked_x_m[t][k], y = ra.tracked_y_m[t][k];
      EXPECT_NEAR(rb.tracked_x_m[t][k], 0.31 + c * x - s * y, 1e-12);
      EXPECT_NEAR(rb.tracked_y_m[t][k], -0.2 + s * x + c * y, 1e-12);
    }
  }
}

TEST(Swim, PeriodicFromTheFirstCycleAndStraightOnAverage) {
  // The body-frame velocity depends only on the shape: re-solving a second
  // and third cycle from other warm starts gives the same velocities, and
  // the mirror symmetry of the wave cancels the net rotation, even at ξ = 0.5.
  const auto set = Load("glass-3mm-lp");
  BodyShapeOptions so;
  so.periods = 0.5;
  SwimOptions opt;
  opt.head = HeadModel::FLAT;
  opt.cycles = 3;
  const SwimResult r = Swim(set.law, so, opt);
  ASSERT_TRUE(r.IsUsable());
  EXPECT_LT(r.periodicity_error, 1e-10);
  EXPECT_LT(std::fabs(r.rotation_per_cycle_deg), 1e-9);
}

double CycleAveragedEta(const forcelaw::ForceLaw& law, double q, HeadModel head) {
  Waveform w;
  w.amplitude_ratio = q;
  w.periods = 1.0;
  Options o;
  o.head = head;
  o.kinematics = Kinematics::INEXTENSIBLE;
  return Solve(law, w, o).wave_efficiency;
}

TEST(Swim, WithoutRecoilReproducesTheCycleAveragedSolver) {
  // Recoil::NONE is the cycle-averaged model's assumption; for ξ = 1 the
  // forward force of a full wavelength is time invariant (Sec. 2.2), so the
  // instantaneous balance gives the same η as Eq. 9 with inextensible
  // kinematics. The chain of links converges as O(ds²). (With a head the
  // head force varies in time, so an instantaneous balance gives a varying
  // speed whose mean is not the root of the mean force: 0.4% apart at
  // A/λ = 0.2, a model difference measured in docs/validation.md (section 4).)
  const auto set = Load("glass-3mm-lp");
  for (HeadModel head : {HeadModel::NONE}) {
    const double ref = CycleAveragedEta(set.law, 0.2, head);
    double err[2];
    int idx = 0;
    for (int n : {60, 240}) {
      BodyShapeOptions so;
      so.elements = n;
      SwimOptions opt;
      opt.head = head;
      opt.recoil = Recoil::NONE;
      opt.steps_per_cycle = 20;
      opt.record_history = false;
      const SwimResult r = Swim(set.law, so, opt);
      ASSERT_TRUE(r.IsUsable());
      EXPECT_EQ(r.yaw_amplitude_deg, 0.0);
      err[idx++] = std::fabs(r.wave_efficiency / ref - 1);
    }
    EXPECT_LT(err[1], 4e-4) << HeadModelToString(head);
    EXPECT_LT(err[1], err[0] / 8) << "second-order convergence in the link length";
  }
}

// The cylinder head (issue 19): the whole Eq. 11 cylinder's axial force at
// the head tip. Its table matches the law; without recoil the instantaneous
// balance is within the head's time variation (0.4%, as for the cap) of the
// cycle-averaged model's cylinder head; the balance holds with the exact law.
TEST(Swim, CylinderHeadIsTheWholeCylindersAxialForce) {
  for (const char* name : {"glass-0.3mm-lp", "glass-0.3mm-cp"}) {
    const auto set = Load(name);
    const ElementLaw table(set.law);
    const double scale = set.law.CylinderTotalForce(0.0).par;
    for (double psi : {0.0, 0.3, 0.9, 1.4, kPi / 2}) {
      forcelaw::Components<double> p, dp;
      table.Cylinder(psi, &p, &dp);
      const auto e = set.law.CylinderTotalForce(psi);
      EXPECT_NEAR(p.perp, e.perp, 1e-11 * scale) << name << " psi " << psi;
      EXPECT_NEAR(p.par, e.par, 1e-11 * scale) << name << " psi " << psi;
    }
    const double ref = CycleAveragedEta(set.law, 0.22, HeadModel::CYLINDER);
    BodyShapeOptions so;
    so.amplitude_ratio = 0.22;
    so.elements = 240;
    SwimOptions opt;
    opt.head = HeadModel::CYLINDER;
    opt.recoil = Recoil::NONE;
    opt.steps_per_cycle = 40;
    const SwimResult r = Swim(set.law, so, opt);
    ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
    EXPECT_NEAR(r.wave_efficiency / ref, 1.0, 6e-3) << name;
    // More drag than the cap, with recoil too.
    opt.recoil = Recoil::FREE;
    const SwimResult rc = Swim(set.law, so, opt);
    opt.head = HeadModel::FLAT;
    const SwimResult rf = Swim(set.law, so, opt);
    ASSERT_TRUE(rc.IsUsable() && rf.IsUsable());
    EXPECT_LT(rc.wave_efficiency, rf.wave_efficiency) << name;
    // The exact law balances every instant of the cylinder-head swimmer.
    opt.head = HeadModel::CYLINDER;
    const BodyShape shape(so);
    double worst = 0;
    for (std::size_t k = 0; k < rc.history.size(); ++k) {
      const SwimStep& st = rc.history[k];
      const BalanceCheck b = CheckBalance(set.law, shape, opt, static_cast<double>(k) / 40, st.vx_m_s,
                                          st.vy_m_s, st.omega_rad_s);
      worst = std::max({worst, std::fabs(b.fx_N) / b.force_scale_N, std::fabs(b.fy_N) / b.force_scale_N});
    }
    EXPECT_LT(worst, 1e-10) << name;
  }
  // Only the measured cylinder of Eq. 11 has it.
  SwimOptions o;
  o.head = HeadModel::CYLINDER;
  try {
    Swim(Load("plastic-6mm").law, BodyShapeOptions{}, o);
    FAIL() << "expected grft::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "head = cylinder is the whole measured cylinder of Eq. 11 and needs an eq12 "
                           "law, but the law is eq13 (use head = flat)");
  }
}

// The robot's block head is the cap scaled to 27.5 cm² (Fig. 48A), in the
// time-resolved model as in the cycle-averaged one.
TEST(Swim, BlockHeadIsTheCapScaledToTheRobotsHeadArea) {
  const auto set = Load("plastic-6mm");
  BodyShapeOptions so;
  so.kind = BodyKind::ROBOT_EQ32;
  so.segments = 7;
  so.body_length_m = 0.48;
  SwimOptions a, b;
  a.head = HeadModel::BLOCK;
  b.head = HeadModel::FLAT;
  b.head_scale = 27.5e-4 / (0.016 * 0.016);
  a.steps_per_cycle = b.steps_per_cycle = 20;
  const SwimResult ra = Swim(set.law, so, a), rb = Swim(set.law, so, b);
  ASSERT_TRUE(ra.IsUsable() && rb.IsUsable());
  EXPECT_NEAR(ra.wave_efficiency, rb.wave_efficiency, 1e-12);
  EXPECT_NEAR(ra.head_power_W, rb.head_power_W, 1e-12 * std::fabs(rb.head_power_W));
}

// The robot's η rises with its segment count N toward the continuous body
// (Fig. 26). Without recoil its continuous limit (all of 481 elements driven)
// is within 1% of the cycle-averaged continuous sinusoid with inextensible
// kinematics (0.839; the serpenoid is not exactly a sinusoid), and 2% above
// the thesis's lateral-kinematics grey line, 0.824 (cycle_averaged_test).
TEST(Swim, RobotApproachesTheContinuousBodyAsSegmentsGrow) {
  const auto set = Load("plastic-6mm");
  auto eta = [&](int robot_elements, int n, Recoil recoil) {
    BodyShapeOptions so;
    so.kind = BodyKind::ROBOT_EQ32;
    so.robot_elements = robot_elements;
    so.segments = n;
    so.elements = robot_elements;
    so.body_length_m = 0.48;
    SwimOptions opt;
    opt.head = HeadModel::FLAT;
    opt.recoil = recoil;
    opt.steps_per_cycle = 20;
    opt.record_history = false;
    const SwimResult r = Swim(set.law, so, opt);
    EXPECT_TRUE(r.IsUsable()) << r.BriefReport();
    return r.wave_efficiency;
  };
  double last = 0;
  for (int n : {5, 7, 13, 25, 49}) {
    const double e = eta(49, n, Recoil::FREE);
    EXPECT_GT(e, last) << "N " << n;
    last = e;
  }
  Waveform w;
  w.amplitude_ratio = 0.2;
  w.body_length_m = 0.48;
  w.body_height_m = 0.016;
  Options o;
  o.head = HeadModel::FLAT;
  o.kinematics = Kinematics::INEXTENSIBLE;
  const double continuous = Solve(set.law, w, o).wave_efficiency;
  const double e241 = eta(241, 241, Recoil::NONE), e481 = eta(481, 481, Recoil::NONE);
  EXPECT_NEAR(e481 / continuous, 1.0, 0.01);
  EXPECT_LT(std::fabs(e481 - continuous), std::fabs(e241 - continuous)) << "converges with N";
}

TEST(Swim, RecoilLowersEtaBelowTheCycleAveragedValueByAMeasuredAmount) {
  // For ξ = 1 and many segments, free recoil lowers η by the lateral and yaw
  // motion the cycle-averaged model leaves out (docs/validation.md (section 4)):
  // measured 9.3% (no head) and 25% (flat head) for glass-3mm-lp at
  // A/λ = 0.2, converged in segments to < 0.2%. The bounds below bracket
  // those values; they fail if recoil vanished or doubled.
  const auto set = Load("glass-3mm-lp");
  struct {
    HeadModel head;
    double lo, hi;
  } expect[] = {{HeadModel::NONE, 0.07, 0.12}, {HeadModel::FLAT, 0.20, 0.30}};
  for (const auto& e : expect) {
    const double ref = CycleAveragedEta(set.law, 0.2, e.head);
    BodyShapeOptions so;
    so.kind = BodyKind::SEGMENTED_EQ31;
    so.segments = 120;
    so.elements = 120;
    SwimOptions opt;
    opt.head = e.head;
    opt.record_history = false;
    const SwimResult r120 = Swim(set.law, so, opt);
    so.segments = 60;
    so.elements = 60;
    const SwimResult r60 = Swim(set.law, so, opt);
    const double deficit = 1 - r120.wave_efficiency / ref;
    EXPECT_GT(deficit, e.lo) << HeadModelToString(e.head);
    EXPECT_LT(deficit, e.hi) << HeadModelToString(e.head);
    EXPECT_NEAR(r60.wave_efficiency / r120.wave_efficiency, 1.0, 5e-3);
  }
}

// Small-amplitude theory of a finite slender body in a viscous medium with
// recoil (Gray & Hancock 1955 resistive forces; Lighthill 1975, "Mathematical
// Biofluiddynamics", ch. 3, for recoil): to O(A²), with y(x, t) the lateral
// displacement after lateral and yaw recoil have removed its projection on
// {1, x} over the body (zero net lateral force and torque at first order),
//     U = (C_N/C_L − 1) ⟨∫ ẏ y' dx⟩ / L.
// Returns U/c divided by (kA)², by Gauss quadrature in x and t.
double RecoilTheoryEtaOverKA2(double ratio, double xi) {
  const double L = 2 * kPi * xi;  // k = 1, ω = 1, A = 1
  const GaussLegendre g(40);
  const int panels = std::max(4, static_cast<int>(std::ceil(4 * xi)));
  auto integrate_x = [&](auto&& f) {
    double s = 0;
    for (int p = 0; p < panels; ++p)
      s += g.Integrate(f, -L / 2 + L * p / panels, -L / 2 + L * (p + 1) / panels);
    return s;
  };
  auto mean_t = [&](auto&& f) {
    double s = 0;
    for (int p = 0; p < 8; ++p) s += g.Integrate(f, 2 * kPi * p / 8, 2 * kPi * (p + 1) / 8);
    return s / (2 * kPi);
  };
  return (ratio - 1) / L * mean_t([&](double t) {
           const double adot = integrate_x([&](double x) { return std::cos(x + t); }) / L;
           const double b = 12 / (L * L * L) * integrate_x([&](double x) { return x * std::sin(x + t); });
           const double bdot = 12 / (L * L * L) * integrate_x([&](double x) { return x * std::cos(x + t); });
           return integrate_x([&](double x) {
             const double ydot = std::cos(x + t) - adot - bdot * x;
             const double yx = std::cos(x + t) - b;
             return ydot * yx;
           });
         });
}

TEST(Swim, ViscousSmallAmplitudeMatchesRecoilTheory) {
  // Closed form for integer ξ: η = (r − 1)(kA)²/2 · (1 − 3/(π²ξ²)); the
  // quadrature above reproduces it, and gives non-integer ξ.
  EXPECT_NEAR(RecoilTheoryEtaOverKA2(2.0, 1.0), 0.5 * (1 - 3 / (kPi * kPi)), 1e-12);
  EXPECT_NEAR(RecoilTheoryEtaOverKA2(2.0, 2.0), 0.5 * (1 - 3 / (4 * kPi * kPi)), 1e-12);
  const auto set = Load("viscous-ratio-2");
  const double q = 0.005, ka = 2 * kPi * q;
  for (double xi : {0.5, 1.0, 1.5, 2.0}) {
    BodyShapeOptions so;
    so.amplitude_ratio = q;
    so.periods = xi;
    so.elements = 160;
    SwimOptions opt;
    opt.steps_per_cycle = 160;
    opt.record_history = false;
    const SwimResult r = Swim(set.law, so, opt);
    ASSERT_TRUE(r.IsUsable());
    const double theory = RecoilTheoryEtaOverKA2(2.0, xi) * ka * ka;
    // O((kA)²) = 1e-3 relative corrections, plus discretisation.
    EXPECT_NEAR(r.wave_efficiency / theory, 1.0, 3e-3) << "xi = " << xi;
    // And without recoil the classic (r − 1)(kA)²/2.
    opt.recoil = Recoil::NONE;
    const SwimResult n = Swim(set.law, so, opt);
    if (xi == 1.0 || xi == 2.0) {
      EXPECT_NEAR(n.wave_efficiency / (0.5 * ka * ka), 1.0, 3e-3);
    }
  }
}

TEST(Swim, InvalidOptionsNameFieldAndRange) {
  SwimOptions o;
  std::string err;
  o.steps_per_cycle = 2;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "steps_per_cycle = 2 is outside [4, 100000]");
  o = {};
  o.head = HeadModel::FLAT_CONSTANT;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "head = flat-constant is a cycle-averaged model (allowed: none, flat, block, cylinder)");
  o.head = HeadModel::CYLINDER_CONSTANT;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "head = cylinder-constant is a cycle-averaged model (allowed: none, flat, block, cylinder)");
  o = {};
  o.tracked_points = {1.5};
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "tracked_points = 1.5 is outside [0, 1]");
  o = {};
  o.head = HeadModel::FLAT;
  const auto set = Load("viscous-ratio-2");
  try {
    Swim(set.law, BodyShapeOptions{}, o);
    FAIL() << "expected grft::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "head = flat needs head-cap forces, but force law eq10 has none (use head = none)");
  }
}

TEST(Swim, NearlyStoppedPointIsBalancedWithAWiderRestSpeed) {
  // Small amplitude, large head drag (glass-3mm-cp cap): at two instants a
  // point nearly stops and the balance needs it at rest; the solver widens
  // the rest speed there, says so, and every instant balances.
  const auto set = Load("glass-3mm-cp");
  BodyShapeOptions so;
  so.kind = BodyKind::SEGMENTED_EQ31;
  so.segments = 60;
  so.amplitude_ratio = 0.04;
  SwimOptions opt;
  opt.head = HeadModel::FLAT;
  const SwimResult r = Swim(set.law, so, opt);
  EXPECT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_GT(r.widened_rest_steps, 0);
  EXPECT_NE(r.message.find("widened rest speed"), std::string::npos);
  EXPECT_NEAR(r.actuator_power_W / r.dissipated_power_W, 1.0, 1e-9);
}

TEST(Swim, StraightBodyDoesNotMove) {
  const auto set = Load("glass-3mm-lp");
  BodyShapeOptions so;
  so.amplitude_ratio = 0.0;
  SwimOptions opt;
  opt.head = HeadModel::FLAT;
  const SwimResult r = Swim(set.law, so, opt);
  EXPECT_TRUE(r.IsUsable());
  EXPECT_EQ(r.speed_per_cycle, 0.0);
  EXPECT_EQ(r.actuator_power_W, 0.0);
}

}  // namespace
}  // namespace grft::rft
