// Oscillating rod (Fig. 39) and sphere impact (Fig. 21) set-ups and their
// analysis (lammps_validate.hpp).
#include "grft/dem/lammps_validate.hpp"

#include <algorithm>
#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/bed_cache.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/time_step.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

namespace {

// A fresh simulation of the bed with the body inserted (overlapping grains
// removed) and registered, with a time step for v_max.
PreparedRun Insert(const Simulation& bed, std::shared_ptr<RigidIntruder> body, double v_max,
                   double steps_per_contact, int threads, double max_overlap_fraction = 0.05) {
  Scene sc = bed.scene();
  Particles p = bed.particles();
  PreparedRun r{Simulation(sc, p, bed.options()), nullptr, 0, 0, 0, 0};
  r.removed_particles = RemoveOverlappingParticles(*body, 0.0, &p, sc.species);
  EngineOptions eo = bed.options();
  SetTimeStep(sc, v_max, steps_per_contact, &eo);
  eo.threads = threads;
  eo.max_overlap_fraction = max_overlap_fraction;
  r.sim = Simulation(sc, p, eo);
  // Continue the clock of the bed (in whole steps of the new dt).
  r.sim.Restore(r.sim.particles(), static_cast<long>(std::ceil(bed.time() / eo.dt_s)), 0,
                r.sim.particles().x);
  r.body = std::move(body);
  // The body's clock starts at the simulation's (before it is registered, so
  // that a FREE body is not drifted over the bed's whole history).
  const Vec3 v0 = r.body->motion().kind == Motion::Kind::FREE
                      ? r.body->motion().initial_velocity_m_s
                      : Vec3{};
  r.body->SetState(r.body->pose(), v0, r.sim.time());
  r.sim.AddIntruder(r.body);
  r.sim.RecomputeForces();
  return r;
}

double SurfaceHeight(const Simulation& sim) { return MeasureBed(sim).height_m; }

// The bed from the one content-keyed cache (bed_cache.hpp; dir empty: not cached).
Simulation CachedBed(const BedOptions& options, const std::string& dir, bool progress,
                     const std::string& label) {
  BedOptions o = options;
  o.progress = progress;
  return LoadOrPrepareCachedBed(o, dir, label);
}

}  // namespace

bool OscRodOptions::IsValid(std::string* error) const {
  if (!InRange(width_m, 1e-3, 0.2)) return ValidationFail(error, OutsideRange("width_m", width_m, "[0.001, 0.2] m"));
  if (!InRange(length_m, 1e-3, 1.0)) return ValidationFail(error, OutsideRange("length_m", length_m, "[0.001, 1] m"));
  if (!InRange(depth_m, 0.0, 1.0)) return ValidationFail(error, OutsideRange("depth_m", depth_m, "[0, 1] m"));
  if (!InRange(amplitude_m, 1e-4, 0.2))
    return ValidationFail(error, OutsideRange("amplitude_m", amplitude_m, "[0.0001, 0.2] m"));
  if (!InRange(frequency_Hz, 0.01, 100))
    return ValidationFail(error, OutsideRange("frequency_Hz", frequency_Hz, "[0.01, 100] Hz"));
  if (!InRange(cycles, 0.5, 100)) return ValidationFail(error, OutsideRange("cycles", cycles, "[0.5, 100]"));
  if (!InRange(relax_s, 0.0, 10)) return ValidationFail(error, OutsideRange("relax_s", relax_s, "[0, 10] s"));
  const double need_x = 2 * amplitude_m + width_m;
  if (need_x >= bed.lx_m)
    return ValidationFail(error, "the rod's sweep 2A + width = " + FormatNumber(need_x) +
                                     " m does not fit the bed's lx = " + FormatNumber(bed.lx_m) + " m");
  if (length_m >= bed.ly_m)
    return ValidationFail(error, "length_m = " + FormatNumber(length_m) +
                                     " m does not fit the bed's ly = " + FormatNumber(bed.ly_m) + " m");
  return true;
}

