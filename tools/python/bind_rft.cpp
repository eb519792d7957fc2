// Chapter II's swimmer from Python: grft.predict and grft.sweep (the
// cycle-averaged RFT, Eq. 9), grft.swim (the time-resolved RFT). The same
// library calls as grft predict / sweep / swim, with the swimmer options of
// rft/swimmer.hpp as keyword arguments, so the numbers are the command's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/rft/analytic_regions.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/stress_solve.hpp"
#include "grft/rft/swimmer.hpp"
#include "grft/rft/swim_checks.hpp"
#include "grft/rft/time_resolved.hpp"
#include "grft/optimize/gait.hpp"
#include "grft/optimize/request.hpp"
#include "py_arrays.hpp"
#include "py_run.hpp"
#include "py_schema.hpp"

namespace grft::py {

namespace {

using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

/// The `law` argument: a path to a parameter set or a grft.ParameterSet.
forcelaw::ParameterSet LawArgument(const pyb::handle& law) {
  if (pyb::isinstance<forcelaw::ParameterSet>(law)) return law.cast<forcelaw::ParameterSet>();
  if (pyb::isinstance<pyb::str>(law) || pyb::hasattr(law, "__fspath__"))
    return LoadParameterSetWarning(PathArg(law, "law"));
  throw Error("law must be a path to a parameter set (TOML) or a grft.ParameterSet");
}

/// The head model must have a cap in the law (the command's CheckHeadCap).
void CheckHead(rft::HeadModel head, const forcelaw::ParameterSet& set) {
  if (head != rft::HeadModel::NONE && !set.law.has_head_cap())
    throw Error("head = '" + std::string(EnumName(head)) + "': the law of " + set.name + " (" +
                forcelaw::ModelToString(set.law.model()) + ") has no head-cap forces; use head='none'");
  if (rft::IsCylinderHead(head) && !set.law.has_cylinder_total())
    throw Error("head = '" + std::string(EnumName(head)) +
                "' is the whole measured cylinder of Eq. 11: the law of " + set.name + " (" +
                forcelaw::ModelToString(set.law.model()) + ") is not eq12; use head='flat'");
}

/// predict / sweep keywords: the swimmer and the element kinematics.
struct CycleAveragedKw {
  rft::SwimmerOptions swimmer;
  rft::Kinematics kinematics = rft::Kinematics::LATERAL;
  template <class A>
  void Describe(A& a) {
    swimmer.Describe(a);
    a.Visit("kinematics", kinematics,
            schema::Doc("element velocities: lateral (the thesis, elements at fixed x) | "
                        "inextensible (material points slide along the curve)"));
  }
};

/// swim keywords: the swimmer, the time-resolved body and the run.
struct SwimKw {
  rft::SwimmerOptions swimmer;
  rft::TimeResolvedSettings body;
  int cycles = 2;
  rft::Recoil recoil = rft::Recoil::FREE;
  std::vector<double> track{0.16, 0.42, 0.75};
  template <class A>
  void Describe(A& a) {
    swimmer.Describe(a);
    body.Describe(a);
    a.Visit("cycles", cycles, schema::Doc("cycles to integrate; results from the last").Range(1, 1000));
    a.Visit("recoil", recoil,
            schema::Doc("free (force and torque balance) | none (v_y = omega = 0: the "
                        "cycle-averaged assumption)"));
    a.Visit("track", track, schema::Doc("body points to trace, fractions of L from the head").Range(0, 1));
  }
};

pyb::dict ResultDict(const rft::Result& r) {
  pyb::dict d;
  d["status"] = std::string(EnumName(r.status));
  d["message"] = r.message;
  d["wave_efficiency"] = r.wave_efficiency;
  d["speed_per_cycle"] = r.speed_per_cycle;
  d["wavelength_over_length"] = r.wavelength_over_length;
  d["wavelength_m"] = r.wavelength_m;
  d["amplitude_m"] = r.amplitude_m;
  d["thrust_N"] = r.thrust_N;
  d["body_drag_N"] = r.body_drag_N;
  d["head_force_N"] = r.head_force_N;
  d["net_force_N"] = r.net_force_N;
  d["iterations"] = r.iterations;
  d["force_evaluations"] = r.force_evaluations;
  return d;
}

rft::CycleAveragedSetup Setup(const forcelaw::ParameterSet& set, const CycleAveragedKw& k) {
  CheckHead(k.swimmer.head, set);
  rft::Options base;
  base.kinematics = k.kinematics;
  return rft::MakeCycleAveragedSetup(set, k.swimmer, base);
}

pyb::dict Predict(const pyb::object& law, const pyb::kwargs& kw) {
  const CycleAveragedKw k = ReadAllKwargs<CycleAveragedKw>(kw, "predict");
  const forcelaw::ParameterSet set = LawArgument(law);
  const rft::CycleAveragedSetup s = Setup(set, k);
  rft::Result r;
  {
    pyb::gil_scoped_release release;
    r = rft::Solve(s.set.law, s.wave, s.options);
  }
  pyb::dict d = ResultDict(r);
  d["model"] = forcelaw::ModelToString(set.law.model());
  d["body_length_m"] = s.wave.body_length_m;
  d["body_height_m"] = s.wave.body_height_m;
  CycleAveragedKw used = k;
  used.swimmer = k.swimmer.Resolved(set.body);
  d["options"] = ToDict(used);
  return d;
}

pyb::dict Sweep(const pyb::object& law, const pyb::object& ratios_arg, const pyb::object& progress,
                const pyb::kwargs& kw) {
  if (kw.contains("amplitude_ratio"))
    throw pyb::type_error("sweep() takes the amplitude ratios as its second argument");
  const CycleAveragedKw k = ReadAllKwargs<CycleAveragedKw>(kw, "sweep");
  pyb::array a = pyb::array::ensure(ratios_arg);
  if (!a || a.ndim() != 1) throw Error("amplitude_ratio must be a 1-D array of numbers");
  if (a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw Error("amplitude_ratio must be a 1-D array of numbers (got dtype " +
                std::string(pyb::str(a.dtype())) + ")");
  const Array ratios = Array::ensure(a);
  const forcelaw::ParameterSet set = LawArgument(law);
  const double* q = ratios.data();
  for (pyb::ssize_t i = 0; i < ratios.size(); ++i)
    if (!(q[i] >= kinematics::kMinAmplitudeRatio && q[i] <= kinematics::kMaxAmplitudeRatio))
      throw Error("amplitude_ratio[" + std::to_string(i) + "] = " + FormatNumber(q[i]) + " is outside [" +
                  FormatNumber(kinematics::kMinAmplitudeRatio) + ", " +
                  FormatNumber(kinematics::kMaxAmplitudeRatio) + "]");
  const rft::CycleAveragedSetup s = Setup(set, k);
  const auto n = ratios.size();
  std::atomic<bool> stop{false};
  const std::vector<rft::Result> results = RunInterruptible<std::vector<rft::Result>>(
      [&](Progress& p) {
        std::vector<rft::Result> out(static_cast<std::size_t>(n));
        p.total = static_cast<double>(n);
        for (pyb::ssize_t i = 0; i < n && !stop; ++i) {
          rft::Waveform w = s.wave;
          w.amplitude_ratio = q[i];
          out[static_cast<std::size_t>(i)] = rft::Solve(s.set.law, w, s.options);
          p.done = static_cast<double>(i + 1);
        }
        return out;
      },
      progress, [&stop] { stop = true; });
  Array eta(n), speed(n), lambda_over_l(n), thrust(n), drag(n), head(n);
  pyb::list status;
  for (pyb::ssize_t i = 0; i < n; ++i) {
    const auto& r = results[static_cast<std::size_t>(i)];
    eta.mutable_data()[i] = r.wave_efficiency;
    speed.mutable_data()[i] = r.speed_per_cycle;
    lambda_over_l.mutable_data()[i] = r.wavelength_over_length;
    thrust.mutable_data()[i] = r.thrust_N;
    drag.mutable_data()[i] = r.body_drag_N;
    head.mutable_data()[i] = r.head_force_N;
    status.append(std::string(EnumName(r.status)));
  }
  pyb::dict d;
  d["amplitude_ratio"] = Array(ratios);
  d["wave_efficiency"] = eta;
  d["speed_per_cycle"] = speed;
  d["wavelength_over_length"] = lambda_over_l;
  d["thrust_N"] = thrust;
  d["body_drag_N"] = drag;
  d["head_force_N"] = head;
  d["status"] = status;
  CycleAveragedKw used = k;
  used.swimmer = k.swimmer.Resolved(set.body);
  d["options"] = ToDict(used);
  return d;
}

pyb::dict SwimCall(const pyb::object& law, const pyb::kwargs& kw) {
  const SwimKw k = ReadAllKwargs<SwimKw>(kw, "swim");
  if (k.track.empty()) throw Error("track: give at least one fraction in [0, 1]");
  const forcelaw::ParameterSet set = LawArgument(law);
  CheckHead(k.swimmer.head, set);
  rft::SwimOptions base;
  base.cycles = k.cycles;
  base.recoil = k.recoil;
  base.tracked_points = k.track;
  base.record_history = true;
  const rft::SwimSetup setup = rft::MakeSwimSetup(k.swimmer, k.body, set.body, base);
  const kinematics::BodyShapeOptions& so = setup.shape;
  const rft::SwimOptions& opt = setup.options;
  const kinematics::BodyShape shape(so);
  const rft::ElementLaw table(set.law);
  rft::SwimResult r;
  {
    pyb::gil_scoped_release release;
    r = rft::Swim(table, shape, opt);
  }
  pyb::dict d;
  d["status"] = std::string(EnumName(r.status));
  d["message"] = r.message;
  d["model"] = forcelaw::ModelToString(set.law.model());
  d["links"] = shape.links();
  d["points"] = shape.points();
  d["body_length_m"] = so.body_length_m;
  d["wavelength_m"] = r.wavelength_m;
  d["joint_amplitude_deg"] = RadToDeg(shape.joint_amplitude_rad());
  d["max_joint_angle_deg"] = r.max_joint_angle_deg;
  d["speed_per_cycle"] = r.speed_per_cycle;
  d["wave_efficiency"] = r.wave_efficiency;
  d["mean_speed_m_s"] = r.mean_speed_m_s;
  d["yaw_amplitude_deg"] = r.yaw_amplitude_deg;
  d["wave_axis_yaw_amplitude_deg"] = r.wave_axis_yaw_amplitude_deg;
  d["lateral_amplitude"] = r.lateral_amplitude;
  d["lateral_amplitude_m"] = r.lateral_amplitude_m;
  d["rotation_per_cycle_deg"] = r.rotation_per_cycle_deg;
  d["travel_direction_deg"] = r.travel_direction_deg;
  d["actuator_power_W"] = r.actuator_power_W;
  d["dissipated_power_W"] = r.dissipated_power_W;
  d["head_power_W"] = r.head_power_W;
  d["cost_of_transport_J_per_m"] = r.cost_of_transport_J_per_m;
  d["peak_joint_torque_Nm"] = r.peak_joint_torque_Nm;
  d["max_residual"] = r.max_residual;
  d["periodicity_error"] = r.periodicity_error;
  d["newton_iterations"] = r.newton_iterations;
  d["fallback_steps"] = r.fallback_steps;
  d["widened_rest_steps"] = r.widened_rest_steps;
  // Outputs no physical swimmer has, with their likely causes (as grft swim
  // prints them; docs/swim.md, "Physically impossible outputs").
  d["warnings"] = rft::SwimWarnings(r, shape, opt);
  // Along the body: the driven joints and the force points.
  std::vector<double> jp, jt, jw;
  for (std::size_t j = 0; j < r.joint_position.size(); ++j)
    if (r.joint_driven[j]) {
      jp.push_back(r.joint_position[j]);
      jt.push_back(r.joint_torque_rms_Nm[j]);
      jw.push_back(r.joint_power_W[j]);
    }
  d["joint_position"] = ToArray(jp);
  d["joint_torque_rms_Nm"] = ToArray(jt);
  d["joint_power_W"] = ToArray(jw);
  d["point_position"] = ToArray(r.point_position);
  d["point_power_W"] = ToArray(r.point_power_W);
  d["lateral_rms"] = ToArray(r.lateral_rms);
  // The time history, one array per column (grft swim --csv).
  pyb::dict h;
  auto col = [&](double rft::SwimStep::*m) {
    std::vector<double> v;
    v.reserve(r.history.size());
    for (const auto& s : r.history) v.push_back(s.*m);
    return ToArray(v);
  };
  h["time_s"] = col(&rft::SwimStep::time_s);
  h["x_m"] = col(&rft::SwimStep::x_m);
  h["y_m"] = col(&rft::SwimStep::y_m);
  h["heading_rad"] = col(&rft::SwimStep::heading_rad);
  h["vx_m_s"] = col(&rft::SwimStep::vx_m_s);
  h["vy_m_s"] = col(&rft::SwimStep::vy_m_s);
  h["omega_rad_s"] = col(&rft::SwimStep::omega_rad_s);
  h["actuator_power_W"] = col(&rft::SwimStep::actuator_power_W);
  h["dissipated_power_W"] = col(&rft::SwimStep::dissipated_power_W);
  h["head_force_x_N"] = col(&rft::SwimStep::head_force_x_N);
  h["head_force_y_N"] = col(&rft::SwimStep::head_force_y_N);
  h["residual"] = col(&rft::SwimStep::residual);
  d["history"] = h;
  pyb::dict tracked;
  for (std::size_t t = 0; t < r.tracked_points.size(); ++t)
    tracked[pyb::float_(r.tracked_points[t])] = pyb::make_tuple(ToArray(r.tracked_x_m[t]), ToArray(r.tracked_y_m[t]));
  d["tracked"] = tracked;
  SwimKw used = k;
  used.swimmer = k.swimmer.Resolved(set.body);
  if (so.kind != kinematics::BodyKind::SINUSOID) used.body.segments = so.segments;
  d["options"] = ToDict(used);
  if (!r.IsUsable()) throw Error("swim did not converge: " + r.message);
  return d;
}

pyb::dict OptimizeCall(const pyb::object& law, const pyb::object& constraints, const pyb::object& progress,
                       const pyb::kwargs& kw) {
  namespace opt = grft::optimize;
  if (kw.contains("joint_amplitude_deg"))
    throw pyb::type_error("optimize() got an unexpected keyword argument 'joint_amplitude_deg' (the "
                          "robot's beta0 is a decision variable here: vars='beta0')");
  opt::GaitRequest req = ReadAllKwargs<opt::GaitRequest>(kw, "optimize");
  // constraints: {"max_joint_angle_deg": 60, ...} or ["NAME=LIMIT", ...]
  if (!constraints.is_none()) {
    if (pyb::isinstance<pyb::dict>(constraints)) {
      for (const auto& [name, limit] : constraints.cast<pyb::dict>()) {
        const std::string n = pyb::str(name);
        req.constraints.push_back(n + "=" + FormatNumber(ToDouble(limit, "constraints['" + n + "']")));
      }
    } else if (pyb::isinstance<pyb::str>(constraints)) {
      req.constraints.push_back(constraints.cast<std::string>());
    } else {
      for (const auto& item : pyb::iter(constraints)) {
        if (!pyb::isinstance<pyb::str>(item)) throw Error("constraints: give a dict {name: limit} or NAME=LIMIT strings");
        req.constraints.push_back(item.cast<std::string>());
      }
    }
  }
  const forcelaw::ParameterSet set = LawArgument(law);
  CheckHead(req.swimmer.head, set);
  const opt::PreparedGait prepared = opt::PrepareGait(req, set, "");
  const opt::GaitProblem& p = prepared.problem;
  std::atomic<bool> stop{false};
  const opt::GaitResult g = RunInterruptible<opt::GaitResult>(
      [&](Progress& pr) {
        opt::Options o = prepared.options;
        pr.total = static_cast<double>(o.global_max_evaluations + o.local_max_evaluations);
        o.on_evaluation = [&pr, &stop](int evals) {
          pr.done = static_cast<double>(evals);
          if (stop) throw Error("optimization stopped");
        };
        return opt::OptimizeGait(set.law, p, o);
      },
      progress, [&stop] { stop = true; });
  const opt::Result& res = g.result;
  pyb::dict d;
  d["status"] = std::string(EnumName(res.status));
  d["message"] = res.message;
  d["model"] = std::string(EnumName(p.model));
  d["objective"] = std::string(EnumName(p.objective));
  d["objective_quantity"] = opt::ObjectiveQuantity(p.objective);
  d["objective_value"] = res.objective;
  d["body_length_m"] = p.body_length_m;
  d["body_height_m"] = p.body_height_m;
  pyb::dict vars, bounds;
  for (std::size_t i = 0; i < res.x.size(); ++i) {
    vars[pyb::str(res.variable_names[i])] = res.x[i];
    bounds[pyb::str(res.variable_names[i])] = pyb::make_tuple(p.variables[i].lower, p.variables[i].upper);
  }
  d["variables"] = vars;
  d["bounds"] = bounds;
  pyb::dict gait;
  gait["amplitude_ratio"] = g.optimum.amplitude_ratio;
  gait["periods"] = g.optimum.periods;
  gait["head_scale"] = g.optimum.head_scale;
  gait["segments"] = g.optimum.segments;
  gait["beta0_rad"] = g.optimum.beta0_rad;
  d["gait"] = gait;
  const opt::GaitMetrics& m = g.metrics;
  pyb::dict metrics;
  metrics["speed_per_cycle"] = m.speed_per_cycle;
  metrics["wave_efficiency"] = m.wave_efficiency;
  metrics["mean_speed_m_s"] = m.mean_speed_m_s;
  metrics["actuator_power_W"] = m.actuator_power_W;
  metrics["cost_of_transport_J_per_m"] = m.cost_of_transport_J_per_m;
  metrics["speed_per_power_m_per_J"] = m.speed_per_power_m_per_J;
  metrics["max_joint_angle_deg"] = RadToDeg(m.max_joint_angle_rad);
  metrics["max_rms_torque_Nm"] = m.max_rms_torque_Nm;
  metrics["max_peak_torque_Nm"] = m.max_peak_torque_Nm;
  metrics["max_lateral_excursion_m"] = m.max_lateral_excursion_m;
  metrics["yaw_amplitude_deg"] = m.yaw_amplitude_deg;
  metrics["wavelength_m"] = m.wavelength_m;
  d["metrics"] = metrics;
  pyb::list cons;
  for (std::size_t i = 0; i < prepared.constraints.size(); ++i) {
    const auto& c = res.constraints[i];
    pyb::dict e;
    e["name"] = prepared.constraints[i].name;
    e["limit"] = prepared.constraints[i].limit;
    e["value"] = prepared.constraints[i].ToRequestUnits(c.value);
    e["active"] = c.active;
    e["satisfied"] = c.satisfied;
    cons.append(e);
  }
  d["constraints"] = cons;
  d["evaluations"] = res.evaluations;
  d["global_evaluations"] = res.global_evaluations;
  d["local_evaluations"] = res.local_evaluations;
  d["failed_evaluations"] = res.failed_evaluations;
  std::vector<double> path_obj;
  for (const auto& s : res.path) path_obj.push_back(s.objective);
  d["path_objective"] = ToArray(path_obj);
  opt::GaitRequest used = req;
  used.swimmer = req.swimmer.Resolved(set.body);
  used.max_evaluations = prepared.options.global_max_evaluations;
  pyb::dict options = ToDict(used);
  options["constraints"] = req.constraints;
  d["options"] = options;
  return d;
}

pyb::dict Regions(const pyb::object& law, const pyb::object& ratios_arg, const pyb::kwargs& kw) {
  const rft::RegionRequest k = ReadAllKwargs<rft::RegionRequest>(kw, "regions");
  pyb::array a = pyb::array::ensure(ratios_arg);
  if (!a || a.ndim() != 1 || (a.dtype().kind() != 'f' && a.dtype().kind() != 'i'))
    throw Error("amplitude_ratio must be a 1-D array of numbers");
  const Array ratios = Array::ensure(a);
  for (pyb::ssize_t i = 0; i < ratios.size(); ++i)
    if (!(ratios.data()[i] >= 1e-6 && ratios.data()[i] <= kinematics::kMaxAmplitudeRatio))
      throw Error("amplitude_ratio[" + std::to_string(i) + "] = " + FormatNumber(ratios.data()[i]) +
                  " is outside [1e-06, " + FormatNumber(kinematics::kMaxAmplitudeRatio) + "]");
  constexpr double kDegPerRad = 180.0 / kPi;  // as grft regions, to the last digit
  const rft::RegionOptions o = k.ToOptions();
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  const forcelaw::ParameterSet set = LawArgument(law);
  const rft::StressFunction stress = rft::BodyStressOf(set.law);
  const pyb::ssize_t n = ratios.size();
  Array printed(n), best(n), numerical(n), psi(n);
  pyb::array_t<int> region(n);
  rft::RegionModel m;
  {
    pyb::gil_scoped_release release;
    m = rft::BuildRegionModel(stress, o);
    if (m.status == rft::RegionStatus::OK)
      for (pyb::ssize_t i = 0; i < n; ++i) {
        rft::Waveform w;
        w.amplitude_ratio = ratios.data()[i];
        w.body_length_m = set.body.length_m;
        w.body_height_m = set.body.height_m;
        const rft::Result r = rft::Solve(set.law, w, rft::Options{});  // NH, lateral
        const rft::AnalyticResult p = rft::PredictAnalytic(m, w, rft::AnalyticBranch::PRINTED);
        const rft::AnalyticResult b = rft::PredictAnalytic(m, w, rft::AnalyticBranch::BEST);
        region.mutable_data()[i] = p.region;
        printed.mutable_data()[i] = p.wave_efficiency;
        best.mutable_data()[i] = b.wave_efficiency;
        numerical.mutable_data()[i] = r.wave_efficiency;
        psi.mutable_data()[i] = rft::SolveStress(stress, ratios.data()[i]).mean_abs_psi * kDegPerRad;
      }
  }
  if (m.status != rft::RegionStatus::OK) throw Error(set.name + ": " + m.message);
  pyb::dict d;
  d["amplitude_ratio"] = Array(ratios);
  d["region"] = region;
  d["eta_printed"] = printed;
  d["eta_best"] = best;
  d["eta_numerical"] = numerical;
  d["mean_abs_psi_deg"] = psi;
  d["split"] = std::string(EnumName(m.split));
  pyb::dict bounds;
  bounds["amplitude_12"] = m.bounds.amplitude_12;
  bounds["amplitude_23"] = m.bounds.amplitude_23;
  bounds["psi_12_deg"] = m.bounds.psi_12 * kDegPerRad;
  bounds["psi_23_deg"] = m.bounds.psi_23 * kDegPerRad;
  d["bounds"] = bounds;
  const auto& c = m.coefficients;
  pyb::dict co;
  co["C1_S_perp_Pa"] = c.C1_S_perp;
  co["C1_par_Pa_per_rad"] = c.C1_par;
  co["C2_S_perp_Pa"] = c.C2_S_perp;
  co["C2_perp_Pa_per_rad"] = c.C2_perp;
  co["C2_S_par_Pa"] = c.C2_S_par;
  co["C3_perp_Pa_per_rad"] = c.C3_perp;
  co["C3_S_par_Pa"] = c.C3_S_par;
  co["C3_par_Pa_per_rad"] = c.C3_par;
  d["coefficients"] = co;
  d["options"] = ToDict(k);
  return d;
}

}  // namespace

void BindRft(pyb::module_& m) {
  m.def("_regions", &Regions, pyb::arg("law"), pyb::arg("amplitude_ratio"));
  m.def("_fields_regions", [] { return FieldsOf<rft::RegionRequest>(); });
  m.def("_optimize", &OptimizeCall, pyb::arg("law"), pyb::arg("constraints") = pyb::none(),
        pyb::arg("progress") = pyb::none());
  m.def("_fields_optimize", [] {
    pyb::list out;
    for (const auto& f : FieldsOf<grft::optimize::GaitRequest>())
      if (f.cast<pyb::tuple>()[0].cast<std::string>() != "joint_amplitude_deg") out.append(f);
    return out;
  });
  m.def("_predict", &Predict, pyb::arg("law"));
  m.def("_sweep", &Sweep, pyb::arg("law"), pyb::arg("amplitude_ratio"), pyb::arg("progress") = pyb::none());
  m.def("_swim", &SwimCall, pyb::arg("law"));
  m.def("_fields_predict", [] { return FieldsOf<CycleAveragedKw>(); });
  m.def("_fields_swim", [] { return FieldsOf<SwimKw>(); });
}

}  // namespace grft::py
