// A swimming run in the DEM (issue 15 item 3; thesis Ch. III, Sec. 3.3-3.4):
// an ArticulatedSwimmer inserted into a prepared bed (grains overlapping it
// removed) undulates for a number of cycles with the kinematics `grft swim`
// takes (kinematics::BodyShapeOptions: Eq. 31 or 32, A/λ or β₀, ξ, N, and a
// frequency f); RunSwimmer reduces the run to the thesis's measures:
//  * wave efficiency η = v̄ / (f λ) (Sec. 3.4, as grft swim's η: λ the
//    BodyShape's wavelength), v̄ the mean speed along the initial heading ê
//    over the last `average_cycles` cycles, from the displacement of the
//    centre of mass over that window;
//  * speed per cycle in body lengths, v̄ / (f L);
//  * yaw amplitude of the heading (the shape frame's yaw φ, whose x axis is
//    the wave's axis), (max φ − min φ)/2 over the window;
//  * the lateral RMS displacement of each segment's centre from the line
//    through the centre of mass along the window's mean heading;
//  * the mean actuator power P̄ = mean Σ_j τ_j β̇_j (ArticulatedSwimmer::
//    JointLoads, thesis Fig. 34) at the samples of the window (net power:
//    negative joint powers count), and the cost of transport P̄ / (M g v̄);
//  * sampled time series of the centre of mass, yaw, power and every
//    segment's force (instantaneous at the sample).
#pragma once

#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/dem/swimmer.hpp"
#include "grft/dem/system.hpp"
#include "grft/kinematics/body_shape.hpp"

namespace grft::dem {

struct SwimRunOptions {
  double frequency_Hz = 3.0;   ///< f > 0
  double cycles = 2.0;         ///< cycles to run (> 0)
  double average_cycles = 1.0; ///< the last cycles the means are taken over, in (0, cycles]
  Vec3 start_cm_m;             ///< lab centre of mass at the start (z: the axis height)
  double start_yaw_rad = 0.0;  ///< initial heading (0: head toward +x)
  double insert_margin_m = 0.0;  ///< grains closer than this to the body are removed
  double mu_body = -1.0;       ///< grain-body friction (negative: the medium's)
  double dt_s = -1.0;          ///< time step (negative: the bed simulation's)
  long sample_every = 20;      ///< steps between samples (>= 1)
  int threads = -1;            ///< OpenMP threads (negative: the bed simulation's)
  bool progress = false;
  std::string label = "dem swim";
  bool IsValid(std::string* error) const;
};

enum class SwimStatus { NOT_RUN, COMPLETED, INTERRUPTED };
inline constexpr EnumTable<SwimStatus, 3> kSwimStatusNames{{{{SwimStatus::NOT_RUN, "NOT_RUN"},
                                                             {SwimStatus::COMPLETED, "COMPLETED"},
                                                             {SwimStatus::INTERRUPTED, "INTERRUPTED"}}}};
constexpr const auto& EnumNames(SwimStatus) { return kSwimStatusNames; }

struct SwimSeries {
  std::vector<double> time_s;             ///< since the start of the motion
  std::vector<Vec3> cm_m;                 ///< centre of mass
  std::vector<double> yaw_rad;            ///< φ
  std::vector<double> power_W;            ///< Σ_j τ_j β̇_j
  std::vector<std::vector<Vec3>> segment_force_N;  ///< [sample][segment], lab frame
};

struct SwimRunResult {
  SwimStatus status = SwimStatus::NOT_RUN;
  std::string message = "RunSwimmer was not called";
  double wavelength_m = 0;         ///< λ of η
  double body_length_m = 0, body_mass_kg = 0;
  double mean_speed_m_s = 0;       ///< v̄ along the initial heading, last average_cycles
  double wave_efficiency = 0;      ///< η = v̄ / (f λ)
  double speed_per_cycle = 0;      ///< v̄ / (f L) [body lengths per cycle]
  double yaw_amplitude_deg = 0;
  std::vector<double> lateral_rms_m;  ///< per segment, head to tail
  double lateral_rms_mean_m = 0;      ///< their mean
  double mean_power_W = 0;
  double cost_of_transport = 0;    ///< P̄ / (M g v̄); NaN when v̄ <= 0
  Vec3 displacement_m;             ///< of the centre of mass over the whole run
  long particles = 0, removed_particles = 0, steps = 0;
  double dt_s = 0, wall_seconds = 0;
  SwimSeries series;
};

/// Inserts `body` into a copy of the bed (its scene, grains and engine
/// options; the bed itself is not changed), removing the grains that
/// overlap it, and swims for options.cycles cycles. Stops early
/// (INTERRUPTED, no means) on SIGINT/SIGTERM (run.hpp's flag). Throws
/// grft::Error for invalid options, kinematics, a body crossing itself, no
/// grains left, or the DEM guard.
SwimRunResult RunSwimmer(const Simulation& bed, const SwimmerBody& body,
                         const kinematics::BodyShapeOptions& shape, const SwimRunOptions& options);

}  // namespace grft::dem
