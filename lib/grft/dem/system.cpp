#include "grft/dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"

namespace grft::dem {

void Particles::Add(Vec3 pos, Vec3 vel, std::uint8_t sp, std::uint8_t fl) {
  id.push_back(static_cast<std::uint32_t>(x.size()));
  x.push_back(pos);
  v.push_back(vel);
  f.push_back({});
  species.push_back(sp);
  flags.push_back(fl);
}

bool Scene::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!medium.IsValid(error)) return false;
  if (species.empty() || species.size() > 255)
    return fail("scene: the number of species must be in [1, 255], got " +
                std::to_string(species.size()));
  for (const Species& s : species)
    if (!(s.radius_m > 0 && std::isfinite(s.radius_m) && s.mass_kg > 0 && std::isfinite(s.mass_kg)))
      return fail("scene: a species has radius " + FormatNumber(s.radius_m) + " m and mass " +
                  FormatNumber(s.mass_kg) + " kg (both must be finite and > 0)");
  for (const PlaneWall& w : walls)
    if (std::fabs(Norm(w.normal) - 1.0) > 1e-12 || !std::isfinite(w.offset_m) || !(w.mu >= 0))
      return fail("scene: wall '" + w.label + "' needs a unit normal, a finite offset and mu >= 0");
  if (!IsFinite(gravity)) return fail("scene: gravity is not finite");
  if (!(background_damping_per_s >= 0 && std::isfinite(background_damping_per_s)))
    return fail("scene: background_damping_per_s = " + FormatNumber(background_damping_per_s) +
                " must be finite and >= 0");
  return true;
}

ContactParams Scene::ParticleParticle() const {
  ContactParams p = medium.ParticleParticle();
  if (mu_pp_override >= 0.0) p.mu = mu_pp_override;
  return p;
}

double Scene::MaxRadius() const {
  double r = 0;
  for (const Species& s : species) r = std::max(r, s.radius_m);
  return r;
}
double Scene::MinRadius() const {
  double r = species.empty() ? 0.0 : species[0].radius_m;
  for (const Species& s : species) r = std::min(r, s.radius_m);
  return r;
}

void AddMediumSpecies(Scene* scene) {
  const Medium& m = scene->medium;
  scene->species.push_back({0.5 * m.diameter_small_m, m.MassOf(m.diameter_small_m)});
  scene->species.push_back({0.5 * m.diameter_large_m, m.MassOf(m.diameter_large_m)});
}

void AddBoxWalls(Scene* scene, double lx, double ly, double mu_floor, double mu_sides) {
  scene->walls.push_back({{0, 0, 1}, 0.0, mu_floor, "floor"});
  scene->walls.push_back({{1, 0, 0}, 0.0, mu_sides, "x-"});
  scene->walls.push_back({{-1, 0, 0}, -lx, mu_sides, "x+"});
  scene->walls.push_back({{0, 1, 0}, 0.0, mu_sides, "y-"});
  scene->walls.push_back({{0, -1, 0}, -ly, mu_sides, "y+"});
}

double ChooseTimeStep(const Scene& scene, double v_max, double steps_per_contact) {
  // The shortest contact is between the two lightest particles (reduced mass
  // m/2, Hertz t_c ∝ m_eff^{2/5}); walls (m_eff = m) give longer contacts.
  double m_min = scene.species.at(0).mass_kg;
  for (const Species& s : scene.species) m_min = std::min(m_min, s.mass_kg);
  return HertzContactTime(scene.medium.hardness_k, 0.5 * m_min, v_max) / steps_per_contact;
}

