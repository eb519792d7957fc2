#include "grft/optimize/request.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::optimize {

namespace {

double ParseNumber(const std::string& s, const std::string& what) {
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw Error(what + ": '" + s + "' is not a number");
  return v;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

RequestedConstraint ParseConstraint(const std::string& spec, const std::string& field) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw Error(field + " '" + spec + "': expected NAME=VALUE, e.g. max_joint_angle_deg=60");
  const std::string name = spec.substr(0, eq);
  const double v = ParseNumber(spec.substr(eq + 1), field + " " + name);
  RequestedConstraint c{name, v, {kConstraintRequestNames.Parse(name, field), v}};
  if (c.constraint.kind == ConstraintKind::MAX_JOINT_ANGLE) c.constraint.limit = v * kPi / 180;
  if (!(v > 0))
    throw Error(field + " " + name + "=" + FormatNumber(v) + " is infeasible: the limit must be > 0");
  return c;
}

}  // namespace

void DefaultBounds(Variable v, kinematics::BodyKind body, int robot_elements, double* lo, double* hi) {
  switch (v) {
    case Variable::AMPLITUDE_RATIO: *lo = 0.05; *hi = 0.6; return;
    case Variable::PERIODS: *lo = 0.5; *hi = 2.0; return;
    case Variable::BETA0: *lo = 0.05; *hi = 1.0; return;
    case Variable::SEGMENTS:
      *lo = body == kinematics::BodyKind::ROBOT_EQ32 ? 1 : 2;
      *hi = body == kinematics::BodyKind::ROBOT_EQ32 ? std::min(24, robot_elements - 1) : 16;
      return;
    case Variable::HEAD_SCALE: *lo = 0.0; *hi = 1.0; return;
  }
}

const std::string& DefaultBoundsText() {
  static const std::string text = [] {
    std::string t;
    for (const auto& row : kVariableNames.rows) {
      double lo = 0, hi = 0;
      DefaultBounds(row.value, kinematics::BodyKind::SINUSOID, 49, &lo, &hi);
      t += (t.empty() ? "" : ", ") + std::string(row.name) + "=" + FormatNumber(lo) + ":" + FormatNumber(hi);
    }
    double lo = 0, hi = 0;
    DefaultBounds(Variable::SEGMENTS, kinematics::BodyKind::ROBOT_EQ32, 49, &lo, &hi);
    return "NAME=LO:HI,... (defaults " + t + "; robot segments=" + FormatNumber(lo) + ":" +
           FormatNumber(hi) + ")";
  }();
  return text;
}

const std::string& GaitRequest::VarsDoc() {
  static const std::string text =
      "decision variables, comma-separated: " + EnumAllowed<Variable>() + " (beta0 in rad)";
  return text;
}

double RequestedConstraint::ToRequestUnits(double si) const {
  return constraint.kind == ConstraintKind::MAX_JOINT_ANGLE ? RadToDeg(si) : si;
}

PreparedGait PrepareGait(const GaitRequest& f, const forcelaw::ParameterSet& set, const std::string& pre) {
  PreparedGait out;
  GaitProblem& p = out.problem;
  p.model = f.model;
  p.objective = f.objective;
  const auto names = Split(f.vars, ',');
  if (names.empty()) throw Error(pre + "vars: give at least one of " + EnumAllowed<Variable>());
  std::map<std::string, std::pair<double, double>> given;
  for (const std::string& item : Split(f.bounds, ',')) {
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw Error(pre + "bounds '" + item + "': expected NAME=LO:HI, e.g. amplitude_ratio=0.05:0.6");
    const std::string name = item.substr(0, eq);
    ParseEnum<Variable>(name, pre + "bounds");  // names the allowed values
    given[name] = {ParseNumber(item.substr(eq + 1, colon - eq - 1), pre + "bounds " + name),
                   ParseNumber(item.substr(colon + 1), pre + "bounds " + name)};
  }
  for (const std::string& n : names) {
    VariableBound b;
    b.variable = ParseEnum<Variable>(n, pre + "vars");
    DefaultBounds(b.variable, f.body.body, f.body.robot_elements, &b.lower, &b.upper);
    if (auto it = given.find(n); it != given.end()) {
      b.lower = it->second.first;
      b.upper = it->second.second;
      given.erase(it);
    }
    p.variables.push_back(b);
  }
  if (!given.empty())
    throw Error(pre + "bounds " + given.begin()->first + ": not among " + pre + "vars " + f.vars);
  for (const std::string& spec : f.constraints)
    for (const std::string& item : Split(spec, ',')) {
      out.constraints.push_back(ParseConstraint(item, pre + "constraint"));
      p.constraints.push_back(out.constraints.back().constraint);
    }
  if (f.max_evaluations && *f.max_evaluations != std::floor(*f.max_evaluations))
    throw Error(pre + "max-evaluations = " + FormatNumber(*f.max_evaluations) + " is not an integer");
  SetSwimmer(f.swimmer, f.body, set.body, &p);
  std::string err;
  if (!p.IsValid(&err)) throw Error(err);
  Options& o = out.options;
  o.global_algorithm = f.global;
  o.local_algorithm = f.local;
  o.global_max_evaluations = f.max_evaluations ? static_cast<int>(*f.max_evaluations)
                                               : static_cast<int>(60 * p.variables.size());
  o.local_max_evaluations = f.local_max_evaluations;
  if (p.model == Model::TIME_RESOLVED) o.local_xtol = 1e-5;
  o.seed = f.seed;
  if (!o.IsValid(&err)) throw Error(err);
  return out;
}

}  // namespace grft::optimize
