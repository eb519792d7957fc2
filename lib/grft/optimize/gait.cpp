#include "grft/optimize/gait.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/rft/swim_checks.hpp"

namespace grft::optimize {

using kinematics::BodyKind;

Sense ObjectiveSense(Objective o) {
  return o == Objective::COST_OF_TRANSPORT ? Sense::MINIMIZE : Sense::MAXIMIZE;
}

double GaitPoint::Get(Variable v) const {
  switch (v) {
    case Variable::AMPLITUDE_RATIO: return amplitude_ratio;
    case Variable::PERIODS: return periods;
    case Variable::BETA0: return beta0_rad;
    case Variable::SEGMENTS: return segments;
    case Variable::HEAD_SCALE: return head_scale;
  }
  return std::nan("");
}

void GaitPoint::Set(Variable v, double value) {
  switch (v) {
    case Variable::AMPLITUDE_RATIO: amplitude_ratio = value; break;
    case Variable::PERIODS: periods = value; break;
    case Variable::BETA0: beta0_rad = value; break;
    case Variable::SEGMENTS: segments = value; break;
    case Variable::HEAD_SCALE: head_scale = value; break;
  }
}

double GaitMetrics::Objective(optimize::Objective o) const {
  switch (o) {
    case Objective::SPEED: return speed_per_cycle;
    case Objective::EFFICIENCY: return wave_efficiency;
    case Objective::SPEED_PER_POWER: return speed_per_power_m_per_J;
    case Objective::COST_OF_TRANSPORT: return cost_of_transport_J_per_m;
  }
  return std::nan("");
}

double GaitMetrics::Constraint(ConstraintKind c) const {
  switch (c) {
    case ConstraintKind::MAX_JOINT_ANGLE: return max_joint_angle_rad;
    case ConstraintKind::MAX_RMS_TORQUE: return max_rms_torque_Nm;
    case ConstraintKind::MAX_PEAK_TORQUE: return max_peak_torque_Nm;
    case ConstraintKind::MAX_LATERAL_EXCURSION: return max_lateral_excursion_m;
  }
  return std::nan("");
}

void VariableRange(const GaitProblem& p, Variable v, double* lo, double* hi) {
  const bool tr = p.model == Model::TIME_RESOLVED;
  switch (v) {
    case Variable::AMPLITUDE_RATIO: {
      // The one A/λ range of every model; the robot's serpenoid reaches less.
      *lo = 1e-6;
      *hi = tr && p.body == BodyKind::ROBOT_EQ32 ? kinematics::SerpenoidMaxAmplitudeRatio()
                                                 : kinematics::kMaxAmplitudeRatio;
      return;
    }
    case Variable::PERIODS: *lo = 0.05; *hi = 20.0; return;
    case Variable::BETA0: *lo = 1e-6; *hi = kPi / 2; return;
    case Variable::SEGMENTS:
      if (p.body == BodyKind::ROBOT_EQ32) {
        *lo = 1;
        *hi = p.robot_elements - 1;
      } else {
        *lo = 2;
        *hi = 1000;
      }
      return;
    case Variable::HEAD_SCALE: *lo = 0; *hi = 1000; return;
  }
}

namespace {


constexpr int kJointAngleSamples = 128;

std::string BodyName(BodyKind k) { return std::string(EnumName(k)); }
std::string Name(Objective o) { return std::string(EnumName(o)); }
std::string Name(Variable v) { return std::string(EnumName(v)); }
std::string Name(ConstraintKind c) { return std::string(EnumName(c)); }
std::string Name(Model m) { return std::string(EnumName(m)); }

// The fixed point with every variable at the middle of its bounds: a
// representative gait to validate the model settings on.
GaitPoint MidPoint(const GaitProblem& p) {
  GaitPoint g = p.fixed;
  for (const auto& b : p.variables) {
    double mid = 0.5 * (b.lower + b.upper);
    if (b.variable == Variable::SEGMENTS) mid = std::round(mid);
    g.Set(b.variable, mid);
  }
  return g;
}

kinematics::BodyShapeOptions ShapeOptions(const GaitProblem& p, const GaitPoint& g) {
  kinematics::BodyShapeOptions so;
  so.kind = p.body;
  so.amplitude_ratio = g.amplitude_ratio;
  so.periods = g.periods;
  so.body_length_m = p.body_length_m;
  so.elements = p.elements;
  so.segments = static_cast<int>(std::lround(g.segments));
  so.robot_elements = p.robot_elements;
  so.joint_amplitude_rad = p.body == BodyKind::ROBOT_EQ32 ? g.beta0_rad : std::nan("");
  return so;
}

rft::SwimOptions SwimOpts(const GaitProblem& p, const GaitPoint& g, bool history) {
  rft::SwimOptions o;
  o.head = p.head;
  o.head_scale = g.head_scale;
  o.body_force = p.body_force;
  o.body_height_m = p.body_height_m;
  o.frequency_hz = p.frequency_hz;
  o.steps_per_cycle = p.steps_per_cycle;
  o.cycles = 1;  // the body-frame motion is periodic from the first step (time_resolved.hpp)
  o.record_history = history;
  o.tracked_points = {0.5};
  return o;
}

rft::Options CycleOpts(const GaitProblem& p, const GaitPoint& g) {
  rft::Options o;
  o.head = p.head;
  o.head_scale = g.head_scale;
  o.body_force = p.body_force;
  o.rel_tol = p.rel_tol;
  o.points_per_panel = p.points_per_panel;
  return o;
}

bool Has(const GaitProblem& p, Variable v) {
  return std::any_of(p.variables.begin(), p.variables.end(),
                     [v](const VariableBound& b) { return b.variable == v; });
}

}  // namespace

bool GaitProblem::IsValid(std::string* error) const {
  const bool tr = model == Model::TIME_RESOLVED;
  if (!tr && (objective == Objective::SPEED_PER_POWER || objective == Objective::COST_OF_TRANSPORT))
    return ValidationFail(error, "objective " + Name(objective) +
                           " needs actuator power, which only the time-resolved model computes "
                           "(model time-resolved)");
  if (variables.empty()) return ValidationFail(error, "variables: give at least one decision variable");
  std::set<Variable> seen;
  for (const auto& b : variables) {
    const std::string name = Name(b.variable);
    if (!seen.insert(b.variable).second)
      return ValidationFail(error, "variables: " + name + " appears twice");
    if (!std::isfinite(b.lower) || !std::isfinite(b.upper) || !(b.lower < b.upper))
      return ValidationFail(error, "bounds " + name + "=" + FormatNumber(b.lower) + ":" +
                             FormatNumber(b.upper) + " are empty (need lower < upper)");
    double lo = 0, hi = 0;
    VariableRange(*this, b.variable, &lo, &hi);
    if (b.lower < lo || b.upper > hi)
      return ValidationFail(error, "bounds " + name + "=" + FormatNumber(b.lower) + ":" +
                             FormatNumber(b.upper) + " are outside the allowed range [" +
                             FormatNumber(lo) + ", " + FormatNumber(hi) + "] for the " +
                             Name(model) + " model" +
                             (tr ? " (" + BodyName(body) + " body)" : ""));
    switch (b.variable) {
      case Variable::PERIODS:
        if (!tr)
          return ValidationFail(error,
                      "variable periods needs model time-resolved: in the cycle-averaged model "
                      "the thrust, drag and head force of a body of fixed length do not depend "
                      "on xi at fixed A/lambda, so eta does not either and speed per cycle "
                      "(eta lambda / L, proportional to 1/xi) is always best at the smallest "
                      "xi allowed");
        break;
      case Variable::BETA0:
        if (!tr || body != BodyKind::ROBOT_EQ32)
          return ValidationFail(error, "variable beta0 (Eq. 32) needs model time-resolved with the robot body");
        break;
      case Variable::SEGMENTS:
        if (!tr || body == BodyKind::SINUSOID)
          return ValidationFail(error,
                      "variable segments needs model time-resolved with a segmented or robot body "
                      "(the sinusoid is continuous)");
        if (body == BodyKind::ROBOT_EQ32)
          return ValidationFail(error,
                      "variable segments with body robot: only N with N - 1 dividing the robot's " +
                          std::to_string(robot_elements - 1) +
                          " actuators exist (no integer neighbours to interpolate); run the "
                          "robot at each allowed N with grft swim --segments N");
        if (b.upper - b.lower < 1)
          return ValidationFail(error, "bounds segments=" + FormatNumber(b.lower) + ":" +
                                 FormatNumber(b.upper) + " contain fewer than two integers");
        break;
      case Variable::HEAD_SCALE:
        if (head == rft::HeadModel::NONE)
          return ValidationFail(error, "variable head_scale needs a head model (head flat)");
        break;
      case Variable::AMPLITUDE_RATIO: break;
    }
  }
  if (Has(*this, Variable::BETA0) && Has(*this, Variable::AMPLITUDE_RATIO))
    return ValidationFail(error,
                "variables beta0 and amplitude_ratio together: for the robot, beta0 sets the "
                "amplitude; optimize one of them");
  if (!std::isnan(fixed.beta0_rad) && body != BodyKind::ROBOT_EQ32)
    return ValidationFail(error, "fixed beta0 applies to the robot body only");
  if (tr && rft::IsConstantHead(head))
    return ValidationFail(error, "head " + std::string(EnumName(head)) +
                                     " is a cycle-averaged construct; use none, flat, block or cylinder");
  if (!(body_length_m > 0 && body_length_m <= 100))
    return ValidationFail(error, "body_length_m = " + FormatNumber(body_length_m) + " is outside (0, 100]");
  if (!(body_height_m > 0 && body_height_m <= 100))
    return ValidationFail(error, "body_height_m = " + FormatNumber(body_height_m) + " is outside (0, 100]");
  if (segment_radius < 0 || segment_radius > 100)
    return ValidationFail(error, "segment_radius = " + std::to_string(segment_radius) + " is outside [0, 100]");
  std::set<ConstraintKind> kinds;
  for (const auto& c : constraints) {
    const std::string name = Name(c.kind);
    if (!kinds.insert(c.kind).second) return ValidationFail(error, "constraint " + name + " appears twice");
    if (!std::isfinite(c.limit) || !(c.limit > 0))
      return ValidationFail(error, "constraint " + name + " = " + FormatNumber(c.limit) +
                             " is infeasible: the limit must be finite and > 0");
    if (c.kind == ConstraintKind::MAX_JOINT_ANGLE && (!tr || body == BodyKind::SINUSOID))
      return ValidationFail(error, "constraint " + name +
                             " needs model time-resolved with a segmented or robot body (a "
                             "continuous body has no joints)");
    if ((c.kind == ConstraintKind::MAX_RMS_TORQUE || c.kind == ConstraintKind::MAX_PEAK_TORQUE) &&
        !tr)
      return ValidationFail(error, "constraint " + name + " needs model time-resolved (joint torques)");
    if (c.kind == ConstraintKind::MAX_JOINT_ANGLE && c.limit > kPi)
      return ValidationFail(error, "constraint " + name + " = " + FormatNumber(c.limit) +
                             " is outside (0, pi]");
  }
  // The model's own settings, checked at a representative gait.
  const GaitPoint mid = MidPoint(*this);
  std::string e;
  if (tr) {
    if (!ShapeOptions(*this, mid).IsValid(&e)) return ValidationFail(error, e);
    if (!SwimOpts(*this, mid, false).IsValid(&e)) return ValidationFail(error, e);
  } else {
    rft::Waveform w{mid.amplitude_ratio, mid.periods, body_length_m, body_height_m};
    if (!rft::IsValid(w, &e)) return ValidationFail(error, e);
    if (!CycleOpts(*this, mid).IsValid(&e)) return ValidationFail(error, e);
  }
  return true;
}

struct GaitEvaluator::Impl {
  std::unique_ptr<rft::ElementLaw> table;
  rft::SwimWorkspace ws;
  kinematics::ShapeState state;
};

GaitEvaluator::GaitEvaluator(const forcelaw::ForceLaw& law, const GaitProblem& problem)
    : problem_(problem), law_(law), impl_(std::make_unique<Impl>()) {
  std::string err;
  if (!problem_.IsValid(&err)) throw Error(err);
  if (problem_.head != rft::HeadModel::NONE && !law_.has_head_cap())
    throw Error("head " + std::string(EnumName(problem_.head)) + ": the law (" +
                forcelaw::ModelToString(law_.model()) + ") has no head-cap forces; use head none");
  if (rft::IsCylinderHead(problem_.head) && !law_.has_cylinder_total())
    throw Error("head " + std::string(EnumName(problem_.head)) +
                " is the whole measured cylinder of Eq. 11: the law (" +
                forcelaw::ModelToString(law_.model()) + ") is not eq12; use head flat");
  if (problem_.model == Model::TIME_RESOLVED) impl_->table = std::make_unique<rft::ElementLaw>(law_);
}

GaitEvaluator::~GaitEvaluator() = default;

GaitMetrics GaitEvaluator::Evaluate(const GaitPoint& g) {
  ++evaluations_;
  GaitMetrics m;
  const GaitProblem& p = problem_;
  if (p.model == Model::CYCLE_AVERAGED) {
    const rft::Waveform w{g.amplitude_ratio, g.periods, p.body_length_m, p.body_height_m};
    const rft::Result r = rft::Solve(law_, w, CycleOpts(p, g));
    m.ok = r.IsUsable();
    m.message = r.message;
    m.speed_per_cycle = r.speed_per_cycle;
    m.wave_efficiency = r.wave_efficiency;
    m.wavelength_m = r.wavelength_m;
    // No recoil: every point moves on y = A sin(...), the band is ±A.
    m.max_lateral_excursion_m = r.amplitude_m;
    return m;
  }
  const bool need_band =
      std::any_of(p.constraints.begin(), p.constraints.end(), [](const GaitConstraint& c) {
        return c.kind == ConstraintKind::MAX_LATERAL_EXCURSION;
      }) || full_metrics_;
  const kinematics::BodyShape shape(ShapeOptions(p, g));
  const rft::SwimOptions so = SwimOpts(p, g, need_band);
  const rft::SwimResult r = rft::Swim(*impl_->table, shape, so, &impl_->ws);
  m.ok = r.IsUsable();
  m.message = r.message;
  m.speed_per_cycle = r.speed_per_cycle;
  m.wave_efficiency = r.wave_efficiency;
  m.mean_speed_m_s = r.mean_speed_m_s;
  m.actuator_power_W = r.actuator_power_W;
  m.cost_of_transport_J_per_m = r.cost_of_transport_J_per_m;
  m.speed_per_power_m_per_J =
      r.actuator_power_W > 0 ? r.mean_speed_m_s / r.actuator_power_W : std::nan("");
  // The solver samples the joint angles at its steps; the constraint uses a
  // finer sampling of the shape, independent of steps_per_cycle.
  const bool need_angle =
      std::any_of(p.constraints.begin(), p.constraints.end(), [](const GaitConstraint& c) {
        return c.kind == ConstraintKind::MAX_JOINT_ANGLE;
      }) || full_metrics_;
  m.max_joint_angle_rad = need_angle ? shape.MaxJointAngle(kJointAngleSamples)
                                     : r.max_joint_angle_deg * kPi / 180;
  double rms = 0;
  for (std::size_t j = 0; j < r.joint_torque_rms_Nm.size(); ++j)
    if (r.joint_driven[j]) rms = std::max(rms, r.joint_torque_rms_Nm[j]);
  m.max_rms_torque_Nm = rms;
  m.max_peak_torque_Nm = r.peak_joint_torque_Nm;
  m.yaw_amplitude_deg = r.yaw_amplitude_deg;
  m.wavelength_m = r.wavelength_m;
  if (full_metrics_) m.warnings = rft::SwimWarnings(r, shape, so);
  if (need_band && !r.history.empty()) {
    // Half-width of the band swept by every joint of the body across the
    // travel direction over the (last, here only) cycle.
    const int S = p.steps_per_cycle;
    const std::size_t first = r.history.size() - static_cast<std::size_t>(S);
    double hsum = 0;
    for (std::size_t k = first; k < r.history.size(); ++k) hsum += r.history[k].heading_rad;
    const double dir = hsum / S + r.travel_direction_deg * kPi / 180;
    const double dx = std::cos(dir), dy = std::sin(dir);
    shape.Prepare(&impl_->state);
    double lo = 1e300, hi = -1e300;
    for (std::size_t k = first; k < r.history.size(); ++k) {
      const rft::SwimStep& s = r.history[k];
      shape.Evaluate(static_cast<double>(k - first) / S, &impl_->state);
      const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad);
      for (std::size_t j = 0; j < impl_->state.joint_x.size(); ++j) {
        const double bx = impl_->state.joint_x[j], by = impl_->state.joint_y[j];
        const double px = s.x_m + c * bx - sn * by, py = s.y_m + sn * bx + c * by;
        const double lat = -px * dy + py * dx;
        lo = std::min(lo, lat);
        hi = std::max(hi, lat);
      }
    }
    m.max_lateral_excursion_m = 0.5 * (hi - lo);
  }
  return m;
}

