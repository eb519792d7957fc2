// The 3D granular RFT from Python: the force and torque on a body at one
// pose and twist (grft.rft3d_force, as `grft rft3d force`) and the fit of
// Li's Fourier form to an α map (grft.rft3d_fit, as `grft rft3d fit`),
// through the library's rft3d/setup.hpp (the bodies, media and fit the
// command builds).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/units.hpp"
#include "grft/rft3d/alpha_fit.hpp"
#include "grft/rft3d/law.hpp"
#include "grft/rft3d/motion.hpp"
#include "grft/rft3d/rft3d.hpp"
#include "grft/rft3d/setup.hpp"
#include "py_arrays.hpp"
#include "py_schema.hpp"

namespace grft::py {

namespace {

// The pose and twist of grft.rft3d_force when not given (the command's
// --position-m, --orientation-deg and --angular-velocity-rad-s defaults).
const Eigen::Vector3d kDefaultPosition(0, 0, -0.05);
const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

std::string Text(const Eigen::Vector3d& v) {
  return schema::FormatDefault(v.x()) + "," + schema::FormatDefault(v.y()) + "," + schema::FormatDefault(v.z());
}

pyb::object TakeKw(const pyb::kwargs& kw, std::set<std::string>* used, const char* key) {
  used->insert(key);
  return kw.contains(key) ? pyb::reinterpret_borrow<pyb::object>(kw[key]) : pyb::none();
}

Eigen::Vector3d Vec3Or(const pyb::object& h, const char* name, const Eigen::Vector3d& fallback) {
  return h.is_none() ? fallback : Vec3Arg(h, name);
}

pyb::dict ForcesDict(const rft3d::ForceResult& r) {
  pyb::dict d;
  d["force_N"] = ToArray(r.force_N);
  d["torque_N_m"] = ToArray(r.torque_N_m);
  d["active_elements"] = r.active_elements;
  d["active_area_m2"] = r.active_area_m2;
  d["submerged_area_m2"] = r.submerged_area_m2;
  return d;
}

pyb::dict Rft3dForcePy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  rft3d::BodySpec body;
  rft3d::MediumSpec medium;
  rft3d::EvaluateOptions evaluate;
  ReadKwargs(kw, &used, body);
  ReadKwargs(kw, &used, medium);
  ReadKwargs(kw, &used, evaluate);
  const pyb::object pos = TakeKw(kw, &used, "position_m"), ori = TakeKw(kw, &used, "orientation_deg"),
                    vel = TakeKw(kw, &used, "velocity_m_s"), ang = TakeKw(kw, &used, "angular_velocity_rad_s");
  std::vector<std::string> known{"position_m", "orientation_deg", "velocity_m_s", "angular_velocity_rad_s"};
  for (const auto& k : KeywordsOf<rft3d::BodySpec>()) known.push_back(k);
  for (const auto& k : KeywordsOf<rft3d::MediumSpec>()) known.push_back(k);
  for (const auto& k : KeywordsOf<rft3d::EvaluateOptions>()) known.push_back(k);
  RefuseUnknownKwargs(kw, used, known, "rft3d_force");
  // The command's order: pose and twist, then body, then medium.
  if (vel.is_none()) throw Error("velocity_m_s (vx, vy, vz) is required");
  rft3d::Pose pose;
  pose.position_m = Vec3Or(pos, "position_m", kDefaultPosition);
  const Eigen::Vector3d rpy = Vec3Or(ori, "orientation_deg", kZero);
  pose.rotation = rft3d::Pose::FromRollPitchYaw(rpy.x() * kDeg, rpy.y() * kDeg, rpy.z() * kDeg);
  rft3d::Twist tw;
  tw.velocity_m_s = Vec3Arg(vel, "velocity_m_s");
  tw.angular_velocity_rad_s = Vec3Or(ang, "angular_velocity_rad_s", kZero);
  rft3d::BodySetup b;
  rft3d::MediumSetup m;
  rft3d::ForceResult r;
  {
    pyb::gil_scoped_release release;  // fine meshes take a while
    b = rft3d::MakeBody(body);
    m = rft3d::MakeMedium(medium, evaluate);
    r = rft3d::EvaluateSubmergedForces(b.body, *m.law, pose, tw, m.options);
  }
  pyb::dict out = ForcesDict(r);
  out["body"] = RecordToDict(b.info);
  out["medium"] = RecordToDict(m.info);
  pyb::dict p, t;
  p["position_m"] = ToArray(pose.position_m);
  p["orientation_deg"] = ToArray(rpy);
  t["velocity_m_s"] = ToArray(tw.velocity_m_s);
  t["angular_velocity_rad_s"] = ToArray(tw.angular_velocity_rad_s);
  out["pose"] = p;
  out["twist"] = t;
  if (m.options.keep_elements) {
    const auto n = static_cast<pyb::ssize_t>(r.elements.size());
    pyb::array_t<double> c({n, pyb::ssize_t{3}}), nn({n, pyb::ssize_t{3}}), v({n, pyb::ssize_t{3}}),
        f({n, pyb::ssize_t{3}});
    pyb::array_t<double> depth(n), beta(n), gamma(n);
    pyb::array_t<bool> active(n);
    auto C = c.mutable_unchecked<2>(), N = nn.mutable_unchecked<2>(), V = v.mutable_unchecked<2>(),
         F = f.mutable_unchecked<2>();
    for (pyb::ssize_t i = 0; i < n; ++i) {
      const auto& e = r.elements[static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        C(i, k) = e.center_m[k];
        N(i, k) = e.normal[k];
        V(i, k) = e.velocity_m_s[k];
        F(i, k) = e.force_N[k];
      }
      depth.mutable_data()[i] = e.depth_m;
      beta.mutable_data()[i] = e.beta_rad;
      gamma.mutable_data()[i] = e.gamma_rad;
      active.mutable_data()[i] = e.active;
    }
    pyb::dict el;
    el["center_m"] = c;
    el["normal"] = nn;
    el["velocity_m_s"] = v;
    el["force_N"] = f;
    el["depth_m"] = depth;
    el["active"] = active;
    el["beta_rad"] = beta;
    el["gamma_rad"] = gamma;
    out["elements"] = el;
  }
  pyb::dict opts;
  opts["body"] = ToDict(body);
  opts["medium"] = ToDict(medium);
  opts["evaluate"] = ToDict(m.options);
  out["options"] = opts;
  return out;
}

// ---- trajectories and sinkage ---------------------------------------------

/// Keys of a motion struct the command sets itself (and so does this
/// module): refused as keywords.
void RefuseKeys(const pyb::kwargs& kw, const std::vector<std::string>& keys, const std::string& function,
                const std::string& why) {
  for (const auto& k : keys)
    if (kw.contains(k.c_str()))
      throw pyb::type_error(function + "() got an unexpected keyword argument '" + k + "' (" + why + ")");
}

pyb::list Without(const pyb::list& fields, const std::vector<std::string>& skip) {
  pyb::list out;
  for (const auto& f : fields) {
    const std::string k = f.cast<pyb::tuple>()[0].cast<std::string>();
    if (std::find(skip.begin(), skip.end(), k) == skip.end()) out.append(f);
  }
  return out;
}

pyb::tuple Row(const char* key, const char* type, const std::string& def, const char* doc) {
  return pyb::make_tuple(key, type, def, doc, "");
}

/// Body, medium and the evaluation options from the keywords, built
/// (the caller reads its own keywords first and refuses unknown ones after).
struct Scene {
  rft3d::BodySpec body;
  rft3d::MediumSpec medium;
  rft3d::EvaluateOptions evaluate;
};

Scene ReadScene(const pyb::kwargs& kw, std::set<std::string>* used, std::vector<std::string>* known,
                const std::string& function) {
  // Per-element detail is for one evaluation (rft3d_force), not a trajectory.
  RefuseKeys(kw, {"keep_elements"}, function, "per-element detail is given by rft3d_force only");
  Scene s;
  ReadKwargs(kw, used, s.body);
  ReadKwargs(kw, used, s.medium);
  ReadKwargs(kw, used, s.evaluate);
  for (const auto& k : KeywordsOf<rft3d::BodySpec>()) known->push_back(k);
  for (const auto& k : KeywordsOf<rft3d::MediumSpec>()) known->push_back(k);
  for (const auto& k : KeywordsOf<rft3d::EvaluateOptions>()) known->push_back(k);
  return s;
}

pyb::dict SceneOptions(const Scene& s, const rft3d::EvaluateOptions& used) {
  pyb::dict o;
  o["body"] = ToDict(s.body);
  o["medium"] = ToDict(s.medium);
  o["evaluate"] = ToDict(used);
  return o;
}

/// The trajectory as the command's --json (motion, steps, mean, first, last)
/// and its --csv columns as arrays (time_s, angle_deg, position_m (n, 3),
/// force_N, torque_N_m (n, 3), active_elements).
pyb::dict TrajectoryDict(const rft3d::Trajectory& t) {
  const auto n = static_cast<pyb::ssize_t>(t.samples.size());
  pyb::array_t<double> time(n), angle(n), pos({n, pyb::ssize_t{3}}), force({n, pyb::ssize_t{3}}),
      torque({n, pyb::ssize_t{3}});
  pyb::array_t<std::int64_t> active(n);
  auto P = pos.mutable_unchecked<2>(), F = force.mutable_unchecked<2>(), T = torque.mutable_unchecked<2>();
  for (pyb::ssize_t i = 0; i < n; ++i) {
    const auto& s = t.samples[static_cast<std::size_t>(i)];
    time.mutable_data()[i] = s.time_s;
    angle.mutable_data()[i] = s.angle_rad / kDeg;
    for (int k = 0; k < 3; ++k) {
      P(i, k) = s.pose.position_m[k];
      F(i, k) = s.forces.force_N[k];
      T(i, k) = s.forces.torque_N_m[k];
    }
    active.mutable_data()[i] = s.forces.active_elements;
  }
  pyb::dict d;
  d["motion"] = t.description;
  d["steps"] = t.samples.size();
  d["mean"] = ForcesDict(rft3d::MeanForces(t));
  d["first"] = ForcesDict(t.samples.front().forces);
  d["last"] = ForcesDict(t.samples.back().forces);
  d["time_s"] = time;
  d["angle_deg"] = angle;
  d["position_m"] = pos;
  d["force_N"] = force;
  d["torque_N_m"] = torque;
  d["active_elements"] = active;
  return d;
}

double NumberKw(const pyb::object& h, const char* name, double fallback) {
  return h.is_none() ? fallback : ToDouble(h, name);
}

pyb::dict Rft3dWheelPy(const pyb::kwargs& kw) {
  RefuseKeys(kw, {"axle_z_m"}, "rft3d_wheel", "the axle follows from sinkage_m or load_N");
  std::set<std::string> used;
  std::vector<std::string> known{"sinkage_m", "load_N", "phases"};
  Scene sc = ReadScene(kw, &used, &known, "rft3d_wheel");
  rft3d::WheelRolling w = rft3d::DefaultWheelRolling();
  ReadKwargs(kw, &used, w);
  for (const auto& k : KeywordsOf<rft3d::WheelRolling>()) known.push_back(k);
  rft3d::WheelInputs in;
  in.sinkage_m = NumberKw(TakeKw(kw, &used, "sinkage_m"), "sinkage_m", in.sinkage_m);
  in.load_N = NumberKw(TakeKw(kw, &used, "load_N"), "load_N", in.load_N);
  if (kw.contains("duration_s")) in.duration_s = w.duration_s;
  const pyb::object phases = TakeKw(kw, &used, "phases");
  if (!phases.is_none()) {
    if (pyb::isinstance<pyb::bool_>(phases) || !pyb::isinstance<pyb::int_>(phases))
      throw Error("phases must be an integer");
    in.phases = phases.cast<int>();
  }
  RefuseUnknownKwargs(kw, used, known, "rft3d_wheel");
  rft3d::CheckWheelInputs(sc.body, in);
  rft3d::BodySetup b;
  rft3d::MediumSetup m;
  rft3d::TrajectoryRun run;
  {
    pyb::gil_scoped_release release;
    b = rft3d::MakeBody(sc.body);
    m = rft3d::MakeMedium(sc.medium, sc.evaluate);
    run = rft3d::RollWheel(b, m, sc.body, w, in);
    rft3d::RequireSubmerged(run.trajectory, m.options);
  }
  pyb::dict out = TrajectoryDict(run.trajectory);
  out["body"] = RecordToDict(b.info);
  out["medium"] = RecordToDict(m.info);
  for (const auto& [k, v] : RecordToDict(run.info)) out[k] = v;
  pyb::dict opts = SceneOptions(sc, m.options);
  pyb::dict motion = ToDict(run.wheel);
  motion["phases"] = in.phases;
  opts["motion"] = motion;
  out["options"] = opts;
  return out;
}

// The leg's and the intrusion's vectors and degrees, with the command's defaults.
const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();
constexpr double kLegStartDeg = 0.0, kLegSweepDeg = 180.0;

pyb::dict Rft3dLegPy(const pyb::kwargs& kw) {
  RefuseKeys(kw, {"start_angle_rad", "sweep_rad"}, "rft3d_leg", "give start_deg and sweep_deg");
  std::set<std::string> used;
  std::vector<std::string> known{"hip_m", "hip_velocity_m_s", "start_deg", "sweep_deg"};
  Scene sc = ReadScene(kw, &used, &known, "rft3d_leg");
  rft3d::LegRotation leg = rft3d::DefaultLegRotation();
  ReadKwargs(kw, &used, leg);
  for (const auto& k : KeywordsOf<rft3d::LegRotation>()) known.push_back(k);
  const pyb::object hip = TakeKw(kw, &used, "hip_m"), hipv = TakeKw(kw, &used, "hip_velocity_m_s");
  const double start_deg = NumberKw(TakeKw(kw, &used, "start_deg"), "start_deg", kLegStartDeg);
  const double sweep_deg = NumberKw(TakeKw(kw, &used, "sweep_deg"), "sweep_deg", kLegSweepDeg);
  RefuseUnknownKwargs(kw, used, known, "rft3d_leg");
  rft3d::BodySetup b;
  rft3d::MediumSetup m;
  rft3d::Trajectory t;
  {
    pyb::gil_scoped_release release;
    b = rft3d::MakeBody(sc.body);
    m = rft3d::MakeMedium(sc.medium, sc.evaluate);
  }
  leg.hip_m = Vec3Or(hip, "hip_m", kOrigin);
  leg.hip_velocity_m_s = Vec3Or(hipv, "hip_velocity_m_s", kOrigin);
  leg.start_angle_rad = start_deg * kDeg;
  leg.sweep_rad = sweep_deg * kDeg;
  {
    pyb::gil_scoped_release release;
    t = rft3d::RunTrajectory(b.body, *m.law, leg, m.options);
    rft3d::RequireSubmerged(t, m.options);
  }
  pyb::dict out = TrajectoryDict(t);
  out["body"] = RecordToDict(b.info);
  out["medium"] = RecordToDict(m.info);
  pyb::dict opts = SceneOptions(sc, m.options);
  pyb::dict motion = ToDict(leg);
  motion["hip_m"] = ToArray(leg.hip_m);
  motion["hip_velocity_m_s"] = ToArray(leg.hip_velocity_m_s);
  opts["motion"] = motion;
  out["options"] = opts;
  return out;
}

pyb::dict Rft3dIntrudePy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  std::vector<std::string> known{"start_m", "orientation_deg", "gamma_deg", "direction"};
  Scene sc = ReadScene(kw, &used, &known, "rft3d_intrude");
  rft3d::LinearIntrusion li = rft3d::DefaultLinearIntrusion();
  const bool distance_given = kw.contains("distance_m");
  ReadKwargs(kw, &used, li);
  for (const auto& k : KeywordsOf<rft3d::LinearIntrusion>()) known.push_back(k);
  const pyb::object start = TakeKw(kw, &used, "start_m"), ori = TakeKw(kw, &used, "orientation_deg"),
                    gamma = TakeKw(kw, &used, "gamma_deg"), dir = TakeKw(kw, &used, "direction");
  RefuseUnknownKwargs(kw, used, known, "rft3d_intrude");
  if (!distance_given) throw Error("distance_m is required");
  const double gamma_deg = gamma.is_none() ? std::numeric_limits<double>::quiet_NaN() : ToDouble(gamma, "gamma_deg");
  if (gamma.is_none() == dir.is_none())
    throw Error("give exactly one of gamma_deg (direction (cos G, 0, -sin G)) or direction (x, y, z)");
  rft3d::BodySetup b;
  rft3d::MediumSetup m;
  {
    pyb::gil_scoped_release release;
    b = rft3d::MakeBody(sc.body);
    m = rft3d::MakeMedium(sc.medium, sc.evaluate);
  }
  li.start.position_m = Vec3Or(start, "start_m", kOrigin);
  const Eigen::Vector3d rpy = Vec3Or(ori, "orientation_deg", kZero);
  li.start.rotation = rft3d::Pose::FromRollPitchYaw(rpy.x() * kDeg, rpy.y() * kDeg, rpy.z() * kDeg);
  if (!dir.is_none()) {
    const Eigen::Vector3d d = Vec3Arg(dir, "direction");
    li.direction = rft3d::IntrusionDirection(gamma_deg, &d, std::string(pyb::str(dir)));
  } else {
    li.direction = rft3d::IntrusionDirection(gamma_deg, nullptr, "");
  }
  rft3d::Trajectory t;
  {
    pyb::gil_scoped_release release;
    t = rft3d::RunTrajectory(b.body, *m.law, li, m.options);
    rft3d::RequireSubmerged(t, m.options);
  }
  pyb::dict out = TrajectoryDict(t);
  out["body"] = RecordToDict(b.info);
  out["medium"] = RecordToDict(m.info);
  pyb::dict opts = SceneOptions(sc, m.options);
  pyb::dict motion = ToDict(li);
  motion["start_m"] = ToArray(li.start.position_m);
  motion["orientation_deg"] = ToArray(rpy);
  motion["direction"] = ToArray(li.direction);
  opts["motion"] = motion;
  out["options"] = opts;
  return out;
}