bool EngineOptions::IsValid(const Scene& scene, std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!scene.IsValid(error)) return false;
  if (!(max_impact_speed_m_s > 0 && max_impact_speed_m_s < 1e3))
    return fail("max_impact_speed_m_s = " + FormatNumber(max_impact_speed_m_s) +
                " is outside (0, 1000) m/s");
  if (!(min_steps_per_contact >= 1 && min_steps_per_contact <= 1e4))
    return fail("min_steps_per_contact = " + FormatNumber(min_steps_per_contact) +
                " is outside [1, 1e4]");
  const double dt_max = ChooseTimeStep(scene, max_impact_speed_m_s, min_steps_per_contact);
  if (!(dt_s > 0 && dt_s <= dt_max)) {
    const double tc = dt_max * min_steps_per_contact;
    return fail("dt = " + FormatNumber(dt_s) + " s is outside (0, " + FormatNumber(dt_max) +
                "] s: the Hertz contact time at the largest expected impact speed " +
                FormatNumber(max_impact_speed_m_s) + " m/s is " + FormatNumber(tc) +
                " s and needs at least " + FormatNumber(min_steps_per_contact) + " steps");
  }
  if (!(skin_fraction > 0 && skin_fraction <= 2.0))
    return fail("skin_fraction = " + FormatNumber(skin_fraction) + " is outside (0, 2]");
  if (!(max_overlap_fraction > 0 && max_overlap_fraction <= 0.5))
    return fail("max_overlap_fraction = " + FormatNumber(max_overlap_fraction) +
                " is outside (0, 0.5]");
  if (threads < 1 || threads > 1024)
    return fail("threads = " + std::to_string(threads) + " is outside [1, 1024]");
  if (reorder_every_builds < 0)
    return fail("reorder_every_builds = " + std::to_string(reorder_every_builds) + " must be >= 0");
  return true;
}

Simulation::Simulation(Scene scene, Particles particles, EngineOptions options)
    : scene_(std::move(scene)), p_(std::move(particles)), opt_(options) {
  std::string err;
  if (!opt_.IsValid(scene_, &err)) throw Error(err);
  const std::size_t n = p_.size();
  if (p_.v.size() != n || p_.f.size() != n || p_.id.size() != n || p_.species.size() != n ||
      p_.flags.size() != n)
    throw Error("particles: arrays have different lengths");
  if (n == 0) throw Error("particles: the system has no particles");
  if (n >= (1u << 31)) throw Error("particles: at most 2^31 particles are supported");
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.species[i] >= scene_.species.size())
      throw Error("particle " + std::to_string(p_.id[i]) + ": species " +
                  std::to_string(p_.species[i]) + " is outside [0, " +
                  std::to_string(scene_.species.size() - 1) + "]");
    if (!IsFinite(p_.x[i]) || !IsFinite(p_.v[i]))
      throw Error("particle " + std::to_string(p_.id[i]) +
                  ": position or velocity is not finite (NaN or infinite)");
  }
  p_.x.shrink_to_fit();
  p_.v.shrink_to_fit();
  p_.f.shrink_to_fit();
  p_.id.shrink_to_fit();
  p_.species.shrink_to_fit();
  p_.flags.shrink_to_fit();
  skin_m_ = opt_.skin_fraction * 2.0 * scene_.MaxRadius();
  Rebuild(false);
  ComputeForces();
}

void Simulation::Rebuild(bool allow_reorder) {
  const std::size_t n = p_.size();
  if (allow_reorder && opt_.reorder_every_builds > 0 && builds_ > 0 &&
      builds_ % opt_.reorder_every_builds == 0) {
    const auto order = nl_.SpatialOrder(p_.x, 2.0 * scene_.MaxRadius() + skin_m_);
    Particles q;
    q.x.resize(n);
    q.v.resize(n);
    q.f.resize(n);
    q.id.resize(n);
    q.species.resize(n);
    q.flags.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t o = order[k];
      q.x[k] = p_.x[o];
      q.v[k] = p_.v[o];
      q.f[k] = p_.f[o];
      q.id[k] = p_.id[o];
      q.species[k] = p_.species[o];
      q.flags[k] = p_.flags[o];
    }
    p_ = std::move(q);
  }
  inv_mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    inv_mass_[i] = (p_.flags[i] & kFixed) ? 0.0 : 1.0 / scene_.species[p_.species[i]].mass_kg;
  std::vector<double> radius_of;
  for (const Species& s : scene_.species) radius_of.push_back(s.radius_m);
  nl_.Build(p_.x, p_.species, radius_of, skin_m_, opt_.threads, /*full=*/false);
  ResizeExact(pair_force_, nl_.indices().size());
  ++builds_;
}

