#include "grft/rft3d/setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/rft3d/mesh_io.hpp"

namespace grft::rft3d {

BodySetup MakeBody(const BodySpec& b) {
  const bool mesh = !b.mesh.empty();
  if (mesh == !b.body.empty()) throw Error("give exactly one body: --body KIND or --mesh FILE");
  std::optional<BodyKind> kind;
  if (!mesh) kind = ParseEnum<BodyKind>(b.body, "--body");
  const std::string what = mesh ? "--mesh" : "--body " + std::string(EnumName(*kind));
  auto need = [](double v, const char* flag, const std::string& for_what) {
    if (std::isnan(v)) throw Error(std::string(flag) + " is required for " + for_what);
    RequireInRange(v, 1e-6, 100.0, flag);
    return v;
  };
  auto unused = [&](double v, const char* flag) {
    if (!std::isnan(v)) throw Error(std::string(flag) + " does not apply to " + what);
  };
  auto h_for = [&](double size) {
    if (std::isnan(b.element_size_m)) return size / 20.0;
    RequireInRange(b.element_size_m, 1e-6, 100.0, "--element-size-m");
    return b.element_size_m;
  };
  if (!std::isnan(b.arc_deg) && kind != BodyKind::C_LEG)
    throw Error(std::string("--arc-deg applies to --body c-leg only, not ") + what);
  for (auto [given, flag] : {std::pair{b.grousers > 0, "--grousers"},
                             {!std::isnan(b.grouser_height_m), "--grouser-height-m"},
                             {!std::isnan(b.grouser_thickness_m), "--grouser-thickness-m"}})
    if (given && kind != BodyKind::WHEEL)
      throw Error(std::string(flag) + " applies to --body wheel only, not " + what);
  BodySetup s;
  Record& info = s.info;
  if (mesh) {
    for (auto [v, f] : {std::pair{b.length_m, "--length-m"}, {b.width_m, "--width-m"},
                        {b.height_m, "--height-m"}, {b.thickness_m, "--thickness-m"},
                        {b.radius_m, "--radius-m"}})
      unused(v, f);
    RequireInRange(b.mesh_scale, 1e-12, 1e12, "--mesh-scale");
    MeshReadOptions o;
    o.scale_to_m = b.mesh_scale;
    if (!std::isnan(b.element_size_m)) {
      RequireInRange(b.element_size_m, 1e-6, 100.0, "--element-size-m");
      o.max_edge_m = b.element_size_m;
    }
    s.body = ReadMeshBody(b.mesh, o);
    info.Set("kind", "mesh").Set("file", b.mesh).Set("scale_to_m", b.mesh_scale);
  } else if (kind == BodyKind::PLATE) {
    unused(b.height_m, "--height-m");
    unused(b.radius_m, "--radius-m");
    const double lx = need(b.length_m, "--length-m", "a plate"), wy = need(b.width_m, "--width-m", "a plate"),
                 tz = need(b.thickness_m, "--thickness-m", "a plate");
    s.body = MakePlate(lx, wy, tz, h_for(std::max(lx, wy)));
    info.Set("kind", "plate").Set("length_m", lx).Set("width_m", wy).Set("thickness_m", tz);
  } else if (kind == BodyKind::BOX) {
    unused(b.thickness_m, "--thickness-m");
    unused(b.radius_m, "--radius-m");
    const double lx = need(b.length_m, "--length-m", "a box"), wy = need(b.width_m, "--width-m", "a box"),
                 lz = need(b.height_m, "--height-m", "a box");
    s.body = MakeBox(lx, wy, lz, h_for(std::max({lx, wy, lz})));
    info.Set("kind", "box").Set("length_m", lx).Set("width_m", wy).Set("height_m", lz);
  } else if (kind == BodyKind::CYLINDER) {
    unused(b.width_m, "--width-m");
    unused(b.height_m, "--height-m");
    unused(b.thickness_m, "--thickness-m");
    const double r = need(b.radius_m, "--radius-m", "a cylinder"),
                 ly = need(b.length_m, "--length-m", "a cylinder (its length along y)");
    s.body = MakeCylinder(r, ly, h_for(std::max(2 * r, ly)));
    info.Set("kind", "cylinder").Set("radius_m", r).Set("length_m", ly);
  } else if (kind == BodyKind::SPHERE) {
    for (auto [v, f] : {std::pair{b.length_m, "--length-m"}, {b.width_m, "--width-m"},
                        {b.height_m, "--height-m"}, {b.thickness_m, "--thickness-m"}})
      unused(v, f);
    const double r = need(b.radius_m, "--radius-m", "a sphere");
    s.body = MakeSphere(r, h_for(2 * r));
    info.Set("kind", "sphere").Set("radius_m", r);
  } else if (kind == BodyKind::C_LEG) {
    unused(b.length_m, "--length-m");
    unused(b.height_m, "--height-m");
    const double r = need(b.radius_m, "--radius-m", "a c-leg"), t = need(b.thickness_m, "--thickness-m", "a c-leg"),
                 wy = need(b.width_m, "--width-m", "a c-leg");
    const double arc = std::isnan(b.arc_deg) ? 180.0 : b.arc_deg;
    if (!(arc > 0 && arc < 360)) throw Error("--arc-deg " + FormatNumber(arc) + " is outside (0, 360)");
    s.body = MakeCLeg(r, t, wy, arc, h_for(2 * r));
    info.Set("kind", "c-leg").Set("radius_m", r).Set("thickness_m", t).Set("width_m", wy).Set("arc_deg", arc);
  } else if (kind == BodyKind::WHEEL) {
    unused(b.length_m, "--length-m");
    unused(b.height_m, "--height-m");
    unused(b.thickness_m, "--thickness-m");
    const double r = need(b.radius_m, "--radius-m", "a wheel"), wy = need(b.width_m, "--width-m", "a wheel");
    const int ng = b.grousers;
    double gh = 0.0, gt = 0.0;
    if (ng > 0) {
      gh = need(b.grouser_height_m, "--grouser-height-m", "a wheel with grousers");
      gt = need(b.grouser_thickness_m, "--grouser-thickness-m", "a wheel with grousers");
    } else if (!std::isnan(b.grouser_height_m) || !std::isnan(b.grouser_thickness_m)) {
      throw Error("--grouser-height-m and --grouser-thickness-m need --grousers N > 0");
    }
    s.body = MakeWheel(r, wy, ng, gh, gt, h_for(2 * r));
    info.Set("kind", "wheel")
        .Set("radius_m", r)
        .Set("width_m", wy)
        .Set("grousers", ng)
        .Set("grouser_height_m", gh)
        .Set("grouser_thickness_m", gt);
  }
  info.Set("name", s.body.name).Set("elements", s.body.elements.size()).Set("area_m2", s.body.TotalArea());
  return s;
}

MediumSetup MakeMedium(const MediumSpec& m, const EvaluateOptions& evaluate) {
  MediumSetup s;
  const int given = (!m.medium.empty()) + (!std::isnan(m.zeta_N_m3)) + (!m.plate_stress.empty());
  if (given > 1) throw Error("give at most one medium: --medium SET.toml, --zeta-N-m3 Z or --plate-stress TABLE.csv");
  s.options = evaluate;
  if (!std::isnan(m.table_depth_m) && m.plate_stress.empty())
    throw Error("--table-depth-m applies to --plate-stress only");
  if (!m.medium.empty()) {
    const Rft3dSet set = LoadRft3dSet(m.medium);
    s.law = std::make_shared<LiElementLaw>(set.law);
    s.info.Set("kind", "li2013")
        .Set("file", m.medium)
        .Set("name", set.name)
        .Set("zeta_N_m3", set.law.zeta_N_m3)
        .Set("terms", set.law.terms.size());
  } else if (!m.plate_stress.empty()) {
    const lift::PlateTable t = lift::ReadPlateTable(m.plate_stress);
    double d = t.depth_m;
    if (!std::isnan(m.table_depth_m)) {
      RequireInRange(m.table_depth_m, 1e-9, 1000, "--table-depth-m");
      d = m.table_depth_m;
    }
    if (!(d > 0))
      throw Error("--plate-stress " + m.plate_stress +
                  ": the table has no '# depth_m:' metadata; give --table-depth-m");
    s.law = std::make_shared<PlateElementLaw>(
        std::make_shared<lift::TablePlateLaw>(t.alpha_rad, t.sigma_Pa, t.tau_Pa, d, m.plate_stress));
    s.info.Set("kind", "plate-stress").Set("file", m.plate_stress).Set("reference_depth_m", d);
  } else {
    const double z = std::isnan(m.zeta_N_m3) ? 1e6 : m.zeta_N_m3;
    RequireInRange(z, 1e-9, 1e15, "--zeta-N-m3");
    s.law = std::make_shared<LiElementLaw>(LiSeries::Generic(z));
    s.info.Set("kind", "li2013-generic")
        .Set("zeta_N_m3", z)
        .Set("zeta_source", std::isnan(m.zeta_N_m3) ? "default (1 N/cm^3)" : "--zeta-N-m3");
  }
  s.info.Set("law", s.law->Describe())
      .Set("surface_z_m", evaluate.surface_z_m)
      .Set("out_of_plane", std::string(EnumName(evaluate.out_of_plane)));
  return s;
}

ForceResult EvaluateSubmergedForces(const Body& body, const ElementLaw& law, const Pose& pose,
                                    const Twist& twist, const EvaluateOptions& options) {
  ForceResult r = EvaluateForces(body, law, pose, twist, options);
  if (r.submerged_area_m2 == 0)
    throw Error("the body is entirely above the free surface (z = " + FormatNumber(options.surface_z_m) +
                " m): lower --position-m or raise --surface-z-m");
  return r;
}

WheelRolling DefaultWheelRolling() {
  WheelRolling w;
  w.steps = 360;
  return w;
}

LegRotation DefaultLegRotation() {
  LegRotation l;
  l.steps = 181;
  return l;
}

LinearIntrusion DefaultLinearIntrusion() {
  LinearIntrusion li;
  li.steps = 101;
  return li;
}

void CheckWheelInputs(const BodySpec& body, const WheelInputs& in) {
  if (body.mesh.empty() && body.body.empty()) throw Error("give the wheel: --body wheel ... or --mesh FILE");
  if (std::isnan(body.radius_m)) throw Error("--radius-m is required (the rim radius R of the slip)");
  if (std::isnan(in.sinkage_m) == std::isnan(in.load_N))
    throw Error("give exactly one of --sinkage-m D (rim depth below the surface) or --load-N W");
}

TrajectoryRun RollWheel(const BodySetup& body, const MediumSetup& m, const BodySpec& spec, WheelRolling w,
                        const WheelInputs& in) {
  CheckWheelInputs(spec, in);
  TrajectoryRun run;
  Record& info = run.info;
  w.radius_m = spec.radius_m;
  w.duration_s = std::isnan(in.duration_s) ? 2 * kPi / w.angular_speed_rad_s : in.duration_s;
  std::string err;
  w.axle_z_m = 0.0;
  if (!w.IsValid(&err)) throw Error(err);
  if (!std::isnan(in.load_N)) {
    const SinkageResult s = WheelSinkage(body.body, *m.law, w, std::max(0, spec.grousers), in.phases, in.load_N, m.options);
    w.axle_z_m = s.reference_z_m;
    info.Set("load_N", in.load_N).Set("sinkage_m", s.sinkage_m).Set("sinkage_converged", s.converged);
  } else {
    RequireInRange(in.sinkage_m, -100.0, 100.0, "--sinkage-m");
    w.axle_z_m = m.options.surface_z_m + w.radius_m - in.sinkage_m;
    info.Set("sinkage_m", in.sinkage_m);
  }
  info.Set("slip", w.slip)
      .Set("angular_speed_rad_s", w.angular_speed_rad_s)
      .Set("forward_speed_m_s", (1 - w.slip) * w.angular_speed_rad_s * w.radius_m)
      .Set("axle_z_m", w.axle_z_m);
  run.trajectory = RunTrajectory(body.body, *m.law, w, m.options);
  run.wheel = w;
  const ForceResult mean = MeanForces(run.trajectory);
  info.Set("drawbar_pull_N", mean.force_N.x()).Set("driving_torque_N_m", -mean.torque_N_m.y());
  return run;
}

Vec3 IntrusionDirection(double gamma_deg, const Vec3* direction, const std::string& direction_text) {
  if (std::isnan(gamma_deg) == (direction == nullptr))
    throw Error("give exactly one of --gamma-deg G (direction (cos G, 0, -sin G)) or --direction X,Y,Z");
  if (!std::isnan(gamma_deg)) {
    RequireInRange(gamma_deg, -180.0, 180.0, "--gamma-deg");
    return Vec3(std::cos(gamma_deg * kDeg), 0.0, -std::sin(gamma_deg * kDeg));
  }
  if (!(direction->norm() > 0)) throw Error("--direction " + direction_text + ": must not be zero");
  return direction->normalized();
}

void RequireSubmerged(const Trajectory& t, const EvaluateOptions& options) {
  bool any = false;
  for (const auto& s : t.samples) any = any || s.forces.submerged_area_m2 > 0;
  if (!any)
    throw Error("the body is above the free surface (z = " + FormatNumber(options.surface_z_m) +
                " m) at every step of the trajectory");
}

AlphaMapFit FitAlphaMap(const Table& t, const AlphaFitOptions& o, const std::string& table_name,
                        const std::string& set_name, const std::string& command) {
  AlphaMapFit out;
  out.samples = AlphaSamplesFromTable(t);
  out.fit = FitAlpha(out.samples, o);
  AlphaFitOptions g;
  g.form = AlphaFitForm::GENERIC_SCALED;
  g.covariance_scaling = o.covariance_scaling;
  out.generic = FitAlpha(out.samples, g);
  std::vector<std::pair<std::string, std::string>> prov{
      {"source", "grft rft3d fit (Ceres) of Li 2013's Fourier form to " + table_name}};
  for (const char* k : {"medium", "scene", "packing", "bed_seed", "command"})
    if (t.HasMeta(k)) prov.emplace_back(std::string("table_") + k, t.Meta(k));
  prov.emplace_back("fit_command", command);
  prov.emplace_back("generic_scaled_zeta_N_m3", FormatNumber(out.generic.zeta_N_m3));
  prov.emplace_back("generic_scaled_reduced_chi2", FormatNumber(out.generic.reduced_chi2));
  out.set = FittedSet(out.fit, set_name, prov);
  const auto& b = t.Column("beta_deg");
  const auto& gm = t.Column("gamma_deg");
  out.beta_deg.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(out.samples.size()));
  out.gamma_deg.assign(gm.begin(), gm.begin() + static_cast<std::ptrdiff_t>(out.samples.size()));
  return out;
}

}  // namespace grft::rft3d
