// Two further validations of the thesis's DEM, run in grft and in LAMMPS
// (issue 9; docs/validation.md, section 9):
//
//  * Oscillating rod (Sec. 3.5.2, Fig. 39): a 10 cm long, 1.6 cm square rod
//    in the 6 mm medium, its axis along lab y, displaced along lab x as
//    x(t) = A sin(2π f t). The empirical (speed-independent) law predicts a
//    lateral force that is a square wave −F₀ sign(ẋ); the DEM shows that the
//    force drops to ≈ 0 at each reversal and recovers over a travel set by
//    the amplitude, not the frequency ("transient weakening").
//  * Sphere impact (Sec. 3.2.3, Fig. 21): a 6.35 cm aluminium sphere of
//    385 g dropped into the 6 mm medium at 0.5-3 m/s; FREE motion under the
//    granular force and gravity; the peak deceleration (granular force / M,
//    in units of g, what the sphere's accelerometer read) against the
//    impact speed.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "grft/dem/bed.hpp"
#include "grft/dem/bed_cache.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {

/// State right before the motion starts, and how long to run.
struct PreparedRun {
  Simulation sim;
  std::shared_ptr<RigidIntruder> body;
  long steps = 0;               ///< steps of the measured motion
  double start_time_s = 0.0;    ///< motion starts here
  double surface_z_m = 0.0;     ///< bed surface before insertion
  long removed_particles = 0;
};

struct OscRodOptions {
  BedOptions bed;               ///< the medium and container
  /// Folder of cached beds (bed_cache.hpp: keyed by the bed's content, the
  /// experiments' cache); empty: the bed is prepared and not cached.
  std::string bed_cache;
  double width_m = 0.016;       ///< square section side (Sec. 3.5.2: 1.6 cm)
  double length_m = 0.10;       ///< rod length (10 cm)
  double depth_m = 0.03;        ///< depth of the rod's mid-point below the surface
  double amplitude_m = 0.0159;  ///< A of x(t) = A sin(2π f t)
  double frequency_Hz = 4.0;
  double cycles = 2.0;          ///< cycles simulated
  double relax_s = 0.03;        ///< settling after insertion, rod held still
  double steps_per_contact = 12.0;
  double max_impact_speed_m_s = 0.5;
  int threads = 1;
  bool progress = false;
  bool IsValid(std::string* error) const;
};
PreparedRun SetUpOscillatingRod(const OscRodOptions& o);

struct ImpactOptions {
  BedOptions bed;
  std::string bed_cache;       ///< as OscRodOptions::bed_cache
  double radius_m = 0.03175;   ///< 6.35 cm diameter
  double mass_kg = 0.385;
  double speed_m_s = 1.4;      ///< impact speed (downward)
  double gap_m = 0.002;        ///< start: this far above the highest grain under it
  double duration_s = 0.15;    ///< simulated after release
  double mu_body = -1.0;       ///< negative: the medium's mu_body
  double steps_per_contact = 12.0;
  /// The grains under a 385 g sphere decelerating at ~10 g carry ~2 N each:
  /// δ = (F/k)^{2/3} ≈ 8 % of a 6 mm diameter with k = 2e5 (Table 4), so the
  /// overlap guard is raised from the default 5 %.
  double max_overlap_fraction = 0.15;
  int threads = 1;
  bool progress = false;
  bool IsValid(std::string* error) const;
};
PreparedRun SetUpSphereImpact(const ImpactOptions& o);

/// Transient weakening after the reversals of an oscillating rod. For each
/// half cycle after the first (reversal to reversal, travel 0 → 2A): the
/// peak F_p of |F_x| smoothed over 1/25 of a half cycle, the travel from the
/// reversal at which the smoothed |F_x| first reaches level × F_p, and the
/// mean |F_x| over the half cycle / F_p (the square wave of a speed-
/// independent law: 1).
struct OscillationMetrics {
  double recovery_travel_m = 0.0;   ///< mean over the half cycles
  double recovery_travel_se_m = 0.0;
  double recovery_fraction = 0.0;   ///< recovery_travel / (2A)
  double mean_over_peak = 0.0;      ///< ⟨|F_x|⟩ / F_p (square wave: 1)
  double peak_force_N = 0.0;        ///< F_p, mean over the half cycles
  int half_cycles = 0;
};
OscillationMetrics AnalyzeOscillation(const IntruderSeries& s, double amplitude_m,
                                      double frequency_Hz, double start_time_s, double level);

/// Peak of the granular force along +z over the mass, in units of g (9.81).
double PeakDecelerationG(const IntruderSeries& s, double mass_kg);

}  // namespace grft::dem