PreparedRun SetUpOscillatingRod(const OscRodOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error("oscillating rod: " + err);
  const Simulation bed = CachedBed(o.bed, o.bed_cache, o.progress, "oscillating rod");
  const double surface = SurfaceHeight(bed);
  if (o.depth_m + 0.5 * o.width_m >= surface)
    throw Error("oscillating rod: depth_m = " + FormatNumber(o.depth_m) +
                " m puts the rod's bottom below the floor (bed height " + FormatNumber(surface) +
                " m)");
  const double lx = bed.scene().box_m.x, ly = bed.scene().box_m.y;
  Pose pose;  // body y (the rod axis) along lab y; oscillation along lab x
  pose.origin = {0.5 * lx, 0.5 * ly, surface - o.depth_m};
  Motion m;
  m.kind = Motion::Kind::PRESCRIBED;
  m.amplitude_m = {o.amplitude_m, 0, 0};
  m.frequency_Hz = o.frequency_Hz;
  m.start_time_s = 0;  // set below, after insertion (the body is still until then)
  ContactParams cp = bed.scene().medium.ParticleBody();
  // The start time must be known when the body is made: the bed's time plus relax.
  m.start_time_s = bed.time() + o.relax_s;
  auto body = std::make_shared<RigidIntruder>(
      Shape::Box(0.5 * o.width_m, 0.5 * o.length_m, 0.5 * o.width_m), pose, m, cp, "osc-rod");
  PreparedRun r = Insert(bed, body, o.max_impact_speed_m_s, o.steps_per_contact, o.threads);
  r.surface_z_m = surface;
  r.body->AdvanceTo(r.sim.time());
  const long relax_steps = static_cast<long>(std::ceil((m.start_time_s - r.sim.time()) / r.sim.dt()));
  if (relax_steps > 0) r.sim.Advance(relax_steps);
  r.start_time_s = m.start_time_s;
  r.steps = static_cast<long>(std::ceil(o.cycles / o.frequency_Hz / r.sim.dt()));
  return r;
}

bool ImpactOptions::IsValid(std::string* error) const {
  if (!InRange(radius_m, 1e-3, 0.5)) return ValidationFail(error, OutsideRange("radius_m", radius_m, "[0.001, 0.5] m"));
  if (!InRange(mass_kg, 1e-4, 100)) return ValidationFail(error, OutsideRange("mass_kg", mass_kg, "[0.0001, 100] kg"));
  if (!InRange(speed_m_s, 0.01, 20)) return ValidationFail(error, OutsideRange("speed_m_s", speed_m_s, "[0.01, 20] m/s"));
  if (!InRange(gap_m, 0, 0.1)) return ValidationFail(error, OutsideRange("gap_m", gap_m, "[0, 0.1] m"));
  if (!InRange(duration_s, 1e-3, 10)) return ValidationFail(error, OutsideRange("duration_s", duration_s, "[0.001, 10] s"));
  if (2 * radius_m >= std::min(bed.lx_m, bed.ly_m))
    return ValidationFail(error, "the sphere (diameter " + FormatNumber(2 * radius_m) +
                                     " m) does not fit the bed's floor");
  return true;
}

PreparedRun SetUpSphereImpact(const ImpactOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error("sphere impact: " + err);
  const Simulation bed = CachedBed(o.bed, o.bed_cache, o.progress, "sphere impact");
  const double lx = bed.scene().box_m.x, ly = bed.scene().box_m.y;
  // Start just above the highest grain under the sphere's footprint.
  const Particles& p = bed.particles();
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = bed.scene().species[p.species[i]].radius_m;
    const double dx = p.x[i].x - 0.5 * lx, dy = p.x[i].y - 0.5 * ly;
    const double rho = std::sqrt(dx * dx + dy * dy);
    const double R = o.radius_m + r;
    if (rho < R) top = std::max(top, p.x[i].z + std::sqrt(R * R - rho * rho) - o.radius_m);
  }
  Pose pose;
  pose.origin = {0.5 * lx, 0.5 * ly, top + o.radius_m + o.gap_m};
  Motion m;
  m.kind = Motion::Kind::FREE;
  m.mass_kg = o.mass_kg;
  m.initial_velocity_m_s = {0, 0, -o.speed_m_s};
  m.gravity_m_s2 = bed.scene().gravity;
  ContactParams cp = bed.scene().medium.ParticleBody();
  if (o.mu_body >= 0) cp.mu = o.mu_body;
  auto body = std::make_shared<RigidIntruder>(Shape::Sphere(o.radius_m), pose, m, cp, "sphere");
  PreparedRun r = Insert(bed, body, std::max(o.speed_m_s, 0.5), o.steps_per_contact, o.threads,
                         o.max_overlap_fraction);
  r.body->SetState(pose, m.initial_velocity_m_s, r.sim.time());  // undo any kick of RecomputeForces
  r.surface_z_m = SurfaceHeight(bed);
  r.start_time_s = r.sim.time();
  r.steps = static_cast<long>(std::ceil(o.duration_s / r.sim.dt()));
  return r;
}

