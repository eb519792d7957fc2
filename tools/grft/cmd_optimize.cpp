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
#include "grft/optimize/request.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
namespace opt = grft::optimize;

struct OptimizeFlags {
  std::string law;
  opt::GaitRequest request;  // constraints: --constraint, repeatable (bound by hand)
  bool json = false;
  std::string plot;
  std::string plot_grid = "";
  std::string landscape_csv;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("law", law, kLawSpec);
    request.Describe(a);
  }
};

double ParseNumber(const std::string& s, const std::string& what) {
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw Error(what + ": '" + s + "' is not a number");
  return v;
}

std::string Fmt(double v, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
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
  std::vector<double> values;  // the map's finite cells, for the colour range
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
      values.push_back(v);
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
  // One extreme cell (a cost of transport of 1e6 J/m where the swimmer
  // barely moves) must not set the colour scale: clip it to the 2-98 %
  // quantiles and say so; the title wraps instead of running off the plot.
  const ColourRange cr = RobustColourRange(values);
  gp << "set title \"" << WrapTitle(title) << "\" noenhanced font ',10'\n"
     << "set xlabel 'A/{/Symbol l}'\nset ylabel '{/Symbol x} (periods along the body)'\n"
     << "set cblabel '" << opt::ObjectiveQuantity(problem.objective)
     << (cr.clipped ? " (colours clipped to the 2-98 % range)" : "") << "' noenhanced\n";
  if (cr.clipped) gp << "set cbrange [" << Fmt(cr.lo, 8) << ":" << Fmt(cr.hi, 8) << "]\n";
  gp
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
  const opt::Model model_kind = f.request.model;
  if (f.plot_grid.empty()) {
    nq = model_kind == opt::Model::TIME_RESOLVED ? 23 : 56;
    nxi = model_kind == opt::Model::TIME_RESOLVED ? 16 : 31;
  } else {
    const auto x = f.plot_grid.find('x');
    if (x == std::string::npos) throw Error("--plot-grid " + f.plot_grid + ": expected NQxNXI, e.g. 25x16");
    nq = static_cast<int>(ParseNumber(f.plot_grid.substr(0, x), "--plot-grid"));
    nxi = static_cast<int>(ParseNumber(f.plot_grid.substr(x + 1), "--plot-grid"));
    if (nq < 2 || nq > 1000 || nxi < 2 || nxi > 1000)
      throw Error("--plot-grid " + f.plot_grid + ": each count must be in [2, 1000]");
  }
  const forcelaw::ParameterSet set = LoadParameterSetChecked(f.law);
  CheckHeadCap(f.request.swimmer.head, set, f.law);
  const opt::PreparedGait prepared = opt::PrepareGait(f.request, set, "--");
  const opt::GaitProblem& p = prepared.problem;
  const opt::Options& o = prepared.options;
  const std::vector<opt::RequestedConstraint>& cons = prepared.constraints;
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
    for (const auto& c : cons) t << ", " << c.name << " <= " << Fmt(c.limit);
    PlotLandscape(f.plot, f.landscape_csv, t.str(), set.law, p, r, nq, nxi);
  }
  const std::string qty = opt::ObjectiveQuantity(p.objective);
  for (const auto& w : r.metrics.warnings) std::cerr << "grft: warning: optimum: " << OneLineMessage(w) << "\n";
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
    j["warnings"] = m.warnings;
    j[qty] = JsonNumber(res.objective);
    nlohmann::json cj = nlohmann::json::array(), active = nlohmann::json::array();
    for (std::size_t i = 0; i < cons.size(); ++i) {
      const opt::ConstraintReport& c = res.constraints[i];
      cj.push_back({{"name", cons[i].name},
                    {"limit", cons[i].limit},
                    {"value", JsonNumber(cons[i].ToRequestUnits(c.value))},
                    {"active", c.active},
                    {"satisfied", c.satisfied}});
      if (c.active) active.push_back(cons[i].name);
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
    used.request.swimmer = f.request.swimmer.Resolved(set.body);
    if (p.body != kinematics::BodyKind::SINUSOID) used.request.body.segments = p.fixed.segments;
    used.request.max_evaluations = o.global_max_evaluations;
    j["options"] = schema::ToJson(used);
    j["options"].erase("joint_amplitude_deg");  // not a flag here
    j["options"]["constraint"] = f.request.constraints;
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
      os << "constraint           " << cons[i].name << " <= " << Fmt(cons[i].limit)
         << ": " << Fmt(cons[i].ToRequestUnits(c.value)) << (c.active ? " (active)" : " (inactive)")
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
  cmd->add_option("--constraint", f->request.constraints,
                  "NAME=LIMIT, repeatable or comma-separated: " +
                      opt::kConstraintRequestNames.Allowed());
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--plot", f->plot, "landscape heat map over A/lambda and xi (FILE.png|svg)");
  cmd->add_option("--landscape-csv", f->landscape_csv,
                  "write the landscape grid (A/lambda, xi, objective) as CSV");
  cmd->add_option("--plot-grid", f->plot_grid, "landscape grid NQxNXI (default 56x31, time-resolved 23x16)");
  cmd->callback([f]() { RunOptimize(*f); });
}

GRFT_REGISTER_COMMAND(AddOptimizeCommand, 40)

}  // namespace grft::cli
