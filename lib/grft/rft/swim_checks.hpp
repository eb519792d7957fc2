// Plausibility of a time-resolved swimmer's outputs (issue 18): numbers a
// converged solve can print that no physical swimmer has, each with the
// likely cause, so a command never prints them silently as CONVERGED.
// docs/swim.md, "Physically impossible outputs".
//
// * Under-resolved sinusoid body: neighbouring links turn by more than
//   kMaxResolvedLinkTurnDeg. The straight links then cut the crests of the
//   wave, and η and the powers are not converged in `elements` (measured:
//   glass-3mm-lp, A/λ = 2: η = 1.56 at 60 elements, links turn by 142°;
//   0.942 at 480 and 0.943 at 960, where the cycle-averaged model gives
//   0.942-0.946).
// * η > 1: the body outruns its wave. With a dissipative law and a resolved
//   body neither model gives it (the cycle-averaged η ∈ [0, 1] by
//   construction: at η = 1 the wave stands still in the lab and every
//   point slides along its own axis, pure drag).
// * η < 0: the body travels tail first, i.e. the wave gives no forward
//   thrust with this law (the cycle-averaged model's NO_THRUST). A real
//   result (e.g. Eq. 13 with γ = 0 has P⊥ = 0, so the only forces are the
//   parallel ones), flagged so it is not read as a forward speed.
// * Negative mean actuator or dissipated power: the medium would do work on
//   the body. Impossible for a dissipative law (forcelaw::NonDissipativeReason,
//   which ElementLaw enforces); kept as a guard.
// * Mean actuator power per body mass above kMaxPowerPerBodyMass_W_per_kg:
//   beyond what any animal or robot delivers (muscle: about 140 W/kg of
//   muscle, 50 % of the body, Sec. 3.5.4); likely a force unit slip or a
//   frequency far outside the quasi-static range (below about 4 Hz,
//   Sec. 3.5.3). The body mass is estimated as a cylinder of diameter h and
//   length L at kBodyDensity_kg_m3.
#pragma once

#include <string>
#include <vector>

#include "grft/kinematics/body_shape.hpp"
#include "grft/rft/time_resolved.hpp"

namespace grft::rft {

inline constexpr double kMaxResolvedLinkTurnDeg = 45.0;
inline constexpr double kMaxPowerPerBodyMass_W_per_kg = 1000.0;
inline constexpr double kBodyDensity_kg_m3 = 1000.0;

/// The body mass the power check assumes [kg]: ρ L π h²/4.
double EstimatedBodyMassKg(double body_length_m, double body_height_m);

/// The smallest element count (doubling from the shape's, at most 5000) at
/// which the sinusoid body's links turn by at most kMaxResolvedLinkTurnDeg;
/// 0 for the other bodies or when even 5000 elements do not.
int ResolvedElements(const kinematics::BodyShape& shape);

/// One line per implausible output of a converged (or not) swim, each
/// naming the likely cause; empty when all is plausible.
std::vector<std::string> SwimWarnings(const SwimResult& result, const kinematics::BodyShape& shape,
                                      const SwimOptions& options);

}  // namespace grft::rft
