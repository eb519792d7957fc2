// Two-sphere collisions against closed forms and an independent ODE solve.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;

struct Collision {
  double contact_time_s = 0;
  double peak_overlap_m = 0;
  double max_energy_error = 0;  // relative, during and after contact
  double restitution = 0;
};

// Head-on collision along x. fixed_target: particle 1 is glued (infinite
// mass), as in the thesis's restitution measurement; otherwise both move
// toward each other with v/2.
Collision Collide(const Medium& m, double v, double steps_per_contact, bool fixed_target) {
  Scene sc = OneSpeciesScene(m);
  const double r = sc.species[0].radius_m, mass = sc.species[0].mass_kg;
  const double m_eff = fixed_target ? mass : 0.5 * mass;
  EngineOptions eo;
  eo.max_impact_speed_m_s = v;
  eo.dt_s = HertzContactTime(m.hardness_k, m_eff, v) / steps_per_contact;
  eo.reorder_every_builds = 0;
  Particles p;
  const double gap = 0.25 * v * eo.dt_s * 7.0;  // a few steps before contact
  if (fixed_target) {
    p.Add({-r - gap, 0, 0}, {v, 0, 0}, 0);
    p.Add({r, 0, 0}, {0, 0, 0}, 0, kFixed);
  } else {
    p.Add({-r - gap, 0, 0}, {0.5 * v, 0, 0}, 0);
    p.Add({r + gap, 0, 0}, {-0.5 * v, 0, 0}, 0);
  }
  Simulation sim(sc, p, eo);
  const double e0 = sim.KineticEnergy();
  Collision c;
  bool in_contact = false, done = false;
  double t_start = 0, prev_t = 0;
  double prev_delta = 2 * r - Norm(sim.particles().x[0] - sim.particles().x[1]);
  for (int s = 0; s < 100000 && !done; ++s) {
    sim.Advance(1);
    const auto& q = sim.particles();
    const double delta = 2 * r - Norm(q.x[0] - q.x[1]);
    const double t = sim.time();
    const double pe = delta > 0 ? 0.4 * m.hardness_k * std::pow(delta, 2.5) : 0.0;
    c.max_energy_error = std::max(c.max_energy_error, std::fabs(sim.KineticEnergy() + pe - e0) / e0);
    if (!in_contact && delta > 0) {
      in_contact = true;
      t_start = prev_t + (t - prev_t) * (0 - prev_delta) / (delta - prev_delta);
    }
    if (in_contact) c.peak_overlap_m = std::max(c.peak_overlap_m, delta);
    if (in_contact && delta <= 0) {
      const double t_end = prev_t + (t - prev_t) * prev_delta / (prev_delta - delta);
      c.contact_time_s = t_end - t_start;
      const double vrel = q.v[0].x - q.v[1].x;
      c.restitution = -vrel / v;
      done = true;
    }
    prev_delta = delta;
    prev_t = t;
  }
  EXPECT_TRUE(done);
  return c;
}

Medium Elastic(const std::string& name) {
  Medium m = LoadMedium(MediumPath(name));
  m.damping_gn = 0.0;
  m.mu_pp = 0.0;
  return m;
}

TEST(DemContact, HertzClosedFormContactTimeAndPeakOverlap) {
  for (const char* name : {"plastic-6mm", "glass-3mm"}) {
    const Medium m = Elastic(name);
    const double mass = m.MassOf(m.diameter_small_m);
    for (double v : {0.1, 1.0}) {
      const Collision c = Collide(m, v, 400, false);
      const double tc = HertzContactTime(m.hardness_k, 0.5 * mass, v);
      const double dmax = HertzPeakOverlap(m.hardness_k, 0.5 * mass, v);
      SCOPED_TRACE(std::string(name) + " v = " + std::to_string(v));
      // dt = t_c/400: the step-resolved contact time and peak are good to
      // ~ (1/400)² relative from the integrator plus interpolation error.
      EXPECT_NEAR(c.contact_time_s / tc, 1.0, 2e-4);
      EXPECT_NEAR(c.peak_overlap_m / dmax, 1.0, 2e-5);
      EXPECT_NEAR(c.restitution, 1.0, 1e-6);  // elastic: no loss
    }
  }
}

