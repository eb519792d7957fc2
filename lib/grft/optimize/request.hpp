// A gait optimization as a user asks for it (grft optimize's flags, the
// Python module's grft.optimize keywords): the objective, the decision
// variables with their bounds as text, the constraints in the units of their
// names, the model, the swimmer and the NLopt budgets, declared once
// (core/schema.hpp), and the one function that turns it into a GaitProblem
// and optimizer Options. The command and the module are both thin clients
// of PrepareGait, so they run the same optimization.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/optimize/gait.hpp"
#include "grft/optimize/optimize.hpp"
#include "grft/rft/swimmer.hpp"

namespace grft::optimize {

/// The constraint names of a request: the SI kinds in the units the names
/// carry (degrees for the joint angle).
inline constexpr EnumTable<ConstraintKind, 4> kConstraintRequestNames{
    {{{ConstraintKind::MAX_JOINT_ANGLE, "max_joint_angle_deg"},
      {ConstraintKind::MAX_RMS_TORQUE, "max_rms_torque_Nm"},
      {ConstraintKind::MAX_PEAK_TORQUE, "max_peak_torque_Nm"},
      {ConstraintKind::MAX_LATERAL_EXCURSION, "max_lateral_excursion_m"}}}};

/// The default search range of a variable (grft optimize --bounds).
void DefaultBounds(Variable v, kinematics::BodyKind body, int robot_elements, double* lo, double* hi);
/// "NAME=LO:HI,... (defaults amplitude_ratio=0.05:0.6, ...)" for docs.
const std::string& DefaultBoundsText();

struct GaitRequest {
  Objective objective = Objective::SPEED;
  std::string vars = "amplitude_ratio";  ///< comma-separated Variable names
  std::string bounds;                    ///< NAME=LO:HI,...; absent names: DefaultBounds
  /// NAME=LIMIT items (kConstraintRequestNames), each may be comma-separated.
  std::vector<std::string> constraints;
  Model model = Model::CYCLE_AVERAGED;
  rft::SwimmerOptions swimmer;
  rft::TimeResolvedSettings body;
  GlobalAlgorithm global = GlobalAlgorithm::DIRECT_L;
  LocalAlgorithm local = LocalAlgorithm::AUTO;
  std::optional<double> max_evaluations;  ///< absent: 60 per variable
  int local_max_evaluations = 300;
  std::uint64_t seed = 1;

  GaitRequest() {
    // An optimization runs the time-resolved model hundreds of times: fewer
    // force points and steps than grft swim (docs/cli.md, "Swimmer flags").
    body.elements = 40;
    body.steps_per_cycle = 40;
  }

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("objective", objective, schema::Doc("what to optimize"));
    a.Visit("vars", vars, schema::Doc(VarsDoc()));
    a.Visit("bounds", bounds, schema::Doc(DefaultBoundsText()));
    a.Visit("model", model, schema::Doc("RFT model"));
    swimmer.Describe(a);
    body.Describe(a);
    a.Visit("global", global, schema::Doc("global phase (NLopt)"));
    a.Visit("local", local, schema::Doc("local polish (NLopt; auto: BOBYQA, COBYLA with constraints)"));
    a.Visit("max_evaluations", max_evaluations,
            schema::Doc("global evaluation budget").Range(1, 1e7).DefaultDoc("60 per variable"));
    a.Visit("local_max_evaluations", local_max_evaluations, schema::Doc("local budget").Range(1, 1e7));
    a.Visit("seed", seed, schema::Doc("seed for crs2/mlsl"));
  }
  static const std::string& VarsDoc();
};

/// A constraint as requested (name and limit in the name's unit) and as
/// given to the optimizer (SI).
struct RequestedConstraint {
  std::string name;
  double limit = 0;
  GaitConstraint constraint;
  /// An SI value of this constraint's quantity in the name's unit.
  double ToRequestUnits(double si) const;
};

struct PreparedGait {
  GaitProblem problem;
  Options options;
  std::vector<RequestedConstraint> constraints;
};

/// Parses and checks a request against a parameter set (its body supplies L
/// and h where the swimmer leaves them open). @throws grft::Error naming the
/// keyword (`field_prefix` + name: "--" for the command's flags, "" for
/// Python) and the allowed values.
PreparedGait PrepareGait(const GaitRequest& request, const forcelaw::ParameterSet& set,
                         const std::string& field_prefix = "--");

}  // namespace grft::optimize
