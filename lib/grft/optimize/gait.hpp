// Gait optimization: the best waveform for a medium (a parameter set) and a
// body, from either RFT model, under a robot's constraints
// (docs/optimize.md).
//
// Objectives (Result::objective in natural units and sign):
//   SPEED              speed per cycle v_x/(fL) = ηλ/L [body lengths/cycle], Eq. 14 (max)
//   EFFICIENCY         wave efficiency η = v_x/v_w (max)
//   SPEED_PER_POWER    mean speed / mean actuator power [m/J] (max; time-resolved)
//   COST_OF_TRANSPORT  mean actuator power / mean speed [J/m], Sec. 3.4.8 (min;
//                      time-resolved)
// SPEED_PER_POWER is 1/COST_OF_TRANSPORT, so both have the same optimum; it is
// offered because it stays bounded where the swimmer barely moves (CoT → ∞
// as A/λ → 0), which gives the global phase a better-behaved landscape.
//
// Decision variables (any subset; the others keep GaitPoint's fixed values):
//   amplitude_ratio  A/λ of the wave (both models)
//   periods          ξ, wavelengths along the body (time-resolved only: in the
//                    cycle-averaged model thrust, drag and head force of a body
//                    of fixed length do not depend on ξ at fixed A/λ, so η does
//                    not either and speed per cycle ∝ 1/ξ is always best at the
//                    smallest ξ allowed)
//   beta0            β₀ of Eq. 32 [rad] (time-resolved robot; replaces A/λ)
//   segments         N (time-resolved segmented body, Eq. 31; not the robot,
//                    whose N − 1 must divide its actuators). Integer: the continuous phases use the
//                    linear interpolation of the model between the two nearest
//                    integers; then every integer within segment_radius of the
//                    continuous optimum is polished (other variables) and the
//                    best feasible one is kept.
//   head_scale       factor on the head-cap force (head FLAT only)
// The body length L is always fixed.
//
// Constraints (g <= limit, SI):
//   MAX_JOINT_ANGLE        largest |β| of any joint over a cycle [rad], from
//                          128 instants (BodyShape::MaxJointAngle) (servo
//                          range; time-resolved segmented or robot body)
//   MAX_RMS_TORQUE         largest RMS joint torque along the body [N m] (time-resolved)
//   MAX_PEAK_TORQUE        largest |joint torque| over a cycle [N m] (time-resolved)
//   MAX_LATERAL_EXCURSION  half-width of the band the body sweeps across its
//                          travel direction over a cycle [m] (a container of
//                          width W needs 2·excursion + body width <= W). Cycle-
//                          averaged: the amplitude A (no recoil); time-resolved:
//                          from the lab positions of every joint.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "grft/forcelaw/force_law.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/optimize/optimize.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/swimmer.hpp"
#include "grft/rft/time_resolved.hpp"

