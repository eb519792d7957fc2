// grft optimize: global-then-local gait optimization over A/λ, ξ, β₀, N and
// the head scale, from either RFT model (lib/grft/optimize/gait.hpp).
#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/optimize/gait.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
namespace opt = grft::optimize;

// The --constraint names: the SI kinds in the CLI's units (degrees for the
// joint angle).
inline constexpr EnumTable<opt::ConstraintKind, 4> kCliConstraintNames{
    {{{opt::ConstraintKind::MAX_JOINT_ANGLE, "max_joint_angle_deg"},
      {opt::ConstraintKind::MAX_RMS_TORQUE, "max_rms_torque_Nm"},
      {opt::ConstraintKind::MAX_PEAK_TORQUE, "max_peak_torque_Nm"},
      {opt::ConstraintKind::MAX_LATERAL_EXCURSION, "max_lateral_excursion_m"}}}};

void DefaultBounds(opt::Variable v, kinematics::BodyKind body, int robot_elements, double* lo,
                   double* hi);

// "amplitude_ratio=0.05:0.6, periods=0.5:2, ..." from DefaultBounds.
const std::string& DefaultBoundsText() {
  static const std::string text = [] {
    std::string t;
    for (const auto& row : opt::kVariableNames.rows) {
      double lo = 0, hi = 0;
      DefaultBounds(row.value, kinematics::BodyKind::SINUSOID, 49, &lo, &hi);
      t += (t.empty() ? "" : ", ") + std::string(row.name) + "=" + FormatNumber(lo) + ":" + FormatNumber(hi);
    }
    double lo = 0, hi = 0;
    DefaultBounds(opt::Variable::SEGMENTS, kinematics::BodyKind::ROBOT_EQ32, 49, &lo, &hi);
    return "NAME=LO:HI,... (defaults " + t + "; robot segments=" + FormatNumber(lo) + ":" +
           FormatNumber(hi) + ")";
  }();
  return text;
}

const std::string& VarsDoc() {
  static const std::string text =
      "decision variables, comma-separated: " + EnumAllowed<opt::Variable>() + " (beta0 in rad)";
  return text;
}

struct OptimizeFlags {
  std::string law;
  opt::Objective objective = opt::Objective::SPEED;
  std::string vars = "amplitude_ratio";
  std::string bounds;
  std::vector<std::string> constraints;  // --constraint, repeatable (not a declared field)
  opt::Model model = opt::Model::CYCLE_AVERAGED;
  rft::SwimmerOptions swimmer;
  rft::TimeResolvedSettings body;
  opt::GlobalAlgorithm global = opt::GlobalAlgorithm::DIRECT_L;
  opt::LocalAlgorithm local = opt::LocalAlgorithm::AUTO;
  std::optional<double> max_evaluations;
  int local_max_evaluations = 300;
  std::uint64_t seed = 1;
  bool json = false;
  std::string plot;
  std::string plot_grid = "";
  std::string landscape_csv;

  OptimizeFlags() {
    // An optimization runs the time-resolved model hundreds of times: fewer
    // force points and steps than grft swim (docs/cli.md, "Swimmer flags").
    body.elements = 40;
    body.steps_per_cycle = 40;
  }

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("law", law, kLawSpec);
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
};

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

// Default search ranges per variable.
void DefaultBounds(opt::Variable v, kinematics::BodyKind body, int robot_elements, double* lo,
                   double* hi) {
  switch (v) {
    case opt::Variable::AMPLITUDE_RATIO: *lo = 0.05; *hi = 0.6; return;
    case opt::Variable::PERIODS: *lo = 0.5; *hi = 2.0; return;
    case opt::Variable::BETA0: *lo = 0.05; *hi = 1.0; return;
    case opt::Variable::SEGMENTS:
      *lo = body == kinematics::BodyKind::ROBOT_EQ32 ? 1 : 2;
      *hi = body == kinematics::BodyKind::ROBOT_EQ32 ? std::min(24, robot_elements - 1) : 16;
      return;
    case opt::Variable::HEAD_SCALE: *lo = 0.0; *hi = 1.0; return;
  }
}

struct CliConstraint {
  std::string flag_name;  // as given, with its unit
  double flag_value;
  opt::GaitConstraint c;
};

