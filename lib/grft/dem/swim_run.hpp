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
//  * the RMS over the window of each joint's torque τ_j (JointLoads);
//  * the mean actuator power P̄ = mean Σ_j τ_j β̇_j (ArticulatedSwimmer::
//    JointLoads, thesis Fig. 34) at the samples of the window (net power:
//    negative joint powers count), and the cost of transport P̄ / (M g v̄);
//  * sampled time series of the centre of mass, yaw, power and every
//    segment's force (instantaneous at the sample).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/schema_util.hpp"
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
  std::vector<std::vector<double>> joint_torque_Nm;  ///< [sample][joint] τ_j (JointLoads)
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
  /// RMS over the window of each joint's torque τ_j (joint j between
  /// segments j and j + 1; thesis Fig. 34's actuator torques), head to tail.
  std::vector<double> joint_torque_rms_Nm;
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

// --- scenes: grft dem swim SCENE.toml ---------------------------------------
//
// Sections [swimmer] (name, description, the kinematics as grft swim takes
// them, cycles, placement), [body] (SwimmerBodyTable: a preset or lists),
// [bed] (BedSpec, as a drag scene's) and [run]. Every key is declared once
// in the Describe members below; an unknown key is an error with file:line.

/// The [swimmer] keys.
struct SwimmerSpec {
  std::string name, description;
  kinematics::BodyKind kinematics = kinematics::BodyKind::SEGMENTED_EQ31;
  double amplitude_ratio = 0.2;  ///< A/λ
  double periods = 1.0;          ///< ξ
  int segments = 0;              ///< robot: N (N − 1 driven actuators); 0: every joint
  double joint_amplitude_rad = -1.0;  ///< robot: β₀ (negative: from amplitude_ratio)
  double frequency_Hz = 3.0;
  double cycles = 2.0;
  double average_cycles = 1.0;
  double depth_m = 0.03;         ///< of the body's axis below the bed surface
  double x_m = -1.0, y_m = -1.0; ///< centre of mass (negative: the box's centre)
  double yaw_deg = 0.0;
  double mu_body = -1.0;
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("name", name, Doc("name in progress lines and the JSON (default: the file stem)"));
    a.Visit("description", description, Doc("free text"));
    a.Visit("kinematics", kinematics,
            Doc("segmented: Eq. 31 (one link per segment); robot: Eq. 32 (sinusoid is refused)"));
    a.Visit("amplitude_ratio", amplitude_ratio, Doc("A/lambda").Range(0.0, 10.0));
    a.Visit("periods", periods, Doc("xi: wavelengths along the body").Range(0.05, 20.0));
    a.Visit("segments", segments,
            Doc("robot: N segments, N - 1 driven actuators (0: every joint driven)").Range(0, 100000));
    a.Visit("joint_amplitude_rad", joint_amplitude_rad,
            Doc("robot: beta_0 of Eq. 32 [rad] (negative: from amplitude_ratio)").Range(-1.0, 3.2));
    a.Visit("frequency_Hz", frequency_Hz, Doc("undulation frequency f [Hz]").Range(1e-3, 1e3));
    a.Visit("cycles", cycles, Doc("cycles to swim").Range(1e-3, 1e4));
    a.Visit("average_cycles", average_cycles,
            Doc("the measures are taken over the last this many cycles (at most cycles)").Range(1e-3, 1e4));
    a.Visit("depth_m", depth_m, Doc("depth of the body's axis below the bed surface [m]").Range(0.0, 10.0));
    a.Visit("x_m", x_m, Doc("start x of the centre of mass [m] (negative: the box's centre)").Range(-1.0, 100.0));
    a.Visit("y_m", y_m, Doc("start y of the centre of mass [m] (negative: the box's centre)").Range(-1.0, 100.0));
    a.Visit("yaw_deg", yaw_deg, Doc("initial heading [deg] (0: head toward +x)").Range(-360.0, 360.0));
    a.Visit("mu_body", mu_body, Doc("grain-body friction (negative: the medium's mu_body)").Range(-1.0, 10.0));
  }
};

/// The [run] keys.
struct SwimRunSpec {
  int threads = 1;
  double steps_per_contact = 12.0;
  double max_impact_speed_m_s = 0.5;
  long sample_every = 20;
  double insert_margin_m = 0.0;
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("threads", threads, Doc("OpenMP threads (results do not depend on it)").Range(1, 256));
    a.Visit("steps_per_contact", steps_per_contact,
            Doc("dt = Hertz contact time at max_impact_speed_m_s / this").Range(10.0, 1e4));
    a.Visit("max_impact_speed_m_s", max_impact_speed_m_s,
            Doc("the largest grain impact speed the time step is chosen for [m/s]").Range(1e-3, 100.0));
    schema_util::VisitLong(a, "sample_every", sample_every, Doc("steps between samples").Range(1, 1e6));
    a.Visit("insert_margin_m", insert_margin_m,
            Doc("grains closer than this to the body are removed at the insertion [m]").Range(0.0, 1.0));
  }
};

struct SwimScene {
  std::string source, text_hash;
  SwimmerSpec swimmer;
  SwimmerBody body;  ///< from [body] (SwimmerBodyFromToml; not visited here)
  BedSpec bed;
  SwimRunSpec run;
  template <class Archive>
  void Describe(Archive& a) {
    a.Section("swimmer", swimmer);
    a.Section("bed", bed);
    a.Section("run", run);
  }
  /// The kinematics the [swimmer] keys give for `body`.
  kinematics::BodyShapeOptions Shape() const;
};

/// Reads a scene; relative paths against the scene's folder. Throws
/// grft::Error with file:line and key.
SwimScene LoadSwimScene(const std::filesystem::path& path);
/// The same from a parsed file; relative paths against the folder of
/// doc.source() (the fuzz harness's entry point; text_hash is left empty).
SwimScene SwimSceneFromToml(const TomlDoc& doc);

struct SwimSceneResult {
  SwimRunResult run;
  std::string bed_path;
  double surface_z_m = 0;
  Vec3 start_cm_m;
};
/// Loads or prepares (and caches) the bed, places the swimmer depth_m
/// below the measured surface and runs it (grains start from rest).
SwimSceneResult RunSwimScene(const SwimScene& scene, const SetUpOptions& setup, bool progress);

}  // namespace grft::dem
