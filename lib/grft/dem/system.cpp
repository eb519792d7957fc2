#include "grft/dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"

#ifdef GRFT_HAVE_OPENMP
#include <omp.h>
#endif

namespace grft::dem {

void Particles::Add(Vec3 pos, Vec3 vel, std::uint8_t sp, std::uint8_t fl) {
  id.push_back(static_cast<std::uint32_t>(x.size()));
  x.push_back(pos);
  v.push_back(vel);
  f.push_back({});
  species.push_back(sp);
  flags.push_back(fl);
}

long Particles::RemoveIf(const std::function<bool(std::size_t)>& remove) {
  Particles kept;
  long removed = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (remove(i)) {
      ++removed;
      continue;
    }
    kept.x.push_back(x[i]);
    kept.v.push_back(v[i]);
    kept.f.push_back(f[i]);
    kept.id.push_back(id[i]);
    kept.species.push_back(species[i]);
    kept.flags.push_back(flags[i]);
  }
  *this = std::move(kept);
  return removed;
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
  // (Written so that NaN fails: every comparison with NaN is false.)
  for (const PlaneWall& w : walls)
    if (!(std::fabs(Norm(w.normal) - 1.0) <= 1e-12) || !(std::fabs(w.offset_m) <= 1e6) ||
        !(w.mu >= 0 && w.mu <= 1e3))
      return fail("scene: wall '" + w.label + "' needs a unit normal, an offset within 1e6 m and mu in [0, 1000]");
  if (!IsFinite(gravity) || !(Norm(gravity) <= 1e4)) return fail("scene: gravity is not finite (or above 1e4 m/s^2)");
  if (!(box_m.x >= 0 && box_m.x <= 1e6 && box_m.y >= 0 && box_m.y <= 1e6 && box_m.z >= 0 && box_m.z <= 1e6))
    return fail("scene: box_m (" + FormatNumber(box_m.x) + ", " + FormatNumber(box_m.y) + ", " +
                FormatNumber(box_m.z) + ") must be finite, >= 0 and within 1e6 m");
  if (!(prep_tangential_spring_k >= 0 && std::isfinite(prep_tangential_spring_k)))
    return fail("scene: prep_tangential_spring_k = " + FormatNumber(prep_tangential_spring_k) +
                " must be finite and >= 0");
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
    if (scene_.prep_tangential_spring_k > 0.0) reorder_ = order;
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
  // Preparation with static friction: keep the old lists to carry ξ over.
  const bool carry = scene_.prep_tangential_spring_k > 0.0 &&
                     spring_.size() == nl_.indices().size() && !spring_.empty();
  std::vector<std::uint32_t> old_off, old_idx;
  std::vector<Vec3> old_spring;
  if (carry) {
    old_off = nl_.offsets();
    old_idx = nl_.indices();
    old_spring.swap(spring_);
  }
  nl_.Build(p_.x, p_.species, radius_of, skin_m_, threads_in_use(), /*full=*/false);
  ResizeExact(pair_force_, nl_.indices().size());
  if (carry) CarrySpringState(old_off, old_idx, old_spring, reorder_);
  reorder_.clear();
  ++builds_;
}

void Simulation::CarrySpringState(const std::vector<std::uint32_t>& old_off,
                                  const std::vector<std::uint32_t>& old_idx,
                                  const std::vector<Vec3>& old_spring,
                                  const std::vector<std::uint32_t>& old_of_new) {
  const auto& off = nl_.offsets();
  const auto& idx = nl_.indices();
  spring_.assign(idx.size(), Vec3{});
  auto old_index = [&](std::uint32_t i) { return old_of_new.empty() ? i : old_of_new[i]; };
  auto find = [&](std::uint32_t a, std::uint32_t b) -> long {
    for (std::uint32_t q = old_off[a]; q < old_off[a + 1]; ++q)
      if (old_idx[q] == b) return q;
    return -1;
  };
  const std::size_t n = off.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t oi = old_index(static_cast<std::uint32_t>(i));
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t oj = old_index(idx[k]);
      // ξ of entry (i, j) is the displacement of i relative to j.
      if (oi < oj) {
        const long q = find(oi, oj);
        if (q >= 0) spring_[k] = old_spring[static_cast<std::size_t>(q)];
      } else {
        const long q = find(oj, oi);
        if (q >= 0) spring_[k] = -old_spring[static_cast<std::size_t>(q)];
      }
    }
  }
}