Problem MakeProblem(const GaitProblem& gp, GaitEvaluator* ev) {
  Problem p;
  p.sense = ObjectiveSense(gp.objective);
  p.objective_name = ObjectiveQuantity(gp.objective);
  for (const auto& b : gp.variables) {
    p.variable_names.push_back(Name(b.variable));
    p.lower.push_back(b.lower);
    p.upper.push_back(b.upper);
  }
  for (const auto& c : gp.constraints) {
    p.constraint_names.push_back(Name(c.kind));
    p.constraint_limits.push_back(c.limit);
  }
  p.evaluate = [gp, ev](const std::vector<double>& x, Evaluation* e) {
    GaitPoint g = gp.fixed;
    int seg_index = -1;
    for (std::size_t i = 0; i < x.size(); ++i) {
      g.Set(gp.variables[i].variable, x[i]);
      if (gp.variables[i].variable == Variable::SEGMENTS) seg_index = static_cast<int>(i);
    }
    auto fill = [&](const GaitMetrics& m, double w, bool first) {
      const double f = m.Objective(gp.objective);
      e->objective = first ? w * f : e->objective + w * f;
      for (std::size_t i = 0; i < gp.constraints.size(); ++i) {
        const double v = m.Constraint(gp.constraints[i].kind);
        e->constraints[i] = first ? w * v : e->constraints[i] + w * v;
      }
      e->ok = first ? m.ok : (e->ok && m.ok);
    };
    if (seg_index >= 0) {
      // Linear interpolation between the neighbouring integers N.
      const double n0 = std::floor(g.segments), t = g.segments - n0;
      g.segments = n0;
      fill(ev->Evaluate(g), 1 - t, true);
      if (t > 0) {
        g.segments = n0 + 1;
        fill(ev->Evaluate(g), t, false);
      }
    } else {
      fill(ev->Evaluate(g), 1.0, true);
    }
  };
  return p;
}

