// grft regions: the analytic region solutions of Sec. 2.5 (Eq. 15-28) for a
// parameter set, next to the numerical η of Eq. 9 (no head, lateral
// kinematics, as in the thesis's analysis), with the region coefficients
// and the exact asymptotes (docs/analytic.md).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/rft/analytic_regions.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
// Degrees per radian, 180/π (rad * kDegPerRad is in degrees; grft::kDeg is
// the inverse, radians per degree). The products and quotients below are
// written with this constant, as before, so the printed degrees are
// unchanged to the last digit.
constexpr double kDegPerRad = 180.0 / kPi;

struct RegionsFlags {
  std::string law;
  std::string range = "0.005:0.6:0.005";
  rft::RegionRequest regions;
  bool json = false;
  std::string plot;
  std::string plot_law;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("law", law, kLawSpec);
    a.Visit("amplitude_ratio", range, schema::Doc("A/lambda range FROM:TO:STEP"));
    regions.Describe(a);
  }
};

struct Row {
  double q;
  int region;
  double printed, best, numerical, mean_psi;
};

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void PlotEta(const std::string& path, const std::string& title, const rft::RegionModel& m,
             const std::vector<Row>& rows) {
  std::ostringstream num, br[3], small, large, psi;
  for (auto* o : {&num, &br[0], &br[1], &br[2], &small, &large, &psi}) o->precision(10);
  for (const Row& r : rows) {
    num << r.q << " " << r.numerical << "\n";
    psi << r.q << " " << r.mean_psi * kDegPerRad << "\n";
    // Each printed branch inside its own region, as in Fig. 15.
    const double e = m.EtaPrinted(r.region, r.q);
    if (std::isfinite(e)) br[r.region - 1] << r.q << " " << e << "\n";
    const double s = m.small.Eta(r.q), l = m.large.Eta(r.q);
    if (std::isfinite(s) && s < 1.5) small << r.q << " " << s << "\n";
    if (std::isfinite(l) && l > -0.2) large << r.q << " " << l << "\n";
  }
  // Empty blocks upset gnuplot; give each at least one (off-range) point.
  std::vector<std::string> blocks;
  for (auto* o : {&num, &br[0], &br[1], &br[2], &small, &large, &psi}) {
    std::string b = o->str();
    if (b.empty()) b = "-1 -1\n";
    blocks.push_back(b);
  }
  const double qmax = rows.back().q;
  std::ostringstream gp;
  gp << "set multiplot\n"
     << "set title \"" << title << "\" noenhanced\n"
     << "set xlabel 'A/{/Symbol l}'\nset ylabel 'wave efficiency {/Symbol h}'\n"
     << "set xrange [0:" << qmax << "]\nset yrange [0:1.5]\nset grid\nset ytics 0.2\n"
     << "set key at graph 0.98, graph 0.99 right top box opaque font ',9' maxrows 3\n"
     << "set arrow from " << m.bounds.amplitude_12 << ",0 to " << m.bounds.amplitude_12
     << ",1.5 nohead dt 2 lc rgb 'black'\n"
     << "set arrow from " << m.bounds.amplitude_23 << ",0 to " << m.bounds.amplitude_23
     << ",1.5 nohead dt 2 lc rgb 'black'\n"
     << "set label 'region 1' at " << 0.5 * m.bounds.amplitude_12 << ",1.05 center font ',9'\n"
     << "set label 'region 2' at " << 0.5 * (m.bounds.amplitude_12 + m.bounds.amplitude_23)
     << ",1.05 center font ',9'\n"
     << "set label 'region 3' at " << 0.5 * (m.bounds.amplitude_23 + qmax)
     << ",1.05 center font ',9'\n"
     << "plot $d0 using 1:2 with lines lw 3 lc rgb 'black' title 'numerical (Eq. 9)', "
     << "$d1 using 1:2 with lines lw 2 lc rgb '#888888' title 'Eq. 18 (region 1)', "
     << "$d2 using 1:2 with lines lw 2 dt 4 lc rgb '#888888' title 'Eq. 22 (region 2)', "
     << "$d3 using 1:2 with lines lw 2 dt 5 lc rgb '#555555' title 'Eq. 28 (region 3)', "
     << "$d4 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'small-A/{/Symbol l} asymptote', "
     << "$d5 using 1:2 with lines lw 2 lc rgb '#d62728' title 'large-A/{/Symbol l} asymptote'\n"
     << "unset arrow\nunset label\nunset title\nunset key\n"
     << "set origin 0.55,0.14\nset size 0.4,0.3\n"
     << "set xlabel 'A/{/Symbol l}' font ',8'\nset ylabel 'mean |{/Symbol y}| (deg)' font ',8'\n"
     << "set tics font ',8'\nset yrange [0:90]\nset ytics 30\n"
     << "set object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb 'white' fs solid\n"
     << "plot $d6 using 1:2 with lines lw 2 lc rgb 'black'\n"
     << "unset multiplot\n";
  RunGnuplot(path, gp.str(), blocks);
}