pyb::dict Rft3dSinkPy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  std::vector<std::string> known{"load_N", "orientation_deg"};
  Scene sc = ReadScene(kw, &used, &known, "rft3d_sink");
  const pyb::object load = TakeKw(kw, &used, "load_N"), ori = TakeKw(kw, &used, "orientation_deg");
  RefuseUnknownKwargs(kw, used, known, "rft3d_sink");
  if (load.is_none()) throw Error("load_N is required");
  const double load_N = ToDouble(load, "load_N");
  rft3d::BodySetup b;
  rft3d::MediumSetup m;
  {
    pyb::gil_scoped_release release;
    b = rft3d::MakeBody(sc.body);
    m = rft3d::MakeMedium(sc.medium, sc.evaluate);
  }
  const Eigen::Vector3d rpy = Vec3Or(ori, "orientation_deg", kZero);
  const Eigen::Matrix3d R = rft3d::Pose::FromRollPitchYaw(rpy.x() * kDeg, rpy.y() * kDeg, rpy.z() * kDeg);
  rft3d::SinkageResult s;
  {
    pyb::gil_scoped_release release;
    s = rft3d::FootSinkage(b.body, *m.law, R, load_N, m.options);
  }
  pyb::dict out = ForcesDict(s.forces);
  out["body"] = RecordToDict(b.info);
  out["medium"] = RecordToDict(m.info);
  out["load_N"] = load_N;
  out["sinkage_m"] = s.sinkage_m;
  out["reference_z_m"] = s.reference_z_m;
  out["converged"] = s.converged;
  out["message"] = s.message;
  out["evaluations"] = s.evaluations;
  out["orientation_deg"] = ToArray(rpy);
  out["options"] = SceneOptions(sc, m.options);
  return out;
}