void Simulation::ComputeForces(bool kick) {
  const double h = 0.5 * opt_.dt_s;
  const double* im = inv_mass_.data();
  Vec3* vk = p_.v.data();
  const std::size_t n = p_.size();
  const ContactParams pp = scene_.ParticleParticle();
  const Medium& med = scene_.medium;
  double radius[256], mass[256];
  for (std::size_t s = 0; s < scene_.species.size(); ++s) {
    radius[s] = scene_.species[s].radius_m;
    mass[s] = scene_.species[s].mass_kg;
  }
  const Vec3 g = scene_.gravity;
  const double c_bg = scene_.background_damping_per_s;
  const std::size_t nw = scene_.walls.size();
  ContactParams pw[16];
  Vec3 wn[16];
  double woff[16];
  if (nw > 16) throw Error("scene: at most 16 plane walls are supported");
  for (std::size_t w = 0; w < nw; ++w) {
    pw[w] = {med.hardness_k, med.damping_gn, scene_.walls[w].mu, med.tangential_damping_ratio};
    wn[w] = scene_.walls[w].normal;
    woff[w] = scene_.walls[w].offset_m;
  }
  const Vec3* x = p_.x.data();
  const Vec3* v = p_.v.data();
  Vec3* f = p_.f.data();
  const std::uint8_t* sp = p_.species.data();
  const std::uint32_t* off = nl_.offsets().data();
  const std::uint32_t* idx = nl_.indices().data();
  Vec3* pf = pair_force_.data();
  const std::uint32_t* roff = nl_.rev_offsets().data();
  const std::uint32_t* rpairs = nl_.rev_pairs().data();
  double max_ov = 0.0;
  int bad = 0;
  // Intruder forces (after the pair passes) must enter before the kick.
  const bool fuse_kick = kick && intruders_.empty();
#pragma omp parallel num_threads(opt_.threads) reduction(max : max_ov) reduction(max : bad)
  {
  // Pass 1: each pair (i < j) once, from i's half list; its force on i is
  // stored per list entry and summed into f_i in list order.
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    const Vec3 vi = v[i];
    const double ri = radius[sp[i]];
    const double mi = mass[sp[i]];
    Vec3 fi = mi * g;
    if (c_bg > 0.0) fi -= (c_bg * mi) * vi;
    double fn;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = idx[k];
      const Vec3 d = xi - x[j];
      const double rj = radius[sp[j]];
      const double rs = ri + rj;
      const double r2 = Dot(d, d);
      if (r2 >= rs * rs) {
        pf[k] = Vec3{};
        continue;
      }
      const double r = std::sqrt(r2);
      const double delta = rs - r;
      const Vec3 nrm = (1.0 / r) * d;
      const Vec3 fc = ContactForce(pp, nrm, delta, vi - v[j], &fn);  // Eq. 29
      pf[k] = fc;
      fi += fc;
      const double ov = delta / (2.0 * std::min(ri, rj));
      if (ov > max_ov) max_ov = ov;
    }
    for (std::size_t w = 0; w < nw; ++w) {
      const double s = Dot(wn[w], xi) - woff[w];
      if (s >= ri) continue;
      const double delta = ri - s;
      fi += ContactForce(pw[w], wn[w], delta, vi, &fn);  // Eq. 29, static wall
      const double ov = delta / (2.0 * ri);
      if (ov > max_ov) max_ov = ov;
    }
    f[i] = fi;
  }
  // Pass 2 (after the implicit barrier): each j subtracts the forces of the
  // pairs that name it, in increasing i. Both passes are per particle with a
  // fixed order, so the sums do not depend on the thread count.
#pragma omp for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    Vec3 fj = f[j];
    for (std::uint32_t q = roff[j]; q < roff[j + 1]; ++q) fj -= pf[rpairs[q]];
    if (!IsFinite(fj)) bad = 1;
    f[j] = fj;
    if (fuse_kick) vk[j] += (h * im[j]) * fj;
  }
  }

  // Intruders (issue 8 hook): serial, in particle order, so per-face sums
  // are deterministic.
  for (const auto& body : intruders_) {
    Vec3 lo, hi;
    body->Bounds(&lo, &hi);
    const double rm = scene_.MaxRadius();
    const ContactParams pb = body->Params();
    std::vector<Vec3> per_face(static_cast<std::size_t>(body->FaceCount()));
    long contacts = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = x[i];
      if (xi.x < lo.x - rm || xi.y < lo.y - rm || xi.z < lo.z - rm || xi.x > hi.x + rm ||
          xi.y > hi.y + rm || xi.z > hi.z + rm)
        continue;
      SurfaceContact c;
      if (!body->Query(xi, radius[sp[i]], &c) || c.overlap_m <= 0) continue;
      double fn;
      const Vec3 fc = ContactForce(pb, c.normal, c.overlap_m, v[i] - c.surface_velocity, &fn);
      f[i] += fc;
      per_face.at(static_cast<std::size_t>(c.face)) -= fc;
      ++contacts;
      max_ov = std::max(max_ov, c.overlap_m / (2.0 * radius[sp[i]]));
    }
    body->ReceiveForces(per_face, contacts);
  }
  if (kick && !fuse_kick) {
    for (std::size_t i = 0; i < n; ++i) vk[i] += (h * im[i]) * f[i];
  }
  max_overlap_ = max_ov;
  non_finite_ = bad != 0;
}

