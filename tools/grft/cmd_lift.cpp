// grft lift: drag and lift on an intruder's cross-section from plate
// elements (thesis Sec. 4.4), with plate stresses from a σ(α), τ(α) table,
// the Coulomb wedge model (Sec. 4.5, optionally fitted to a table with
// Ceres) or the 3D RFT of Li, Zhang & Goldman (2013); a sweep over wedge
// angle (Fig. 49); and tabulation of a law (data/plate/*.csv).
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/core/table.hpp"
#include "grft/core/units.hpp"
#include "grft/core/record_json.hpp"
#include "grft/lift/law_setup.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/shape_integral.hpp"
#include "grft/lift/wedge_fit.hpp"
#include "grft/lift/wedge_model.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LiftFlags {
  std::string stress, model, shape;
  double size_m = kNaN, table_depth_m = kNaN;
  double wedge_length_m = kNaN;
  /// --depth-m, --length-m, --quadrature, --rel-tol (declared by the library).
  lift::IntegrationOptions integration;
  lift::PlateModelOptions models;
  std::string wedge_friction, fit_wedge;
  bool fit_gamma = false;
  std::string sweep_wedge, output, write_table, table_alpha = "0:180:1";
  bool no_depth_correction = false;
  bool json = false;
  std::string plot;
};

