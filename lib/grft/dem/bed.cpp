#include "grft/dem/bed.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/run.hpp"
#include "grft/dem/time_step.hpp"

namespace grft::dem {

std::string BedResult::BriefReport() const {
  std::ostringstream os;
  os << EnumName(status) << ": " << message << "; N = " << info.n
     << ", phi = " << info.volume_fraction << ", height = " << info.height_m << " m";
  return os.str();
}

bool BedOptions::IsValid(std::string* error) const {
  if (!medium.IsValid(error)) return false;
  const double d = medium.diameter_large_m;
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(lx_m, 4 * d, 100.0) || !in(ly_m, 4 * d, 100.0) || !in(height_m, 2 * d, 100.0))
    return ValidationFail(error, "box = " + FormatNumber(lx_m) + "x" + FormatNumber(ly_m) + "x" +
                                     FormatNumber(height_m) +
                                     " m: each side must be in [4 d, 100] m and the height in [2 d, 100] m (d = " +
                                     FormatNumber(d) + " m)");
  if (!schema::CheckRanges(*this, error)) return false;  // the declared ranges (bed.hpp)
  const long n = ParticleCount();
  if (n < 1 || n > 50000000)
    return ValidationFail(error, "the box holds " + std::to_string(n) + " particles; allowed [1, 5e7]");
  return true;
}

long BedOptions::ParticleCount() const {
  const double phi = packing == Packing::LOOSE ? 0.59 : 0.63;
  return std::lround(phi * lx_m * ly_m * height_m / medium.MeanParticleVolume());
}

namespace {
double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// Jacobi overlap relaxation with the neighbor list; returns the iterations.
long RemoveOverlaps(Particles& p, const Scene& sc, int threads) {
  std::vector<double> radius_of;
  for (const Species& s : sc.species) radius_of.push_back(s.radius_m);
  const double dmin = 2.0 * sc.MinRadius();
  const double skin = 0.2 * dmin;
  NeighborList nl;
  nl.Build(p.x, p.species, radius_of, skin, threads);
  const std::size_t n = p.size();
  std::vector<Vec3> disp(n);
  const double cap = 0.1 * dmin;
  long it = 0;
  for (; it < 20000; ++it) {
    if (nl.NeedsRebuild(p.x, threads)) nl.Build(p.x, p.species, radius_of, skin, threads);
    double max_ov = 0.0;
    const auto& off = nl.offsets();
    const auto& idx = nl.indices();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : max_ov)
    for (std::size_t i = 0; i < n; ++i) {
      const double ri = radius_of[p.species[i]];
      Vec3 di{};
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::uint32_t j = idx[k];
        const Vec3 d = p.x[i] - p.x[j];
        const double rs = ri + radius_of[p.species[j]];
        const double r2 = Dot(d, d);
        if (r2 >= rs * rs) continue;
        double r = std::sqrt(r2);
        Vec3 nrm = r > 1e-12 * rs ? (1.0 / r) * d : Vec3{0, 0, 1};
        if (r <= 1e-12 * rs) nrm = i < j ? Vec3{0, 0, 1} : Vec3{0, 0, -1};
        const double ov = rs - r;
        max_ov = std::max(max_ov, ov / dmin);
        di += (0.5 * ov) * nrm;
      }
      for (const PlaneWall& w : sc.walls) {
        const double s = Dot(w.normal, p.x[i]) - w.offset_m;
        if (s < ri) {
          di += (ri - s) * w.normal;
          max_ov = std::max(max_ov, (ri - s) / dmin);
        }
      }
      const double m = Norm(di);
      if (m > cap) di = (cap / m) * di;
      disp[i] = di;
    }
    if (max_ov < 1e-3) break;
    for (std::size_t i = 0; i < n; ++i) p.x[i] += disp[i];
  }
  return it;
}

RunResult Settle(Simulation& sim, double min_time_s, double max_time_s, double ke_per_particle,
                 bool progress, const std::string& label) {
  const long min_steps = static_cast<long>(min_time_s / sim.dt());
  RunOptions ro;
  ro.progress = progress;
  ro.label = label;
  ro.steps = min_steps;
  RunResult r = Run(sim, ro);
  if (r.status == RunStatus::INTERRUPTED) return r;
  ro.steps = std::max(0L, static_cast<long>(max_time_s / sim.dt()) - min_steps);
  ro.stop_kinetic_energy_per_particle_J = ke_per_particle;
  ro.check_every = 200;
  return Run(sim, ro);
}
}  // namespace

