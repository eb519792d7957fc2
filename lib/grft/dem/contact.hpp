// The contact law of the thesis's DEM (Sec. 3.2.1, Eq. 29) as stateless
// kernels, plus the Hertz closed forms used to pick the time step.
//
// Normal force (Eq. 29), with δ the virtual overlap and v_n = (v_i - v_j)·n
// the normal component of the relative velocity (n points from j to i, so
// v_n < 0 while the spheres approach):
//
//   F_n = k δ^{3/2} − G_n v_n δ^{1/2},    clamped to F_n >= 0 (never attractive).
//
// Tangential force (Eq. 29, F_s = μ F_n): Coulomb sliding friction opposing
// the relative tangential velocity v_t. A pure μF_n v̂_t is discontinuous at
// v_t = 0, so it is regularised by a viscous branch below the sliding speed:
//
//   F_t = −min(μ F_n, γ_t |v_t|) v̂_t,    γ_t = x_t G_n δ^{1/2},
//
// i.e. a tangential damper whose coefficient follows the normal one (x_t =
// `tangential_damping_ratio` of the medium) capped by the Coulomb limit. This
// is exactly LAMMPS's `tangential linear_nohistory x_t μ` on top of `damping
// viscoelastic` (docs/dem.md), so the two engines can be compared term by
// term. The crossover speed below which friction is viscous is
// v* = μ F_n / γ_t ≈ μ k δ / (x_t G_n) (about 3 mm/s for the 6 mm medium at
// bed-bottom loads with x_t = 20).
//
// No rotation (Sec. 3.2.1: "Rotation was not considered").
//
// Static friction for bed preparation only (not part of Eq. 29, not used in
// runs): TangentialSpringForce() adds a tangential spring (Cundall & Strack
// 1979) with one Vec3 of state per neighbor-list entry, the accumulated
// tangential displacement ξ. Eq. 29's friction has no static part, so a
// loaded contact creeps at v = F_t/γ_t and a settling bed keeps compacting;
// with the spring a contact can hold a tangential load up to μ F_n at rest,
// which is what lets a poured bed arrest at a loose packing (bed.hpp).
#pragma once

#include <cmath>

#include "grft/dem/vec3.hpp"

namespace grft::dem {

/// Parameters of one interaction class (particle-particle, particle-wall,
/// particle-intruder).
struct ContactParams {
  double k = 0.0;        ///< hardness k of Eq. 29 [kg s^-2 m^-1/2]
  double gn = 0.0;       ///< viscoelastic constant G_n of Eq. 29 [kg m^-1/2 s^-1]
  double mu = 0.0;       ///< Coulomb friction coefficient (Eq. 29, F_s = μ F_n)
  double x_t = 0.0;      ///< tangential damping ratio (regularisation, see above)
};

/// Eq. 29 normal force magnitude for overlap delta > 0 and normal relative
/// velocity vn (negative = approaching), clamped to be non-negative.
/// `sqrt_delta` is passed in because the caller also needs it for γ_t.
inline double NormalForce(const ContactParams& p, double delta, double sqrt_delta, double vn) {
  const double f = (p.k * delta - p.gn * vn) * sqrt_delta;  // Eq. 29
  return f > 0.0 ? f : 0.0;
}

/// Regularised Coulomb friction (Eq. 29, see the header comment) on the
/// particle whose relative tangential velocity is vt; fn >= 0.
inline Vec3 TangentialForce(const ContactParams& p, double fn, double sqrt_delta, Vec3 vt) {
  const double gamma_t = p.x_t * p.gn * sqrt_delta;
  const double vt2 = Dot(vt, vt);
  const double fs = p.mu * fn;  // Coulomb limit F_s = μ F_n (Eq. 29)
  if (gamma_t * gamma_t * vt2 <= fs * fs) return -gamma_t * vt;  // viscous (stick) branch
  return -(fs / std::sqrt(vt2)) * vt;                             // sliding branch
}

/// Full contact force on particle i from a contact with normal n (unit, from
/// the partner to i), overlap delta > 0 and relative velocity v_rel = v_i − v_partner.
/// Returns the force and writes the normal magnitude to *fn_out.
inline Vec3 ContactForce(const ContactParams& p, Vec3 n, double delta, Vec3 v_rel,
                         double* fn_out) {
  const double sqrt_delta = std::sqrt(delta);
  const double vn = Dot(v_rel, n);
  const double fn = NormalForce(p, delta, sqrt_delta, vn);
  *fn_out = fn;
  Vec3 f = fn * n;
  if (p.mu > 0.0) {
    const Vec3 vt = v_rel - vn * n;
    f += TangentialForce(p, fn, sqrt_delta, vt);
  }
  return f;
}

/// Tangential force with static friction (preparation only, see the header):
///   ξ ← (ξ − (ξ·n) n) + v_t dt        (kept in the current tangent plane)
///   F_t = −k_t δ^{1/2} ξ − γ_t v_t,    γ_t = x_t G_n δ^{1/2} as above,
///   |F_t| ≤ μ F_n (Coulomb; on sliding ξ is reset so that equality holds).
/// k_t δ^{1/2} is a Hertz–Mindlin-like stiffness ∝ the contact radius; with
/// k_t = k it is 2/3 of the normal stiffness dF_n/dδ = 1.5 k δ^{1/2}, so the
/// tangential oscillation is resolved by the same time step.
/// v_rel = v_i − v_partner with n from the partner to i; *xi is the state.
inline Vec3 TangentialSpringForce(const ContactParams& p, double k_t, double fn,
                                  double sqrt_delta, Vec3 n, Vec3 vt, double dt, Vec3* xi) {
  Vec3 s = *xi - Dot(*xi, n) * n;
  s += dt * vt;
  const double kts = k_t * sqrt_delta;
  const double gamma_t = p.x_t * p.gn * sqrt_delta;
  Vec3 ft = -kts * s - gamma_t * vt;
  const double fs = p.mu * fn;
  const double f2 = Dot(ft, ft);
  if (f2 > fs * fs) {  // sliding: Coulomb limit, spring stretched to match
    ft = (fs / std::sqrt(f2)) * ft;
    s = (-1.0 / kts) * (ft + gamma_t * vt);
  }
  *xi = s;
  return ft;
}

// ---------------------------------------------------------------------------
// Hertz closed forms (G_n = 0) for m_eff δ'' = −k δ^{3/2} with δ(0) = 0,
// δ'(0) = v (Landau & Lifshitz, Theory of Elasticity, §9).

/// ∫_0^1 du / sqrt(1 − u^{5/2}) = √π Γ(7/5) / Γ(9/10).
double HertzTimeIntegral();

/// Peak overlap δ_max = (5 m_eff v² / (4 k))^{2/5} [m].
double HertzPeakOverlap(double k, double m_eff_kg, double v_m_s);

/// Contact duration t_c = 2 (δ_max / v) ∫_0^1 du/sqrt(1 − u^{5/2}) ≈ 2.943 δ_max / v [s].
double HertzContactTime(double k, double m_eff_kg, double v_m_s);

}  // namespace grft::dem