namespace {

// Velocity Verlet's opening half kick, v(t + dt/2) = v(t) + (dt/2) F(t)/m,
// and drift, x(t + dt) = x(t) + dt v(t + dt/2), of one particle; true when
// it is now more than skin/2 (lim2 = (skin/2)²) from its position at the
// list build. Advance() and the fused pass of ComputeForces() both call it,
// so the two give the same bits.
inline bool KickDrift(Vec3& x, Vec3& v, Vec3 f, double h_im, double dt, Vec3 x_build,
                      double lim2) {
  v += h_im * f;
  x += dt * v;
  const Vec3 d = x - x_build;
  return Dot(d, d) > lim2;
}

// The contacts of a batch of consecutive particles, gathered so that Eq. 29
// can be evaluated for all of them in one branch-free loop that the compiler
// vectorises (SSE2 on any x86-64: two contacts per sqrt/div instruction).
// The arithmetic is operation for operation that of ContactForce()
// (contact.hpp), and IEEE sqrt/div are correctly rounded in packed form too,
// so a contact's force has the same bits as from ContactForce()
// (DemEngine.BatchedForcesMatchContactForceBitwise).
struct PairBatch {
  static constexpr int kCap = 256;  // contacts (and particles) per batch
  alignas(64) double dx[kCap], dy[kCap], dz[kCap];  // x_i − x_j
  alignas(64) double wx[kCap], wy[kCap], wz[kCap];  // v_i − v_j
  alignas(64) double rs[kCap], r2[kCap], inv_d[kCap];
  alignas(64) double ox[kCap], oy[kCap], oz[kCap], ov[kCap];  // force on i, overlap/d
  std::uint32_t k[kCap];                         // half-list entry of the contact
  int first[kCap + 1];                           // contacts of the batch's q-th particle

  // Eq. 29 with the regularised Coulomb friction of contact.hpp.
  template <bool kFriction>
  void Forces(const ContactParams& p, int m) {
    const double kk = p.k, gn = p.gn, mu = p.mu, xt = p.x_t;
#ifdef GRFT_HAVE_OPENMP
#pragma omp simd
#endif
    for (int c = 0; c < m; ++c) {
      const double r = std::sqrt(r2[c]);
      const double ir = 1.0 / r;
      const double nx = ir * dx[c], ny = ir * dy[c], nz = ir * dz[c];
      const double delta = rs[c] - r;
      const double sd = std::sqrt(delta);
      const double vn = wx[c] * nx + wy[c] * ny + wz[c] * nz;
      double fn = (kk * delta - gn * vn) * sd;  // Eq. 29, normal
      fn = fn > 0.0 ? fn : 0.0;                 // never attractive
      double fx = fn * nx, fy = fn * ny, fz = fn * nz;
      if constexpr (kFriction) {
        const double tx = wx[c] - vn * nx, ty = wy[c] - vn * ny, tz = wz[c] - vn * nz;
        const double gt = xt * gn * sd;
        const double vt2 = tx * tx + ty * ty + tz * tz;
        const double fs = mu * fn;  // Coulomb limit (Eq. 29)
        // Both branches of TangentialForce, then a select (no branch):
        // viscous below the sliding speed, Coulomb sliding above.
        const double slide = fs / std::sqrt(vt2);
        const bool viscous = gt * gt * vt2 <= fs * fs;
        fx += viscous ? -gt * tx : -slide * tx;
        fy += viscous ? -gt * ty : -slide * ty;
        fz += viscous ? -gt * tz : -slide * tz;
      }
      ox[c] = fx;
      oy[c] = fy;
      oz[c] = fz;
      ov[c] = delta * inv_d[c];
    }
  }
};

}  // namespace

