#include "grft/rft/swim_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/units.hpp"

namespace grft::rft {

namespace {
// Three significant digits, without an exponent below 10^7 (1050, not 1.05e+03).
std::string Num(double v) {
  std::ostringstream os;
  if (std::fabs(v) >= 1000 && std::fabs(v) < 1e7) {
    os << std::llround(v);
  } else {
    os.precision(3);
    os << v;
  }
  return os.str();
}

// Largest turn between neighbouring links [deg], sampled finely enough for
// the check (the solver's own sampling is steps_per_cycle).
double LinkTurnDeg(const kinematics::BodyShape& shape) { return shape.MaxJointAngle(64) / kDeg; }

// "links turn by up to 142 deg between neighbours with 60 elements; rerun
// with --elements 960" for the messages.
std::string ResolutionNote(const kinematics::BodyShape& shape, double turn_deg) {
  const auto& o = shape.options();
  std::string s = "links turn by up to " + Num(turn_deg) + " deg between neighbours";
  if (o.kind == kinematics::BodyKind::SINUSOID) {
    const int n = ResolvedElements(shape);
    s += " with " + std::to_string(o.elements) + " elements";
    if (n > 0) s += "; rerun with --elements " + std::to_string(n);
  } else {
    s += " (" + std::string(EnumName(o.kind)) + " body: the chain is coarse for this amplitude)";
  }
  return s;
}
}  // namespace

double EstimatedBodyMassKg(double L, double h) { return kBodyDensity_kg_m3 * L * kPi * h * h / 4; }

int ResolvedElements(const kinematics::BodyShape& shape) {
  kinematics::BodyShapeOptions o = shape.options();
  if (o.kind != kinematics::BodyKind::SINUSOID) return 0;
  for (int n = o.elements;; n = std::min(5000, 2 * n)) {
    o.elements = n;
    if (LinkTurnDeg(kinematics::BodyShape(o)) <= kMaxResolvedLinkTurnDeg) return n;
    if (n >= 5000) return 0;
  }
}

std::vector<std::string> SwimWarnings(const SwimResult& r, const kinematics::BodyShape& shape,
                                      const SwimOptions& opt) {
  std::vector<std::string> out;
  const double turn = LinkTurnDeg(shape);
  const bool coarse = turn > kMaxResolvedLinkTurnDeg;
  if (coarse && shape.options().kind == kinematics::BodyKind::SINUSOID)
    out.push_back("the sinusoid body is under-resolved at A/lambda = " + Num(shape.options().amplitude_ratio) +
                  ": " + ResolutionNote(shape, turn) + " (the straight links cut the crests; eta and the "
                  "powers are not converged in the elements)");
  const double eta = r.wave_efficiency;
  if (std::isfinite(eta) && eta > 1.0)
    out.push_back("eta = " + Num(eta) + " > 1: the body outruns its wave, which no resolved body does "
                  "with a dissipative law (the cycle-averaged eta is at most 1); likely cause: " +
                  (coarse ? ResolutionNote(shape, turn) : std::string("a numerical error, check --elements and --steps-per-cycle")));
  if (std::isfinite(eta) && eta < 0.0)
    out.push_back("the body travels tail first (eta = " + Num(eta) + ", speed " + Num(r.speed_per_cycle) +
                  " L per cycle): this wave gives no forward thrust with this law (the cycle-averaged "
                  "model reports NO_THRUST); cost of transport is infinite");
  // Negative power: the medium doing work on the body. The floor is the
  // rounding of the cycle means of terms of either sign.
  double scale = std::fabs(r.dissipated_power_W);
  for (double p : r.point_power_W) scale += std::fabs(p);
  for (double p : r.joint_power_W) scale += std::fabs(p);
  const double floor = 1e-9 * scale + 1e-300;
  if (r.actuator_power_W < -floor || r.dissipated_power_W < -floor)
    out.push_back("negative mean power (actuator " + Num(r.actuator_power_W) + " W, dissipated " +
                  Num(r.dissipated_power_W) + " W): the medium would do work on the body, which a "
                  "dissipative law cannot; check the force law's signs");
  const double mass = EstimatedBodyMassKg(shape.options().body_length_m, opt.body_height_m);
  const double per_kg = r.actuator_power_W / mass;
  if (std::isfinite(per_kg) && per_kg > kMaxPowerPerBodyMass_W_per_kg)
    out.push_back("mean actuator power " + Num(r.actuator_power_W) + " W at " + Num(opt.frequency_hz) +
                  " Hz is " + Num(per_kg) + " W per kg of body (" + Num(mass * 1e3) +
                  " g: a cylinder of diameter h and length L at " + Num(kBodyDensity_kg_m3) +
                  " kg/m^3), beyond any animal or robot (muscle gives about 140 W/kg, Sec. 3.5.4): "
                  "the law's forces are probably in the wrong unit (mN entered as N?) or the "
                  "frequency is far beyond the quasi-static range (below about 4 Hz, Sec. 3.5.3)");
  return out;
}

}  // namespace grft::rft