void PlotLaw(const std::string& path, const std::string& title, const rft::StressFunction& law,
             const rft::RegionModel& m) {
  std::ostringstream d;
  d.precision(10);
  for (int i = 0; i <= 300; ++i) {
    const double psi = (kPi / 2) * i / 300.0;
    const auto P = law(psi);
    const auto F = rft::PiecewiseLinearStress(m.coefficients, m.bounds.psi_12, m.bounds.psi_23, psi);
    d << psi * kDegPerRad << " " << P.perp << " " << P.par << " " << F.perp << " " << F.par << "\n";
  }
  std::ostringstream gp;
  gp << "set title \"" << title << "\" noenhanced\n"
     << "set xlabel '{/Symbol y} (deg)'\nset ylabel 'stress (Pa)'\nset xrange [0:90]\n"
     << "set grid\nset key top left\nset yrange [0:*]\n"
     << "set arrow from " << m.bounds.psi_23 * kDegPerRad << ", graph 0 to " << m.bounds.psi_23 * kDegPerRad
     << ", graph 1 nohead dt 2 lc rgb 'gray'\n"
     << "set arrow from " << m.bounds.psi_12 * kDegPerRad << ", graph 0 to " << m.bounds.psi_12 * kDegPerRad
     << ", graph 1 nohead dt 2 lc rgb 'gray'\n"
     << "plot $d0 using 1:2 with lines lw 3 lc rgb '#1f77b4' title 'P_{/Symbol \\136} (law)', "
     << "$d0 using 1:4 with lines lw 2 dt 2 lc rgb 'black' title 'P_{/Symbol \\136} (Eq. 15, 19, 23)', "
     << "$d0 using 1:3 with lines lw 3 lc rgb '#d62728' title 'P_{||} (law)', "
     << "$d0 using 1:5 with lines lw 2 dt 2 lc rgb '#555555' title 'P_{||} (Eq. 15, 19, 23)'\n";
  RunGnuplot(path, gp.str(), {d.str()});
}

