// A swimmer's options, declared once for every RFT model and command
// (grft predict, sweep, swim, optimize): the waveform, the body, the head
// and the body-force scale, with one set of defaults, ranges and docs
// (core/schema.hpp). From the declaration come the command's flags, the
// JSON record of what a result used and the Python keyword arguments; the
// functions below turn it, with a parameter set's body defaults, into the
// inputs of each model.
//
//   SwimmerOptions s;                 // A/λ 0.2, ξ 1, no head, scale 1 (element)
//   s.head = HeadModel::FLAT;
//   const auto set = forcelaw::LoadParameterSet("fits/glass-3mm-lp.toml");
//   const CycleAveragedSetup ca = MakeCycleAveragedSetup(set, s);  // Eq. 9
//   const Result r = Solve(set.law, ca.wave, ca.options);
//
// Ranges are the widest any model accepts; a model's own check narrows them
// (the time-resolved bodies take ξ in [0.05, 20], the robot's serpenoid
// A/λ up to SerpenoidMaxAmplitudeRatio()).
#pragma once

#include <optional>
#include <string>

#include "grft/core/schema.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/kinematics/sinusoid.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/time_resolved.hpp"

namespace grft::rft {

/// The waveform, head and body-force scale of a swimmer, and its size (by
/// default the parameter set's [body]).
struct SwimmerOptions {
  double amplitude_ratio = 0.2;
  double periods = 1.0;
  HeadModel head = HeadModel::NONE;
  double head_scale = 1.0;
  BodyForceScale body_force;
  std::optional<double> body_length_m;  ///< absent: the parameter set's body
  std::optional<double> body_height_m;  ///< absent: the parameter set's body

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("amplitude_ratio", amplitude_ratio,
            schema::Doc("A/lambda, wave amplitude over wavelength")
                .Range(kinematics::kMinAmplitudeRatio, kinematics::kMaxAmplitudeRatio));
    a.Visit("periods", periods,
            schema::Doc("xi, wavelengths along the body (time-resolved bodies: [0.05, 20])")
                .Range(1e-6, 1000));
    a.Visit("head", head,
            schema::Doc("head model: none (NH) | flat (FH, the end cap) | flat-constant (the "
                        "cap always face-on; cycle-averaged only) | cylinder (the axial force of the "
                        "whole measured 4 cm cylinder of Eq. 11, eq12 laws) | cylinder-constant (it "
                        "always face-on; cycle-averaged only) | block (the robot's block head of "
                        "Sec. 4.6: the cap scaled to 27.5 cm^2)"));
    a.Visit("head_scale", head_scale, schema::Doc("factor on the head's forces").Range(0, 1000));
    body_force.Describe(a);  // thrust_scale, thrust_scale_mode
    a.Visit("body_length_m", body_length_m,
            schema::Doc("body arc length L in m").Range(1e-6, 100).DefaultDoc("the parameter set's body"));
    a.Visit("body_height_m", body_height_m,
            schema::Doc("body height h in m").Range(1e-6, 100).DefaultDoc("the parameter set's body"));
  }

  double BodyLength(const forcelaw::BodyDefaults& set_body) const {
    return body_length_m.value_or(set_body.length_m);
  }
  double BodyHeight(const forcelaw::BodyDefaults& set_body) const {
    return body_height_m.value_or(set_body.height_m);
  }
  /// A copy with L and h filled in (the record of the options used).
  SwimmerOptions Resolved(const forcelaw::BodyDefaults& set_body) const {
    SwimmerOptions out = *this;
    out.body_length_m = BodyLength(set_body);
    out.body_height_m = BodyHeight(set_body);
    return out;
  }
};