OscillationMetrics AnalyzeOscillation(const IntruderSeries& s, double A, double f,
                                      double start_time_s, double level) {
  OscillationMetrics out;
  if (s.size() < 8) throw Error("oscillation analysis: fewer than 8 samples");
  const double T = 1.0 / f;
  // |F_x| smoothed by a centred moving average over 1/25 of a half cycle
  // (single samples fluctuate by tens of percent in a bed of a few thousand
  // grains).
  const double dts = (s.time_s.back() - s.time_s.front()) / static_cast<double>(s.size() - 1);
  const std::size_t half =
      static_cast<std::size_t>(std::max(1.0, std::round(0.5 * T / dts / 25.0 / 2.0)));
  std::vector<double> sm(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t lo = i < half ? 0 : i - half, hi = std::min(s.size() - 1, i + half);
    double sum = 0;
    for (std::size_t j = lo; j <= hi; ++j) sum += std::fabs(s.force_N[j].x);
    sm[i] = sum / static_cast<double>(hi - lo + 1);
  }
  std::vector<double> travel, ratio, plateau;
  for (int k = 0;; ++k) {
    // Half cycle k runs from the reversal at t0 (x at an extreme) to the next.
    const double t0 = start_time_s + (0.25 + 0.5 * k) * T, t1 = t0 + 0.5 * T;
    if (t1 > s.time_s.back() + 1e-12) break;
    const double x_rev = A * std::sin(2 * kPi * f * (t0 - start_time_s));
    std::vector<std::size_t> idx;
    std::vector<double> tr;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.time_s[i] >= t0 && s.time_s[i] < t1) {
        idx.push_back(i);
        tr.push_back(std::fabs(A * std::sin(2 * kPi * f * (s.time_s[i] - start_time_s)) - x_rev));
      }
    if (idx.size() < 8) continue;
    // Peak: the largest smoothed |F_x| of the half cycle (a speed-independent
    // law predicts this value over the whole half cycle).
    double fp = 0, all = 0;
    for (std::size_t i : idx) {
      fp = std::max(fp, sm[i]);
      all += std::fabs(s.force_N[i].x);
    }
    if (!(fp > 0)) continue;
    double rec = NAN;
    for (std::size_t q = 0; q < idx.size(); ++q)
      if (sm[idx[q]] >= level * fp) {
        rec = tr[q];
        break;
      }
    travel.push_back(rec);
    ratio.push_back(all / static_cast<double>(idx.size()) / fp);
    plateau.push_back(fp);
  }
  out.half_cycles = static_cast<int>(travel.size());
  if (travel.empty()) throw Error("oscillation analysis: no complete half cycle after the first reversal");
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return m / static_cast<double>(v.size());
  };
  out.recovery_travel_m = mean(travel);
  if (travel.size() > 1) {
    double var = 0;
    for (double x : travel) var += (x - out.recovery_travel_m) * (x - out.recovery_travel_m);
    out.recovery_travel_se_m =
        std::sqrt(var / static_cast<double>(travel.size() - 1) / static_cast<double>(travel.size()));
  }
  out.recovery_fraction = out.recovery_travel_m / (2 * A);
  out.mean_over_peak = mean(ratio);
  out.peak_force_N = mean(plateau);
  return out;
}

double PeakDecelerationG(const IntruderSeries& s, double mass_kg) {
  double peak = -1e300;
  for (const Vec3& f : s.force_N) peak = std::max(peak, f.z / (mass_kg * kStandardGravity));
  return peak;
}

}  // namespace grft::dem