void RunRegions(const RegionsFlags& f) {
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  if (!f.plot_law.empty()) CheckPlotPath(f.plot_law);
  const std::vector<double> ratios = ParseRange(f.range, "--amplitude-ratio");
  for (double q : ratios)
    RequireInRange(q, 1e-6, kinematics::kMaxAmplitudeRatio, "--amplitude-ratio");
  const rft::RegionOptions o = f.regions.ToOptions();
  const rft::RegionRequest& g = f.regions;
  std::string err;
  if (!o.IsValid(&err)) {
    // Name the flags, not the fields.
    if (!(g.boundary_12 >= 1e-3 && g.boundary_12 <= 10))
      throw Error("--boundary-12 " + FormatNumber(g.boundary_12) + " is outside [0.001, 10]");
    if (!(g.boundary_23 > g.boundary_12 && g.boundary_23 <= 10))
      throw Error("--boundary-23 " + FormatNumber(g.boundary_23) + " is outside (" +
                  FormatNumber(g.boundary_12) + ", 10] (must exceed --boundary-12)");
    if (!(g.psi_23_deg > 0 && g.psi_23_deg < 90))
      throw Error("--psi-23-deg " + FormatNumber(g.psi_23_deg) + " is outside (0, 90)");
    throw Error("--psi-12-deg " + FormatNumber(g.psi_12_deg) + " is outside (" +
                FormatNumber(g.psi_23_deg) + ", 90) (must exceed --psi-23-deg)");
  }
  const forcelaw::ParameterSet set = forcelaw::LoadParameterSet(f.law);
  const rft::StressFunction law = rft::BodyStressOf(set.law);
  const rft::RegionModel m = rft::BuildRegionModel(law, o);
  if (m.status != rft::RegionStatus::OK) throw Error(f.law + ": " + m.message);

  std::vector<Row> rows;
  double max_err[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
  for (double q : ratios) {
    rft::Waveform w;
    w.amplitude_ratio = q;
    w.body_length_m = set.body.length_m;
    w.body_height_m = set.body.height_m;
    const rft::Result n = rft::Solve(set.law, w, rft::Options{});  // NH, lateral
    const rft::AnalyticResult p = rft::PredictAnalytic(m, w, rft::AnalyticBranch::PRINTED);
    const rft::AnalyticResult b = rft::PredictAnalytic(m, w, rft::AnalyticBranch::BEST);
    const double psi = rft::SolveStress(law, q).mean_abs_psi;
    rows.push_back({q, p.region, p.wave_efficiency, b.wave_efficiency, n.wave_efficiency, psi});
    max_err[0][p.region] = std::max(max_err[0][p.region], std::fabs(p.wave_efficiency - n.wave_efficiency));
    max_err[1][p.region] = std::max(max_err[1][p.region], std::fabs(b.wave_efficiency - n.wave_efficiency));
  }
  if (!f.plot.empty()) PlotEta(f.plot, set.name + ": analytic regions (Sec. 2.5) vs Eq. 9", m, rows);
  if (!f.plot_law.empty())
    PlotLaw(f.plot_law, set.name + ": body stresses and region fits (Fig. 17 style)", law, m);

  const auto& c = m.coefficients;
  if (f.json) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Row& r : rows)
      pts.push_back({{"amplitude_ratio", r.q},
                     {"region", r.region},
                     {"eta_printed", Num(r.printed)},
                     {"eta_best", Num(r.best)},
                     {"eta_numerical", Num(r.numerical)},
                     {"diff_printed", Num(r.printed - r.numerical)},
                     {"diff_best", Num(r.best - r.numerical)},
                     {"mean_abs_psi_deg", Num(r.mean_psi * kDegPerRad)}});
    nlohmann::json res = nlohmann::json::array();
    for (const auto& r : m.residuals)
      res.push_back({{"rms_perp_Pa", Num(r.rms_perp_Pa)}, {"rms_par_Pa", Num(r.rms_par_Pa)}});
    nlohmann::json j{
        {"law", f.law},
        {"name", set.name},
        {"split", std::string(EnumName(m.split))},
        {"bounds",
         {{"amplitude_12", m.bounds.amplitude_12},
          {"amplitude_23", m.bounds.amplitude_23},
          {"psi_12_deg", m.bounds.psi_12 * kDegPerRad},
          {"psi_23_deg", m.bounds.psi_23 * kDegPerRad}}},
        {"coefficients",
         {{"C1_S_perp_Pa", c.C1_S_perp},
          {"C1_par_Pa_per_rad", c.C1_par},
          {"C2_S_perp_Pa", c.C2_S_perp},
          {"C2_perp_Pa_per_rad", c.C2_perp},
          {"C2_S_par_Pa", c.C2_S_par},
          {"C3_perp_Pa_per_rad", c.C3_perp},
          {"C3_S_par_Pa", c.C3_S_par},
          {"C3_par_Pa_per_rad", c.C3_par}}},
        {"residuals", res},
        {"small_amplitude",
         {{"applicable", m.small.applicable},
          {"reason", m.small.reason},
          {"perp_at_90_Pa", m.small.perp_at_90_Pa},
          {"par_slope_at_90_Pa_per_rad", m.small.par_slope_at_90_Pa},
          {"inner_integral_Pa", m.small.inner_integral_Pa}}},
        {"large_amplitude",
         {{"applicable", m.large.applicable},
          {"reason", m.large.reason},
          {"eta_limit", Num(m.large.eta_limit)},
          {"perp_slope_at_0_Pa_per_rad", m.large.perp_slope_at_0_Pa},
          {"par_at_0_Pa", m.large.par_at_0_Pa},
          {"B_Pa", m.large.b_Pa},
          {"M_Pa", m.large.m_Pa}}},
        {"max_abs_error",
         {{"printed", {max_err[0][1], max_err[0][2], max_err[0][3]}},
          {"best", {max_err[1][1], max_err[1][2], max_err[1][3]}}}},
        {"points", pts}};
    if (!f.plot.empty()) j["plot"] = f.plot;
    if (!f.plot_law.empty()) j["plot_law"] = f.plot_law;
    j["options"] = schema::ToJson(f);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ostringstream os;
  os.precision(5);
  os << "law      " << f.law << " (" << set.name << ")\n"
     << "regions  " << m.BriefReport() << "\n"
     << "coefficients [Pa, Pa/rad]\n"
     << "  Eq. 15 (psi " << m.bounds.psi_12 * kDegPerRad << "-90 deg): C1_S_perp " << c.C1_S_perp
     << "  C1_par " << c.C1_par << "  (rms residual " << m.residuals[0].rms_perp_Pa << ", "
     << m.residuals[0].rms_par_Pa << ")\n"
     << "  Eq. 19 (psi " << m.bounds.psi_23 * kDegPerRad << "-" << m.bounds.psi_12 * kDegPerRad
     << " deg): C2_S_perp " << c.C2_S_perp << "  C2_perp " << c.C2_perp << "  C2_S_par "
     << c.C2_S_par << "  (rms " << m.residuals[1].rms_perp_Pa << ", "
     << m.residuals[1].rms_par_Pa << ")\n"
     << "  Eq. 23 (psi 0-" << m.bounds.psi_23 * kDegPerRad << " deg): C3_perp " << c.C3_perp
     << "  C3_S_par " << c.C3_S_par << "  C3_par " << c.C3_par << "  (rms "
     << m.residuals[2].rms_perp_Pa << ", " << m.residuals[2].rms_par_Pa << ")\n";
  if (m.small.applicable)
    os << "small A/lambda  P_perp(90) " << m.small.perp_at_90_Pa << ", D " << m.small.par_slope_at_90_Pa
       << ", J " << m.small.inner_integral_Pa << "\n";
  else
    os << "small A/lambda  not applicable: " << m.small.reason << "\n";
  if (m.large.applicable)
    os << "large A/lambda  eta_inf " << m.large.eta_limit << ", B " << m.large.b_Pa << ", M "
       << m.large.m_Pa << "\n";
  else
    os << "large A/lambda  not applicable: " << m.large.reason << "\n";
  os << "\n  A/lambda  region  eta_printed   eta_best  eta_numerical  diff_printed   diff_best  "
        "mean|psi|_deg\n";
  char line[200];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%10.4f  %6d  %11.5f  %9.5f  %13.5f  %12.5f  %10.5f  %13.2f\n",
                  r.q, r.region, r.printed, r.best, r.numerical, r.printed - r.numerical,
                  r.best - r.numerical, r.mean_psi * kDegPerRad);
    os << line;
  }
  os << "\nmax |diff| by region (1, 2, 3): printed " << max_err[0][1] << ", " << max_err[0][2]
     << ", " << max_err[0][3] << "; best " << max_err[1][1] << ", " << max_err[1][2] << ", "
     << max_err[1][3] << "\n";
  if (!f.plot.empty()) os << "plot     " << f.plot << "\n";
  if (!f.plot_law.empty()) os << "plot-law " << f.plot_law << "\n";
  std::cout << os.str();
}
}  // namespace

void AddRegionsCommand(CLI::App& app) {
  auto f = std::make_shared<RegionsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "regions", "analytic region solutions (Eq. 15-28) vs the numerical eta of Eq. 9");
  BindFlags(cmd, *f);
  cmd->add_flag("--json", f->json, "print JSON instead of a table");
  cmd->add_option("--plot", f->plot, "eta vs A/lambda, Fig. 15 style (FILE.png or FILE.svg)");
  cmd->add_option("--plot-law", f->plot_law,
                  "the law and its piecewise-linear fits vs psi, Fig. 17 style (FILE.png|svg)");
  cmd->callback([f]() { RunRegions(*f); });
}

GRFT_REGISTER_COMMAND(AddRegionsCommand, 30)

}  // namespace grft::cli
