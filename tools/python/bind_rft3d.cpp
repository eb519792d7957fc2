// The 3D granular RFT from Python: the force and torque on a body at one
// pose and twist (grft.rft3d_force, as `grft rft3d force`) and the fit of
// Li's Fourier form to an α map (grft.rft3d_fit, as `grft rft3d fit`),
// through the library's rft3d/setup.hpp (the bodies, media and fit the
// command builds).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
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
  m.def("_rft3d_fit_fields", [] { return FieldsOf<rft3d::AlphaFitOptions>(); });
}

}  // namespace grft::py