Simulation PrepareBed(const BedOptions& o, BedResult* result) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  Scene sc;
  sc.medium = o.medium;
  AddMediumSpecies(&sc);
  sc.box_m = {o.lx_m, o.ly_m, o.height_m};
  const long n = o.ParticleCount();
  const double h_place = static_cast<double>(n) * o.medium.MeanParticleVolume() /
                         (o.place_fraction * o.lx_m * o.ly_m);
  // 1. random placement
  std::mt19937_64 rng(o.seed);
  const long n_large = std::lround(o.medium.fraction_large * static_cast<double>(n));
  std::vector<std::uint8_t> sp(static_cast<std::size_t>(n), 0);
  for (long i = 0; i < n_large; ++i) sp[static_cast<std::size_t>(i)] = 1;
  for (long i = n - 1; i > 0; --i) {  // Fisher–Yates with our own uniform draw
    const long j = static_cast<long>(Uniform01(rng) * static_cast<double>(i + 1));
    std::swap(sp[static_cast<std::size_t>(i)], sp[static_cast<std::size_t>(std::min(j, i))]);
  }
  Particles p;
  const double rl = 0.5 * o.medium.diameter_large_m;
  for (long i = 0; i < n; ++i) {
    Vec3 x{rl + (o.lx_m - 2 * rl) * Uniform01(rng), rl + (o.ly_m - 2 * rl) * Uniform01(rng),
           rl + (h_place - 2 * rl) * Uniform01(rng)};
    p.Add(x, {}, sp[static_cast<std::size_t>(i)]);
  }
  // 2. overlap removal in the closed placement volume
  AddBoxWalls(&sc, o.lx_m, o.ly_m, 0.0, 0.0);
  Scene lid = sc;
  lid.walls.push_back({{0, 0, -1}, -h_place, 0.0, "lid"});
  BedResult res;
  res.relax_iterations =
      RemoveOverlaps(p, lid, ThreadsForRows(p.size(), o.threads, o.min_rows_per_thread));
  // 3. settle with the packing's friction and background drag
  const double v_max = std::sqrt(2.0 * kStandardGravity * h_place) + 0.1;
  EngineOptions eo;
  SetTimeStep(sc, v_max, o.steps_per_contact, &eo);
  eo.threads = o.threads;
  eo.min_rows_per_thread = o.min_rows_per_thread;
  sc.mu_pp_override = o.packing == Packing::LOOSE ? o.mu_settle_loose : o.mu_settle_close;
  if (sc.mu_pp_override < 0) sc.mu_pp_override = o.medium.mu_pp;
  sc.background_damping_per_s = o.background_damping_per_s;
  sc.prep_tangential_spring_k = o.settle_spring_ratio * o.medium.hardness_k;
  Simulation sim(sc, std::move(p), eo);
  const Species& s0 = sim.scene().species[0];
  const double ke = o.ke_threshold * s0.mass_kg * kStandardGravity * 2.0 * s0.radius_m;
  const double t_fall = std::sqrt(2.0 * h_place / kStandardGravity);
  RunResult r1 = Settle(sim, 1.5 * t_fall, o.max_settle_time_s, ke, o.progress, "dem bed: settle");
  // 4. hand-off to the medium's own law (Eq. 29 with μ_pp, no spring, no
  // drag); optionally relax in it until the kinetic energy is low again.
  sim.mutable_scene().mu_pp_override = -1.0;
  sim.mutable_scene().background_damping_per_s = 0.0;
  sim.mutable_scene().prep_tangential_spring_k = 0.0;
  res.settled_volume_fraction = MeasureBed(sim).volume_fraction;
  sim.RecomputeForces();
  RunResult r2;
  r2.status = RunStatus::KINETIC_ENERGY_REACHED;
  if (o.relax_with_medium_law && r1.status != RunStatus::INTERRUPTED)
    r2 = Settle(sim, 0.02, o.max_settle_time_s, ke, o.progress, "dem bed: relax");
  res.settle_time_s = sim.time();
  res.info = MeasureBed(sim);
  if (r1.status == RunStatus::INTERRUPTED || r2.status == RunStatus::INTERRUPTED) {
    res.status = BedStatus::NOT_SETTLED;
    res.message = "interrupted";
  } else if (r1.status == RunStatus::KINETIC_ENERGY_REACHED &&
             r2.status == RunStatus::KINETIC_ENERGY_REACHED) {
    res.status = BedStatus::SETTLED;
    res.message = "kinetic energy per particle below " + FormatNumber(ke) + " J after " +
                  FormatNumber(res.settle_time_s) + " s";
  } else {
    res.status = BedStatus::NOT_SETTLED;
    res.message = "kinetic energy per particle still above " + FormatNumber(ke) +
                  " J after max_settle_time_s";
  }
  if (result) *result = res;
  return sim;
}

namespace {
// Volume of the part of a sphere of radius r (centre at the origin) with
// x > u and y > v: ∫_u^r (area of the disk of radius √(r² − x²) beyond the
// chord at y = v) dx, by 32-point Gauss–Legendre (the integrand is smooth
// except for a square-root edge; relative error < 1e-4, far below φ's
// statistical error).
double TwoFaceOverlap(double r, double u, double v) {
  static const GaussLegendre gl(32);
  const double a = std::max(u, -r);
  if (a >= r) return 0.0;
  return gl.Integrate(
      [&](double x) {
        const double rho2 = std::max(r * r - x * x, 0.0), rho = std::sqrt(rho2);
        if (v >= rho) return 0.0;
        if (v <= -rho) return kPi * rho2;
        return rho2 * std::acos(v / rho) - v * std::sqrt(rho2 - v * v);
      },
      a, r);
}
}  // namespace

