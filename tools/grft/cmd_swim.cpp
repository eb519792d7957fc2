// grft swim: the time-resolved, quasi-static RFT of a finite swimmer with
// lateral and yaw recoil (lib/grft/rft/time_resolved.hpp).
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/kinematics/body_shape.hpp"
#include "grft/rft/time_resolved.hpp"
#include "plot.hpp"

namespace grft::cli {

namespace {
using std::numbers::pi;

struct SwimFlags {
  std::string law;
  double amplitude_ratio = 0.2;
  double periods = 1.0;
  std::string head = "none";
  double head_scale = 1.0;
  double thrust_scale = 1.0;
  std::string body;  // "" = sinusoid, or segmented when --segments is given
  int segments = -1;
  int elements = 60;
  int robot_elements = 49;
  double joint_amplitude_deg = std::nan("");
  int cycles = 2;
  int steps = 100;
  double frequency_hz = 1.0;
  std::string recoil = "free";
  std::string track = "0.16,0.42,0.75";
  double body_length_m = std::nan("");
  double body_height_m = std::nan("");
  bool json = false;
  std::string csv, body_csv, plot;
};


std::vector<double> ParseList(const std::string& s, const std::string& flag) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      const double v = std::stod(item, &pos);
      if (pos != item.size()) throw std::invalid_argument(item);
      RequireInRange(v, 0.0, 1.0, flag);
      out.push_back(v);
    } catch (const std::logic_error&) {
      throw Error(flag + " '" + s + "': '" + item + "' is not a number");
    }
  }
  if (out.empty()) throw Error(flag + " '" + s + "': give at least one fraction in [0, 1]");
  return out;
}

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
    os << s.time_s << ',' << s.x_m << ',' << s.y_m << ',' << s.heading_rad * 180 / pi << ','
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
  kinematics::BodyShapeOptions so;
  std::string body = f.body.empty() ? (f.segments > 0 ? "segmented" : "sinusoid") : f.body;
  so.kind = kinematics::StringToBodyKind(body);
  if (so.kind == kinematics::BodyKind::SINUSOID && f.segments > 0)
    throw Error("--segments applies to --body segmented or robot, not sinusoid");
  so.amplitude_ratio = f.amplitude_ratio;
  so.periods = f.periods;
  so.elements = f.elements;
  so.segments = f.segments > 0 ? f.segments : (so.kind == kinematics::BodyKind::ROBOT_EQ32 ? 7 : 60);
  so.robot_elements = f.robot_elements;
  if (!std::isnan(f.joint_amplitude_deg)) {
    if (so.kind != kinematics::BodyKind::ROBOT_EQ32)
      throw Error("--joint-amplitude-deg applies to --body robot only");
    RequireInRange(f.joint_amplitude_deg, 0.0, 90.0, "--joint-amplitude-deg");
    so.joint_amplitude_rad = f.joint_amplitude_deg * pi / 180;
  }
  rft::SwimOptions opt;
  opt.head = rft::StringToHeadModel(f.head);
  opt.head_scale = f.head_scale;
  opt.thrust_scale = f.thrust_scale;
  opt.cycles = f.cycles;
  opt.steps_per_cycle = f.steps;
  opt.frequency_hz = f.frequency_hz;
  opt.recoil = rft::StringToRecoil(f.recoil);
  opt.tracked_points = ParseList(f.track, "--track");
  opt.record_history = true;
  if (!std::isnan(f.body_length_m)) RequireInRange(f.body_length_m, 1e-6, 100.0, "--body-length-m");
  if (!std::isnan(f.body_height_m)) RequireInRange(f.body_height_m, 1e-6, 100.0, "--body-height-m");
  const forcelaw::ParameterSet set = forcelaw::LoadParameterSet(f.law);
  so.body_length_m = std::isnan(f.body_length_m) ? set.body.length_m : f.body_length_m;
  opt.body_height_m = std::isnan(f.body_height_m) ? set.body.height_m : f.body_height_m;
  std::string err;
  if (!so.IsValid(&err)) throw Error(err);
  if (!opt.IsValid(&err)) throw Error(err);
  if (opt.head == rft::HeadModel::FLAT && !set.law.has_head_cap())
    throw Error("--head flat: the law in " + f.law + " (" + forcelaw::ModelToString(set.law.model()) +
                ") has no head-cap forces; use --head none");

  const kinematics::BodyShape shape(so);
  const rft::ElementLaw table(set.law);
  const rft::SwimResult r = rft::Swim(table, shape, opt);

  if (!f.csv.empty()) WriteHistoryCsv(f.csv, r);
  if (!f.body_csv.empty()) WriteBodyCsv(f.body_csv, r);
  if (!f.plot.empty()) {
    std::ostringstream t;
    t << set.name << ": " << body << ", A/lambda = " << Fmt(shape.options().amplitude_ratio)
      << ", xi = " << Fmt(so.periods) << ", head " << f.head;
    PlotSwim(f.plot, t.str(), r, so.body_length_m);
  }
  if (f.json) {
    nlohmann::json j;
    j["status"] = rft::SwimStatusToString(r.status);
    j["message"] = r.message;
    j["law"] = f.law;
    j["model"] = forcelaw::ModelToString(set.law.model());
    j["body"] = body;
    j["amplitude_ratio"] = shape.options().amplitude_ratio;
    j["periods"] = so.periods;
    j["segments"] = so.kind == kinematics::BodyKind::SINUSOID ? nlohmann::json(nullptr)
                                                             : nlohmann::json(so.segments);
    j["links"] = shape.links();
    j["points"] = shape.points();
    j["head"] = f.head;
    j["head_scale"] = opt.head_scale;
    j["thrust_scale"] = opt.thrust_scale;
    j["recoil"] = f.recoil;
    j["body_length_m"] = so.body_length_m;
    j["body_height_m"] = opt.body_height_m;
    j["frequency_hz"] = opt.frequency_hz;
    j["cycles"] = opt.cycles;
    j["steps_per_cycle"] = opt.steps_per_cycle;
    j["wavelength_m"] = JsonNumber(r.wavelength_m);
    j["joint_amplitude_deg"] = JsonNumber(shape.joint_amplitude_rad() * 180 / pi);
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
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream os;
    os.precision(6);
    os << "law                    " << f.law << " (" << set.name << ")\n"
       << "body                   " << body << ", " << shape.links() << " links, "
       << shape.points() << " force points, L = " << so.body_length_m << " m\n"
       << "waveform               A/lambda = " << shape.options().amplitude_ratio
       << ", xi = " << so.periods << ", lambda = " << r.wavelength_m << " m\n"
       << "head                   " << f.head << " (scale " << opt.head_scale << "), recoil "
       << f.recoil << "\n"
       << "speed per cycle        " << r.speed_per_cycle << " body lengths per cycle\n"
       << "wave efficiency eta    " << r.wave_efficiency << "\n"
       << "yaw amplitude          " << r.yaw_amplitude_deg << " deg (body), "
       << r.wave_axis_yaw_amplitude_deg << " deg (wave axis)\n"
       << "lateral amplitude      " << r.lateral_amplitude << " L\n"
       << "actuator power         " << r.actuator_power_W << " W at " << opt.frequency_hz
       << " Hz (dissipated " << r.dissipated_power_W << " W, head " << r.head_power_W << " W)\n"
       << "cost of transport      " << r.cost_of_transport_J_per_m << " J/m\n"
       << "peak joint torque      " << r.peak_joint_torque_Nm << " N m\n"
       << "status                 " << rft::SwimStatusToString(r.status) << " (" << r.message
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
  cmd->add_option("--law", f->law, "parameter set (TOML), e.g. fits/glass-3mm-lp.toml")->required();
  cmd->add_option("--amplitude-ratio", f->amplitude_ratio, "A/lambda in [0, 2] (default 0.2)");
  cmd->add_option("--periods", f->periods, "xi, wavelengths along the body, [0.05, 20] (default 1)");
  cmd->add_option("--head", f->head, "head model: none | flat (default none)");
  cmd->add_option("--head-scale", f->head_scale, "factor on the head-cap forces (default 1)");
  cmd->add_option("--thrust-scale", f->thrust_scale, "factor on P_perp of the body (default 1)");
  cmd->add_option("--body", f->body,
                  "sinusoid (continuous) | segmented (Eq. 31) | robot (Eq. 32); default "
                  "sinusoid, or segmented when --segments is given");
  cmd->add_option("--segments", f->segments,
                  "N: segments (segmented, default 60) or driven actuators (robot, default 7)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--elements", f->elements, "force points along the body (default 60)");
  cmd->add_option("--robot-elements", f->robot_elements, "robot elements, actuators + 1 (default 49)");
  cmd->add_option("--joint-amplitude-deg", f->joint_amplitude_deg,
                  "robot: beta_0 of Eq. 32 in degrees (default: from --amplitude-ratio)")
      ->check(FiniteIn(0.0, 90.0));
  cmd->add_option("--cycles", f->cycles, "cycles to integrate (default 2)");
  cmd->add_option("--steps-per-cycle", f->steps, "time steps per cycle (default 100)");
  cmd->add_option("--frequency-hz", f->frequency_hz, "undulation frequency f (default 1)");
  cmd->add_option("--recoil", f->recoil, "free | none (none: the cycle-averaged assumption)");
  cmd->add_option("--track", f->track, "body points to trace, fractions of L (default 0.16,0.42,0.75)");
  cmd->add_option("--body-length-m", f->body_length_m, "L in m (default: the parameter set's)");
  cmd->add_option("--body-height-m", f->body_height_m, "h in m (default: the parameter set's)");
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--csv", f->csv, "write the time history (CSV)");
  cmd->add_option("--body-csv", f->body_csv, "write torque and power along the body (CSV)");
  cmd->add_option("--plot", f->plot, "write trajectory and torque/power plots (FILE.png|svg)");
  cmd->callback([f]() { RunSwim(*f); });
}

GRFT_REGISTER_COMMAND(AddSwimCommand, 30)

}  // namespace grft::cli
