// Angle of repose of a DEM medium (thesis Sec. 4.5: "measured in separate
// simulations by tilting the initially horizontal container and recording the
// post avalanche surface orientation"; simulated γ = 13° ± 1° for 3 mm glass,
// 20° ± 2° in experiment). A tool-size experiment, not a test:
//
//   bench_dem_repose [--medium data/media/glass-3mm.toml] [--box 0.05x0.02x0.025]
//                    [--tilt-deg 30] [--rate-deg-s 20] [--hold-s 5.0] [--seed 3]
//                    [--ke-stop 1e-4] [--threads 1] [--relax 0|1]
//
// --relax 1 relaxes the prepared bed in the medium's own Eq. 29 law before
// tilting (BedOptions::relax_with_medium_law; φ ≈ 0.61 instead of 0.59).
//
// A loose bed is prepared, gravity is rotated in the x-z plane (the container
// tilts) at the given rate up to the tilt, held, and the surface angle to the
// (lab) horizontal is fitted from the column tops over the middle 80 % of the
// container length.
//
// Stopping rule ("post avalanche"): an avalanche is under way once the
// kinetic energy per particle exceeds 10 ke_stop · m g d (m, d of the small
// grain); it is over at the first later time t_stop at which the kinetic
// energy per particle has fallen below ke_stop · m g d (the criterion of a
// settled bed, bed.hpp) and the surface angle has changed by less than 0.5°
// over the last 1 s (i.e. it moves slower than 0.5°/s: Eq. 29 has no static
// friction, so the slope never stops creeping entirely; a shorter window is
// fooled by the intermittent holds between avalanches in this small box). The angle at t_stop is the result; the
// run continues to --hold-s and prints the angle every 0.1 s so that the
// slow creep afterwards (Eq. 29 has no static friction) is on record too.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "grft/dem/bed.hpp"
#include "grft/dem/run.hpp"

using namespace grft::dem;

namespace {
double SurfaceAngleDeg(const Simulation& s, double tilt_rad) {
  const auto& p = s.particles();
  const double d = 2 * s.scene().MaxRadius();
  const double lx = s.scene().box_m.x;
  const int nb = static_cast<int>(0.8 * lx / (2 * d));
  std::vector<double> top(static_cast<std::size_t>(nb), -1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int b = static_cast<int>((p.x[i].x - 0.1 * lx) / (2 * d));
    if (b < 0 || b >= nb) continue;
    top[static_cast<std::size_t>(b)] =
        std::max(top[static_cast<std::size_t>(b)], p.x[i].z + s.scene().species[p.species[i]].radius_m);
  }
  double sx = 0, sz = 0, sxx = 0, sxz = 0;
  int n = 0;
  for (int b = 0; b < nb; ++b) {
    if (top[static_cast<std::size_t>(b)] < 0) continue;
    const double x = 0.1 * lx + (b + 0.5) * 2 * d, z = top[static_cast<std::size_t>(b)];
    sx += x; sz += z; sxx += x * x; sxz += x * z; ++n;
  }
  const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);  // container frame
  // Gravity points toward −x (and −z): a lab-horizontal surface has slope −tan(tilt).
  return (std::atan(slope) + tilt_rad) * 180.0 / M_PI;
}
}  // namespace

int main(int argc, char** argv) {
  std::string medium = std::string(GRFT_SOURCE_DIR) + "/data/media/glass-3mm.toml";
  std::string box = "0.05x0.02x0.025";
  double tilt_deg = 30, rate = 20, hold = 5.0, ke_stop = 1e-4;
  int threads = 1;
  bool relax = false;
  unsigned long seed = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--medium") medium = v;
    else if (a == "--box") box = v;
    else if (a == "--tilt-deg") tilt_deg = std::stod(v);
    else if (a == "--rate-deg-s") rate = std::stod(v);
    else if (a == "--hold-s") hold = std::stod(v);
    else if (a == "--seed") seed = std::stoul(v);
    else if (a == "--ke-stop") ke_stop = std::stod(v);
    else if (a == "--threads") threads = std::stoi(v);
    else if (a == "--relax") relax = std::stoi(v) != 0;
  }
  try {
    BedOptions o;
    o.medium = LoadMedium(medium);
    std::sscanf(box.c_str(), "%lfx%lfx%lf", &o.lx_m, &o.ly_m, &o.height_m);
    o.seed = seed;
    o.threads = threads;
    o.relax_with_medium_law = relax;
    BedResult r;
    Simulation s = PrepareBed(o, &r);
    std::printf("bed: %s\n", r.BriefReport().c_str());
    const double g = 9.81, dt = s.dt();
    const double tilt = tilt_deg * M_PI / 180, w = rate * M_PI / 180;
    double th = 0;
    std::printf("surface angle before tilting: %.2f deg\n", SurfaceAngleDeg(s, 0));
    double ke_tilt_max = 0;
    while (th < tilt) {
      th = std::min(tilt, th + w * 100 * dt);
      s.mutable_scene().gravity = {-g * std::sin(th), 0, -g * std::cos(th)};
      s.Advance(100);
      ke_tilt_max = std::max(ke_tilt_max, s.KineticEnergy() / static_cast<double>(s.particles().size()));
    }
    const Species& s0 = s.scene().species[0];
    const double ke_thr = ke_stop * s0.mass_kg * g * 2.0 * s0.radius_m;
    const long chunk = static_cast<long>(0.1 / dt);
    double prev_angle = SurfaceAngleDeg(s, tilt), t_stop = -1, angle_stop = NAN;
    bool avalanche = false;
    std::vector<double> angles{prev_angle};
    std::printf("reached the tilt of %.1f deg at t = %.3f s; surface angle %.2f deg\n", tilt_deg,
                s.time(), prev_angle);
    std::printf("largest KE/particle while tilting: %.3g m g d\n", ke_tilt_max / (ke_thr / ke_stop));
    if (ke_tilt_max > 10.0 * ke_thr) avalanche = true;
    std::printf("hold[s]  angle[deg]  KE/particle[m g d]\n");
    const int n_chunks = static_cast<int>(std::lround(hold / 0.1));
    for (int k = 1; k <= n_chunks; ++k) {
      s.Advance(chunk);
      const double angle = SurfaceAngleDeg(s, tilt);
      const double ke = s.KineticEnergy() / static_cast<double>(s.particles().size());
      std::printf("%7.2f  %10.2f  %18.3g\n", 0.1 * k, angle, ke / (ke_thr / ke_stop));
      if (ke > 10.0 * ke_thr) avalanche = true;
      angles.push_back(angle);
      const std::size_t na = angles.size();
      if (avalanche && t_stop < 0 && ke < ke_thr && na > 10 &&
          std::fabs(angle - angles[na - 11]) < 0.5) {
        t_stop = 0.1 * k;
        angle_stop = angle;
      }
      prev_angle = angle;
      std::fflush(stdout);
    }
    if (t_stop > 0)
      std::printf("post-avalanche angle of repose: %.2f deg at %.2f s after reaching the tilt "
                  "(KE/particle < %.3g m g d and |d angle| < 0.5 deg over 1 s)\n",
                  angle_stop, t_stop, ke_stop);
    else
      std::printf("the stopping rule was not met within %.2f s of hold (avalanche %s)\n", hold,
                  avalanche ? "seen" : "not seen");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_repose: %s\n", e.what());
    return 1;
  }
  return 0;
}
