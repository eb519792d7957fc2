// grft swim: the time-resolved, quasi-static RFT of a finite swimmer with
// lateral and yaw recoil (lib/grft/rft/time_resolved.hpp).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/rft/swim_checks.hpp"
#include "grft/rft/swimmer.hpp"
#include "grft/rft/time_resolved.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {

struct SwimFlags {
  std::string law;
  rft::SwimmerOptions swimmer;
  rft::TimeResolvedSettings body;
  int cycles = 2;
  rft::Recoil recoil = rft::Recoil::FREE;
  std::vector<double> track{0.16, 0.42, 0.75};
  bool json = false;
  std::string csv, body_csv, plot;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("law", law, kLawSpec);
    swimmer.Describe(a);
    body.Describe(a);
    a.Visit("cycles", cycles, schema::Doc("cycles to integrate; results from the last").Range(1, 1000));
    a.Visit("recoil", recoil,
            schema::Doc("free (force and torque balance) | none (v_y = omega = 0: the "
                        "cycle-averaged assumption)"));
    a.Visit("track", track, schema::Doc("body points to trace, fractions of L from the head").Range(0, 1));
  }
};

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(8);
  os << v;
  return os.str();
}

void WriteHistoryCsv(const std::string& path, const rft::SwimResult& r) {
  std::ostringstream os;
  os.precision(10);
  os << "# generator: grft swim\n# speed_per_cycle: " << r.speed_per_cycle
     << "\n# wave_efficiency: " << r.wave_efficiency << "\n";
  os << "time_s,x_m,y_m,heading_deg,vx_m_s,vy_m_s,omega_rad_s,actuator_power_W,"
        "dissipated_power_W,head_force_x_N,head_force_y_N,residual";
  for (double u : r.tracked_points) os << ",x_" << u << "_m,y_" << u << "_m";
  os << "\n";
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    const auto& s = r.history[k];
    os << s.time_s << ',' << s.x_m << ',' << s.y_m << ',' << RadToDeg(s.heading_rad) << ','
       << s.vx_m_s << ',' << s.vy_m_s << ',' << s.omega_rad_s << ',' << s.actuator_power_W << ','
       << s.dissipated_power_W << ',' << s.head_force_x_N << ',' << s.head_force_y_N << ','
       << s.residual;
    for (std::size_t t = 0; t < r.tracked_points.size(); ++t)
      os << ',' << r.tracked_x_m[t][k] << ',' << r.tracked_y_m[t][k];
    os << "\n";
  }
  WriteFileAtomic(path, os.str());
}

void WriteBodyCsv(const std::string& path, const rft::SwimResult& r) {
  std::ostringstream os;
  os.precision(10);
  os << "# generator: grft swim (along the body; joints then points)\n";
  os << "kind,position,driven,torque_rms_Nm,power_W,lateral_rms\n";
  for (std::size_t j = 0; j < r.joint_position.size(); ++j)
    os << "joint," << r.joint_position[j] << ',' << int(r.joint_driven[j]) << ','
       << r.joint_torque_rms_Nm[j] << ',' << r.joint_power_W[j] << ",\n";
  for (std::size_t i = 0; i < r.point_position.size(); ++i)
    os << "point," << r.point_position[i] << ",,," << r.point_power_W[i] << ','
       << (i < r.lateral_rms.size() ? r.lateral_rms[i] : std::nan("")) << "\n";
  WriteFileAtomic(path, os.str());
}

void PlotSwim(const std::string& path, const std::string& title, const rft::SwimResult& r,
              double L) {
  // Panel 1: trajectories of the tracked points and of B's origin (Fig. 30),
  // in body lengths. Panel 2: RMS torque and mean power along the body
  // (Fig. 34B, 35).
  std::ostringstream d0, d1, d2;
  d0.precision(8);
  d1.precision(8);
  d2.precision(8);
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    d0 << r.history[k].x_m / L << ' ' << r.history[k].y_m / L;
    for (std::size_t t = 0; t < r.tracked_points.size(); ++t)
      d0 << ' ' << r.tracked_x_m[t][k] / L << ' ' << r.tracked_y_m[t][k] / L;
    d0 << "\n";
  }
  for (std::size_t j = 0; j < r.joint_position.size(); ++j)
    if (r.joint_driven[j])
      d1 << r.joint_position[j] << ' ' << r.joint_torque_rms_Nm[j] * 1e3 << ' '
         << r.joint_power_W[j] * 1e3 << "\n";
  const double dl = r.point_position.empty() ? 1.0 : 1.0 / r.point_position.size();
  for (std::size_t i = 0; i < r.point_position.size(); ++i)
    d2 << r.point_position[i] << ' ' << r.point_power_W[i] * 1e3 / (dl * 100) << "\n";
  std::ostringstream gp;
  gp << "set multiplot layout 1,2 title '" << title << "'\n"
     << "set xlabel 'x / L'\nset ylabel 'y / L'\nset size ratio -1\nset key top left font ',8'\n"
     << "plot $d0 using 1:2 with lines lw 2 lc rgb 'red' title 'B origin (centroid)'";
  const char* colors[] = {"black", "magenta", "dark-green", "blue", "orange", "cyan"};
  for (std::size_t t = 0; t < r.tracked_points.size(); ++t)
    gp << ", $d0 using " << 3 + 2 * t << ":" << 4 + 2 * t << " with lines lc rgb '"
       << colors[t % 6] << "' title '" << Fmt(100 * r.tracked_points[t]) << "% of L'";
  gp << "\nset size noratio\nset xlabel 'position along the body (head = 0)'\n"
     << "set ylabel 'RMS torque [mN m]'\nset y2label 'mean power [mW]'\nset ytics nomirror\n"
     << "set y2tics\nset key top right\nset xrange [0:1]\n"
     << "plot $d1 using 1:2 with linespoints lc rgb 'blue' title 'RMS actuator torque', "
     << "$d1 using 1:3 axes x1y2 with linespoints lc rgb 'red' title 'mean actuator power', "
     << "$d2 using 1:2 axes x1y2 with lines lc rgb 'gray' title 'dissipated power per 1% of L'\n"
     << "unset multiplot\n";
  RunGnuplot(path, gp.str(), {d0.str(), d1.str(), d2.str()}, 1400, 600);
}