TEST(DemContact, ElasticEnergyErrorIsSecondOrderInDt) {
  const Medium m = Elastic("plastic-6mm");
  const Collision a = Collide(m, 0.5, 50, false);
  const Collision b = Collide(m, 0.5, 100, false);
  std::printf("max relative energy error: dt = tc/50: %.3e, tc/100: %.3e, ratio %.3f\n",
              a.max_energy_error, b.max_energy_error, a.max_energy_error / b.max_energy_error);
  EXPECT_LT(a.max_energy_error, 5e-3);
  // Velocity Verlet: halving dt divides the energy error by ~4.
  EXPECT_GT(a.max_energy_error / b.max_energy_error, 3.0);
  EXPECT_LT(a.max_energy_error / b.max_energy_error, 5.0);
}

// Independent reference: Eq. 29 as an ODE in the overlap δ and its rate u,
// m δ'' = −max(0, k δ^{3/2} + G_n u δ^{1/2}), solved with GSL's rk8pd at
// tight tolerance; e = −u(δ = 0, end) / v0.
struct OdeParams {
  double k, gn, m;
};
int Rhs(double, const double y[], double dydt[], void* params) {
  const auto* p = static_cast<const OdeParams*>(params);
  const double d = y[0] > 0 ? y[0] : 0.0;
  const double f = std::max(0.0, p->k * d * std::sqrt(d) + p->gn * y[1] * std::sqrt(d));
  dydt[0] = y[1];
  dydt[1] = -f / p->m;
  return GSL_SUCCESS;
}
double RestitutionOde(double k, double gn, double m_eff, double v0) {
  OdeParams p{k, gn, m_eff};
  gsl_odeiv2_system sys{Rhs, nullptr, 2, &p};
  const double tc = HertzContactTime(k, m_eff, v0);
  gsl_odeiv2_driver* drv =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, tc * 1e-6, 1e-13, 1e-13);
  double y[2] = {0.0, v0};
  double t = 0, prev[2] = {0, v0};
  const double h = tc * 1e-5;
  for (int i = 1; i < 1000000; ++i) {
    prev[0] = y[0];
    prev[1] = y[1];
    if (gsl_odeiv2_driver_apply(drv, &t, i * h, y) != GSL_SUCCESS) break;
    if (i > 10 && y[0] <= 0) break;
  }
  gsl_odeiv2_driver_free(drv);
  const double s = prev[0] / (prev[0] - y[0]);  // linear in the last 1e-5 t_c
  return -(prev[1] + s * (y[1] - prev[1])) / v0;
}

TEST(DemContact, RestitutionAgainstGluedParticleMatchesOdeOfEq29) {
  for (const char* name : {"plastic-6mm", "glass-3mm"}) {
    const Medium m = LoadMedium(MediumPath(name));
    const double mass = m.MassOf(m.diameter_small_m);
    const double e_ode = RestitutionOde(m.hardness_k, m.damping_gn, mass, 0.48);
    const Collision c = Collide(m, 0.48, 50, true);
    const Collision fine = Collide(m, 0.48, 400, true);
    std::printf("%s: e(0.48 m/s, glued) DEM dt=tc/50 %.5f, tc/400 %.6f, ODE rk8pd %.6f, "
                "thesis %.2f; free pair (m/2) ODE %.5f\n",
                name, c.restitution, fine.restitution, e_ode, m.restitution_thesis,
                RestitutionOde(m.hardness_k, m.damping_gn, 0.5 * mass, 0.48));
    const double mass_l = m.MassOf(m.diameter_large_m);
    const double mass_mean = m.MassOf(0.5 * (m.diameter_small_m + m.diameter_large_m));
    std::printf("%s: ODE e(0.48 m/s, glued) for d_large %.5f, mean d %.5f\n", name,
                RestitutionOde(m.hardness_k, m.damping_gn, mass_l, 0.48),
                RestitutionOde(m.hardness_k, m.damping_gn, mass_mean, 0.48));
    EXPECT_NEAR(c.restitution, e_ode, 2e-3);
    EXPECT_NEAR(fine.restitution, e_ode, 5e-5);
    // The thesis quotes 0.88 for both media; see docs/validation.md (section 7).
    EXPECT_NEAR(e_ode, m.restitution_thesis, 0.06);
  }
}

