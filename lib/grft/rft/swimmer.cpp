#include "grft/rft/swimmer.hpp"

#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::rft {

int DefaultSegments(kinematics::BodyKind body) {
  return body == kinematics::BodyKind::ROBOT_EQ32 ? 7 : 60;
}

int Segments(const TimeResolvedSettings& t) {
  if (!t.segments) return DefaultSegments(t.body);
  const double n = *t.segments;
  if (t.body == kinematics::BodyKind::SINUSOID)
    throw Error("segments applies to body segmented or robot, not sinusoid");
  if (!(n == std::floor(n)) || !(n >= 1 && n <= 1000))
    throw Error("segments = " + FormatNumber(n) + " must be an integer in [1, 1000]");
  return static_cast<int>(n);
}

Waveform MakeWaveform(const SwimmerOptions& s, const forcelaw::BodyDefaults& set_body) {
  Waveform w;
  w.amplitude_ratio = s.amplitude_ratio;
  w.periods = s.periods;
  w.body_length_m = s.BodyLength(set_body);
  w.body_height_m = s.BodyHeight(set_body);
  return w;
}

Options MakeOptions(const SwimmerOptions& s, Options base) {
  base.head = s.head;
  base.head_scale = s.head_scale;
  base.body_force = s.body_force;
  return base;
}

CycleAveragedSetup MakeCycleAveragedSetup(const forcelaw::ParameterSet& set, const SwimmerOptions& s,
                                          const Options& base) {
  std::string err;
  if (!schema::CheckRanges(s, &err)) throw Error(err);
  CycleAveragedSetup out{set, MakeWaveform(s, set.body), MakeOptions(s, base)};
  if (out.options.head != HeadModel::NONE && !set.law.has_head_cap())
    throw Error("head = " + std::string(EnumName(out.options.head)) + ": the law in " +
                (set.source_file.empty() ? set.name : set.source_file) + " (" +
                forcelaw::ModelToString(set.law.model()) + ") has no head-cap forces; use head = none");
  if (IsCylinderHead(out.options.head) && !set.law.has_cylinder_total())
    throw Error("head = " + std::string(EnumName(out.options.head)) +
                " is the whole measured cylinder of Eq. 11: the law in " +
                (set.source_file.empty() ? set.name : set.source_file) + " (" +
                forcelaw::ModelToString(set.law.model()) + ") is not eq12; use head = flat");
  if (!out.options.IsValid(&err)) throw Error(err);
  if (!IsValid(out.wave, &err)) throw Error(err);
  return out;
}

kinematics::BodyShapeOptions MakeBodyShapeOptions(const SwimmerOptions& s, const TimeResolvedSettings& t,
                                                  const forcelaw::BodyDefaults& set_body) {
  kinematics::BodyShapeOptions so;
  so.kind = t.body;
  so.amplitude_ratio = s.amplitude_ratio;
  so.periods = s.periods;
  so.body_length_m = s.BodyLength(set_body);
  so.elements = t.elements;
  so.segments = Segments(t);
  so.robot_elements = t.robot_elements;
  if (t.joint_amplitude_deg) {
    if (t.body != kinematics::BodyKind::ROBOT_EQ32)
      throw Error("joint_amplitude_deg applies to body robot only");
    RequireInRange(*t.joint_amplitude_deg, 0.0, 90.0, "joint_amplitude_deg");
    so.joint_amplitude_rad = *t.joint_amplitude_deg * kPi / 180;
  }
  return so;
}

SwimOptions MakeSwimOptions(const SwimmerOptions& s, const TimeResolvedSettings& t,
                            const forcelaw::BodyDefaults& set_body, SwimOptions base) {
  base.head = s.head;
  base.head_scale = s.head_scale;
  base.body_force = s.body_force;
  base.body_height_m = s.BodyHeight(set_body);
  base.frequency_hz = t.frequency_hz;
  base.steps_per_cycle = t.steps_per_cycle;
  return base;
}

SwimSetup MakeSwimSetup(const SwimmerOptions& s, const TimeResolvedSettings& t,
                        const forcelaw::BodyDefaults& set_body, const SwimOptions& base) {
  SwimSetup out{MakeBodyShapeOptions(s, t, set_body), MakeSwimOptions(s, t, set_body, base)};
  std::string err;
  if (!out.shape.IsValid(&err)) throw Error(err);
  if (!out.options.IsValid(&err)) throw Error(err);
  return out;
}

}  // namespace grft::rft
