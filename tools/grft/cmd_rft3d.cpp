// grft rft3d: the 3D granular RFT of Li, Zhang & Goldman (2013) for any
// rigid body and motion (docs/rft3d.md).
//
//   grft rft3d force   BODY MEDIUM --position-m X,Y,Z --velocity-m-s VX,VY,VZ [...] [--vtk F.vtk]
//   grft rft3d wheel   BODY MEDIUM --slip S (--sinkage-m D | --load-N W) [--csv F] [--plot F]
//   grft rft3d leg     BODY MEDIUM --hip-m X,Y,Z --angular-speed-rad-s W --sweep-deg A [...]
//   grft rft3d intrude BODY MEDIUM --start-m X,Y,Z --gamma-deg G --distance-m D [...]
//   grft rft3d sink    BODY MEDIUM --load-N W           (a foot sinking until it carries W)
//   grft rft3d fit     --table MAP.csv --out SET.toml   (Li's Fourier form fitted with Ceres)
//   grft rft3d alpha   [--medium SET.toml] [--compare SET2.toml] --plot maps.png
//
// BODY: --body plate|box|cylinder|sphere|c-leg|wheel with sizes, or --mesh
// FILE.stl|obj [--mesh-scale]; --element-size-m h refines. MEDIUM: --medium
// SET.toml (a 3D RFT set), --zeta-N-m3 Z (Li's generic shape scaled) or
// --plate-stress TABLE.csv (the thesis's plate stresses; horizontal motion
// only). Every result file is written whole after the computation, or not
// at all.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "dem_cli_util.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/record_json.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/core/table.hpp"
#include "grft/core/units.hpp"
#include "grft/lift/plate_law.hpp"
#include "grft/rft3d/alpha_fit.hpp"
#include "grft/rft3d/body.hpp"
#include "grft/rft3d/law.hpp"
#include "grft/rft3d/mesh_io.hpp"
#include "grft/rft3d/motion.hpp"
#include "grft/rft3d/rft3d.hpp"
#include "grft/rft3d/setup.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {
namespace {

using rft3d::Vec3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- shared flags -------------------------------------------------------
// Declared once (name, default, range, doc): the flags come from these
// schemas (BindFlags) and every JSON result records them ("options").

// The body (--body KIND with its sizes, or --mesh) and the medium (--medium,
// --zeta-N-m3 or --plate-stress) are declared by the library
// (rft3d/setup.hpp), which also builds them; the free surface and the
// out-of-plane rule are rft3d::EvaluateOptions.
using BodyFlags = rft3d::BodySpec;
using MediumFlags = rft3d::MediumSpec;

struct OutputFlags {
  bool json = false;
  std::string csv, plot, vtk;
};

// The motions' scalar options are the library's structs (their flags from
// the declared schema, with this command's default numbers of steps); the
// vectors X,Y,Z, the angles in degrees and the wheel's load are bound here.
struct Rft3dFlags {
  BodyFlags body;
  MediumFlags medium;
  rft3d::EvaluateOptions evaluate;
  OutputFlags out;
  std::string command;  // which subcommand
  std::string command_line;
  // force / intrude / sink
  std::string position = "0,0,-0.05", orientation = "0,0,0", velocity, angular_velocity = "0,0,0";
  // wheel: --slip, --angular-speed-rad-s, --steps
  rft3d::WheelRolling wheel = rft3d::DefaultWheelRolling();
  double sinkage_m = kNaN, load_N = kNaN, duration_s = kNaN;
  int phases = 16;
  // leg: --angular-speed-rad-s, --steps
  rft3d::LegRotation leg = rft3d::DefaultLegRotation();
  std::string hip = "0,0,0", hip_velocity = "0,0,0";
  double start_deg = 0.0, sweep_deg = 180.0;
  // intrude: --speed-m-s, --steps
  rft3d::LinearIntrusion intrude = rft3d::DefaultLinearIntrusion();
  std::string start = "0,0,0", direction;
  double gamma_deg = kNaN, distance_m = kNaN;
};

// "options" of a JSON result: the declared structs as used.
nlohmann::json OptionsJson(const Rft3dFlags& f, const rft3d::EvaluateOptions& used) {
  return {{"body", schema::ToJson(f.body)}, {"medium", schema::ToJson(f.medium)},
          {"evaluate", schema::ToJson(used)}};
}

Vec3 ParseVec3(const std::string& spec, const std::string& flag) {
  Vec3 v;
  std::stringstream ss(spec);
  std::string part;
  int i = 0;
  while (std::getline(ss, part, ',')) {
    if (i >= 3) break;
    std::size_t pos = 0;
    double x = kNaN;
    try {
      x = std::stod(part, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    while (pos < part.size() && part[pos] == ' ') ++pos;
    if (part.empty() || pos != part.size() || !std::isfinite(x))
      throw Error(flag + " '" + spec.substr(0, 80) + "': '" + part.substr(0, 40) +
                  "' is not a finite number (expected X,Y,Z)");
    v[i++] = x;
  }
  if (i != 3 || std::getline(ss, part, ','))
    throw Error(flag + " '" + spec.substr(0, 80) + "': expected three numbers X,Y,Z");
  return v;
}


void AddMediumFlags(CLI::App* c, MediumFlags& m, rft3d::EvaluateOptions& e) {
  BindFlags(c, m);
  BindFlags(c, e, {.skip = {"keep_elements"}, .group = ""});  // --surface-z-m, --out-of-plane
}

void AddOutputFlags(CLI::App* c, OutputFlags& o, bool trajectory) {
  c->add_flag("--json", o.json, "print JSON instead of a table");
  c->add_option("--vtk", o.vtk, trajectory ? "per-element stresses at the last step (legacy VTK, ParaView)"
                                           : "per-element stresses (legacy VTK, for ParaView)");
  if (trajectory) {
    c->add_option("--csv", o.csv, "the trajectory's forces and torques, one row per step");
    c->add_option("--plot", o.plot, "forces over the trajectory (FILE.png or FILE.svg)");
  }
}

// ---- body and medium ------------------------------------------------------

rft3d::Body MakeBodyFromFlags(const BodyFlags& b, nlohmann::json* info) {
  rft3d::BodySetup s = rft3d::MakeBody(b);
  *info = ToJson(s.info);
  return std::move(s.body);
}

struct MediumSetup {
  std::shared_ptr<const rft3d::ElementLaw> law;
  rft3d::EvaluateOptions options;
  nlohmann::json info;
};

MediumSetup MakeMediumFromFlags(const MediumFlags& m, const rft3d::EvaluateOptions& evaluate) {
  rft3d::MediumSetup s = rft3d::MakeMedium(m, evaluate);
  return {s.law, s.options, ToJson(s.info)};
}

nlohmann::json Vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ForcesJson(const rft3d::ForceResult& r) {
  return {{"force_N", Vec(r.force_N)},
          {"torque_N_m", Vec(r.torque_N_m)},
          {"active_elements", r.active_elements},
          {"active_area_m2", r.active_area_m2},
          {"submerged_area_m2", r.submerged_area_m2}};
}

void PrintForces(const std::string& label, const rft3d::ForceResult& r) {
  std::printf("%s\n  force   F = (%.6g, %.6g, %.6g) N\n  torque  T = (%.6g, %.6g, %.6g) N m\n"
              "  %d leading elements, %.6g m^2 leading of %.6g m^2 submerged\n",
              label.c_str(), r.force_N.x(), r.force_N.y(), r.force_N.z(), r.torque_N_m.x(),
              r.torque_N_m.y(), r.torque_N_m.z(), r.active_elements, r.active_area_m2,
              r.submerged_area_m2);
}

Eigen::Matrix3d OrientationFrom(const std::string& spec) {
  const Vec3 rpy = ParseVec3(spec, "--orientation-deg") * kDeg;
  return rft3d::Pose::FromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
}

// ---- trajectory outputs --------------------------------------------------

void WriteTrajectoryOutputs(const Rft3dFlags& f, const rft3d::Body& body, const rft3d::ElementLaw& law,
                            const rft3d::EvaluateOptions& options, const rft3d::Trajectory& t,
                            const nlohmann::json& info, const std::string& x_label, bool x_is_angle) {
  rft3d::RequireSubmerged(t, options);
  // Everything computed before anything is written.
  std::string csv, vtk;
  if (!f.out.csv.empty()) {
    Table tab({"time_s", "angle_deg", "x_m", "y_m", "z_m", "F_x_N", "F_y_N", "F_z_N", "T_x_N_m",
               "T_y_N_m", "T_z_N_m", "active_elements"});
    tab.SetMeta("source", "grft rft3d " + f.command + " (3D granular RFT, Li, Zhang & Goldman 2013)");
    tab.SetMeta("generator", "grft " GRFT_VERSION);
    tab.SetMeta("body", body.name);
    tab.SetMeta("law", law.Describe());
    tab.SetMeta("motion", t.description);
    tab.SetMeta("surface_z_m", FormatNumber(options.surface_z_m));
    tab.SetMeta("torque_about", "the body's reference point (its origin), world frame");
    tab.SetMeta("command", f.command_line);
    for (const auto& s : t.samples) {
      const auto& p = s.pose.position_m;
      const auto& r = s.forces;
      tab.AddRow({s.time_s, s.angle_rad / kDeg, p.x(), p.y(), p.z(), r.force_N.x(), r.force_N.y(),
                  r.force_N.z(), r.torque_N_m.x(), r.torque_N_m.y(), r.torque_N_m.z(),
                  static_cast<double>(r.active_elements)});
    }
    csv = tab.ToCsv();
  }
  if (!f.out.vtk.empty()) {
    rft3d::EvaluateOptions o = options;
    o.keep_elements = true;
    const auto& last = t.samples.back();
    const rft3d::ForceResult r = rft3d::EvaluateForces(body, law, last.pose, last.twist, o);
    vtk = rft3d::ToVtk(body, last.pose, r, "grft rft3d " + f.command + ": " + body.name);
  }
  if (!f.out.plot.empty()) {
    std::ostringstream d0;
    d0.precision(10);
    for (const auto& s : t.samples)
      d0 << (x_is_angle ? s.angle_rad / kDeg : s.time_s) << " " << s.forces.force_N.x() << " "
         << s.forces.force_N.y() << " " << s.forces.force_N.z() << " " << s.forces.torque_N_m.y() << "\n";
    std::ostringstream gp;
    std::string title = body.name + "; " + law.Describe();
    if (title.size() > 110) title = title.substr(0, 107) + "...";
    gp << "set title \"" << title << "\" noenhanced font 'Sans,9'\n"
       << "set xlabel '" << x_label << "'\nset ylabel 'force (N)'\nset y2label 'torque T_y (N m)'\n"
       << "set ytics nomirror\nset y2tics\nset grid\nset key below\nset autoscale xfix\n"
       << "plot $d0 u 1:2 w l lw 2 lc rgb '#1f77b4' t 'F_x', $d0 u 1:3 w l lw 1 lc rgb '#2ca02c' t 'F_y', "
       << "$d0 u 1:4 w l lw 2 lc rgb '#d62728' t 'F_z', $d0 u 1:5 axes x1y2 w l lw 1.5 dt 2 lc rgb '#444444' t 'T_y'\n";
    RunGnuplot(f.out.plot, gp.str(), {d0.str()});
  }
  if (!csv.empty()) WriteFileAtomic(f.out.csv, csv);
  if (!vtk.empty()) WriteFileAtomic(f.out.vtk, vtk);
  const rft3d::ForceResult mean = rft3d::MeanForces(t);
  if (f.out.json) {
    nlohmann::json j = info;
    j["motion"] = t.description;
    j["steps"] = t.samples.size();
    j["mean"] = ForcesJson(mean);
    j["first"] = ForcesJson(t.samples.front().forces);
    j["last"] = ForcesJson(t.samples.back().forces);
    if (!f.out.csv.empty()) j["csv"] = f.out.csv;
    if (!f.out.vtk.empty()) j["vtk"] = f.out.vtk;
    if (!f.out.plot.empty()) j["plot"] = f.out.plot;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << t.description << "\n" << body.name << "; " << law.Describe() << "\n";
    PrintForces("mean over " + std::to_string(t.samples.size()) + " steps:", mean);
  }
}

// ---- subcommands ---------------------------------------------------------

void RunForce(const Rft3dFlags& f) {
  if (!f.out.vtk.empty()) CheckOutPath(f.out.vtk, "--vtk");
  if (f.velocity.empty()) throw Error("--velocity-m-s VX,VY,VZ is required");
  rft3d::Pose pose;
  pose.position_m = ParseVec3(f.position, "--position-m");
  pose.rotation = OrientationFrom(f.orientation);
  rft3d::Twist tw;
  tw.velocity_m_s = ParseVec3(f.velocity, "--velocity-m-s");
  tw.angular_velocity_rad_s = ParseVec3(f.angular_velocity, "--angular-velocity-rad-s");
  nlohmann::json binfo;
  const rft3d::Body body = MakeBodyFromFlags(f.body, &binfo);
  MediumSetup m = MakeMediumFromFlags(f.medium, f.evaluate);
  rft3d::EvaluateOptions o = m.options;
  o.keep_elements = !f.out.vtk.empty();
  const rft3d::ForceResult r = rft3d::EvaluateSubmergedForces(body, *m.law, pose, tw, o);
  if (!f.out.vtk.empty())
    WriteFileAtomic(f.out.vtk, rft3d::ToVtk(body, pose, r, "grft rft3d force: " + body.name));
  if (f.out.json) {
    nlohmann::json j{{"body", binfo}, {"medium", m.info},
                     {"pose", {{"position_m", Vec(pose.position_m)}, {"orientation_deg", f.orientation}}},
                     {"twist", {{"velocity_m_s", Vec(tw.velocity_m_s)},
                                {"angular_velocity_rad_s", Vec(tw.angular_velocity_rad_s)}}}};
    j.update(ForcesJson(r));
    if (!f.out.vtk.empty()) j["vtk"] = f.out.vtk;
    j["options"] = OptionsJson(f, o);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << body.name << "; " << m.law->Describe() << "\n";
    PrintForces("torque about the body's reference point:", r);
  }
}

void CheckTrajectoryOutputs(const Rft3dFlags& f) {
  if (!f.out.csv.empty()) CheckOutPath(f.out.csv, "--csv");
  if (!f.out.vtk.empty()) CheckOutPath(f.out.vtk, "--vtk");
  if (!f.out.plot.empty()) CheckPlotPath(f.out.plot);
}

void RunWheel(const Rft3dFlags& f) {
  CheckTrajectoryOutputs(f);
  rft3d::WheelInputs in;
  in.sinkage_m = f.sinkage_m;
  in.load_N = f.load_N;
  in.duration_s = f.duration_s;
  in.phases = f.phases;
  rft3d::CheckWheelInputs(f.body, in);
  rft3d::BodySetup body = rft3d::MakeBody(f.body);
  const rft3d::MediumSetup m = rft3d::MakeMedium(f.medium, f.evaluate);
  // The axle from the sinkage or the load, the trajectory, drawbar pull and
  // torque: rft3d/setup.hpp (shared with the Python module).
  const rft3d::TrajectoryRun run = rft3d::RollWheel(body, m, f.body, f.wheel, in);
  nlohmann::json info{{"body", ToJson(body.info)}, {"medium", ToJson(m.info)}};
  info.update(ToJson(run.info));
  info["options"] = OptionsJson(f, m.options);
  info["options"]["motion"] = schema::ToJson(run.wheel);
  info["options"]["motion"]["phases"] = f.phases;
  WriteTrajectoryOutputs(f, body.body, *m.law, m.options, run.trajectory, info, "wheel rotation (deg)", true);
}

void RunLeg(const Rft3dFlags& f) {
  CheckTrajectoryOutputs(f);
  nlohmann::json binfo;
  const rft3d::Body body = MakeBodyFromFlags(f.body, &binfo);
  MediumSetup m = MakeMediumFromFlags(f.medium, f.evaluate);
  rft3d::LegRotation leg = f.leg;
  leg.hip_m = ParseVec3(f.hip, "--hip-m");
  leg.hip_velocity_m_s = ParseVec3(f.hip_velocity, "--hip-velocity-m-s");
  leg.start_angle_rad = f.start_deg * kDeg;
  leg.sweep_rad = f.sweep_deg * kDeg;
  const rft3d::Trajectory t = rft3d::RunTrajectory(body, *m.law, leg, m.options);
  nlohmann::json info{{"body", binfo}, {"medium", m.info}, {"options", OptionsJson(f, m.options)}};
  info["options"]["motion"] = schema::ToJson(leg);
  info["options"]["motion"]["hip_m"] = Vec(leg.hip_m);
  info["options"]["motion"]["hip_velocity_m_s"] = Vec(leg.hip_velocity_m_s);
  WriteTrajectoryOutputs(f, body, *m.law, m.options, t, info, "leg rotation (deg)", true);
}

void RunIntrude(const Rft3dFlags& f) {
  CheckTrajectoryOutputs(f);
  if (std::isnan(f.distance_m)) throw Error("--distance-m is required");
  if (std::isnan(f.gamma_deg) == f.direction.empty())
    throw Error("give exactly one of --gamma-deg G (direction (cos G, 0, -sin G)) or --direction X,Y,Z");
  nlohmann::json binfo;
  const rft3d::Body body = MakeBodyFromFlags(f.body, &binfo);
  MediumSetup m = MakeMediumFromFlags(f.medium, f.evaluate);
  rft3d::LinearIntrusion li = f.intrude;
  li.start.position_m = ParseVec3(f.start, "--start-m");
  li.start.rotation = OrientationFrom(f.orientation);
  if (!std::isnan(f.gamma_deg)) {
    li.direction = rft3d::IntrusionDirection(f.gamma_deg, nullptr, "");
  } else {
    const Vec3 d = ParseVec3(f.direction, "--direction");
    li.direction = rft3d::IntrusionDirection(f.gamma_deg, &d, f.direction);
  }
  li.distance_m = f.distance_m;
  const rft3d::Trajectory t = rft3d::RunTrajectory(body, *m.law, li, m.options);
  nlohmann::json info{{"body", binfo}, {"medium", m.info}, {"options", OptionsJson(f, m.options)}};
  info["options"]["motion"] = schema::ToJson(li);
  info["options"]["motion"]["start_m"] = Vec(li.start.position_m);
  info["options"]["motion"]["orientation_deg"] = f.orientation;
  info["options"]["motion"]["direction"] = Vec(li.direction);
  WriteTrajectoryOutputs(f, body, *m.law, m.options, t, info, "time (s)", false);
}

void RunSink(const Rft3dFlags& f) {
  if (!f.out.vtk.empty()) CheckOutPath(f.out.vtk, "--vtk");
  if (std::isnan(f.load_N)) throw Error("--load-N is required");
  nlohmann::json binfo;
  const rft3d::Body body = MakeBodyFromFlags(f.body, &binfo);
  MediumSetup m = MakeMediumFromFlags(f.medium, f.evaluate);
  const Eigen::Matrix3d R = OrientationFrom(f.orientation);
  const rft3d::SinkageResult s = rft3d::FootSinkage(body, *m.law, R, f.load_N, m.options);
  if (!f.out.vtk.empty()) {
    rft3d::Pose p;
    p.rotation = R;
    p.position_m = Vec3(0, 0, s.reference_z_m);
    rft3d::Twist down;
    down.velocity_m_s = -Vec3::UnitZ();
    rft3d::EvaluateOptions o = m.options;
    o.keep_elements = true;
    WriteFileAtomic(f.out.vtk, rft3d::ToVtk(body, p, rft3d::EvaluateForces(body, *m.law, p, down, o),
                                            "grft rft3d sink: " + body.name));
  }
  if (f.out.json) {
    nlohmann::json j{{"body", binfo}, {"medium", m.info}, {"load_N", f.load_N},
                     {"sinkage_m", s.sinkage_m}, {"reference_z_m", s.reference_z_m},
                     {"converged", s.converged}, {"evaluations", s.evaluations}};
    j.update(ForcesJson(s.forces));
    j["options"] = OptionsJson(f, m.options);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << body.name << "; " << m.law->Describe() << "\n";
    std::printf("carries %.6g N at a sinkage of %.6g m (lowest point below the surface)\n", f.load_N,
                s.sinkage_m);
    PrintForces("at equilibrium:", s.forces);
  }
}

// ---- fit and maps ----------------------------------------------------------

struct FitFlags {
  std::string table, out, name, plot, command_line;
  rft3d::AlphaFitOptions options;  // --form, --order-beta, --order-gamma, --covariance-scaling
  bool json = false;
};

// gnuplot: α_x and α_z against β for the fitted law (lines) and the data
// (points), one curve per γ, beside the generic shape scaled to the fit's ζ.
void PlotMaps(const std::string& path, const rft3d::LiSeries& law, const std::string& law_label,
              const rft3d::LiSeries* compare, const std::string& compare_label,
              const std::vector<rft3d::AlphaSample>* data) {
  std::vector<double> gammas{-90, -45, 0, 45, 90};
  if (data) {
    gammas.clear();
    for (const auto& s : *data) {
      const double g = std::round(s.gamma_rad / kDeg * 1e6) / 1e6;
      if (std::find(gammas.begin(), gammas.end(), g) == gammas.end()) gammas.push_back(g);
    }
    std::sort(gammas.begin(), gammas.end());
  }
  std::vector<std::string> blocks;
  std::ostringstream gp;
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                          "#7f7f7f", "#bcbd22", "#17becf"};
  const double z = law.zeta_N_m3 / 1e3;  // plot in kN/m^3
  std::string title = law_label.substr(0, 110);
  if (compare) title += "\\ndashed: " + compare_label.substr(0, 80);
  if (data) title += (compare ? "; " : "\\n") + std::string("points: the data with their standard errors");
  gp << "set multiplot layout 1,2 title \"" << title << "\" noenhanced font 'Sans,10'\n";
  for (int comp = 0; comp < 2; ++comp) {
    gp << "set title '" << (comp == 0 ? "{/Symbol a}_x" : "{/Symbol a}_z") << "'\n"
       << "set xlabel '{/Symbol b} (deg)'\nset ylabel 'kN/m^3'\nset xrange [-90:90]\nset xtics 30\n"
       << "set grid\nset key below font 'Sans,8' maxrows 3\nset bmargin 6\n";
    std::ostringstream plot;
    plot << "plot ";
    for (std::size_t gi = 0; gi < gammas.size(); ++gi) {
      const double g = gammas[gi] * kDeg;
      std::ostringstream line, cmp, pts;
      line.precision(8);
      cmp.precision(8);
      for (double b = -90; b <= 90.0001; b += 2) {
        const rft3d::Alpha a = law.EvaluateAngles(b * kDeg, g);
        line << b << " " << (comp == 0 ? a.x_N_m3 : a.z_N_m3) / 1e3 << "\n";
        if (compare) {
          const rft3d::Alpha c = compare->EvaluateAngles(b * kDeg, g);
          cmp << b << " " << (comp == 0 ? c.x_N_m3 : c.z_N_m3) / 1e3 << "\n";
        }
      }
      const std::string col = colors[gi % 10];
      const std::size_t il = blocks.size();
      blocks.push_back(line.str());
      plot << (gi ? ", " : "") << "$d" << il << " u 1:2 w l lw 2 lc rgb '" << col << "' t '{/Symbol g} = "
           << gammas[gi] << "'";
      if (compare) {
        blocks.push_back(cmp.str());
        plot << ", $d" << blocks.size() - 1 << " u 1:2 w l lw 1 dt 2 lc rgb '" << col << "' notitle";
      }
      if (data) {
        for (const auto& s : *data)
          if (std::fabs(s.gamma_rad / kDeg - gammas[gi]) < 1e-6)
            pts << s.beta_rad / kDeg << " " << (comp == 0 ? s.alpha_x_N_m3 : s.alpha_z_N_m3) / 1e3 << " "
                << (comp == 0 ? s.alpha_x_std_N_m3 : s.alpha_z_std_N_m3) / 1e3 << "\n";
        if (!pts.str().empty()) {
          blocks.push_back(pts.str());
          plot << ", $d" << blocks.size() - 1 << " u 1:2:3 w yerrorbars pt 7 ps 0.8 lc rgb '" << col
               << "' notitle";
        }
      }
    }
    gp << plot.str() << "\n";
  }
  gp << "unset multiplot\n";
  (void)z;
  RunGnuplot(path, gp.str(), blocks, 1200, 560);
}

void RunFit(const FitFlags& f) {
  if (f.table.empty()) throw Error("--table MAP.csv is required (beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3)");
  if (!f.out.empty()) CheckOutPath(f.out, "--out");
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  const rft3d::AlphaFitOptions& o = f.options;
  const Table t = ReadCsv(f.table);
  const std::string name = f.name.empty() ? std::filesystem::path(f.table).stem().string() + "-rft3d" : f.name;
  const rft3d::AlphaMapFit job = rft3d::FitAlphaMap(t, o, f.table, name, f.command_line);
  const std::vector<rft3d::AlphaSample>& data = job.samples;
  const rft3d::AlphaFitResult& fit = job.fit;
  const rft3d::AlphaFitResult& generic = job.generic;
  const rft3d::Rft3dSet& set = job.set;
  if (!f.plot.empty()) {
    const rft3d::LiSeries gen = rft3d::LiSeries::Generic(fit.zeta_N_m3);
    std::ostringstream q;
    q.precision(3);
    q << fit.reduced_chi2;
    PlotMaps(f.plot, fit.law, "Li 2013 form, order (" + std::to_string(o.order_beta) + ", " +
                                  std::to_string(o.order_gamma) + "), fitted to " + f.table +
                                  " (chi2/dof " + q.str() + ")",
             &gen, "Li's generic shape with the same zeta", &data);
  }
  if (!f.out.empty()) WriteFileAtomic(f.out, rft3d::ToToml(set));
  auto fit_json = [](const rft3d::AlphaFitResult& r) {
    nlohmann::json p = nlohmann::json::object(), e = nlohmann::json::object();
    for (std::size_t i = 0; i < r.parameter_names.size(); ++i) {
      p[r.parameter_names[i]] = r.parameters[static_cast<Eigen::Index>(i)];
      e[r.parameter_names[i]] = r.standard_errors[static_cast<Eigen::Index>(i)];
    }
    return nlohmann::json{{"form", EnumName(r.form)},
                          {"converged", r.converged},
                          {"zeta_N_m3", r.zeta_N_m3},
                          {"zeta_std_N_m3", r.zeta_std_N_m3},
                          {"parameters_N_m3", p},
                          {"standard_errors_N_m3", e},
                          {"chi2", r.chi2},
                          {"dof", r.dof},
                          {"reduced_chi2", r.reduced_chi2},
                          {"covariance_scaling", EnumName(r.covariance_scaling)},
                          {"rms_residual_x_N_m3", r.rms_x_N_m3},
                          {"rms_residual_z_N_m3", r.rms_z_N_m3}};
  };
  if (f.json) {
    nlohmann::json j{{"table", f.table}, {"samples", data.size()}, {"fit", fit_json(fit)},
                     {"generic_scaled", fit_json(generic)}};
    nlohmann::json dim = nlohmann::json::object();
    for (const auto& term : fit.law.terms) dim[term.Name()] = term.value;
    j["dimensionless"] = dim;
    nlohmann::json res = nlohmann::json::array();
    for (std::size_t i = 0; i < data.size(); ++i)
      res.push_back({{"beta_deg", job.beta_deg[i]},
                     {"gamma_deg", job.gamma_deg[i]},
                     {"residual_x_N_m3", fit.residual_x_N_m3[i]},
                     {"residual_z_N_m3", fit.residual_z_N_m3[i]}});
    j["residuals"] = res;  // observed − fitted, per row
    if (!f.out.empty()) j["out"] = f.out;
    if (!f.plot.empty()) j["plot"] = f.plot;
    j["options"] = schema::ToJson(o);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fit.BriefReport() << "\n";
    for (std::size_t i = 0; i < fit.parameter_names.size(); ++i)
      std::printf("  %-6s = %12.6g +- %.3g N/m^3   (dimensionless %.5g)\n", fit.parameter_names[i].c_str(),
                  fit.parameters[static_cast<Eigen::Index>(i)],
                  fit.standard_errors[static_cast<Eigen::Index>(i)], fit.law.terms[i].value);
    std::cout << "generic shape scaled: " << generic.BriefReport() << "\n";
    if (!f.out.empty()) std::cout << "wrote " << f.out << "\n";
  }
}

struct AlphaFlags {
  std::string medium, compare, plot;
  double zeta_N_m3 = kNaN;
  bool json = false;

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("medium", medium, Doc("3D RFT set").DefaultDoc("Li's generic shape"));
    a.Visit("zeta_N_m3", zeta_N_m3, Doc("zeta of the generic shape [N/m^3]").Range(1e-9, 1e15).DefaultDoc("1e6"));
    a.Visit("compare", compare, Doc("a second set drawn dashed, or 'generic'"));
    a.Visit("plot", plot, Doc("FILE.png|svg"));
    a.Visit("json", json, Doc("print the law on a 15-degree grid"));
  }
};

void RunAlpha(const AlphaFlags& f) {
  if (f.plot.empty() && !f.json) throw Error("give --plot FILE.png|svg and/or --json");
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  if (!f.medium.empty() && !std::isnan(f.zeta_N_m3)) throw Error("give --medium or --zeta-N-m3, not both");
  rft3d::LiSeries law;
  std::string label;
  if (!f.medium.empty()) {
    const rft3d::Rft3dSet s = rft3d::LoadRft3dSet(f.medium);
    law = s.law;
    label = f.medium + (s.name.empty() ? "" : " (" + s.name + ")");
  } else {
    const double z = std::isnan(f.zeta_N_m3) ? 1e6 : f.zeta_N_m3;
    RequireInRange(z, 1e-9, 1e15, "--zeta-N-m3");
    law = rft3d::LiSeries::Generic(z);
    label = "Li 2013 generic, zeta = " + FormatNumber(z) + " N/m^3";
  }
  rft3d::LiSeries cmp;
  std::string cmp_label;
  const bool has_cmp = !f.compare.empty();
  if (has_cmp) {
    if (f.compare == "generic") {
      cmp = rft3d::LiSeries::Generic(law.zeta_N_m3);
      cmp_label = "Li's generic shape with the same zeta";
    } else {
      const rft3d::Rft3dSet s = rft3d::LoadRft3dSet(f.compare);
      cmp = s.law;
      cmp_label = f.compare;
    }
  }
  if (!f.plot.empty()) PlotMaps(f.plot, law, label, has_cmp ? &cmp : nullptr, cmp_label, nullptr);
  if (f.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (double b = -90; b <= 90; b += 15)
      for (double g = -90; g <= 90; g += 15) {
        const rft3d::Alpha a = law.EvaluateAngles(b * kDeg, g * kDeg);
        rows.push_back({{"beta_deg", b}, {"gamma_deg", g}, {"alpha_x_N_m3", a.x_N_m3}, {"alpha_z_N_m3", a.z_N_m3}});
      }
    std::cout << nlohmann::json{{"law", label},
                                {"zeta_N_m3", law.zeta_N_m3},
                                {"grid", rows},
                                {"options", schema::ToJson(f)}}
                     .dump(2)
              << "\n";
  }
}

std::string CommandLine(CLI::App* sub, const std::string& prefix) {
  std::string s = prefix;
  for (const CLI::Option* opt : sub->get_options()) {
    if (opt->count() == 0 || opt->get_name() == "--help") continue;
    s += " " + opt->get_name();
    for (const auto& v : opt->results()) s += " " + v;
  }
  return s;
}

void AddRft3dCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "rft3d", "3D granular RFT (Li, Zhang & Goldman 2013) for any rigid body and motion (docs/rft3d.md)");
  cmd->require_subcommand(1);
  auto f = std::make_shared<Rft3dFlags>();

  auto body_sub = [&](const char* name, const char* help, bool trajectory) {
    CLI::App* s = cmd->add_subcommand(name, help);
    BindFlags(s, f->body);
    AddMediumFlags(s, f->medium, f->evaluate);
    AddOutputFlags(s, f->out, trajectory);
    return s;
  };
  CLI::App* force = body_sub("force", "force and torque on a body at one pose and twist", false);
  force->add_option("--position-m", f->position, "X,Y,Z of the body's reference point")->capture_default_str();
  force->add_option("--orientation-deg", f->orientation, "roll,pitch,yaw about the world x, y, z")
      ->capture_default_str();
  force->add_option("--velocity-m-s", f->velocity, "VX,VY,VZ of the reference point")->required();
  force->add_option("--angular-velocity-rad-s", f->angular_velocity, "WX,WY,WZ (world frame)")
      ->capture_default_str();

  CLI::App* wheel = body_sub("wheel", "a wheel rolling with slip: drawbar pull, torque, sinkage", true);
  BindFlags(wheel, f->wheel, {.skip = {"radius_m", "axle_z_m", "duration_s", "start_angle_rad"}, .group = ""});
  wheel->add_option("--sinkage-m", f->sinkage_m, "rim depth below the surface");
  wheel->add_option("--load-N", f->load_N, "vertical load: solve the sinkage that carries it");
  wheel->add_option("--duration-s", f->duration_s, "trajectory length (default one revolution)");
  wheel->add_option("--phases", f->phases, "rotation phases averaged per grouser pitch for --load-N")
      ->capture_default_str();

  CLI::App* leg = body_sub("leg", "a leg rotating about its hip (the C-leg of Li 2013)", true);
  leg->add_option("--hip-m", f->hip, "X,Y,Z of the hip (the body's origin)")->capture_default_str();
  leg->add_option("--hip-velocity-m-s", f->hip_velocity, "VX,VY,VZ of the hip")->capture_default_str();
  BindFlags(leg, f->leg, {.skip = {"start_angle_rad", "sweep_rad"}, .group = ""});
  leg->add_option("--start-deg", f->start_deg, "body rotation about +y at the start")->capture_default_str();
  leg->add_option("--sweep-deg", f->sweep_deg, "total rotation")->capture_default_str();

  CLI::App* intrude = body_sub("intrude", "a body translating along a line (a plate intruding at angle gamma)", true);
  intrude->add_option("--start-m", f->start, "X,Y,Z at the start")->capture_default_str();
  intrude->add_option("--orientation-deg", f->orientation, "roll,pitch,yaw")->capture_default_str();
  intrude->add_option("--gamma-deg", f->gamma_deg, "direction (cos g, 0, -sin g): 90 straight down");
  intrude->add_option("--direction", f->direction, "X,Y,Z direction instead of --gamma-deg");
  BindFlags(intrude, f->intrude, {.skip = {"distance_m"}, .group = ""});  // --speed-m-s, --steps
  intrude->add_option("--distance-m", f->distance_m, "distance travelled [m]");

  CLI::App* sink = body_sub("sink", "the depth at which a body pushed straight down carries a load", false);
  sink->add_option("--load-N", f->load_N, "the vertical load")->required();
  sink->add_option("--orientation-deg", f->orientation, "roll,pitch,yaw")->capture_default_str();

  for (auto [sub, run] : std::initializer_list<std::pair<CLI::App*, void (*)(const Rft3dFlags&)>>{
           {force, RunForce}, {wheel, RunWheel}, {leg, RunLeg}, {intrude, RunIntrude}, {sink, RunSink}}) {
    sub->callback([f, sub = sub, run = run]() {
      f->command = sub->get_name();
      f->command_line = CommandLine(sub, "grft rft3d " + sub->get_name());
      run(*f);
    });
  }

  auto ff = std::make_shared<FitFlags>();
  CLI::App* fit = cmd->add_subcommand("fit", "fit Li 2013's Fourier form to an alpha map (Ceres), write a 3D RFT set");
  fit->add_option("--table", ff->table, "map: beta_deg, gamma_deg, alpha_x_N_m3, alpha_z_N_m3 [, *_std_N_m3]")
      ->required();
  fit->add_option("--out", ff->out, "parameter set to write (TOML)");
  fit->add_option("--name", ff->name, "name of the written set");
  BindFlags(fit, ff->options);
  fit->add_option("--plot", ff->plot, "fitted maps over the data beside the generic shape (FILE.png|svg)");
  fit->add_flag("--json", ff->json, "print JSON");
  fit->callback([ff, fit]() {
    ff->command_line = CommandLine(fit, "grft rft3d fit");
    RunFit(*ff);
  });

  auto af = std::make_shared<AlphaFlags>();
  CLI::App* alpha = cmd->add_subcommand("alpha", "plot or list a law's alpha_x, alpha_z against beta and gamma");
  BindFlags(alpha, *af);
  alpha->callback([af]() { RunAlpha(*af); });
}

}  // namespace

GRFT_REGISTER_COMMAND(AddRft3dCommand, 75)

}  // namespace grft::cli