std::string LawTitle(const std::string& kind) {
  if (kind == "wedge") return "Coulomb wedge model (Sec. 4.5)";
  if (kind == "li2013") return "Li et al. 2013 RFT";
  return "plate table";
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The plate law from the flags: the tables read here, the law built by the
// library (lift/law_setup.hpp, shared with the Python module).
lift::PlateLawSetup MakeLaw(const LiftFlags& f, std::optional<lift::PlateModel> model) {
  lift::PlateLawSpec spec;
  if (!f.stress.empty()) spec.stress = lift::ReadPlateTable(f.stress);
  spec.table_depth_m = f.table_depth_m;
  spec.model = model;
  spec.models = f.models;
  if (!f.stress.empty()) return lift::MakePlateLaw(spec);
  if (model == lift::PlateModel::WEDGE) {
    if (!f.wedge_friction.empty()) spec.wedge_friction = lift::ReadPlateTable(f.wedge_friction);
    if (!f.fit_wedge.empty()) spec.fit_wedge = lift::ReadPlateTable(f.fit_wedge);
  }
  spec.fit_gamma = f.fit_gamma;
  spec.depth_m = f.integration.depth_m;
  return lift::MakePlateLaw(spec);
}

nlohmann::json LawJson(const lift::PlateLawSetup& law) {
  nlohmann::json j = ToJson(law.info);
  if (law.fit_info) j["fit"] = ToJson(*law.fit_info);
  return j;
}

lift::IntegrationOptions MakeOptions(const LiftFlags& f) {
  lift::IntegrationOptions o = f.integration;
  o.depth_correction = !f.no_depth_correction;
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  return o;
}

void PlotShape(const std::string& path, const lift::Shape& shape, const lift::PlateLaw& law,
               double depth_m, const lift::ShapeForces& r) {
  const double span = std::max(shape.x_max() - shape.x_min(), shape.z_max() - shape.z_min());
  const auto samples = lift::SampleLeadingSurface(shape, law, depth_m, span / 30);
  double fmax = 0;
  for (const auto& s : samples)
    if (s.traction.ok) fmax = std::max(fmax, std::hypot(s.traction.f.fx_Pa, s.traction.f.fz_Pa));
  const double scale = fmax > 0 ? 0.45 * span / fmax : 0;
  std::ostringstream outline, arrows, lead;
  outline.precision(10);
  arrows.precision(10);
  for (const auto& p : shape.Outline()) outline << p.x * 100 << " " << p.z * 100 << "\n";
  // Arrows: the traction the grains exert on the element, drawn ending on
  // the surface (as in Fig. 43).
  for (const auto& s : samples) {
    if (!s.traction.ok) continue;
    const double dx = s.traction.f.fx_Pa * scale, dz = s.traction.f.fz_Pa * scale;
    arrows << (s.p.x - dx) * 100 << " " << (s.p.z - dz) * 100 << " " << dx * 100 << " " << dz * 100 << "\n";
    lead << s.p.x * 100 << " " << s.p.z * 100 << "\n";
  }
  std::ostringstream gp;
  gp.precision(4);
  gp << "set title \"" << shape.name() << " at depth " << depth_m * 100 << " cm: drag " << r.drag_N
     << " N, lift " << r.lift_N << " N\" noenhanced\n"
     << "set size ratio -1\nset xlabel 'x (cm), motion to the right'\nset ylabel 'z (cm)'\n"
     << "set grid\nset key below font 'Sans,9'\n"
     << "set offsets graph 0.35, graph 0.1, graph 0.15, graph 0.15\n"
     << "plot $d0 using 1:2 with lines lw 2 lc rgb '#444444' title 'cross-section', "
     << "$d2 using 1:2 with points pt 7 ps 0.5 lc rgb '#d62728' title 'leading surface', "
     << "$d1 using 1:2:3:4 with vectors head filled lw 1.5 lc rgb '#2ca02c' title 'traction on the surface'\n";
  RunGnuplot(path, gp.str(), {outline.str(), arrows.str(), lead.str()}, 640, 560);
}

void RunLift(const LiftFlags& f) {
  // ---- validate everything before computing ----
  const int sources = (!f.stress.empty()) + (!f.model.empty());
  if (sources != 1)
    throw Error("give exactly one plate law: --stress FILE.csv or --model " + EnumAllowed<lift::PlateModel>());
  std::optional<lift::PlateModel> model;
  if (!f.model.empty()) model = ParseEnum<lift::PlateModel>(f.model, "--model");
  if (!f.fit_wedge.empty() && model != lift::PlateModel::WEDGE) throw Error("--fit-wedge needs --model wedge");
  const bool sweep = !f.sweep_wedge.empty(), table = !f.write_table.empty();
  if (sweep + table + (!f.shape.empty()) != 1)
    throw Error("give exactly one of --shape SPEC, --sweep-wedge FROM:TO:STEP or --write-table FILE");
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  const double depth_m = f.integration.depth_m, length_m = f.integration.length_m;
  if (!table && std::isnan(depth_m))
    throw Error("--depth-m is required: the depth below the free surface of the shape's vertical mid-point");
  std::vector<double> sweep_deg, table_deg;
  if (sweep) {
    sweep_deg = ParseRange(f.sweep_wedge, "--sweep-wedge");
    for (double a : sweep_deg)
      if (!(a > 0 && a < 180))
        throw Error("--sweep-wedge " + f.sweep_wedge + ": wedge angle " + FormatNumber(a) +
                    " deg is outside (0, 180) deg");
    if (std::isnan(f.size_m)) throw Error("--sweep-wedge needs --size-m (the wedge height H)");
    RequireInRange(f.size_m, 1e-9, 100, "--size-m");
  }
  if (table) {
    table_deg = ParseRange(f.table_alpha, "--table-alpha");
    for (double a : table_deg) RequireInRange(a, 0, 180, "--table-alpha");
  }
  const lift::IntegrationOptions options = table ? lift::IntegrationOptions{} : MakeOptions(f);
  const lift::PlateLawSetup law = MakeLaw(f, model);
  // The record of the options used (schema::ToJson of each declared struct).
  nlohmann::json used = nlohmann::json::object();
  if (!table) used["integration"] = schema::ToJson(options);
  if (model == lift::PlateModel::WEDGE) used["wedge"] = schema::ToJson(f.models.wedge);
  if (model == lift::PlateModel::LI2013) used["li"] = schema::ToJson(f.models.li);

  // ---- tabulate a law ----
  if (table) {
    double d = std::isfinite(depth_m) ? depth_m : law.reference_depth_m;
    if (!std::isfinite(d)) throw Error("--write-table with --model li2013 needs --depth-m");
    Table t = lift::MakePlateTable(
        *law.law, table_deg, d,
        {{"source", "model-generated by grft lift (not DEM, not measured)"},
         {"law", law.law->Describe()},
         {"generator", "grft lift " GRFT_VERSION},
         {"convention", "alpha: tangent angle from the motion (+x), leading-face normal (sin a, -cos a); "
                        "tau > 0 pushes the face toward its upper edge; fx along the motion, fz up"}});
    WriteCsv(t, f.write_table);
    if (!f.plot.empty()) {
      std::ostringstream d0;
      d0.precision(10);
      for (std::size_t i = 0; i < t.rows(); ++i)
        d0 << t.At(i, 0) << " " << t.At(i, 1) / 1000 << " " << t.At(i, 2) / 1000 << " "
           << t.At(i, 3) / 1000 << " " << t.At(i, 4) / 1000 << "\n";
      std::ostringstream gp;
      gp << "set title \"" << law.law->Describe().substr(0, 90) << "\\n at depth " << d
         << " m\" noenhanced font 'Sans,9'\n"
         << "set xlabel 'plate angle {/Symbol a} (deg)'\nset ylabel 'stress (kPa)'\nset grid\n"
         << "set xrange [0:180]\nset xtics 30\nset key top right\n"
         << "plot $d0 u 1:2 w l lw 2 lc rgb '#000000' t '{/Symbol s}', "
         << "$d0 u 1:3 w l lw 2 dt 2 lc rgb '#7f7f7f' t '{/Symbol t}', "
         << "$d0 u 1:(-$4) w l lw 2 lc rgb '#1f77b4' t '|f_x| (drag)', "
         << "$d0 u 1:5 w l lw 2 lc rgb '#d62728' t 'f_z (lift)', 0 w l lc rgb '#999999' notitle\n";
      RunGnuplot(f.plot, gp.str(), {d0.str()});
    }
    if (f.json) {
      std::cout << nlohmann::json{{"law", LawJson(law)}, {"table", f.write_table}, {"rows", t.rows()},
                                  {"depth_m", d}, {"options", used}}.dump(2)
                << "\n";
    } else {
      std::cout << "wrote " << t.rows() << " rows to " << f.write_table << " (" << law.law->Describe()
                << ", depth " << d << " m)\n";
    }
    return;
  }

  // ---- sweep over wedge angle (Fig. 49) ----
  if (sweep) {
    // The wedges' forces from the library (lift/law_setup.hpp), then the table.
    const lift::WedgeSweep w = lift::SweepWedge(sweep_deg, f.size_m, f.wedge_length_m, *law.law, options);
    Table t({"alpha_deg", "drag_N", "lift_N", "force_x_N", "force_z_N"});
    t.SetMeta("generator", "grft lift " GRFT_VERSION);
    t.SetMeta("law", law.law->Describe());
    t.SetMeta("shape", "wedge (flat top and bottom, vertical back), height " + FormatNumber(f.size_m) +
                           " m, mean length " + FormatNumber(w.mean_length_m) + " m");
    t.SetMeta("depth_m", FormatNumber(depth_m));
    t.SetMeta("length_m", FormatNumber(length_m));
    nlohmann::json pts = nlohmann::json::array();
    for (std::size_t i = 0; i < w.forces.size(); ++i) {
      const double a = w.alpha_deg[i];
      const lift::ShapeForces& r = w.forces[i];
      t.AddRow({a, r.drag_N, r.lift_N, r.force_x_N, r.force_z_N});
      pts.push_back({{"alpha_deg", a}, {"drag_N", r.drag_N}, {"lift_N", r.lift_N}});
    }
    if (!f.plot.empty()) {
      std::ostringstream d0;
      d0.precision(10);
      for (std::size_t i = 0; i < t.rows(); ++i) d0 << t.At(i, 0) << " " << t.At(i, 1) << " " << t.At(i, 2) << "\n";
      std::ostringstream gp;
      gp << "set title \"wedges of height " << f.size_m * 100 << " cm at depth " << depth_m * 100
         << " cm, " << LawTitle(law.kind) << "\" noenhanced\n"
         << "set xlabel 'wedge angle {/Symbol a} (deg)'\nset ylabel 'force (N)'\nset grid\n"
         << "set key top right\nset xtics 15\n"
         << "plot $d0 u 1:2 w lp pt 6 lw 2 lc rgb '#1f77b4' t 'drag', "
         << "$d0 u 1:3 w lp pt 7 lw 2 lc rgb '#d62728' t 'lift', 0 w l lc rgb '#999999' notitle\n";
      RunGnuplot(f.plot, gp.str(), {d0.str()});
    }
    if (!f.output.empty()) WriteCsv(t, f.output);
    if (f.json) {
      std::cout << nlohmann::json{{"law", LawJson(law)}, {"points", pts},         {"depth_m", depth_m},
                                  {"size_m", f.size_m}, {"length_m", length_m}, {"options", used}}.dump(2)
                << "\n";
    } else if (f.output.empty()) {
      std::cout << t.ToCsv();
    }
    return;
  }

  // ---- one shape ----
  const lift::Shape shape = lift::Shape::FromSpec(f.shape, f.size_m, f.wedge_length_m);
  const lift::ShapeForces r = lift::IntegrateShape(shape, *law.law, options);
  if (!r.IsUsable()) throw Error(f.shape + ": " + r.message);
  if (!f.plot.empty()) PlotShape(f.plot, shape, *law.law, depth_m, r);
  if (f.json) {
    nlohmann::json j{{"law", LawJson(law)},
                     {"law_description", law.law->Describe()},
                     {"shape", shape.name()},
                     {"size_m", Num(f.size_m)},
                     {"depth_m", depth_m},
                     {"length_m", length_m},
                     {"depth_correction", options.depth_correction},
                     {"quadrature", EnumName(options.quadrature)},
                     {"status", EnumName(r.status)},
                     {"drag_N", r.drag_N},
                     {"lift_N", r.lift_N},
                     {"force_x_N", r.force_x_N},
                     {"force_z_N", r.force_z_N},
                     {"abs_error_N", r.abs_error_N},
                     {"leading_length_m", r.leading_length_m},
                     {"alpha_min_deg", Num(lift::TidyDegrees(r.alpha_min_rad))},
                     {"alpha_max_deg", Num(lift::TidyDegrees(r.alpha_max_rad))},
                     {"evaluations", r.evaluations}};
    if (!f.plot.empty()) j["plot"] = f.plot;
    j["options"] = used;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ostringstream os;
  os.precision(6);
  os << "law               " << law.law->Describe() << "\n";
  if (!law.fit_report.empty()) os << "wedge fit         " << law.fit_report << "\n";
  os << "shape             " << shape.name();
  if (std::isfinite(f.size_m)) os << ", size " << f.size_m << " m";
  os << ", depth " << depth_m << " m, length " << length_m << " m\n"
     << "leading surface   " << r.leading_length_m << " m of outline, alpha " << lift::TidyDegrees(r.alpha_min_rad)
     << " .. " << lift::TidyDegrees(r.alpha_max_rad) << " deg"
     << (options.depth_correction ? ", depth-corrected (z/d)" : ", no depth correction") << "\n"
     << "drag_N            " << r.drag_N << "\n"
     << "lift_N            " << r.lift_N << "\n";
  if (!f.plot.empty()) os << "plot              " << f.plot << "\n";
  std::cout << os.str();
}
}  // namespace

void AddLiftCommand(CLI::App& app) {
  auto f = std::make_shared<LiftFlags>();
  CLI::App* cmd = app.add_subcommand(
      "lift", "drag and lift on an intruder's cross-section from plate elements (Sec. 4.4-4.6)");
  cmd->add_option("--stress", f->stress,
                  "plate table CSV (alpha_deg, sigma_Pa, tau_Pa; '# depth_m:' metadata)");
  static const std::string model_help = "plate law from a model: " + EnumAllowed<lift::PlateModel>() +
                                        " (Sec. 4.5 | Li et al. 2013)";
  cmd->add_option("--model", f->model, model_help);
  static const std::string shape_help = lift::ShapeSpecAllowed() + " (x_m,z_m)";
  cmd->add_option("--shape", f->shape, shape_help);
  cmd->add_option("--size-m", f->size_m, "diameter / side / wedge height H [m]");
  // --depth-m, --length-m, --quadrature, --rel-tol from lift::IntegrationOptions.
  BindFlags(cmd, f->integration,
            {.skip = {"abs_tol_N_m", "points_per_panel", "panels_per_piece", "depth_correction",
                      "split_at_breakpoints"},
             .group = ""});
  cmd->add_option("--table-depth-m", f->table_depth_m,
                  "depth at which the --stress table was measured (overrides its depth_m)");
  cmd->add_option("--wedge-length-m", f->wedge_length_m,
                  "mean length (side area / H) of wedge shapes (default 1.1 H; forces do not depend on it)");
  // --wedge-c-N, --wedge-psi-deg, --wedge-gamma-deg, --wedge-alpha-vp-deg,
  // --wedge-mu-pi, --wedge-plate-length-m, --wedge-plate-width-m,
  // --wedge-depth-m (lift::WedgeModelOptions) and --li-zeta-N-m3
  // (lift::Li2013Options).
  BindFlags(cmd, f->models);
  cmd->add_option("--wedge-friction", f->wedge_friction, "wedge model: mu_peff = tau/sigma from this plate table");
  cmd->add_option("--fit-wedge", f->fit_wedge,
                  "fit c, psi_bar, alpha_vp (Ceres) to this table's sigma(alpha), then use the fit");
  cmd->add_flag("--fit-gamma", f->fit_gamma, "with --fit-wedge: fit gamma too");
  cmd->add_option("--sweep-wedge", f->sweep_wedge, "wedge angles FROM:TO:STEP in deg: CSV of drag and lift (Fig. 49)");
  cmd->add_option("--output", f->output, "with --sweep-wedge: write the CSV here instead of stdout");
  cmd->add_option("--write-table", f->write_table, "tabulate the plate law into this CSV");
  cmd->add_option("--table-alpha", f->table_alpha, "with --write-table: angles FROM:TO:STEP")->capture_default_str();
  cmd->add_flag("--no-depth-correction", f->no_depth_correction,
                "every element at --depth-m (the uncorrected plate sum)");
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--plot", f->plot, "write a plot (FILE.png or FILE.svg) drawn by gnuplot");
  cmd->callback([f]() { RunLift(*f); });
}

GRFT_REGISTER_COMMAND(AddLiftCommand, 40)

}  // namespace grft::cli
