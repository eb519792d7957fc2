// grft fit: fit a force law of Sec. 2.3 (Eq. 10-13) to a drag table and write
// a parameter set that grft predict accepts as it is; or, with --synthesize,
// write a synthetic drag table sampled from a parameter set's law.
#include <algorithm>
#include <cmath>
#include <vector>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/core/units.hpp"
#include "grft/fit/checked_fit.hpp"
#include "grft/fit/fit.hpp"
#include "grft/fit/synthesize.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
namespace fs = std::filesystem;

// The fit's own options (model, part, loss, starts, seed, geometry, ...)
// are fit::Options, whose flags come from its declared schema; the rest are
// the command's files and the --synthesize mode.
struct FitFlags {
  fit::Options options;
  std::string data;
  std::string out;
  std::string base;
  std::string name;
  std::string description;
  bool json = false;
  std::string plot;
  // --synthesize
  std::string synthesize;
  std::string angles = "0:90:10";
  double noise = 0.0;
  bool no_std = false;
  std::string command_line;
};

void CheckOutPath(const std::string& out, const std::string& ext) {
  if (out.empty()) return;
  if (fs::path(out).extension() != ext)
    throw Error("--out " + out + ": the file must end in " + ext);
  fs::path dir = fs::path(out).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir))
    throw Error("--out " + out + ": directory " + dir.string() + " does not exist");
}


void RunSynthesize(const FitFlags& f) {
  if (f.out.empty()) throw Error("--synthesize: --out FILE.csv is required");
  CheckOutPath(f.out, ".csv");
  const fit::Options& o = f.options;
  fit::SynthesisOptions so;
  so.model = o.model;
  so.part = o.part;
  so.angles_deg = ParseRange(f.angles, "--angles");
  so.noise_rel = f.noise;
  so.seed = o.seed;
  so.write_std = !f.no_std;
  if (o.cylinder_length_m) so.cylinder_length_m = *o.cylinder_length_m;
  if (o.speed_m_s) so.speed_m_s = *o.speed_m_s;
  if (o.area_m2) so.area_m2 = *o.area_m2;
  std::string err;
  if (!so.IsValid(&err)) throw Error("--synthesize: " + err);
  const forcelaw::ParameterSet set = forcelaw::LoadParameterSet(f.synthesize);
  fit::DragTable t = fit::Synthesize(set, f.synthesize, so);
  fit::WriteDragTable(t, f.out);
  const std::string model(EnumName(so.model)), part(EnumName(so.part));
  if (f.json) {
    nlohmann::json j{{"out", f.out},       {"law", f.synthesize}, {"model", model},
                     {"points", t.size()}, {"noise", f.noise},    {"seed", so.seed}};
    if (so.model == fit::FitModel::EQ13) j["part"] = part;
    j["options"] = schema::ToJson(so);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "wrote " << f.out << ": " << t.size() << " synthetic points of " << model
              << (so.model == fit::FitModel::EQ13 ? " " + part : "") << " from " << f.synthesize
              << " (noise " << f.noise << ", seed " << so.seed << ")\n";
  }
}