namespace grft::optimize {

enum class Model { CYCLE_AVERAGED, TIME_RESOLVED };
inline constexpr EnumTable<Model, 2> kModelNames{
    {{{Model::CYCLE_AVERAGED, "cycle-averaged"}, {Model::TIME_RESOLVED, "time-resolved"}}}};
constexpr const auto& EnumNames(Model) { return kModelNames; }

enum class Objective { SPEED, EFFICIENCY, SPEED_PER_POWER, COST_OF_TRANSPORT };
inline constexpr EnumTable<Objective, 4> kObjectiveNames{
    {{{Objective::SPEED, "speed"},
      {Objective::EFFICIENCY, "efficiency"},
      {Objective::SPEED_PER_POWER, "speed-per-power"},
      {Objective::COST_OF_TRANSPORT, "cost-of-transport"}}}};
constexpr const auto& EnumNames(Objective) { return kObjectiveNames; }
/// The JSON/report name of each objective's quantity.
inline constexpr EnumTable<Objective, 4> kObjectiveQuantities{
    {{{Objective::SPEED, "speed_per_cycle"},
      {Objective::EFFICIENCY, "wave_efficiency"},
      {Objective::SPEED_PER_POWER, "speed_per_power_m_per_J"},
      {Objective::COST_OF_TRANSPORT, "cost_of_transport_J_per_m"}}}};
inline std::string ObjectiveQuantity(Objective o) { return std::string(kObjectiveQuantities.Name(o)); }
Sense ObjectiveSense(Objective o);

/// Named as the GaitPoint fields they set (the CLI's --vars, --bounds).
enum class Variable { AMPLITUDE_RATIO, PERIODS, BETA0, SEGMENTS, HEAD_SCALE };
inline constexpr EnumTable<Variable, 5> kVariableNames{{{{Variable::AMPLITUDE_RATIO, "amplitude_ratio"},
                                                        {Variable::PERIODS, "periods"},
                                                        {Variable::BETA0, "beta0"},
                                                        {Variable::SEGMENTS, "segments"},
                                                        {Variable::HEAD_SCALE, "head_scale"}}}};
constexpr const auto& EnumNames(Variable) { return kVariableNames; }

/// Named with their SI unit (the CLI's --constraint names differ where the
/// unit does: max_joint_angle_deg).
enum class ConstraintKind { MAX_JOINT_ANGLE, MAX_RMS_TORQUE, MAX_PEAK_TORQUE, MAX_LATERAL_EXCURSION };
inline constexpr EnumTable<ConstraintKind, 4> kConstraintKindNames{
    {{{ConstraintKind::MAX_JOINT_ANGLE, "max_joint_angle_rad"},
      {ConstraintKind::MAX_RMS_TORQUE, "max_rms_torque_Nm"},
      {ConstraintKind::MAX_PEAK_TORQUE, "max_peak_torque_Nm"},
      {ConstraintKind::MAX_LATERAL_EXCURSION, "max_lateral_excursion_m"}}}};
constexpr const auto& EnumNames(ConstraintKind) { return kConstraintKindNames; }

struct VariableBound {
  Variable variable = Variable::AMPLITUDE_RATIO;
  double lower = 0, upper = 0;
};

struct GaitConstraint {
  ConstraintKind kind = ConstraintKind::MAX_JOINT_ANGLE;
  double limit = 0;  ///< SI (rad, N m, m), > 0
};

/// Values of all the variables; those not optimized stay fixed.
struct GaitPoint {
  double amplitude_ratio = 0.2;
  double periods = 1.0;
  double beta0_rad = std::numeric_limits<double>::quiet_NaN();  ///< NaN: from amplitude_ratio
  double segments = 7;  ///< an integer except inside the continuous phases
  double head_scale = 1.0;

  double Get(Variable v) const;
  void Set(Variable v, double value);
};

struct GaitProblem {
  Model model = Model::CYCLE_AVERAGED;
  Objective objective = Objective::SPEED;
  std::vector<VariableBound> variables;
  std::vector<GaitConstraint> constraints;
  GaitPoint fixed;
  rft::HeadModel head = rft::HeadModel::NONE;  ///< any; time-resolved: NONE, FLAT, CYLINDER
  double body_length_m = 0.12;   ///< L (fixed)
  double body_height_m = 0.016;  ///< h
  /// The body-force scale of both models (rft::BodyForceScale, docs/models.md).
  rft::BodyForceScale body_force;
  // Cycle-averaged model.
  double rel_tol = 1e-12;    ///< η root tolerance (tight: the optimizer differences f)
  int points_per_panel = 14;
  // Time-resolved model (small defaults: an evaluation is ~1 ms).
  kinematics::BodyKind body = kinematics::BodyKind::SINUSOID;
  int elements = 40;
  int robot_elements = 49;
  int steps_per_cycle = 40;
  double frequency_hz = 1.0;
  /// Integers tried on each side of the continuous optimum of N, in [0, 100].
  int segment_radius = 2;