void Simulation::ComputeForces(bool kick, bool drift_next) {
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
  std::size_t threads_used = 1;
  const std::size_t max_threads = static_cast<std::size_t>(std::max(1, opt_.threads));
  split_pairs_.time.resize(max_threads);
  split_reduce_.time.resize(max_threads);
  std::vector<double> ov_of_thread(max_threads, 0.0);
  int need_any = 0, drift_done = 0;
  Vec3* xw = p_.x.data();
  const Vec3* xb = nl_.build_positions().data();
  const double dt = opt_.dt_s;
  const double lim2 = 0.25 * skin_m_ * skin_m_;
  ContactParams pw[16];
  Vec3 wn[16];
  double woff[16];
  if (nw > 16) throw Error("scene: at most 16 plane walls are supported");
  for (std::size_t w = 0; w < nw; ++w) {
    pw[w] = {med.hardness_k, med.damping_gn, scene_.walls[w].mu, med.tangential_damping_ratio};
    wn[w] = scene_.walls[w].normal;
    woff[w] = scene_.walls[w].offset_m;
  }
  UpdateWallReach();
  const std::uint16_t* reach = wall_reach_.data();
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
  const double k_spring = scene_.prep_tangential_spring_k;
  const bool spring = k_spring > 0.0 && pp.mu > 0.0;
  if (!spring) {
    std::vector<Vec3>().swap(spring_);
  } else if (spring_.size() != nl_.indices().size()) {
    spring_.assign(nl_.indices().size(), Vec3{});
  }
  Vec3* xi_state = spring_.data();
  double inv_diam[256];  // 1 / (2 r) per species: overlap as a fraction of the smaller diameter
  for (std::size_t q = 0; q < scene_.species.size(); ++q) inv_diam[q] = 0.5 / radius[q];
  // Gravity (and the preparation drag), then the pair forces in list order,
  // then the walls: the fixed order of every f_i.
  auto finish_row = [&](std::size_t i, const PairBatch* batch, int c0, int c1, Vec3 fi,
                        double* mov) {
    const Vec3 xi = x[i];
    const Vec3 vi = v[i];
    const double ri = radius[sp[i]];
    if (batch)
      for (int c = c0; c < c1; ++c) fi += Vec3{batch->ox[c], batch->oy[c], batch->oz[c]};
    double fn;
    // Only the walls that particle i can reach before the next list build
    // (wall_reach_); the others contribute exactly nothing.
    for (std::uint32_t bits = reach[i]; bits != 0; bits &= bits - 1) {
      const int w = __builtin_ctz(bits);
      const double s = Dot(wn[w], xi) - woff[w];
      if (s >= ri) continue;
      const double delta = ri - s;
      fi += ContactForce(pw[w], wn[w], delta, vi, &fn);  // Eq. 29, static wall
      const double ov = delta / (2.0 * ri);
      if (ov > *mov) *mov = ov;
    }
    f[i] = fi;
  };
  auto body_force = [&](std::size_t i) {
    const double mi = mass[sp[i]];
    Vec3 fi = mi * g;
    if (c_bg > 0.0) fi -= (c_bg * mi) * v[i];
    return fi;
  };
  [[maybe_unused]] const int run_threads = threads_in_use();  // unused without OpenMP
#pragma omp parallel num_threads(run_threads) reduction(max : max_ov) reduction(max : bad)
  {
  // Pass 1: each pair (i < j) once, from i's half list; its force on i is
  // stored per list entry and summed into f_i in list order. Each thread
  // takes a contiguous range of particles (as schedule(static)) and works
  // through it in batches (PairBatch): gather the contacts (stage A),
  // evaluate Eq. 29 for all of them in one vectorised loop (B), then store
  // the pair forces and sum them per particle in list order (C). Batch
  // boundaries change no sum, so the result does not depend on the thread
  // count.
  //
  // The ranges are contiguous (each thread keeps its particles in its own
  // cache from step to step) but not equal: RowSplit::Balance() moves the
  // boundaries after every pass toward equal pass times, because the rows
  // do not cost the same (a bed is denser at the bottom, and particles are
  // sorted by height) and the vCPUs of a shared machine do not run at the
  // same speed. Which thread takes a row changes no sum.
  std::size_t nt = 1, t = 0;
#ifdef GRFT_HAVE_OPENMP
  nt = static_cast<std::size_t>(omp_get_num_threads());
  t = static_cast<std::size_t>(omp_get_thread_num());
  const double t_start = omp_get_wtime();
#endif
  std::size_t i_begin = 0, i_end = n;
  split_pairs_.Range(n, t, nt, &i_begin, &i_end);
  PairBatch batch;
  std::size_t i = i_begin;
  while (i < i_end) {
    const std::size_t ib = i;
    const std::uint32_t row = off[i + 1] - off[i];
    if (spring || row > static_cast<std::uint32_t>(PairBatch::kCap)) {
      // Scalar path: bed preparation with static friction (the spring state
      // ξ of entry k belongs to row i only), or a row longer than a batch
      // (only in pathological packings).
      Vec3 fi = body_force(i);
      const Vec3 xi = x[i];
      const double ri = radius[sp[i]];
      double fn;
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = idx[k];
        const Vec3 d = xi - x[j];
        const double rs = ri + radius[sp[j]];
        const double r2 = Dot(d, d);
        if (r2 >= rs * rs) {
          pf[k] = Vec3{};
          if (spring) xi_state[k] = Vec3{};  // contact lost: the spring relaxes
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec3 nrm = (1.0 / r) * d;
        Vec3 fc;
        if (spring) {
          const double delta = rs - r;
          const double sd = std::sqrt(delta);
          const Vec3 vr = v[i] - v[j];
          const double vn = Dot(vr, nrm);
          fn = NormalForce(pp, delta, sd, vn);  // Eq. 29, normal
          fc = fn * nrm + TangentialSpringForce(pp, k_spring, fn, sd, nrm, vr - vn * nrm,
                                                opt_.dt_s, &xi_state[k]);
        } else {
          fc = ContactForce(pp, nrm, rs - r, v[i] - v[j], &fn);  // Eq. 29
        }
        pf[k] = fc;
        fi += fc;
        max_ov = std::max(max_ov, (rs - r) * std::max(inv_diam[sp[i]], inv_diam[sp[j]]));
      }
      finish_row(i, nullptr, 0, 0, fi, &max_ov);
      ++i;
      continue;
    }
    // Stage A: gather the contacts of particles [ib, i) (branch-free append).
    int m = 0, np = 0;
    for (; i < i_end && np < PairBatch::kCap; ++i, ++np) {
      const std::uint32_t k0 = off[i], k1 = off[i + 1];
      if (m + static_cast<int>(k1 - k0) > PairBatch::kCap) break;
      batch.first[np] = m;
      const Vec3 xi = x[i];
      const Vec3 vi = v[i];
      const double ri = radius[sp[i]];
      const double wi = inv_diam[sp[i]];
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = idx[k];
        const Vec3 d = xi - x[j];
        const double rs = ri + radius[sp[j]];
        const double r2 = Dot(d, d);
        const Vec3 vr = vi - v[j];
        pf[k] = Vec3{};
        batch.dx[m] = d.x;
        batch.dy[m] = d.y;
        batch.dz[m] = d.z;
        batch.wx[m] = vr.x;
        batch.wy[m] = vr.y;
        batch.wz[m] = vr.z;
        batch.rs[m] = rs;
        batch.r2[m] = r2;
        batch.inv_d[m] = std::max(wi, inv_diam[sp[j]]);
        batch.k[m] = k;
        m += r2 < rs * rs ? 1 : 0;
      }
    }
    batch.first[np] = m;
    // Stage B: Eq. 29 for every contact of the batch.
    if (pp.mu > 0.0)
      batch.Forces<true>(pp, m);
    else
      batch.Forces<false>(pp, m);
    // Stage C: store the pair forces; sum per particle in list order.
    for (int c = 0; c < m; ++c) {
      pf[batch.k[c]] = Vec3{batch.ox[c], batch.oy[c], batch.oz[c]};
      if (batch.ov[c] > max_ov) max_ov = batch.ov[c];
    }
    for (int q = 0; q < np; ++q) {
      const std::size_t iq = ib + static_cast<std::size_t>(q);
      finish_row(iq, &batch, batch.first[q], batch.first[q + 1], body_force(iq), &max_ov);
    }
  }
  ov_of_thread[t] = max_ov;
#ifdef GRFT_HAVE_OPENMP
  split_pairs_.time[t] = omp_get_wtime() - t_start;
#pragma omp single nowait
  threads_used = nt;
#endif
#pragma omp barrier
  // Pass 2 (after the barrier): each j subtracts the forces of the
  // pairs that name it, in increasing i. Both passes are per particle with a
  // fixed order, so the sums do not depend on the thread count.
#ifdef GRFT_HAVE_OPENMP
  const double t_start2 = omp_get_wtime();
#endif
  // The next step's opening half kick and drift, fused into this pass,
  // only when the guard will pass on the overlaps (so that a run the guard
  // stops is left at the step it stopped on); a particle with a non-finite
  // force is not drifted either.
  double ov_all = 0.0;
  for (std::size_t q = 0; q < nt; ++q) ov_all = std::max(ov_all, ov_of_thread[q]);
  const bool drift = fuse_kick && drift_next && ov_all <= opt_.max_overlap_fraction;
  int need_local = 0;
  std::size_t j_begin = 0, j_end = n;
  split_reduce_.Range(n, t, nt, &j_begin, &j_end);
  for (std::size_t j = j_begin; j < j_end; ++j) {
    Vec3 fj = f[j];
    for (std::uint32_t q = roff[j]; q < roff[j + 1]; ++q) fj -= pf[rpairs[q]];
    const bool finite = IsFinite(fj);
    if (!finite) bad = 1;
    f[j] = fj;
    if (fuse_kick) vk[j] += (h * im[j]) * fj;
    if (drift && finite && im[j] != 0.0) {
      // Velocity Verlet, next step: v(t + dt/2) and x(t + dt), as Advance().
      if (KickDrift(xw[j], vk[j], fj, h * im[j], dt, xb[j], lim2)) need_local = 1;
    }
  }
#ifdef GRFT_HAVE_OPENMP
  split_reduce_.time[t] = omp_get_wtime() - t_start2;
#endif
  if (need_local) {
#pragma omp atomic write
    need_any = 1;
  }
#pragma omp single nowait
  drift_done = drift ? 1 : 0;
  }

  split_pairs_.Balance(n, threads_used);
  split_reduce_.Balance(n, threads_used);
  drifted_ = drift_done != 0;
  need_build_ = need_any != 0;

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
      body->ReceiveContact(c, -fc);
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

