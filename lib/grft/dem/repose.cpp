#include "grft/dem/repose.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::dem {

namespace {
constexpr double kG = kStandardGravity;

bool Finite(double v) { return std::isfinite(v); }
}  // namespace

bool ReposeOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!Finite(tilt_deg) || tilt_deg <= 0.0 || tilt_deg >= 90.0)
    return fail("tilt_deg = " + FormatNumber(tilt_deg) + " must be in (0, 90) degrees");
  if (!Finite(rate_deg_s) || rate_deg_s <= 0.0)
    return fail("rate_deg_s = " + FormatNumber(rate_deg_s) + " must be > 0");
  if (!Finite(hold_s) || hold_s <= 0.0) return fail("hold_s = " + FormatNumber(hold_s) + " must be > 0");
  if (!Finite(sample_every_s) || sample_every_s <= 0.0 || sample_every_s > hold_s)
    return fail("sample_every_s = " + FormatNumber(sample_every_s) + " must be in (0, hold_s]");
  if (!Finite(ke_stop) || ke_stop <= 0.0 || !Finite(ke_avalanche) || ke_avalanche <= ke_stop)
    return fail("need 0 < ke_stop < ke_avalanche (got " + FormatNumber(ke_stop) + ", " +
                FormatNumber(ke_avalanche) + ")");
  if (!Finite(still_deg) || still_deg <= 0.0)
    return fail("still_deg = " + FormatNumber(still_deg) + " must be > 0");
  if (!Finite(still_window_s) || still_window_s < 0.0)
    return fail("still_window_s = " + FormatNumber(still_window_s) + " must be >= 0");
  if (!Finite(tilt_tangential_damping_ratio) || tilt_tangential_damping_ratio > 1e6)
    return fail("tilt_tangential_damping_ratio = " + FormatNumber(tilt_tangential_damping_ratio) +
                " must be finite and <= 1e6 (< 0: the medium's)");
  if (!Finite(fit_fraction) || fit_fraction <= 0.0 || fit_fraction > 1.0)
    return fail("fit_fraction = " + FormatNumber(fit_fraction) + " must be in (0, 1]");
  return bed.IsValid(error);
}

double SurfaceAngleDeg(const Simulation& sim, double tilt_rad, double fit_fraction) {
  const Particles& p = sim.particles();
  const Scene& sc = sim.scene();
  const double d = 2.0 * sc.MaxRadius();
  const double lx = sc.box_m.x;
  const double x0 = 0.5 * (1.0 - fit_fraction) * lx;
  const int nb = static_cast<int>(fit_fraction * lx / d);
  if (nb < 3) throw Error("surface angle: the fitted length holds fewer than 3 columns");
  const double w = fit_fraction * lx / nb;
  std::vector<double> top(static_cast<std::size_t>(nb), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double u = (p.x[i].x - x0) / w;
    if (!(u >= 0.0) || u >= nb) continue;
    auto& t = top[static_cast<std::size_t>(u)];
    t = std::max(t, p.x[i].z + sc.species[p.species[i]].radius_m);
  }
  double sx = 0, sz = 0, sxx = 0, sxz = 0;
  int n = 0;
  for (int b = 0; b < nb; ++b) {
    const double z = top[static_cast<std::size_t>(b)];
    if (!std::isfinite(z)) continue;
    const double x = x0 + (b + 0.5) * w;
    sx += x;
    sz += z;
    sxx += x * x;
    sxz += x * z;
    ++n;
  }
  if (n < 3) throw Error("surface angle: fewer than 3 columns of the fitted length hold grains");
  const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);  // container frame
  // A lab-horizontal surface has slope −tan(tilt) in the container frame.
  return (std::atan(slope) + tilt_rad) / kDeg;
}

void ApplyPostAvalancheRule(const ReposeOptions& o, ReposeResult* r) {
  r->avalanche_seen = false;
  r->stopped = false;
  r->t_stop_s = -1.0;
  r->angle_deg = -1.0;
  const auto& s = r->series;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].ke_mgd > o.ke_avalanche) r->avalanche_seen = true;
    if (!r->avalanche_seen || s[k].ke_mgd >= o.ke_stop) continue;
    if (s[k].tilt_deg < o.tilt_deg - 1e-9) continue;  // only once the tilt is held
    // The angle over the last still_window_s (samples at or after t − window).
    if (s[k].t_s - s.front().t_s < o.still_window_s) continue;
    bool still = true;
    for (std::size_t q = k; q-- > 0 && s[q].t_s >= s[k].t_s - o.still_window_s - 1e-9;)
      still = still && std::fabs(s[k].angle_deg - s[q].angle_deg) < o.still_deg;
    if (!still) continue;
    r->stopped = true;
    r->t_stop_s = s[k].t_s;
    r->angle_deg = s[k].angle_deg;
    return;
  }
}

ReposeResult MeasureAngleOfRepose(const ReposeOptions& o,
                                  const std::function<void(const ReposeSample&)>& on_sample) {
  std::string err;
  if (!o.IsValid(&err)) throw Error("angle of repose: " + err);
  ReposeResult r;
  Simulation sim = PrepareBed(o.bed, &r.bed);
  r.grains = sim.particles().size();
  if (o.tilt_tangential_damping_ratio >= 0.0)
    sim.mutable_scene().medium.tangential_damping_ratio = o.tilt_tangential_damping_ratio;
  const double dt = sim.dt();
  const Species& s0 = *std::min_element(
      sim.scene().species.begin(), sim.scene().species.end(),
      [](const Species& a, const Species& b) { return a.radius_m < b.radius_m; });
  const double mgd = s0.mass_kg * kG * 2.0 * s0.radius_m;
  const double n = static_cast<double>(r.grains);
  const double tilt = o.tilt_deg * kDeg, rate = o.rate_deg_s * kDeg;
  r.initial_angle_deg = SurfaceAngleDeg(sim, 0.0, o.fit_fraction);
  // Gravity is turned every ~1 ms of simulated time (≤ 0.02° at 20°/s).
  const long sub = std::max(1L, std::lround(1e-3 / dt));
  const long per_sample = std::max(sub, std::lround(o.sample_every_s / dt / sub) * sub);
  const double t_tilt = tilt / rate;
  const long total = static_cast<long>(std::ceil((t_tilt + o.hold_s) / dt));
  const long step0 = sim.step();
  double theta = 0.0;
  for (long done = 0; done < total;) {
    const long chunk = std::min(per_sample, total - done);
    for (long k = 0; k < chunk; k += sub) {
      const long m = std::min(sub, chunk - k);
      theta = std::min(tilt, rate * static_cast<double>(sim.step() - step0 + m) * dt);
      sim.mutable_scene().gravity = {-kG * std::sin(theta), 0.0, -kG * std::cos(theta)};
      sim.Advance(m);
    }
    done += chunk;
    ReposeSample q;
    q.t_s = static_cast<double>(sim.step() - step0) * dt;
    q.tilt_deg = theta / kDeg;
    q.angle_deg = SurfaceAngleDeg(sim, theta, o.fit_fraction);
    q.ke_mgd = sim.KineticEnergy() / n / mgd;
    r.series.push_back(q);
    if (on_sample) on_sample(q);
  }
  r.final_angle_deg = r.series.back().angle_deg;
  ApplyPostAvalancheRule(o, &r);
  return r;
}

}  // namespace grft::dem
