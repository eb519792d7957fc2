// The shared swimmer declaration (rft/swimmer.hpp) and the one body-force
// scale of both RFT models (BodyForceScale, docs/models.md).
#include "grft/rft/swimmer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "grft/core/error.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::rft {
namespace {

forcelaw::ParameterSet Load(const std::string& name) {
  return forcelaw::LoadParameterSet(std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml");
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Swimmer, DeclaresEveryFieldOnceWithItsDefault) {
  std::vector<std::string> keys;
  for (const auto& f : schema::ListFields<SwimmerOptions>()) keys.push_back(f.key + "=" + f.default_text);
  EXPECT_EQ(keys, (std::vector<std::string>{"amplitude_ratio=0.2", "periods=1", "head=none", "head_scale=1",
                                            "thrust_scale=1", "thrust_scale_mode=element",
                                            "body_length_m=the parameter set's body",
                                            "body_height_m=the parameter set's body"}));
  const auto t = schema::ListFields<TimeResolvedSettings>();
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t[2].key, "elements");
  EXPECT_EQ(t[2].default_text, "60");
  // One A/λ range for every model.
  EXPECT_EQ(schema::ListFields<SwimmerOptions>()[0].spec.hi, kinematics::kMaxAmplitudeRatio);
  SwimmerOptions bad;
  bad.body_force.scale = -0.5;
  std::string err;
  EXPECT_FALSE(schema::CheckRanges(bad, &err));
  EXPECT_EQ(err, "thrust_scale = -0.5 is outside [0, 1000]");
}

TEST(Swimmer, BodyDefaultsComeFromTheParameterSet) {
  const auto set = Load("glass-3mm-lp");
  SwimmerOptions s;
  s.amplitude_ratio = 0.3;
  Waveform w = MakeWaveform(s, set.body);
  EXPECT_EQ(w.amplitude_ratio, 0.3);
  EXPECT_EQ(w.body_length_m, set.body.length_m);
  EXPECT_EQ(w.body_height_m, set.body.height_m);
  s.body_length_m = 0.3;
  w = MakeWaveform(s, set.body);
  EXPECT_EQ(w.body_length_m, 0.3);
  EXPECT_EQ(s.Resolved(set.body).body_height_m.value(), set.body.height_m);
  // The setup is the input of Solve: the same η as building it by hand.
  s.head = HeadModel::FLAT;
  s.body_force = {0.5, ThrustScaleMode::NORMAL_FORCE};
  const CycleAveragedSetup ca = MakeCycleAveragedSetup(set, s);
  Options o;
  o.head = HeadModel::FLAT;
  o.body_force = {0.5, ThrustScaleMode::NORMAL_FORCE};
  EXPECT_EQ(Solve(set.law, ca.wave, ca.options).wave_efficiency, Solve(set.law, w, o).wave_efficiency);
  // A head the law has no cap for, and a bad waveform, are refused by name.
  EXPECT_EQ(ErrorOf([] {
              SwimmerOptions f;
              f.head = HeadModel::FLAT;
              MakeCycleAveragedSetup(Load("viscous-ratio-2"), f);
            }).rfind("head = flat: the law in ", 0),
            0u);
  EXPECT_EQ(ErrorOf([&] {
              SwimmerOptions f;
              f.amplitude_ratio = 12;
              MakeCycleAveragedSetup(set, f);
            }),
            "amplitude_ratio = 12 is outside [0, 10]");
}

TEST(Swimmer, TimeResolvedBodyAndSegments) {
  const auto set = Load("glass-3mm-lp");
  SwimmerOptions s;
  TimeResolvedSettings t;
  EXPECT_EQ(Segments(t), 60);
  t.body = kinematics::BodyKind::ROBOT_EQ32;
  EXPECT_EQ(Segments(t), 7);
  t.joint_amplitude_deg = 30;
  auto so = MakeBodyShapeOptions(s, t, set.body);
  EXPECT_EQ(so.joint_amplitude_rad, 30 * kPi / 180);
  EXPECT_EQ(so.body_length_m, set.body.length_m);
  t.segments = 6.5;
  EXPECT_EQ(ErrorOf([&] { Segments(t); }), "segments = 6.5 must be an integer in [1, 1000]");
  t = {};
  t.segments = 5;
  EXPECT_EQ(ErrorOf([&] { Segments(t); }), "segments applies to body segmented or robot, not sinusoid");
  t = {};
  t.joint_amplitude_deg = 10;
  EXPECT_EQ(ErrorOf([&] { MakeBodyShapeOptions(s, t, set.body); }),
            "joint_amplitude_deg applies to body robot only");
  s.body_force = {0.5, ThrustScaleMode::NORMAL_FORCE};
  s.body_height_m = 0.02;
  t = {};
  t.steps_per_cycle = 40;
  const SwimOptions o = MakeSwimOptions(s, t, set.body);
  EXPECT_EQ(o.body_force.scale, 0.5);
  EXPECT_EQ(o.body_force.mode, ThrustScaleMode::NORMAL_FORCE);
  EXPECT_EQ(o.body_height_m, 0.02);
  EXPECT_EQ(o.steps_per_cycle, 40);
}

// The body-force scale means the same in both models. The time-resolved
// body of the case (glass-3mm-lp, flat head, A/λ = 0.25, ξ = 1) is
// held at a constant speed with no recoil, and its cycle-mean forward force
// (exact law, CheckBalance, 200 instants) is zeroed in v: the cycle-averaged
// model's own assumption. Its η must be Eq. 9's with inextensible
// kinematics (the same body kinematics), at scale 0.5 in both modes as at
// scale 1, to the discretisation error of 60 links (1.4e-3 at scale 1,
// measured; 240 links: 1e-4).
double ConstantSpeedEta(const forcelaw::ParameterSet& set, const SwimmerOptions& s) {
  const TimeResolvedSettings t;
  const kinematics::BodyShape shape(MakeBodyShapeOptions(s, t, set.body));
  SwimOptions base;
  base.recoil = Recoil::NONE;
  const SwimOptions opt = MakeSwimOptions(s, t, set.body, base);
  const int S = 200;
  auto mean = [&](double v) {
    double F = 0;
    for (int k = 0; k < S; ++k) F += CheckBalance(set.law, shape, opt, double(k) / S, v, 0, 0).fx_N;
    return F / S;
  };
  double lo = 0, hi = shape.wavelength_m() * opt.frequency_hz;  // η in [0, 1]
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (mean(m) > 0 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi) / (shape.wavelength_m() * opt.frequency_hz);
}

TEST(BodyForceScale, MeansTheSameInBothModelsAtHalfScaleInBothModes) {
  const auto set = Load("glass-3mm-lp");
  for (ThrustScaleMode mode : {ThrustScaleMode::ELEMENT_FORCE, ThrustScaleMode::NORMAL_FORCE}) {
    for (double scale : {1.0, 0.5}) {
      SCOPED_TRACE(std::string(EnumName(mode)) + " " + std::to_string(scale));
      SwimmerOptions s;
      s.amplitude_ratio = 0.25;
      s.head = HeadModel::FLAT;
      s.body_force = {scale, mode};
      Options inext;
      inext.kinematics = Kinematics::INEXTENSIBLE;
      const CycleAveragedSetup ca = MakeCycleAveragedSetup(set, s, inext);
      const double eta_ca = Solve(set.law, ca.wave, ca.options).wave_efficiency;
      EXPECT_NEAR(ConstantSpeedEta(set, s), eta_ca, 2e-3);
    }
  }
}

TEST(BodyForceScale, ElementModeScalesTheWholeBodyForceInTheTimeResolvedModel) {
  // Without a head, scaling P⊥ and P∥ of every body point scales the whole
  // balance: η does not change (as in the cycle-averaged model); scaling
  // P⊥ alone lowers it.
  const auto set = Load("glass-3mm-lp");
  SwimmerOptions s;
  TimeResolvedSettings t;
  t.steps_per_cycle = 20;
  SwimOptions base;
  base.record_history = false;
  const kinematics::BodyShapeOptions so = MakeBodyShapeOptions(s, t, set.body);
  const double e1 = Swim(set.law, so, MakeSwimOptions(s, t, set.body, base)).wave_efficiency;
  s.body_force = {0.5, ThrustScaleMode::ELEMENT_FORCE};
  const SwimResult el = Swim(set.law, so, MakeSwimOptions(s, t, set.body, base));
  ASSERT_TRUE(el.IsUsable()) << el.message;
  EXPECT_NEAR(el.wave_efficiency, e1, 1e-9);
  s.body_force.mode = ThrustScaleMode::NORMAL_FORCE;
  EXPECT_LT(Swim(set.law, so, MakeSwimOptions(s, t, set.body, base)).wave_efficiency, e1 - 0.05);
  // The solved instants balance with the exact law in element mode too.
  s.body_force = {0.5, ThrustScaleMode::ELEMENT_FORCE};
  s.head = HeadModel::FLAT;
  base.record_history = true;
  const SwimOptions opt = MakeSwimOptions(s, t, set.body, base);
  const SwimResult r = Swim(set.law, so, opt);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  const kinematics::BodyShape shape(so);
  for (int k : {0, 7}) {
    const SwimStep& st = r.history[static_cast<std::size_t>(k)];
    const BalanceCheck b =
        CheckBalance(set.law, shape, opt, double(k) / t.steps_per_cycle, st.vx_m_s, st.vy_m_s, st.omega_rad_s);
    EXPECT_LT(std::fabs(b.fx_N), 1e-6 * b.force_scale_N) << k;
    EXPECT_LT(std::fabs(b.fy_N), 1e-6 * b.force_scale_N) << k;
  }
}

TEST(AmplitudeRatio, OneRangeForEveryModelAndTheRobotsOwnLimit) {
  kinematics::BodyShapeOptions o;
  o.amplitude_ratio = 5;  // a tight zigzag, but within the one range
  std::string err;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  Waveform w;
  w.amplitude_ratio = 10.5;
  EXPECT_FALSE(IsValid(w, &err));
  EXPECT_EQ(err, "amplitude_ratio = 10.5 is outside [0, 10]");
  // The robot's serpenoid has no wavelength beyond θ_m = 2.35 rad.
  const double qmax = kinematics::SerpenoidMaxAmplitudeRatio();
  EXPECT_GT(qmax, 2.0);
  EXPECT_LT(qmax, 10.0);
  o.kind = kinematics::BodyKind::ROBOT_EQ32;
  o.amplitude_ratio = 0.98 * qmax;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  o.amplitude_ratio = 1.02 * qmax;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("the robot's serpenoid"), std::string::npos) << err;
}

}  // namespace
}  // namespace grft::rft
