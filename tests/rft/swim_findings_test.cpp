// The three physics findings of issue 18, each checked against an
// independent method (docs/swim.md, "Physically impossible outputs"):
// a tail-first swimmer (Eq. 13 with γ = 0) against the root of the
// cycle-averaged mean force at negative η; the under-resolved high-amplitude
// body against the cycle-averaged model; a non-dissipative law (C_S = C_F =
// 0, C_L < 0) against the sign of the power it would give.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/roots.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/swim_checks.hpp"
#include "grft/rft/time_resolved.hpp"

namespace grft::rft {
namespace {

using kinematics::BodyShape;
using kinematics::BodyShapeOptions;

forcelaw::ParameterSet Load(const std::string& name) {
  return forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
}

// glass-3mm-lp with the sidewall's γ (or other parameters) replaced.
forcelaw::ForceLaw WithSidewall(const forcelaw::ForceLaw& law, double C_S, double C_F, double C_L,
                                double gamma) {
  return forcelaw::ForceLaw::Rod({C_S, C_F, C_L, gamma}, law.rod_endcap(), law.geometry());
}

bool HasWarning(const std::vector<std::string>& w, const std::string& text) {
  for (const auto& s : w)
    if (s.find(text) != std::string::npos) return true;
  return false;
}

// Eq. 13 with γ = 0 has P⊥ = C_S sin(atan 0) = 0: only parallel forces. The
// cycle-averaged model finds F̄_x(0) < 0 (NO_THRUST); the time-resolved one
// used to report |displacement|/λ = 0.61 as a forward η. The body in fact
// travels tail first, at the η < 0 where the cycle-averaged mean force of
// the same (inextensible, no-recoil) kinematics vanishes.
TEST(SwimFindings, GammaZeroSwimsTailFirstWhereTheCycleAveragedForceVanishes) {
  const auto base = Load("glass-3mm-lp");
  const forcelaw::ForceLaw law = WithSidewall(base.law, 5.57, 2.30, -1.74, 0.0);
  Waveform w;
  w.amplitude_ratio = 0.2;
  w.periods = 1.0;
  w.body_length_m = 0.12;
  w.body_height_m = 0.016;
  Options ca;
  ca.kinematics = Kinematics::INEXTENSIBLE;
  EXPECT_EQ(Solve(law, w, ca).status, Status::NO_THRUST);
  // The cycle-averaged root at negative η (bracketed; F̄_x(0) < 0, F̄_x(−1) > 0).
  auto f = [&](double eta) { return MeanForwardForce(law, w, ca, eta).net(); };
  ASSERT_LT(f(0.0), 0.0);
  ASSERT_GT(f(-1.0), 0.0);
  const RootResult root = FindRootBracketed(f, -1.0, 0.0, f(-1.0), f(0.0), 1e-10, 200);
  ASSERT_TRUE(root.converged);

  BodyShapeOptions so;
  so.amplitude_ratio = 0.2;
  so.periods = 1.0;
  so.body_length_m = 0.12;
  so.elements = 240;
  SwimOptions o;
  o.recoil = Recoil::NONE;
  o.steps_per_cycle = 40;
  const BodyShape shape(so);
  const SwimResult r = Swim(ElementLaw(law), shape, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_LT(r.wave_efficiency, 0.0);
  EXPECT_NEAR(r.wave_efficiency, root.root, 0.01 * std::fabs(root.root)) << root.root;
  EXPECT_LT(r.speed_per_cycle, 0.0);
  EXPECT_TRUE(std::isinf(r.cost_of_transport_J_per_m));
  EXPECT_TRUE(HasWarning(SwimWarnings(r, shape, o), "travels tail first"));

  // With free recoil it still goes tail first; the unmodified law goes head
  // first (η > 0), so the sign is not an artefact of the convention.
  o.recoil = Recoil::FREE;
  EXPECT_LT(Swim(ElementLaw(law), shape, o).wave_efficiency, 0.0);
  const SwimResult fwd = Swim(ElementLaw(base.law), shape, o);
  EXPECT_GT(fwd.wave_efficiency, 0.5);
  EXPECT_TRUE(SwimWarnings(fwd, shape, o).empty());
}

// A/λ = 2 (tan θ up to 4π, the crests turn by ~170° over a short arc): 60
// straight links cut the crests and gave η = 1.56 > 1. The element count at
// which the links turn by at most 45° agrees with the cycle-averaged model
// (inextensible, no recoil: exact for integer ξ) to 0.5 %.
TEST(SwimFindings, UnderResolvedHighAmplitudeBodyIsFlaggedAndResolvedOneAgrees) {
  const auto set = Load("glass-3mm-lp");
  BodyShapeOptions so;
  so.amplitude_ratio = 2.0;
  so.periods = 1.0;
  so.body_length_m = 0.12;
  so.elements = 60;
  SwimOptions o;
  o.steps_per_cycle = 50;
  const ElementLaw table(set.law);
  const BodyShape coarse(so);
  const SwimResult rc = Swim(table, coarse, o);
  const auto wc = SwimWarnings(rc, coarse, o);
  EXPECT_TRUE(HasWarning(wc, "under-resolved")) << (wc.empty() ? "" : wc[0]);
  EXPECT_GT(rc.wave_efficiency, 1.0);
  EXPECT_TRUE(HasWarning(wc, "> 1: the body outruns its wave"));

  so.elements = ResolvedElements(coarse);
  EXPECT_EQ(so.elements, 960);
  const BodyShape fine(so);
  o.recoil = Recoil::NONE;
  const SwimResult rf = Swim(table, fine, o);
  ASSERT_TRUE(rf.IsUsable()) << rf.message;
  Waveform w;
  w.amplitude_ratio = 2.0;
  w.periods = 1.0;
  w.body_length_m = 0.12;
  w.body_height_m = o.body_height_m;
  Options ca;
  ca.kinematics = Kinematics::INEXTENSIBLE;
  const Result ref = Solve(set.law, w, ca);
  ASSERT_EQ(ref.status, Status::CONVERGED);
  EXPECT_NEAR(rf.wave_efficiency, ref.wave_efficiency, 0.005 * ref.wave_efficiency);
  EXPECT_LE(rf.wave_efficiency, 1.0);
  EXPECT_TRUE(SwimWarnings(rf, fine, o).empty());
}

// C_S = C_F = 0 leaves P∥ = C_L (1 − sin ψ) < 0 for C_L < 0: the "drag"
// pushes every point along its motion, so −f·u < 0 and the chain in balance
// had negative actuator power (virtual work) and cost of transport, printed
// as CONVERGED. Such a law is refused where it is read and where the swimmer
// tabulates it.
TEST(SwimFindings, NonDissipativeLawIsRefused) {
  const auto set = Load("glass-3mm-lp");
  const forcelaw::ForceLaw bad = WithSidewall(set.law, 0.0, 0.0, -1.74, 1.93);
  const std::string why = forcelaw::NonDissipativeReason(bad);
  EXPECT_NE(why.find("P_par"), std::string::npos) << why;
  EXPECT_NE(why.find("C_F + C_L >= 0, [sidewall] has 0 + (-1.74)"), std::string::npos) << why;
  try {
    const ElementLaw t(bad);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not dissipative"), std::string::npos) << e.what();
  }
  // The boundary C_F + C_L = 0 is dissipative (P∥ = C_F (cos ψ − 1 + sin ψ) >= 0).
  EXPECT_EQ(forcelaw::NonDissipativeReason(WithSidewall(set.law, 5.57, 1.74, -1.74, 1.93)), "");
  for (const char* name : {"glass-3mm-lp", "glass-3mm-cp", "plastic-6mm", "glass-0.3mm-lp", "glass-0.3mm-cp",
                           "viscous-ratio-2"})
    EXPECT_EQ(forcelaw::NonDissipativeReason(Load(name).law), "") << name;
}

// A dissipative law gives non-negative power at every point for any motion,
// so the cycle means are >= 0 by construction: checked on the shipped sets
// and random dissipative Eq. 13 laws at several waveforms.
TEST(SwimFindings, DissipativeLawsGiveNonNegativePower) {
  const auto set = Load("glass-3mm-lp");
  const double cases[][4] = {{5.57, 2.30, -1.74, 1.93}, {0.0, 1.0, -1.0, 0.0}, {3.0, 0.5, 4.0, 0.2}};
  for (const auto& c : cases) {
    const forcelaw::ForceLaw law = WithSidewall(set.law, c[0], c[1], c[2], c[3]);
    ASSERT_EQ(forcelaw::NonDissipativeReason(law), "");
    for (double q : {0.1, 0.4}) {
      BodyShapeOptions so;
      so.amplitude_ratio = q;
      so.elements = 60;
      SwimOptions o;
      o.steps_per_cycle = 20;
      const BodyShape shape(so);
      const SwimResult r = Swim(ElementLaw(law), shape, o);
      EXPECT_GE(r.dissipated_power_W, 0.0);
      for (double p : r.point_power_W) EXPECT_GE(p, -1e-15);
      EXPECT_FALSE(HasWarning(SwimWarnings(r, shape, o), "negative mean power"));
    }
  }
}

// Power per body mass: the sandfish at 1 Hz needs ~26 W/kg; the same law
// with its forces 1000 x too large (mN entered as N) needs ~26 kW/kg.
TEST(SwimFindings, PowerPerBodyMassBeyondAnyAnimalIsFlagged) {
  const auto set = Load("glass-3mm-lp");
  const auto& s = set.law.rod_sidewall();
  const auto& e = set.law.rod_endcap();
  const forcelaw::ForceLaw big = forcelaw::ForceLaw::Rod(
      {1e3 * s.C_S, 1e3 * s.C_F, 1e3 * s.C_L, s.gamma}, {1e3 * e.C_S, 1e3 * e.C_F, 1e3 * e.C_L, e.gamma},
      set.law.geometry());
  BodyShapeOptions so;
  so.amplitude_ratio = 0.22;
  SwimOptions o;
  o.head = HeadModel::FLAT;
  o.steps_per_cycle = 20;
  const BodyShape shape(so);
  const SwimResult ok = Swim(ElementLaw(set.law), shape, o);
  const double mass = EstimatedBodyMassKg(0.12, o.body_height_m);
  EXPECT_NEAR(mass, 1000 * 0.12 * 3.14159265 * 0.016 * 0.016 / 4, 1e-6);
  EXPECT_LT(ok.actuator_power_W / mass, 100.0);
  EXPECT_TRUE(SwimWarnings(ok, shape, o).empty());
  const SwimResult slip = Swim(ElementLaw(big), shape, o);
  // Granular forces scale the power linearly (speeds unchanged).
  EXPECT_NEAR(slip.actuator_power_W, 1e3 * ok.actuator_power_W, 1e-6 * slip.actuator_power_W);
  EXPECT_TRUE(HasWarning(SwimWarnings(slip, shape, o), "mN entered as N?"));
}

}  // namespace
}  // namespace grft::rft