CliConstraint ParseConstraint(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw Error("--constraint '" + spec + "': expected NAME=VALUE, e.g. max_joint_angle_deg=60");
  const std::string name = spec.substr(0, eq);
  const double v = ParseNumber(spec.substr(eq + 1), "--constraint " + name);
  CliConstraint c{name, v, {kCliConstraintNames.Parse(name, "--constraint"), v}};
  if (c.c.kind == opt::ConstraintKind::MAX_JOINT_ANGLE) c.c.limit = v * kPi / 180;
  if (!(v > 0))
    throw Error("--constraint " + name + "=" + FormatNumber(v) +
                " is infeasible: the limit must be > 0");
  return c;
}

std::string Fmt(double v, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

double ToCliUnits(const CliConstraint& c, double si) {
  return c.c.kind == opt::ConstraintKind::MAX_JOINT_ANGLE ? RadToDeg(si) : si;
}

void PlotLandscape(const std::string& path, const std::string& csv, const std::string& title,
                   const forcelaw::ForceLaw& law, const opt::GaitProblem& problem,
                   const opt::GaitResult& r, int nq, int nxi) {
  // The objective over A/λ (x) and ξ (y), the other variables at the optimum.
  double q0 = 0.05, q1 = 0.6, x0 = 0.5, x1 = 2.0;
  for (const auto& b : problem.variables) {
    if (b.variable == opt::Variable::AMPLITUDE_RATIO) q0 = b.lower, q1 = b.upper;
    if (b.variable == opt::Variable::PERIODS) x0 = b.lower, x1 = b.upper;
  }
  opt::GaitProblem grid = problem;
  grid.constraints.clear();
  grid.fixed.beta0_rad = std::nan("");
  grid.variables = {{opt::Variable::AMPLITUDE_RATIO, q0, q1}};
  if (problem.model == opt::Model::TIME_RESOLVED)
    grid.variables.push_back({opt::Variable::PERIODS, x0, x1});
  opt::GaitEvaluator ev(law, grid);
  ev.SetFullMetrics(!problem.constraints.empty());  // constraint quantities at every cell
  std::ostringstream d0, d1, d2, d3, table;
  d0.precision(8);
  table.precision(10);
  table << "# generator: grft optimize (landscape; other variables at the optimum)\n"
        << "amplitude_ratio,periods," << opt::ObjectiveQuantity(problem.objective) << "\n";
  for (int j = 0; j < nxi; ++j) {
    for (int i = 0; i < nq; ++i) {
      opt::GaitPoint g = r.optimum;
      g.beta0_rad = std::nan("");  // the A/lambda axis sets the amplitude
      g.amplitude_ratio = q0 + (q1 - q0) * i / (nq - 1);
      g.periods = x0 + (x1 - x0) * j / (nxi - 1);
      const opt::GaitMetrics m = ev.Evaluate(g);
      const double v = m.ok ? m.Objective(problem.objective) : std::nan("");
      bool feasible = true;
      for (const auto& c : problem.constraints)
        feasible = feasible && m.Constraint(c.kind) <= c.limit * (1 + 1e-6);
      if (!feasible) d3 << g.amplitude_ratio << ' ' << g.periods << "\n";
      d0 << g.amplitude_ratio << ' ' << g.periods << ' ' << (std::isfinite(v) ? Fmt(v, 8) : "NaN")
         << "\n";
      table << g.amplitude_ratio << ',' << g.periods << ',' << (std::isfinite(v) ? Fmt(v, 10) : "")
            << "\n";
    }
    d0 << "\n";
  }
  d1 << r.optimum.amplitude_ratio << ' ' << r.optimum.periods << "\n";
  d2 << 0.25 << ' ' << 1.0 << ' ' << 0.05 << "\n";
  const double dq = (q1 - q0) / (nq - 1) / 2, dx = (x1 - x0) / (nxi - 1) / 2;
  std::ostringstream gp;
  gp << "set title '" << title << "' noenhanced\n"
     << "set xlabel 'A/{/Symbol l}'\nset ylabel '{/Symbol x} (periods along the body)'\n"
     << "set cblabel '" << opt::ObjectiveQuantity(problem.objective) << "' noenhanced\n"
     << "set xrange [" << q0 - dq << ":" << q1 + dq << "]\nset yrange [" << x0 - dx << ":"
     << x1 + dx << "]\n"
     << "set palette rgbformulae 33,13,10\nset key outside bottom center horizontal\n"
     << "plot $d0 using 1:2:3 with image notitle, "
     << "$d2 using 1:2:3 with xerrorbars pt 6 ps 2 lw 2 lc rgb 'white' title 'animal: A/{/Symbol l} = 0.25 {/Symbol \\261} 0.05, {/Symbol x} = 1', "
     << "$d1 using 1:2 with points pt 3 ps 3 lw 3 lc rgb 'black' title 'optimum'";
  if (!d3.str().empty()) gp << ", $d3 using 1:2 with points pt 2 ps 1 lc rgb 'black' title 'violates a constraint'";
  gp << "\n";
  if (!csv.empty()) WriteFileAtomic(csv, table.str());
  if (!path.empty()) RunGnuplot(path, gp.str(), {d0.str(), d1.str(), d2.str(), d3.str().empty() ? "0 0\n" : d3.str()}, 900, 650);
}

void RunOptimize(const OptimizeFlags& f) {
  // Validate everything before computing.
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  int nq = 0, nxi = 0;
  opt::GaitProblem p;
  p.model = f.model;
  if (f.plot_grid.empty()) {
    nq = p.model == opt::Model::TIME_RESOLVED ? 23 : 56;
    nxi = p.model == opt::Model::TIME_RESOLVED ? 16 : 31;
  } else {
    const auto x = f.plot_grid.find('x');
    if (x == std::string::npos) throw Error("--plot-grid " + f.plot_grid + ": expected NQxNXI, e.g. 25x16");
    nq = static_cast<int>(ParseNumber(f.plot_grid.substr(0, x), "--plot-grid"));
    nxi = static_cast<int>(ParseNumber(f.plot_grid.substr(x + 1), "--plot-grid"));
    if (nq < 2 || nq > 1000 || nxi < 2 || nxi > 1000)
      throw Error("--plot-grid " + f.plot_grid + ": each count must be in [2, 1000]");
  }
  p.objective = f.objective;
  const auto names = Split(f.vars, ',');
  if (names.empty()) throw Error("--vars: give at least one of " + EnumAllowed<opt::Variable>());
  std::map<std::string, std::pair<double, double>> given;
  for (const std::string& item : Split(f.bounds, ',')) {
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw Error("--bounds '" + item + "': expected NAME=LO:HI, e.g. amplitude_ratio=0.05:0.6");
    const std::string name = item.substr(0, eq);
    ParseEnum<opt::Variable>(name, "--bounds");  // names the allowed values
    given[name] = {ParseNumber(item.substr(eq + 1, colon - eq - 1), "--bounds " + name),
                   ParseNumber(item.substr(colon + 1), "--bounds " + name)};
  }
  for (const std::string& n : names) {
    opt::VariableBound b;
    b.variable = ParseEnum<opt::Variable>(n, "--vars");
    DefaultBounds(b.variable, f.body.body, f.body.robot_elements, &b.lower, &b.upper);
    if (auto it = given.find(n); it != given.end()) {
      b.lower = it->second.first;
      b.upper = it->second.second;
      given.erase(it);
    }
    p.variables.push_back(b);
  }
  if (!given.empty())
    throw Error("--bounds " + given.begin()->first + ": not among --vars " + f.vars);
  std::vector<CliConstraint> cons;
  for (const std::string& spec : f.constraints)
    for (const std::string& item : Split(spec, ',')) {
      cons.push_back(ParseConstraint(item));
      p.constraints.push_back(cons.back().c);
    }
  if (f.max_evaluations && *f.max_evaluations != std::floor(*f.max_evaluations))
    throw Error("--max-evaluations = " + FormatNumber(*f.max_evaluations) + " is not an integer");
  const forcelaw::ParameterSet set = forcelaw::LoadParameterSet(f.law);
  CheckHeadCap(f.swimmer.head, set, f.law);
  opt::SetSwimmer(f.swimmer, f.body, set.body, &p);
  std::string err;
  if (!p.IsValid(&err)) throw Error(err);
  opt::Options o;
  o.global_algorithm = f.global;
  o.local_algorithm = f.local;
  o.global_max_evaluations = f.max_evaluations ? static_cast<int>(*f.max_evaluations)
                                               : static_cast<int>(60 * p.variables.size());
  o.local_max_evaluations = f.local_max_evaluations;
  if (p.model == opt::Model::TIME_RESOLVED) o.local_xtol = 1e-5;
  o.seed = f.seed;
  if (!o.IsValid(&err)) throw Error(err);
  const std::string model(EnumName(p.model)), objective(EnumName(p.objective)),
      head(EnumName(p.head)), body(EnumName(p.body));

  const opt::GaitResult r = opt::OptimizeGait(set.law, p, o);
  const opt::Result& res = r.result;

  if (!f.plot.empty() || !f.landscape_csv.empty()) {
    std::ostringstream t;
    t << set.name << ", " << model;
    if (p.model == opt::Model::TIME_RESOLVED) {
      t << ", " << body;
      if (p.body != kinematics::BodyKind::SINUSOID) t << " N = " << r.optimum.segments;
    }
    t << ", head " << head << ": " << objective;
    for (const auto& c : cons) t << ", " << c.flag_name << " <= " << Fmt(c.flag_value);
    PlotLandscape(f.plot, f.landscape_csv, t.str(), set.law, p, r, nq, nxi);
  }
  const std::string qty = opt::ObjectiveQuantity(p.objective);
  if (f.json) {
    nlohmann::json j;
    j["status"] = std::string(EnumName(res.status));
    j["message"] = res.message;
    j["law"] = f.law;
    j["model"] = model;
    j["objective"] = objective;
    j["objective_quantity"] = qty;
    j["objective_value"] = JsonNumber(res.objective);
    j["sense"] = std::string(EnumName(opt::ObjectiveSense(p.objective)));
    j["head"] = head;
    j["body"] = p.model == opt::Model::TIME_RESOLVED ? nlohmann::json(body) : nlohmann::json(nullptr);
    j["body_length_m"] = p.body_length_m;
    j["body_height_m"] = p.body_height_m;
    nlohmann::json vars = nlohmann::json::object(), bounds = nlohmann::json::object();
    for (std::size_t i = 0; i < res.x.size(); ++i) {
      j[res.variable_names[i]] = res.x[i];
      vars[res.variable_names[i]] = res.x[i];
      bounds[res.variable_names[i]] = {p.variables[i].lower, p.variables[i].upper};
    }
    j["variables"] = vars;
    j["bounds"] = bounds;
    j["gait"] = {{"amplitude_ratio", r.optimum.amplitude_ratio},
                 {"periods", r.optimum.periods},
                 {"head_scale", r.optimum.head_scale},
                 {"segments", p.model == opt::Model::TIME_RESOLVED && p.body != kinematics::BodyKind::SINUSOID
                                  ? nlohmann::json(r.optimum.segments)
                                  : nlohmann::json(nullptr)},
                 {"beta0_rad", JsonNumber(r.optimum.beta0_rad)}};
    const opt::GaitMetrics& m = r.metrics;
    j["metrics"] = {{"speed_per_cycle", JsonNumber(m.speed_per_cycle)},
                    {"wave_efficiency", JsonNumber(m.wave_efficiency)},
                    {"mean_speed_m_s", JsonNumber(m.mean_speed_m_s)},
                    {"actuator_power_W", JsonNumber(m.actuator_power_W)},
                    {"cost_of_transport_J_per_m", JsonNumber(m.cost_of_transport_J_per_m)},
                    {"speed_per_power_m_per_J", JsonNumber(m.speed_per_power_m_per_J)},
                    {"max_joint_angle_deg", JsonNumber(RadToDeg(m.max_joint_angle_rad))},
                    {"max_rms_torque_Nm", JsonNumber(m.max_rms_torque_Nm)},
                    {"max_peak_torque_Nm", JsonNumber(m.max_peak_torque_Nm)},
                    {"max_lateral_excursion_m", JsonNumber(m.max_lateral_excursion_m)},
                    {"yaw_amplitude_deg", JsonNumber(m.yaw_amplitude_deg)},
                    {"wavelength_m", JsonNumber(m.wavelength_m)}};
    j[qty] = JsonNumber(res.objective);
    nlohmann::json cj = nlohmann::json::array(), active = nlohmann::json::array();
    for (std::size_t i = 0; i < cons.size(); ++i) {
      const opt::ConstraintReport& c = res.constraints[i];
      cj.push_back({{"name", cons[i].flag_name},
                    {"limit", cons[i].flag_value},
                    {"value", JsonNumber(ToCliUnits(cons[i], c.value))},
                    {"active", c.active},
                    {"satisfied", c.satisfied}});
      if (c.active) active.push_back(cons[i].flag_name);
    }
    j["constraints"] = cj;
    j["active_constraints"] = active;
    j["nlopt"] = {{"global_algorithm", res.global_algorithm},
                  {"global_status", res.global_nlopt_status},
                  {"global_status_string", res.global_nlopt_status_string},
                  {"local_algorithm", res.local_algorithm},
                  {"local_status", res.local_nlopt_status},
                  {"local_status_string", res.local_nlopt_status_string}};
    j["evaluations"] = res.evaluations;
    j["global_evaluations"] = res.global_evaluations;
    j["local_evaluations"] = res.local_evaluations;
    j["failed_evaluations"] = res.failed_evaluations;
    j["seed"] = res.seed;
    nlohmann::json path = nlohmann::json::array();
    for (const auto& s : res.path) {
      nlohmann::json x = nlohmann::json::object();
      for (std::size_t i = 0; i < s.x.size(); ++i) x[res.variable_names[i]] = s.x[i];
      path.push_back({{"evaluation", s.evaluation},
                      {"phase", std::string(EnumName(s.phase))},
                      {"objective", s.objective},
                      {"x", x}});
    }
    j["path"] = path;
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& t : r.segment_trials)
      trials.push_back({{"segments", t.segments}, {"objective", JsonNumber(t.objective)}, {"feasible", t.feasible}});
    j["segment_trials"] = trials;
    if (!f.plot.empty()) j["plot"] = f.plot;
    OptimizeFlags used = f;
    used.swimmer = f.swimmer.Resolved(set.body);
    if (p.body != kinematics::BodyKind::SINUSOID) used.body.segments = p.fixed.segments;
    used.max_evaluations = o.global_max_evaluations;
    j["options"] = schema::ToJson(used);
    j["options"].erase("joint_amplitude_deg");  // not a flag here
    j["options"]["constraint"] = f.constraints;
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream os;
    os << "law                  " << f.law << " (" << set.name << ")\n"
       << "model                " << model << ", head " << head;
    if (p.model == opt::Model::TIME_RESOLVED) os << ", body " << body;
    os << ", L = " << p.body_length_m << " m\n"
       << "objective            " << objective << " ("
       << (opt::ObjectiveSense(p.objective) == opt::Sense::MAXIMIZE ? "maximize " : "minimize ")
       << qty << ")\n"
       << "optimum             ";
    for (std::size_t i = 0; i < res.x.size(); ++i)
      os << (i ? ", " : " ") << res.variable_names[i] << " = " << Fmt(res.x[i], 7);
    os << "\n" << qty << std::string(qty.size() < 21 ? 21 - qty.size() : 1, ' ')
       << Fmt(res.objective, 7) << "\n";
    const opt::GaitMetrics& m = r.metrics;
    os << "speed per cycle      " << Fmt(m.speed_per_cycle) << " body lengths/cycle, eta "
       << Fmt(m.wave_efficiency) << "\n";
    if (p.model == opt::Model::TIME_RESOLVED)
      os << "power, CoT           " << Fmt(m.actuator_power_W) << " W, "
         << Fmt(m.cost_of_transport_J_per_m) << " J/m; yaw " << Fmt(m.yaw_amplitude_deg)
         << " deg\n";
    for (std::size_t i = 0; i < cons.size(); ++i) {
      const opt::ConstraintReport& c = res.constraints[i];
      os << "constraint           " << cons[i].flag_name << " <= " << Fmt(cons[i].flag_value)
         << ": " << Fmt(ToCliUnits(cons[i], c.value)) << (c.active ? " (active)" : " (inactive)")
         << (c.satisfied ? "" : " VIOLATED") << "\n";
    }
    os << "status               " << EnumName(res.status) << " (" << res.message << ")\n"
       << "evaluations          " << res.evaluations << " (" << res.global_algorithm << " "
       << res.global_evaluations << " " << res.global_nlopt_status_string << ", "
       << res.local_algorithm << " " << res.local_evaluations << " "
       << res.local_nlopt_status_string << ")\n";
    std::cout << os.str();
  }
}
}  // namespace

void AddOptimizeCommand(CLI::App& app) {
  auto f = std::make_shared<OptimizeFlags>();
  CLI::App* cmd = app.add_subcommand(
      "optimize", "gait optimization (NLopt, global then local) over A/lambda, xi, beta0, N, head scale");
  BindSelection sel;
  sel.skip = {"joint_amplitude_deg"};  // the robot's beta0 is a variable here (--vars beta0)
  BindFlags(cmd, *f, sel);
  cmd->add_option("--constraint", f->constraints,
                  "NAME=LIMIT, repeatable or comma-separated: " +
                      kCliConstraintNames.Allowed());
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--plot", f->plot, "landscape heat map over A/lambda and xi (FILE.png|svg)");
  cmd->add_option("--landscape-csv", f->landscape_csv,
                  "write the landscape grid (A/lambda, xi, objective) as CSV");
  cmd->add_option("--plot-grid", f->plot_grid, "landscape grid NQxNXI (default 56x31, time-resolved 23x16)");
  cmd->callback([f]() { RunOptimize(*f); });
}

GRFT_REGISTER_COMMAND(AddOptimizeCommand, 40)

}  // namespace grft::cli