/// The time-resolved model's body and discretisation (grft swim, grft
/// optimize --model time-resolved).
struct TimeResolvedSettings {
  kinematics::BodyKind body = kinematics::BodyKind::SINUSOID;
  /// N: segments (segmented, Eq. 31; robot, Eq. 32: N segments of the 49
  /// elements, N − 1 driven actuators, N − 1 dividing 48); absent:
  /// DefaultSegments(body).
  std::optional<double> segments;
  int elements = 60;
  int robot_elements = 49;
  std::optional<double> joint_amplitude_deg;  ///< robot β₀; absent: from A/λ
  int steps_per_cycle = 100;
  double frequency_hz = 1.0;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("body", body,
            schema::Doc("time-resolved body: sinusoid (continuous) | segmented (Eq. 31) | robot "
                        "(Eq. 32)"));
    a.Visit("segments", segments,
            schema::Doc("N: segments (segmented; robot: N segments, N - 1 driven actuators, "
                        "every 48/(N - 1)-th, so N in 2, 3, 4, 5, 7, 9, 13, 17, 25, 49)")
                .Range(1, 1000)
                .DefaultDoc("segmented 60, robot 7"));
    a.Visit("elements", elements, schema::Doc("force points along the body").Range(2, 5000));
    a.Visit("robot_elements", robot_elements,
            schema::Doc("robot elements, actuators + 1").Range(3, 1000));
    a.Visit("joint_amplitude_deg", joint_amplitude_deg,
            schema::Doc("robot: beta_0 of Eq. 32 in degrees").Range(0, 90).DefaultDoc("from the amplitude ratio"));
    a.Visit("steps_per_cycle", steps_per_cycle, schema::Doc("time steps per cycle").Range(4, 100000));
    a.Visit("frequency_hz", frequency_hz, schema::Doc("undulation frequency f in Hz").Range(1e-9, 1000));
  }
};

/// The number of segments a body gets when none is given: segmented 60,
/// robot 7, the thesis's physical robot (sinusoid: unused, 60).
int DefaultSegments(kinematics::BodyKind body);

/// N of a time-resolved body: the given segments (an integer) or
/// DefaultSegments. @throws grft::Error for a fractional N or N given for
/// the sinusoid.
int Segments(const TimeResolvedSettings& t);

/// The cycle-averaged model's waveform: A/λ and ξ of the swimmer, L and h
/// of the swimmer or else of the parameter set's body.
Waveform MakeWaveform(const SwimmerOptions& s, const forcelaw::BodyDefaults& set_body);

/// The cycle-averaged model's options: head, head scale and body-force
/// scale of the swimmer on `base` (kinematics, quadrature, tolerances).
Options MakeOptions(const SwimmerOptions& s, Options base = {});

/// Everything Solve needs for a swimmer on a parameter set.
struct CycleAveragedSetup {
  forcelaw::ParameterSet set;
  Waveform wave;
  Options options;
};
/// Builds and checks the cycle-averaged inputs (waveform from the set's
/// body where the swimmer leaves L, h open). @throws grft::Error naming the
/// field and range, or a head model the set's law has no cap for.
CycleAveragedSetup MakeCycleAveragedSetup(const forcelaw::ParameterSet& set, const SwimmerOptions& s,
                                          const Options& base = {});

/// The time-resolved body shape of a swimmer. @throws grft::Error as
/// Segments, and for joint_amplitude_deg on a body other than the robot.
kinematics::BodyShapeOptions MakeBodyShapeOptions(const SwimmerOptions& s, const TimeResolvedSettings& t,
                                                  const forcelaw::BodyDefaults& set_body);

/// The time-resolved solver options of a swimmer: head, head scale, body
/// force, h, f and steps per cycle on `base` (cycles, recoil, tolerances).
SwimOptions MakeSwimOptions(const SwimmerOptions& s, const TimeResolvedSettings& t,
                            const forcelaw::BodyDefaults& set_body, SwimOptions base = {});

/// Everything a time-resolved run needs besides the law: the body shape and
/// the solver options, both checked.
struct SwimSetup {
  kinematics::BodyShapeOptions shape;
  SwimOptions options;
};
/// MakeBodyShapeOptions and MakeSwimOptions on `base` (cycles, recoil,
/// tracked points, history), checked. @throws grft::Error with the first
/// invalid field.
SwimSetup MakeSwimSetup(const SwimmerOptions& s, const TimeResolvedSettings& t,
                        const forcelaw::BodyDefaults& set_body, const SwimOptions& base);

}  // namespace grft::rft