void Simulation::RowSplit::Range(std::size_t n, std::size_t t, std::size_t nt, std::size_t* b,
                                 std::size_t* e) const {
  if (at.size() == nt + 1 && at.back() == n) {
    *b = at[t];
    *e = at[t + 1];
  } else {
    *b = n * t / nt;
    *e = n * (t + 1) / nt;
  }
}

void Simulation::RowSplit::Balance(std::size_t n, std::size_t threads) {
  if (threads < 2 || threads > time.size()) {
    at.clear();
    return;
  }
  if (at.size() != threads + 1 || at.back() != n) {
    at.resize(threads + 1);
    for (std::size_t t = 0; t <= threads; ++t) at[t] = n * t / threads;
    return;  // the times were measured on another split
  }
  // A thread's time is floored at 1 ns (an empty range or a coarse clock
  // must not freeze the split).
  std::vector<double> tt(threads);
  for (std::size_t t = 0; t < threads; ++t) tt[t] = std::max(time[t], 1e-9);
  const double t_min = *std::min_element(tt.begin(), tt.end());
  const double t_max = *std::max_element(tt.begin(), tt.end());
  if (t_max < 1.02 * t_min) return;  // within 2 %: leave it
  // Rows per second of each thread in the last pass; give each thread the
  // share of the rows it would finish in the same time, moving half-way
  // there (damped: one slow step must not swing the split).
  std::vector<double> share(threads);
  double total = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    const double rows = static_cast<double>(at[t + 1] - at[t]);
    share[t] = std::max(rows, 1.0) / tt[t];
    total += share[t];
  }
  double acc = 0.0;
  for (std::size_t t = 1; t < threads; ++t) {
    acc += share[t - 1] / total;
    const double target = acc * static_cast<double>(n);
    const double moved = 0.5 * (static_cast<double>(at[t]) + target);
    at[t] = std::clamp(static_cast<std::size_t>(std::llround(moved)), at[t - 1], n);
  }
}