void RunSwim(const SwimFlags& f) {
  // Validate everything before computing.
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  if (f.track.empty()) throw Error("--track: give at least one fraction in [0, 1]");
  const forcelaw::ParameterSet set = LoadParameterSetChecked(f.law);
  CheckHeadCap(f.swimmer.head, set, f.law);
  rft::SwimOptions base;
  base.cycles = f.cycles;
  base.recoil = f.recoil;
  base.tracked_points = f.track;
  base.record_history = true;
  const rft::SwimSetup setup = rft::MakeSwimSetup(f.swimmer, f.body, set.body, base);
  const kinematics::BodyShapeOptions& so = setup.shape;
  const rft::SwimOptions& opt = setup.options;
  const std::string body(EnumName(so.kind)), head(EnumName(opt.head));

  const kinematics::BodyShape shape(so);
  const rft::ElementLaw table(set.law);
  const rft::SwimResult r = rft::Swim(table, shape, opt);
  // Outputs no physical swimmer has, each with its likely cause (issue 18).
  const std::vector<std::string> warnings = rft::SwimWarnings(r, shape, opt);
  for (const auto& w : warnings) std::cerr << "grft: warning: " << OneLineMessage(w) << "\n";

  if (!f.csv.empty()) WriteHistoryCsv(f.csv, r);
  if (!f.body_csv.empty()) WriteBodyCsv(f.body_csv, r);
  if (!f.plot.empty()) {
    std::ostringstream t;
    t << set.name << ": " << body << ", A/lambda = " << Fmt(shape.options().amplitude_ratio)
      << ", xi = " << Fmt(so.periods) << ", head " << head;
    PlotSwim(f.plot, t.str(), r, so.body_length_m);
  }
  if (f.json) {
    nlohmann::json j;
    j["status"] = std::string(EnumName(r.status));
    j["message"] = r.message;
    j["law"] = f.law;
    j["model"] = forcelaw::ModelToString(set.law.model());
    j["body"] = body;
    j["amplitude_ratio"] = shape.options().amplitude_ratio;
    j["periods"] = so.periods;
    j["segments"] = so.kind == kinematics::BodyKind::SINUSOID ? nlohmann::json(nullptr)
                                                             : nlohmann::json(so.segments);
    j["links"] = shape.links();
    j["head"] = head;
    j["head_scale"] = opt.head_scale;
    j["thrust_scale"] = opt.body_force.scale;
    j["recoil"] = std::string(EnumName(opt.recoil));
    j["body_length_m"] = so.body_length_m;
    j["body_height_m"] = opt.body_height_m;
    j["frequency_hz"] = opt.frequency_hz;
    j["cycles"] = opt.cycles;
    j["steps_per_cycle"] = opt.steps_per_cycle;
    j["wavelength_m"] = JsonNumber(r.wavelength_m);
    j["joint_amplitude_deg"] = JsonNumber(RadToDeg(shape.joint_amplitude_rad()));
    j["max_joint_angle_deg"] = JsonNumber(r.max_joint_angle_deg);
    j["speed_per_cycle"] = JsonNumber(r.speed_per_cycle);
    j["wave_efficiency"] = JsonNumber(r.wave_efficiency);
    j["mean_speed_m_s"] = JsonNumber(r.mean_speed_m_s);
    j["yaw_amplitude_deg"] = JsonNumber(r.yaw_amplitude_deg);
    j["wave_axis_yaw_amplitude_deg"] = JsonNumber(r.wave_axis_yaw_amplitude_deg);
    j["lateral_amplitude"] = JsonNumber(r.lateral_amplitude);
    j["lateral_amplitude_m"] = JsonNumber(r.lateral_amplitude_m);
    j["rotation_per_cycle_deg"] = JsonNumber(r.rotation_per_cycle_deg);
    j["travel_direction_deg"] = JsonNumber(r.travel_direction_deg);
    j["actuator_power_W"] = JsonNumber(r.actuator_power_W);
    j["dissipated_power_W"] = JsonNumber(r.dissipated_power_W);
    j["head_power_W"] = JsonNumber(r.head_power_W);
    j["cost_of_transport"] = JsonNumber(r.cost_of_transport_J_per_m);
    j["cost_of_transport_J_per_m"] = JsonNumber(r.cost_of_transport_J_per_m);
    j["peak_joint_torque_Nm"] = JsonNumber(r.peak_joint_torque_Nm);
    j["max_residual"] = JsonNumber(r.max_residual);
    j["periodicity_error"] = JsonNumber(r.periodicity_error);
    j["newton_iterations"] = r.newton_iterations;
    j["fallback_steps"] = r.fallback_steps;
    j["widened_rest_steps"] = r.widened_rest_steps;
    j["warnings"] = warnings;
    nlohmann::json joints = nlohmann::json::array(), points = nlohmann::json::array();
    for (std::size_t k = 0; k < r.joint_position.size(); ++k)
      if (r.joint_driven[k])
        joints.push_back({{"position", r.joint_position[k]},
                          {"torque_rms_Nm", r.joint_torque_rms_Nm[k]},
                          {"power_W", r.joint_power_W[k]}});
    for (std::size_t k = 0; k < r.point_position.size(); ++k)
      points.push_back({{"position", r.point_position[k]},
                        {"power_W", r.point_power_W[k]},
                        {"lateral_rms", r.lateral_rms[k]}});
    j["joints"] = joints;
    j["points"] = points;
    if (!f.csv.empty()) j["csv"] = f.csv;
    if (!f.body_csv.empty()) j["body_csv"] = f.body_csv;
    if (!f.plot.empty()) j["plot"] = f.plot;
    SwimFlags used = f;
    used.swimmer = f.swimmer.Resolved(set.body);
    if (so.kind != kinematics::BodyKind::SINUSOID) used.body.segments = so.segments;
    j["options"] = schema::ToJson(used);
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream os;
    os.precision(6);
    os << "law                    " << f.law << " (" << set.name << ")\n"
       << "body                   " << body << ", " << shape.links() << " links, "
       << shape.points() << " force points, L = " << so.body_length_m << " m\n"
       << "waveform               A/lambda = " << shape.options().amplitude_ratio
       << ", xi = " << so.periods << ", lambda = " << r.wavelength_m << " m\n"
       << "head                   " << head << " (scale " << opt.head_scale << "), thrust scale "
       << opt.body_force.scale << " (" << EnumName(opt.body_force.mode) << "), recoil "
       << EnumName(opt.recoil) << "\n"
       << "speed per cycle        " << r.speed_per_cycle << " body lengths per cycle\n"
       << "wave efficiency eta    " << r.wave_efficiency << "\n"
       << "yaw amplitude          " << r.yaw_amplitude_deg << " deg (body), "
       << r.wave_axis_yaw_amplitude_deg << " deg (wave axis)\n"
       << "lateral amplitude      " << r.lateral_amplitude << " L\n"
       << "actuator power         " << r.actuator_power_W << " W at " << opt.frequency_hz
       << " Hz (dissipated " << r.dissipated_power_W << " W, head " << r.head_power_W << " W)\n"
       << "cost of transport      " << r.cost_of_transport_J_per_m << " J/m\n"
       << "peak joint torque      " << r.peak_joint_torque_Nm << " N m\n"
       << "status                 " << EnumName(r.status) << " (" << r.message
       << ")\n";
    std::cout << os.str();
  }
  if (!r.IsUsable()) throw Error("swim did not converge: " + r.message);
}
}  // namespace

void AddSwimCommand(CLI::App& app) {
  auto f = std::make_shared<SwimFlags>();
  CLI::App* cmd = app.add_subcommand(
      "swim",
      "time-resolved RFT of a finite swimmer: speed, yaw, lateral motion, torques, power, CoT");
  BindFlags(cmd, *f);
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--csv", f->csv, "write the time history (CSV)");
  cmd->add_option("--body-csv", f->body_csv, "write torque and power along the body (CSV)");
  cmd->add_option("--plot", f->plot, "write trajectory and torque/power plots (FILE.png|svg)");
  // --segments alone selects the segmented body.
  cmd->callback([f, cmd]() {
    if (cmd->count("--segments") > 0 && cmd->count("--body") == 0)
      f->body.body = kinematics::BodyKind::SEGMENTED_EQ31;
    RunSwim(*f);
  });
}

GRFT_REGISTER_COMMAND(AddSwimCommand, 30)

}  // namespace grft::cli