pyb::dict FitDict(const rft3d::AlphaFitResult& r) {
  pyb::dict p, e;
  for (std::size_t i = 0; i < r.parameter_names.size(); ++i) {
    p[r.parameter_names[i].c_str()] = r.parameters[static_cast<Eigen::Index>(i)];
    e[r.parameter_names[i].c_str()] = r.standard_errors[static_cast<Eigen::Index>(i)];
  }
  pyb::dict d;
  d["form"] = std::string(EnumName(r.form));
  d["converged"] = r.converged;
  d["message"] = r.message;
  d["zeta_N_m3"] = r.zeta_N_m3;
  d["zeta_std_N_m3"] = r.zeta_std_N_m3;
  d["parameters_N_m3"] = p;
  d["standard_errors_N_m3"] = e;
  d["parameter_names"] = r.parameter_names;
  d["covariance"] = ToArray(r.covariance);
  d["chi2"] = r.chi2;
  d["dof"] = r.dof;
  d["reduced_chi2"] = r.reduced_chi2;
  d["covariance_scaling"] = std::string(EnumName(r.covariance_scaling));
  d["rms_residual_x_N_m3"] = r.rms_x_N_m3;
  d["rms_residual_z_N_m3"] = r.rms_z_N_m3;
  return d;
}

pyb::dict Rft3dFitPy(const pyb::kwargs& kw) {
  std::set<std::string> used;
  rft3d::AlphaFitOptions o;
  ReadKwargs(kw, &used, o);
  const pyb::object table_obj = TakeKw(kw, &used, "table"), name_obj = TakeKw(kw, &used, "name"),
                    out_obj = TakeKw(kw, &used, "out"), cmd_obj = TakeKw(kw, &used, "command");
  std::vector<std::string> known{"table", "name", "out"};
  for (const auto& k : KeywordsOf<rft3d::AlphaFitOptions>()) known.push_back(k);
  RefuseUnknownKwargs(kw, used, known, "rft3d_fit");
  if (table_obj.is_none())
    throw Error("table is required: a path or a dict of arrays beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3");
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  Table t;
  std::string table_name;
  bool from_file = false;
  if (pyb::isinstance<pyb::str>(table_obj)) {
    table_name = table_obj.cast<std::string>();
    t = ReadCsv(table_name);
    from_file = true;
  } else if (pyb::isinstance<pyb::dict>(table_obj)) {
    const pyb::dict d = table_obj.cast<pyb::dict>();
    std::vector<std::pair<std::string, pyb::object>> cols;
    for (const auto& [k, v] : d) {
      const std::string key = pyb::str(k);
      if (key != "metadata") cols.emplace_back(key, pyb::reinterpret_borrow<pyb::object>(v));
    }
    table_name = "<arrays>";
    t = TableArg(cols, d.contains("metadata") ? pyb::object(d["metadata"]) : pyb::object(pyb::none()), table_name);
  } else {
    throw Error("table must be a path or a dict of arrays beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3");
  }
  std::string name;
  if (!name_obj.is_none()) {
    if (!pyb::isinstance<pyb::str>(name_obj)) throw Error("name must be a string");
    name = name_obj.cast<std::string>();
  } else {
    name = from_file ? std::filesystem::path(table_name).stem().string() + "-rft3d" : "rft3d-fit";
  }
  const std::string command = cmd_obj.is_none() ? "grft.rft3d_fit" : cmd_obj.cast<std::string>();
  std::string out_path;
  if (!out_obj.is_none()) {
    if (!pyb::isinstance<pyb::str>(out_obj)) throw Error("out must be a path");
    out_path = out_obj.cast<std::string>();
  }
  rft3d::AlphaMapFit job;
  {
    pyb::gil_scoped_release release;
    job = rft3d::FitAlphaMap(t, o, table_name, name, command);
  }
  const std::string toml = rft3d::ToToml(job.set);
  if (!out_path.empty()) WriteFileAtomic(out_path, toml);
  pyb::dict out;
  out["table"] = from_file ? pyb::object(pyb::str(table_name)) : pyb::object(pyb::none());
  out["samples"] = job.samples.size();
  out["fit"] = FitDict(job.fit);
  out["generic_scaled"] = FitDict(job.generic);
  pyb::dict dim;
  for (const auto& term : job.fit.law.terms) dim[term.Name().c_str()] = term.value;
  out["dimensionless"] = dim;
  pyb::dict res;
  res["beta_deg"] = ToArray(job.beta_deg);
  res["gamma_deg"] = ToArray(job.gamma_deg);
  res["residual_x_N_m3"] = ToArray(job.fit.residual_x_N_m3);
  res["residual_z_N_m3"] = ToArray(job.fit.residual_z_N_m3);
  out["residuals"] = res;  // observed − fitted, per row
  out["set_name"] = job.set.name;
  out["set_toml"] = toml;
  if (!out_path.empty()) out["out"] = out_path;
  out["options"] = ToDict(o);
  return out;
}

}  // namespace