void Plot(const std::string& path, const fit::Result& r, const fit::DragTable& t,
          const std::string& title) {
  fit::ModelSetup s;
  fit::ResolveSetup(t, r.options, &s);
  const std::vector<double> p = r.Values();
  std::ostringstream d0, d1, d2;
  d0.precision(10);
  d1.precision(10);
  d2.precision(10);
  for (std::size_t i = 0; i < t.size(); ++i) {
    d0 << t.psi_deg[i] << " " << t.F_perp_N[i] << " " << t.F_par_N[i] << " "
       << (t.has_std() ? t.F_perp_std_N[i] : 0.0) << " " << (t.has_std() ? t.F_par_std_N[i] : 0.0)
       << "\n";
    d2 << t.psi_deg[i] << " " << r.residuals_perp_N[i] << " " << r.residuals_par_N[i] << "\n";
  }
  for (int k = 0; k <= 180; ++k) {
    const double a = 0.5 * k;
    const auto F = fit::ModelForces(s, p.data(), a * kPi / 180.0);
    d1 << a << " " << F.perp << " " << F.par << "\n";
  }
  const char* style = t.has_std() ? "with yerrorbars" : "with points";
  std::ostringstream gp;
  gp << "set multiplot layout 2,1 title \"" << title << "\" noenhanced\n"
     << "set lmargin 10\nset rmargin 20\nset grid\nset xrange [0:90]\nset xtics 10\n"
     << "set size 1,0.65\nset origin 0,0.33\nset ylabel 'force (N)'\nset key outside right\n"
     << "plot $d0 using 1:2" << (t.has_std() ? ":4" : "") << " " << style
     << " pt 7 lc rgb '#1f77b4' title 'F_{/Symbol \\136} data', "
     << "$d1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'F_{/Symbol \\136} fit', "
     << "$d0 using 1:3" << (t.has_std() ? ":5" : "") << " " << style
     << " pt 5 lc rgb '#d62728' title 'F_{/Symbol \\174\\174} data', "
     << "$d1 using 1:3 with lines lw 2 lc rgb '#d62728' title 'F_{/Symbol \\174\\174} fit'\n"
     << "set size 1,0.33\nset origin 0,0\nset xlabel '{/Symbol y} (deg)'\n"
     << "set ylabel 'fit - data (N)'\nunset title\n"
     << "plot $d2 using 1:2 with linespoints pt 7 lc rgb '#1f77b4' title 'F_{/Symbol \\136}', "
     << "$d2 using 1:3 with linespoints pt 5 lc rgb '#d62728' title 'F_{/Symbol \\174\\174}', "
     << "0 with lines lc rgb 'gray' notitle\n"
     << "unset multiplot\n";
  RunGnuplot(path, gp.str(), {d0.str(), d1.str(), d2.str()}, 900, 700);
}