GaitResult OptimizeGait(const forcelaw::ForceLaw& law, const GaitProblem& problem,
                        const Options& options) {
  std::string err;
  if (!options.IsValid(&err)) throw Error(err);
  GaitEvaluator ev(law, problem);  // validates the problem
  GaitResult out;
  out.result = Optimize(MakeProblem(problem, &ev), options);
  Result& res = out.result;
  GaitPoint best = problem.fixed;
  for (std::size_t i = 0; i < res.x.size(); ++i) best.Set(problem.variables[i].variable, res.x[i]);

  int seg = -1;
  for (std::size_t i = 0; i < problem.variables.size(); ++i)
    if (problem.variables[i].variable == Variable::SEGMENTS) seg = static_cast<int>(i);
  if (seg >= 0) {
    const VariableBound& sb = problem.variables[static_cast<std::size_t>(seg)];
    const double n_star = res.x[static_cast<std::size_t>(seg)];
    const int lo = static_cast<int>(std::ceil(sb.lower)), hi = static_cast<int>(std::floor(sb.upper));
    const int centre = static_cast<int>(std::lround(n_star));
    const double sgn = ObjectiveSense(problem.objective) == Sense::MINIMIZE ? 1.0 : -1.0;
    bool found = false;
    Result best_sub;
    int best_n = 0;
    for (int n = std::max(lo, centre - problem.segment_radius);
         n <= std::min(hi, centre + problem.segment_radius); ++n) {
      GaitProblem sub = problem;
      sub.variables.erase(sub.variables.begin() + seg);
      sub.fixed = best;
      sub.fixed.segments = n;
      SegmentTrial trial;
      trial.segments = n;
      Result r;
      if (sub.variables.empty()) {
        // Nothing left to polish: one evaluation of the model at N = n.
        const GaitMetrics m = ev.Evaluate(sub.fixed);
        r.status = m.ok ? Status::CONVERGED : Status::FAILURE;
        r.message = "evaluated at segments = " + std::to_string(n);
        r.objective = m.Objective(problem.objective);
        r.evaluations = r.local_evaluations = 1;
        bool feasible = m.ok && std::isfinite(r.objective);
        for (const auto& c : problem.constraints) {
          ConstraintReport cr;
          cr.name = Name(c.kind);
          cr.limit = c.limit;
          cr.value = m.Constraint(c.kind);
          const double rel = (cr.value - cr.limit) / cr.limit;
          cr.satisfied = rel <= options.feasibility_tol;
          cr.active = std::fabs(rel) <= options.active_tol;
          feasible = feasible && cr.satisfied;
          r.constraints.push_back(cr);
        }
        trial.feasible = feasible;
      } else {
        Options lo_opt = options;
        lo_opt.global_algorithm = GlobalAlgorithm::NONE;
        GaitEvaluator sub_ev(law, sub);
        Problem sp = MakeProblem(sub, &sub_ev);
        for (const auto& b : sub.variables) sp.start.push_back(best.Get(b.variable));
        try {
          r = Optimize(sp, lo_opt);
          trial.feasible = true;
        } catch (const Error&) {
          trial.feasible = false;  // no feasible gait at this N
        }
      }
      trial.objective = r.objective;
      out.segment_trials.push_back(trial);
      res.evaluations += r.evaluations;
      if (trial.feasible && std::isfinite(r.objective) &&
          (!found || sgn * r.objective < sgn * best_sub.objective)) {
        found = true;
        best_sub = r;
        best_n = n;
      }
    }
    if (!found)
      throw Error("infeasible constraints: no integer segments within " +
                  std::to_string(problem.segment_radius) + " of the continuous optimum " +
                  FormatNumber(n_star) + " satisfies them");
    // The integer optimum replaces the continuous one.
    GaitPoint g = best;
    g.segments = best_n;
    std::size_t k = 0;
    for (std::size_t i = 0; i < problem.variables.size(); ++i) {
      if (static_cast<int>(i) == seg) continue;
      g.Set(problem.variables[i].variable, best_sub.x[k++]);
    }
    best = g;
    for (std::size_t i = 0; i < problem.variables.size(); ++i)
      res.x[i] = best.Get(problem.variables[i].variable);
    res.objective = best_sub.objective;
    res.constraints = best_sub.constraints;
    res.local_evaluations += best_sub.evaluations;
    res.status = best_sub.status;
    res.message = best_sub.message + " (segments = " + std::to_string(best_n) +
                  ", best of the integers around the continuous optimum " +
                  FormatNumber(n_star) + ")";
    res.path.push_back({res.evaluations, Phase::INTEGER, res.x, res.objective});
  }
  out.optimum = best;
  ev.SetFullMetrics(true);
  out.metrics = ev.Evaluate(best);
  return out;
}

void SetSwimmer(const rft::SwimmerOptions& swimmer, const rft::TimeResolvedSettings& body,
                const forcelaw::BodyDefaults& set_body, GaitProblem* p) {
  p->head = swimmer.head;
  p->body_force = swimmer.body_force;
  p->body_length_m = swimmer.BodyLength(set_body);
  p->body_height_m = swimmer.BodyHeight(set_body);
  p->fixed.amplitude_ratio = swimmer.amplitude_ratio;
  p->fixed.periods = swimmer.periods;
  p->fixed.head_scale = swimmer.head_scale;
  p->body = body.body;
  p->fixed.segments = rft::Segments(body);
  p->elements = body.elements;
  p->robot_elements = body.robot_elements;
  p->steps_per_cycle = body.steps_per_cycle;
  p->frequency_hz = body.frequency_hz;
}

}  // namespace grft::optimize