  /// Names the field and value; also rejects variables, objectives and
  /// constraints the chosen model or body cannot evaluate.
  bool IsValid(std::string* error) const;
};

/// Everything the models say about one gait (NaN where the model is silent).
struct GaitMetrics {
  bool ok = false;
  std::string message;
  double speed_per_cycle = std::numeric_limits<double>::quiet_NaN();
  double wave_efficiency = std::numeric_limits<double>::quiet_NaN();
  double mean_speed_m_s = std::numeric_limits<double>::quiet_NaN();
  double actuator_power_W = std::numeric_limits<double>::quiet_NaN();
  double cost_of_transport_J_per_m = std::numeric_limits<double>::quiet_NaN();
  double speed_per_power_m_per_J = std::numeric_limits<double>::quiet_NaN();
  double max_joint_angle_rad = std::numeric_limits<double>::quiet_NaN();
  double max_rms_torque_Nm = std::numeric_limits<double>::quiet_NaN();
  double max_peak_torque_Nm = std::numeric_limits<double>::quiet_NaN();
  double max_lateral_excursion_m = std::numeric_limits<double>::quiet_NaN();
  double yaw_amplitude_deg = std::numeric_limits<double>::quiet_NaN();
  double wavelength_m = std::numeric_limits<double>::quiet_NaN();
  /// Time-resolved, full metrics only (the reported optimum): outputs no
  /// physical swimmer has, one line each with its likely cause
  /// (rft::SwimWarnings: under-resolved body, eta > 1 or < 0, negative
  /// power, power per body mass).
  std::vector<std::string> warnings;

  double Objective(optimize::Objective o) const;
  double Constraint(ConstraintKind c) const;
};

/// Evaluates gaits of one problem; tabulates the law once. Not thread-safe
/// (owns a workspace); make one per thread.
class GaitEvaluator {
 public:
  /// @throws grft::Error if the problem is invalid or the law lacks a head
  /// cap with head FLAT.
  GaitEvaluator(const forcelaw::ForceLaw& law, const GaitProblem& problem);
  ~GaitEvaluator();
  GaitEvaluator(const GaitEvaluator&) = delete;
  GaitEvaluator& operator=(const GaitEvaluator&) = delete;

  /// The model at an integer N (point.segments is rounded). Never throws
  /// for a failed solve (ok = false), but grft::Error for a point outside
  /// the model's ranges.
  GaitMetrics Evaluate(const GaitPoint& point);
  const GaitProblem& problem() const { return problem_; }
  int model_evaluations() const { return evaluations_; }
  /// Compute every metric on each evaluation (the lateral band needs the
  /// time history, which is otherwise only recorded for that constraint).
  void SetFullMetrics(bool on) { full_metrics_ = on; }

 private:
  struct Impl;
  GaitProblem problem_;
  forcelaw::ForceLaw law_;
  std::unique_ptr<Impl> impl_;
  int evaluations_ = 0;
  bool full_metrics_ = false;
};

/// One integer N tried after the continuous phases.
struct SegmentTrial {
  int segments = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool feasible = false;
};

struct GaitResult {
  Result result;      ///< x under the variable names, objective, status, path, constraints
  GaitPoint optimum;  ///< all variables at the optimum (segments an integer)
  GaitMetrics metrics;
  std::vector<SegmentTrial> segment_trials;  ///< empty unless segments is a variable
  std::string BriefReport() const { return result.BriefReport(); }
};

/// The generic problem (Optimize's input) for a gait problem; the evaluator
/// must outlive it. Constraint values are in SI, named by
/// EnumName(ConstraintKind).
Problem MakeProblem(const GaitProblem& problem, GaitEvaluator* evaluator);

/// Global-then-local optimization of the gait, with the integer enumeration
/// of N when it is a variable.
/// @throws grft::Error for invalid input or infeasible constraints.
GaitResult OptimizeGait(const forcelaw::ForceLaw& law, const GaitProblem& problem,
                        const Options& options);

/// Allowed range of a variable for a problem (its model and body).
void VariableRange(const GaitProblem& problem, Variable v, double* lo, double* hi);

/// Sets a problem's swimmer from the shared declaration (rft/swimmer.hpp):
/// head, body force and size, the fixed A/λ, ξ, head scale and N, and the
/// time-resolved body and discretisation; L and h from `set_body` where the
/// swimmer leaves them open. @throws grft::Error as rft::Segments.
void SetSwimmer(const rft::SwimmerOptions& swimmer, const rft::TimeResolvedSettings& body,
                const forcelaw::BodyDefaults& set_body, GaitProblem* problem);

}  // namespace grft::optimize