void BindRft3d(pyb::module_& m) {
  m.def("_rft3d_force", &Rft3dForcePy);
  m.def("_rft3d_force_fields", [] {
    pyb::list l = FieldsOf<rft3d::BodySpec>();
    for (const auto& f : FieldsOf<rft3d::MediumSpec>()) l.append(f);
    for (const auto& f : FieldsOf<rft3d::EvaluateOptions>()) l.append(f);
    l.append(pyb::make_tuple("position_m", "numbers", Text(kDefaultPosition),
                             "x, y, z of the body's reference point [m]", ""));
    l.append(pyb::make_tuple("orientation_deg", "numbers", Text(kZero), "roll, pitch, yaw about the world x, y, z [deg]", ""));
    l.append(pyb::make_tuple("velocity_m_s", "optional number", "required", "vx, vy, vz of the reference point [m/s]", ""));
    l.append(pyb::make_tuple("angular_velocity_rad_s", "numbers", Text(kZero), "wx, wy, wz (world frame) [rad/s]", ""));
    return l;
  });
  m.def("_rft3d_fit", &Rft3dFitPy);
  auto scene = [] {
    pyb::list l = FieldsOf<rft3d::BodySpec>();
    for (const auto& f : FieldsOf<rft3d::MediumSpec>()) l.append(f);
    for (const auto& f : Without(FieldsOf<rft3d::EvaluateOptions>(), {"keep_elements"})) l.append(f);
    return l;
  };
  m.def("_rft3d_wheel", &Rft3dWheelPy);
  m.def("_rft3d_wheel_fields", [scene] {
    pyb::list l = scene();
    for (const auto& f : Without(FieldsOf(rft3d::DefaultWheelRolling()), {"radius_m", "axle_z_m", "duration_s"}))
      l.append(f);
    l.append(Row("duration_s", "optional number", "one revolution", "trajectory length [s] (default: one revolution)"));
    l.append(Row("sinkage_m", "optional number", "none", "rim depth below the surface [m] (or load_N)"));
    l.append(Row("load_N", "optional number", "none", "vertical load: solve the sinkage that carries it [N]"));
    l.append(Row("phases", "integer", std::to_string(rft3d::WheelInputs{}.phases),
                 "rotation phases averaged per grouser pitch for load_N"));
    return l;
  });
  m.def("_rft3d_leg", &Rft3dLegPy);
  m.def("_rft3d_leg_fields", [scene] {
    pyb::list l = scene();
    for (const auto& f : Without(FieldsOf(rft3d::DefaultLegRotation()), {"start_angle_rad", "sweep_rad"})) l.append(f);
    l.append(Row("hip_m", "numbers", Text(kOrigin), "x, y, z of the hip (the body's origin) [m]"));
    l.append(Row("hip_velocity_m_s", "numbers", Text(kOrigin), "velocity of the hip [m/s]"));
    l.append(Row("start_deg", "number", schema::FormatDefault(kLegStartDeg), "body rotation about +y at the start [deg]"));
    l.append(Row("sweep_deg", "number", schema::FormatDefault(kLegSweepDeg), "total rotation [deg]"));
    return l;
  });
  m.def("_rft3d_intrude", &Rft3dIntrudePy);
  m.def("_rft3d_intrude_fields", [scene] {
    pyb::list l = scene();
    for (const auto& f : FieldsOf(rft3d::DefaultLinearIntrusion())) {
      if (f.cast<pyb::tuple>()[0].cast<std::string>() == "distance_m")
        l.append(Row("distance_m", "optional number", "required", "distance travelled [m] (required)"));
      else
        l.append(f);
    }
    l.append(Row("start_m", "numbers", Text(kOrigin), "x, y, z of the reference point at the start [m]"));
    l.append(Row("orientation_deg", "numbers", Text(kZero), "roll, pitch, yaw [deg]"));
    l.append(Row("gamma_deg", "optional number", "none", "direction (cos g, 0, -sin g): 90 straight down [deg]"));
    l.append(Row("direction", "optional number", "none", "x, y, z direction instead of gamma_deg"));
    return l;
  });
  m.def("_rft3d_sink", &Rft3dSinkPy);
  m.def("_rft3d_sink_fields", [scene] {
    pyb::list l = scene();
    l.append(Row("load_N", "optional number", "required", "the vertical load [N] (required)"));
    l.append(Row("orientation_deg", "numbers", Text(kZero), "roll, pitch, yaw [deg]"));
    return l;
  });
  m.def("_rft3d_fit_fields", [] { return FieldsOf<rft3d::AlphaFitOptions>(); });
}

}  // namespace grft::py