TEST(DemContact, NormalForceIsNeverAttractive) {
  const ContactParams p{2e5, 5.0, 0.0, 0.0};
  // Fast separation at small overlap: k δ^{3/2} < G_n v_n δ^{1/2}.
  EXPECT_EQ(NormalForce(p, 1e-7, std::sqrt(1e-7), 1.0), 0.0);
  EXPECT_GT(NormalForce(p, 1e-5, std::sqrt(1e-5), -0.1), 2e5 * 1e-5 * std::sqrt(1e-5));
}

TEST(DemContact, FrictionIsCoulombWhileSlidingAndViscousNearZero) {
  const ContactParams p{2e5, 5.0, 0.1, 20.0};
  const double delta = 1e-5, sd = std::sqrt(delta);
  const double fn = 0.05;
  // Sliding: magnitude μ F_n, opposite to v_t.
  const Vec3 f1 = TangentialForce(p, fn, sd, {0.1, 0, 0});
  EXPECT_NEAR(f1.x, -0.1 * fn, 1e-15);
  // Near zero: −γ_t v_t with γ_t = x_t G_n δ^{1/2}, continuous at v*.
  const double gamma = 20.0 * 5.0 * sd;
  const Vec3 f2 = TangentialForce(p, fn, sd, {1e-6, 0, 0});
  EXPECT_NEAR(f2.x, -gamma * 1e-6, 1e-18);
  const double v_star = 0.1 * fn / gamma;
  EXPECT_NEAR(TangentialForce(p, fn, sd, {v_star * (1 - 1e-9), 0, 0}).x, -0.1 * fn, 1e-10);
}

// Preparation-only static friction (contact.hpp, TangentialSpringForce):
// at a constant tangential velocity the force is the spring k_t δ^{1/2} ξ
// with ξ = v_t t plus the damper γ_t v_t, until it reaches the Coulomb limit
// μ F_n, where it stays (the spring is reset to match).
TEST(DemContact, TangentialSpringGrowsLinearlyThenSlidesAtCoulomb) {
  const Medium m = LoadMedium(MediumPath("plastic-6mm"));
  const ContactParams p = m.ParticleParticle();
  const double delta = 2e-5, sd = std::sqrt(delta), fn = m.hardness_k * delta * sd;
  const double kt = m.hardness_k, dt = 1e-5, vt = 1e-3;
  const Vec3 n{0, 0, 1}, v{vt, 0, 0};
  const double gamma_t = p.x_t * p.gn * sd;
  Vec3 xi{};
  bool slid = false;
  for (int step = 1; step <= 20000; ++step) {
    const Vec3 f = TangentialSpringForce(p, kt, fn, sd, n, v, dt, &xi);
    const double elastic = kt * sd * vt * dt * step + gamma_t * vt;
    if (elastic <= p.mu * fn) {
      ASSERT_NEAR(-f.x, elastic, 1e-9 * elastic) << "step " << step;
    } else {
      ASSERT_NEAR(-f.x, p.mu * fn, 1e-12 * fn) << "step " << step;
      slid = true;
    }
    ASSERT_EQ(f.y, 0.0);
    ASSERT_EQ(f.z, 0.0);
  }
  EXPECT_TRUE(slid);
  // A spring stretched out of the tangent plane is projected back into it.
  Vec3 tilted{1e-6, 0, 1e-6};
  TangentialSpringForce(p, kt, fn, sd, n, Vec3{}, dt, &tilted);
  EXPECT_EQ(tilted.z, 0.0);
}