double SphereVolumeInBox(Vec3 c, double r, Vec3 lo, Vec3 hi) {
  // Signed distances of the centre from the six faces (> 0: inside); per
  // axis the nearer face (the window is wider than 2r, so at most one face
  // per axis cuts the sphere).
  const double lo_c[3] = {c.x - lo.x, c.y - lo.y, c.z - lo.z};
  const double hi_c[3] = {hi.x - c.x, hi.y - c.y, hi.z - c.z};
  double dist[3];
  for (int a = 0; a < 3; ++a) {
    dist[a] = std::min(lo_c[a], hi_c[a]);
    if (dist[a] <= -r) return 0.0;  // entirely outside
  }
  // Inclusion–exclusion: sphere − caps beyond each face + the parts beyond
  // two faces (subtracted twice). The parts beyond three faces (corners of
  // the window) are neglected: a relative error of order 8 r³ / V_window.
  double v = 4.0 / 3.0 * kPi * r * r * r;
  for (int a = 0; a < 3; ++a) {
    if (dist[a] >= r) continue;
    const double hcap = r - dist[a];  // height of the cap beyond the face
    v -= kPi * hcap * hcap * (3.0 * r - hcap) / 3.0;
    for (int b = a + 1; b < 3; ++b)
      if (dist[b] < r) v += TwoFaceOverlap(r, dist[a], dist[b]);
  }
  return std::max(v, 0.0);
}

BedInfo MeasureBed(const Simulation& sim) {
  const Scene& sc = sim.scene();
  const Particles& p = sim.particles();
  BedInfo info;
  info.n = static_cast<long>(p.size());
  info.kinetic_energy_J = sim.KineticEnergy();
  info.max_overlap_fraction = sim.max_overlap_fraction();
  const double d = 2.0 * sc.MaxRadius();
  double zmax = 0.0, vol_total = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = sc.species[p.species[i]].radius_m;
    zmax = std::max(zmax, p.x[i].z + r);
    vol_total += 4.0 / 3.0 * kPi * r * r * r;
  }
  const double lx = sc.box_m.x, ly = sc.box_m.y;
  // Window: 2 d from the side walls and floor, top 3 d below the surface;
  // shallow or narrow beds shrink the margins to a quarter of the extent.
  // The surface is first taken at the highest grain, then refined once with
  // the height estimate.
  double h = zmax;
  const double mx = std::min(2.0 * d, 0.25 * lx), my = std::min(2.0 * d, 0.25 * ly);
  for (int pass = 0; pass < 2; ++pass) {
    const double z0 = std::min(2.0 * d, 0.25 * h), top = h - std::min(3.0 * d, 0.25 * h);
    const Vec3 lo{mx, my, z0}, hi{lx - mx, ly - my, top};
    double vol = 0.0;
    long count = 0;
    if (hi.x > lo.x && hi.y > lo.y && hi.z > lo.z) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = sc.species[p.species[i]].radius_m;
        vol += SphereVolumeInBox(p.x[i], r, lo, hi);
        const Vec3 x = p.x[i];
        if (x.x >= lo.x && x.x < hi.x && x.y >= lo.y && x.y < hi.y && x.z >= lo.z && x.z < hi.z)
          ++count;
      }
      if (count == 0) break;
      info.volume_fraction = vol / ((hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z));
      info.window_particles = count;
      info.height_m = vol_total / (lx * ly * info.volume_fraction);
      h = info.height_m;
    }
  }
  return info;
}

double VerticalForceAcross(const Simulation& sim, double z) {
  const Scene& sc = sim.scene();
  const Particles& p = sim.particles();
  const ContactParams pp = sc.ParticleParticle();
  const auto& off = sim.neighbors().offsets();
  const auto& idx = sim.neighbors().indices();
  double total = 0.0;
  const bool full = sim.neighbors().full();
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::uint32_t k = off[a]; k < off[a + 1]; ++k) {
      std::size_t i = a, j = idx[k];
      if (!full && p.x[j].z > z && !(p.x[i].z > z)) std::swap(i, j);
      if (!(p.x[i].z > z)) continue;  // i above the plane
      if (p.x[j].z > z) continue;     // j below (or on) the plane
      const double ri = sc.species[p.species[i]].radius_m;
      const Vec3 d = p.x[i] - p.x[j];
      const double rs = ri + sc.species[p.species[j]].radius_m;
      const double r2 = Dot(d, d);
      if (r2 >= rs * rs) continue;
      const double r = std::sqrt(r2);
      double fn;
      total += ContactForce(pp, (1.0 / r) * d, rs - r, p.v[i] - p.v[j], &fn).z;
    }
  }
  return total;
}

}  // namespace grft::dem