void Simulation::UpdateWallReach() {
  // Between list builds every particle stays within skin/2 of its position
  // at the build, so a wall farther than r + skin/2 from that position
  // cannot touch it (the margin is a full skin). Recomputed after every
  // build and whenever the walls change (mutable_scene()).
  const std::size_t n = p_.size();
  const auto& walls = scene_.walls;
  bool same = wall_reach_.size() == n && reach_builds_ == builds_ &&
              reach_walls_.size() == walls.size();
  for (std::size_t w = 0; same && w < walls.size(); ++w)
    same = walls[w].normal.x == reach_walls_[w].normal.x &&
           walls[w].normal.y == reach_walls_[w].normal.y &&
           walls[w].normal.z == reach_walls_[w].normal.z &&
           walls[w].offset_m == reach_walls_[w].offset_m;
  if (same) return;
  ResizeExact(wall_reach_, n);
  const std::vector<Vec3>& xb = nl_.build_positions();
  for (std::size_t i = 0; i < n; ++i) {
    const double reach = scene_.species[p_.species[i]].radius_m + skin_m_;
    std::uint16_t bits = 0;
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (!(Dot(walls[w].normal, xb[i]) - walls[w].offset_m >= reach))  // NaN: keep
        bits = static_cast<std::uint16_t>(bits | (1u << w));
    wall_reach_[i] = bits;
  }
  reach_walls_ = walls;
  reach_builds_ = builds_;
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
  drifted_ = false;
  for (long s = 0; s < nsteps; ++s) {
    int need = 0;
    if (drifted_) {
      need = need_build_ ? 1 : 0;  // the previous force pass did this step's drift
    } else {
      Vec3* x = p_.x.data();
      Vec3* v = p_.v.data();
      const Vec3* f = p_.f.data();
      const double* im = inv_mass_.data();
      // Velocity Verlet: half kick with F(t), drift with v(t + dt/2); the
      // largest displacement since the list build is tracked in the same pass.
      const Vec3* xb = nl_.build_positions().data();
      const double lim2 = 0.25 * skin_m_ * skin_m_;
#pragma omp parallel for schedule(static) num_threads(threads_in_use()) reduction(max : need)
      for (std::size_t i = 0; i < n; ++i) {
        if (im[i] == 0.0) continue;
        if (KickDrift(x[i], v[i], f[i], h * im[i], dt, xb[i], lim2)) need = 1;
      }
    }
    ++step_;
    for (const auto& body : intruders_) body->AdvanceTo(time());
    if (need) Rebuild(true);
    // F(x(t + dt), v(t + dt/2)), then v(t + dt); within a call, also the
    // next step's half kick and drift (the same operations, one pass fewer).
    ComputeForces(/*final_half_kick=*/true, /*drift_next=*/s + 1 < nsteps);
    CheckGuard();
  }
  drifted_ = false;
}

int ThreadsForRows(std::size_t n, int threads, std::size_t min_rows_per_thread) {
  const int t = std::max(1, threads);
  if (min_rows_per_thread == 0) return t;
  const std::size_t cap = std::max<std::size_t>(1, n / min_rows_per_thread);
  return static_cast<int>(std::min(static_cast<std::size_t>(t), cap));
}

int Simulation::threads_in_use() const {
  return ThreadsForRows(p_.size(), opt_.threads, opt_.min_rows_per_thread);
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
         spring_.capacity() * sizeof(Vec3) + reorder_.capacity() * 4 + wall_reach_.capacity() * 2 +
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
  nl_.Build(x_build, p_.species, radius_of, skin_m_, threads_in_use(), /*full=*/false);
  ResizeExact(pair_force_, nl_.indices().size());
  builds_ = builds;
  reach_builds_ = -1;  // wall_reach_ is recomputed from the restored list
}

}  // namespace grft::dem