// A grain resting on a glued grain under gravity tilted by θ with
// tan θ = μ/2: Eq. 29's friction (viscous below v*) lets it creep at
// v = m g sin θ / γ_t, the preparation spring holds it at the elastic
// displacement ξ = m g sin θ / (k_t δ^{1/2}).
TEST(DemContact, SpringHoldsAGrainThatEq29LetsCreep) {
  const Medium m = LoadMedium(MediumPath("plastic-6mm"));
  double xi_elastic = 0;
  long builds = 0;
  // rebuild_often: a skin of 1e-5 d and a re-sort at every list build, so
  // the spring state must survive many rebuilds and index permutations.
  auto drift = [&](bool spring, double* v_creep, bool rebuild_often = false) {
    Scene sc = OneSpeciesScene(m);
    const double r = sc.species[0].radius_m, mass = sc.species[0].mass_kg;
    const double th = std::atan(0.5 * m.mu_pp);
    // rebuild_often also turns the pair upside down (the free grain below the
    // glued one, gravity up), so the first re-sort swaps their indices and
    // the carried spring state must change sign with the pair's order.
    const double up = rebuild_often ? -1.0 : 1.0;
    sc.gravity = {9.81 * std::sin(th), 0, -up * 9.81 * std::cos(th)};
    if (spring) sc.prep_tangential_spring_k = m.hardness_k;
    const double delta = std::pow(mass * 9.81 * std::cos(th) / m.hardness_k, 2.0 / 3.0);
    EngineOptions eo;
    eo.dt_s = ChooseTimeStep(sc, 1.0, 40);
    if (rebuild_often) {
      eo.skin_fraction = 1e-5;
      eo.reorder_every_builds = 1;
    }
    Particles p;
    p.Add({0, 0, 0}, {}, 0, kFixed);
    p.Add({0, 0, up * (2 * r - delta)}, {}, 0);
    // A far, glued grain moves the cell grid's origin so that the pair falls
    // into two cells and the re-sort can reorder it.
    if (rebuild_often) p.Add({0, 0, -20.5 * r}, {}, 0, kFixed);
    Simulation s(sc, p, eo);
    s.RecomputeForces();
    s.Advance(static_cast<long>(0.05 / eo.dt_s));
    builds = s.neighbor_builds();
    if (rebuild_often) {
      // The re-sort put the free grain (id 1) before the glued one (id 0).
      EXPECT_EQ(s.particles().id[1], 1u);
      EXPECT_EQ(s.particles().id[2], 0u);
    }
    *v_creep = mass * 9.81 * std::sin(th) / (m.tangential_damping_ratio * m.damping_gn * std::sqrt(delta));
    xi_elastic = mass * 9.81 * std::sin(th) / (m.hardness_k * std::sqrt(delta));
    // Lateral displacement of the free grain (id 1; re-sorts permute arrays).
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      if (s.particles().id[i] == 1) return s.particles().x[i].x;
    return std::nan("");
  };
  double v_creep = 0;
  const double creep = drift(false, &v_creep);
  const double held = drift(true, &v_creep);
  std::printf("lateral drift in 0.05 s: Eq. 29 %.3g m (creep prediction %.3g m), spring %.3g m "
              "(elastic %.3g m)\n", creep, v_creep * 0.05, held, xi_elastic);
  EXPECT_NEAR(creep / (v_creep * 0.05), 1.0, 0.2);
  EXPECT_NEAR(held / xi_elastic, 1.0, 0.1);
  EXPECT_LT(std::fabs(held), 0.02 * creep);
  // The same with the state carried over many list rebuilds and re-sorts.
  const double held_rebuilt = drift(true, &v_creep, true);
  std::printf("with %ld list builds: spring %.3g m\n", builds, held_rebuilt);
  EXPECT_GT(builds, 3);
  EXPECT_NEAR(held_rebuilt / xi_elastic, 1.0, 0.1);
}

}  // namespace
}  // namespace grft::dem