void Simulation::RecomputeForces() {
  Rebuild(false);
  ComputeForces();
}

void Simulation::CheckGuard() {
  if (!non_finite_ && max_overlap_ <= opt_.max_overlap_fraction) return;
  std::ostringstream os;
  os << "DEM guard stopped the run at step " << step_ << " (t = " << FormatNumber(time())
     << " s): ";
  if (non_finite_) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (!IsFinite(p_.x[i]) || !IsFinite(p_.v[i]) || !IsFinite(p_.f[i])) {
        bad = i;
        break;
      }
    os << "a non-finite (NaN or infinite) position, velocity or force on particle "
       << p_.id[bad];
  } else {
    os << "overlap " << FormatNumber(100.0 * max_overlap_) << "% of a diameter exceeds "
       << "max_overlap_fraction = " << FormatNumber(100.0 * opt_.max_overlap_fraction) << "%";
  }
  os << "; the time step dt = " << FormatNumber(opt_.dt_s)
     << " s may be too large, or particles hit faster than max_impact_speed_m_s = "
     << FormatNumber(opt_.max_impact_speed_m_s) << " m/s";
  throw Error(os.str());
}

void Simulation::Advance(long nsteps) {
  const double dt = opt_.dt_s;
  const double h = 0.5 * dt;
  const std::size_t n = p_.size();
  for (long s = 0; s < nsteps; ++s) {
    Vec3* x = p_.x.data();
    Vec3* v = p_.v.data();
    const Vec3* f = p_.f.data();
    const double* im = inv_mass_.data();
    // Velocity Verlet: half kick with F(t), drift with v(t + dt/2); the
    // largest displacement since the list build is tracked in the same pass.
    const Vec3* xb = nl_.build_positions().data();
    const double lim2 = 0.25 * skin_m_ * skin_m_;
    int need = 0;
#pragma omp parallel for schedule(static) num_threads(opt_.threads) reduction(max : need)
    for (std::size_t i = 0; i < n; ++i) {
      if (im[i] == 0.0) continue;
      v[i] += (h * im[i]) * f[i];
      x[i] += dt * v[i];
      const Vec3 d = x[i] - xb[i];
      if (Dot(d, d) > lim2) need = 1;
    }
    ++step_;
    for (const auto& body : intruders_) body->AdvanceTo(time());
    if (need) Rebuild(true);
    ComputeForces(/*final_half_kick=*/true);  // F(x(t + dt), v(t + dt/2)), then v(t + dt)
    CheckGuard();
  }
}

double Simulation::KineticEnergy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!(p_.flags[i] & kFixed)) e += 0.5 * scene_.species[p_.species[i]].mass_kg * Dot(p_.v[i], p_.v[i]);
  return e;
}

std::size_t Simulation::MemoryBytes() const {
  return (p_.x.capacity() + p_.v.capacity() + p_.f.capacity()) * sizeof(Vec3) +
         p_.id.capacity() * 4 + p_.species.capacity() +
         p_.flags.capacity() + inv_mass_.capacity() * 8 + pair_force_.capacity() * sizeof(Vec3) +
         nl_.MemoryBytes();
}

void Simulation::Restore(Particles p, long step, long builds, const std::vector<Vec3>& x_build) {
  if (x_build.size() != p.size()) throw Error("restore: x_build has the wrong length");
  p_ = std::move(p);
  p_.x.shrink_to_fit();
  p_.v.shrink_to_fit();
  p_.f.shrink_to_fit();
  p_.id.shrink_to_fit();
  p_.species.shrink_to_fit();
  p_.flags.shrink_to_fit();
  step_ = step;
  const std::size_t n = p_.size();
  inv_mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    inv_mass_[i] = (p_.flags[i] & kFixed) ? 0.0 : 1.0 / scene_.species[p_.species[i]].mass_kg;
  std::vector<double> radius_of;
  for (const Species& s : scene_.species) radius_of.push_back(s.radius_m);
  nl_.Build(x_build, p_.species, radius_of, skin_m_, opt_.threads, /*full=*/false);
  ResizeExact(pair_force_, nl_.indices().size());
  builds_ = builds;
}

}  // namespace grft::dem