void RunFit(const FitFlags& f) {
  // Validate every input before computing.
  if (!f.synthesize.empty()) return RunSynthesize(f);
  if (f.data.empty()) throw Error("--data FILE.csv is required (or --synthesize LAW.toml)");
  const fit::Options& o = f.options;
  const std::string model(EnumName(o.model)), part(EnumName(o.part));
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  CheckOutPath(f.out, ".toml");
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  std::unique_ptr<forcelaw::ParameterSet> base;
  if (!f.base.empty()) {
    fit::CheckBase(o, nullptr, f.base);
    base = std::make_unique<forcelaw::ParameterSet>(forcelaw::LoadParameterSet(f.base));
    fit::CheckBase(o, base.get(), f.base);
  } else if (o.model == fit::FitModel::EQ13 && !f.out.empty()) {
    throw Error("--model eq13: fitting one part (" + part +
                ") needs --base SET.toml to supply the other part of the written parameter "
                "set, e.g. --base fits/glass-3mm-lp.toml");
  }
  const std::string bytes = ReadFile(f.data);
  // Repeated angles are read, then averaged, kept or refused as
  // --repeated-angles says; the merged table is what is fitted and plotted.
  std::vector<fit::MergedAngle> merged;
  const fit::DragTable table = fit::ApplyRepeatedAngles(
      fit::ParseDragTable(bytes, f.data, /*allow_repeats=*/true), o.repeated_angles, &merged);
  int rows_merged = 0;
  for (const auto& m : merged) rows_merged += m.rows;
  const std::string hash = "fnv1a64:" + Fnv1a64Hex(bytes);

  // The fit with its refusals and warnings (a cell orders of magnitude off
  // the rest, a reduced chi2 at odds with the std columns): fit/checked_fit.hpp.
  const fit::CheckedFit checked = fit::FitChecked(table, o, f.data);
  const fit::Result& r = checked.result;
  const std::vector<std::string>& warnings = checked.warnings;
  // Which parameters of the written set came from --base, not from the data.
  std::vector<std::string> from_base;
  if (base && !f.out.empty()) from_base = fit::ParametersFromBase(o);
  for (const auto& w : warnings) std::cerr << "grft: warning: " << OneLineMessage(w) << "\n";

  std::string name = f.name;
  if (name.empty()) name = f.out.empty() ? fs::path(f.data).stem().string() : fs::path(f.out).stem().string();
  if (!f.out.empty()) {
    fit::SetInfo info;
    info.name = name;
    info.description = f.description.empty() ? fit::DefaultDescription(o, f.data) : f.description;
    info.data_file = f.data;
    info.data_hash = hash;
    info.command = f.command_line;
    info.base = base.get();
    info.base_file = f.base;
    const forcelaw::ParameterSet set = fit::MakeParameterSet(r, table, info);
    WriteFileAtomic(f.out, fit::WrittenSetToml(set, f.out + " (not written)"));
  }
  if (!f.plot.empty())
    Plot(f.plot, r, table,
         "grft fit " + model + (o.model == fit::FitModel::EQ13 ? " " + part : "") + ": " +
             fs::path(f.data).filename().string());

  const std::size_t n = r.parameters.size();
  if (f.json) {
    nlohmann::json j;
    j["status"] = EnumName(r.status);
    j["message"] = r.message;
    j["model"] = model;
    if (o.model == fit::FitModel::EQ13) j["part"] = part;
    j["data"] = f.data;
    j["data_hash"] = hash;
    nlohmann::json params = nlohmann::json::array();
    for (const auto& p : r.parameters) {
      j[p.name] = JsonNumber(p.value);
      j[p.name + "_stderr"] = JsonNumber(p.standard_error);
      params.push_back({{"name", p.name}, {"value", JsonNumber(p.value)},
                        {"stderr", JsonNumber(p.standard_error)}, {"lower_bound", p.lower},
                        {"upper_bound", p.upper}, {"at_bound", p.at_bound}});
    }
    j["parameters"] = params;
    nlohmann::json cov = nlohmann::json::array(), cor = nlohmann::json::array();
    for (std::size_t a = 0; a < n; ++a) {
      nlohmann::json rc = nlohmann::json::array(), rr = nlohmann::json::array();
      for (std::size_t b = 0; b < n; ++b) {
        rc.push_back(r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
        rr.push_back(r.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
      }
      cov.push_back(rc);
      cor.push_back(rr);
    }
    j["covariance"] = cov;
    j["correlation"] = cor;
    j["covariance_scaling"] = EnumName(r.covariance_scaling_used);
    j["points"] = r.points;
    j["repeated_angles"] = EnumName(o.repeated_angles);
    nlohmann::json mj = nlohmann::json::array();
    for (const auto& m : merged)
      mj.push_back({{"psi_deg", m.psi_deg}, {"rows", m.rows}, {"lines", m.lines}});
    j["merged_angles"] = mj;
    j["rows_merged"] = rows_merged;
    j["dof"] = r.dof;
    j["weighted"] = table.has_std();
    j["rms_residual_N"] = JsonNumber(r.rms_residual_N);
    j["reduced_chi2"] = JsonNumber(r.reduced_chi2);
    j["r_squared"] = JsonNumber(r.r_squared);
    j["cost"] = JsonNumber(r.cost);
    j["loss"] = EnumName(o.loss);
    j["loss_scale"] = o.loss_scale;
    j["starts"] = r.starts.size();
    j["starts_converged"] = r.starts_converged;
    j["starts_agreeing"] = r.starts_agreeing;
    j["starts_agree"] = r.starts_agree;
    nlohmann::json sj = nlohmann::json::array();
    for (const auto& st : r.starts)
      sj.push_back({{"initial", st.initial}, {"final", st.final}, {"cost", JsonNumber(st.cost)},
                    {"converged", st.converged}, {"agrees_with_best", st.agrees_with_best},
                    {"iterations", st.iterations}});
    j["start_results"] = sj;
    j["seed"] = o.seed;
    if (!f.out.empty()) j["out"] = f.out;
    if (!f.plot.empty()) j["plot"] = f.plot;
    j["warnings"] = warnings;
    if (base) {
      j["base"] = f.base;
      j["from_base"] = from_base;
    }
    j["options"] = schema::ToJson(r.options);  // as used: geometry resolved from the table
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ostringstream os;
  os << "grft fit " << model << (o.model == fit::FitModel::EQ13 ? " " + part : "") << " to "
     << f.data << " (" << r.points << " angles, "
     << (table.has_std() ? "weighted by the std columns" : "unweighted") << ", loss " << EnumName(o.loss)
     << ")\n\n";
  os << std::left << std::setw(18) << "parameter" << std::right << std::setw(16) << "value"
     << std::setw(16) << "stderr" << "\n";
  os << std::setprecision(6);
  for (const auto& p : r.parameters)
    os << std::left << std::setw(18) << p.name << std::right << std::setw(16) << p.value
       << std::setw(16) << p.standard_error << (p.at_bound ? "  (at bound)" : "") << "\n";
  os << "\ncorrelation\n";
  for (std::size_t a = 0; a < n; ++a) {
    os << std::left << std::setw(18) << r.parameters[a].name << std::right << std::fixed
       << std::setprecision(3);
    for (std::size_t b = 0; b < n; ++b)
      os << std::setw(8) << r.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    os << "\n" << std::defaultfloat << std::setprecision(6);
  }
  os << "\nrms residual      " << r.rms_residual_N << " N\n"
     << "reduced chi2      "
     << (std::isfinite(r.reduced_chi2) ? std::to_string(r.reduced_chi2) : std::string("n/a (no std columns)"))
     << " (dof " << r.dof << ")\n"
     << "R^2               " << r.r_squared << "\n"
     << "covariance        " << EnumName(r.covariance_scaling_used) << "\n"
     << "starts            " << r.starts_agreeing << " of " << r.starts.size() << " agree (seed "
     << o.seed << ")\n"
     << "status            " << EnumName(r.status) << " (" << r.message << ")\n";
  if (!merged.empty()) {
    os << "repeated angles   averaged " << rows_merged << " rows into " << merged.size() << ":";
    for (std::size_t i = 0; i < merged.size(); ++i)
      os << (i ? "," : "") << " " << FormatNumber(merged[i].psi_deg) << " deg (" << merged[i].rows
         << " rows)";
    os << "\n";
  }
  if (!f.out.empty()) os << "wrote             " << f.out << "\n";
  if (!from_base.empty()) {
    os << "from --base       " << f.base << " (not fitted):";
    for (const auto& k : from_base) os << " " << k;
    os << "\n";
  }
  for (const auto& w : warnings) os << "warning           " << w << "\n";
  if (!f.plot.empty()) os << "plot              " << f.plot << "\n";
  std::cout << os.str();
}
}  // namespace

void AddFitCommand(CLI::App& app) {
  auto f = std::make_shared<FitFlags>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "fit a force law (Eq. 10-13) to a drag table and write a parameter set; or write a "
      "synthetic table (--synthesize)");
  cmd->add_option("--data", f->data, "drag table CSV: psi_deg,F_perp_N,F_par_N[,F_perp_std_N,F_par_std_N]");
  cmd->add_option("--out", f->out, "write the parameter set (FILE.toml), or with --synthesize the table (FILE.csv)");
  cmd->add_option("--base", f->base,
                  "eq13: parameter set that supplies the other rod part (and the rod geometry "
                  "for an end-cap fit)");
  cmd->add_option("--name", f->name, "name of the written set (default: the --out file's stem)");
  cmd->add_option("--description", f->description, "description of the written set");
  // --model, --part, --loss, --loss-scale, --starts, --seed (also the noise
  // seed of --synthesize), --cylinder-length-m, --cylinder-radius-m,
  // --speed-m-s, --area-m2, --covariance-scaling, --min-angle-span-deg: the
  // declared fit::Options. Its solver controls stay library-only.
  BindFlags(cmd, f->options,
            {.skip = {"initial", "agreement_rel_tol", "agreement_stderr_fraction", "min_reciprocal_condition",
                      "max_iterations", "function_tolerance", "parameter_tolerance", "gradient_tolerance"},
             .group = ""});
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--plot", f->plot, "plot data, fit and residuals (FILE.png or FILE.svg)");
  cmd->add_option("--synthesize", f->synthesize,
                  "write a SYNTHETIC table sampled from this parameter set's law to --out FILE.csv");
  cmd->add_option("--angles", f->angles, "--synthesize: from:to:step in degrees (default 0:90:10)");
  cmd->add_option("--noise", f->noise,
                  "--synthesize: Gaussian noise, std = NOISE x max|F| per component (default 0)");
  cmd->add_flag("--no-std", f->no_std, "--synthesize: omit the std columns");
  cmd->callback([f, cmd]() {
    f->command_line = "grft fit";
    for (const auto* opt : cmd->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      f->command_line += " " + opt->get_name();
      if (opt->get_type_size() != 0)
        for (const auto& v : opt->results()) f->command_line += " " + v;
    }
    RunFit(*f);
  });
}

GRFT_REGISTER_COMMAND(AddFitCommand, 30)

}  // namespace grft::cli
