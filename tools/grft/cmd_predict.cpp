// grft predict: one waveform through the cycle-averaged RFT (Eq. 9, 14).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/rft/analytic_regions.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"
#include "uncertainty.hpp"

namespace grft::cli {

namespace {
enum class Method { NUMERICAL, ANALYTIC };
inline constexpr EnumTable<Method, 2> kMethodNames{
    {{{Method::NUMERICAL, "numerical"}, {Method::ANALYTIC, "analytic"}}}};
constexpr const auto& EnumNames(Method) { return kMethodNames; }

struct PredictFlags {
  RftFlags rft;
  Method method = Method::NUMERICAL;
  rft::AnalyticBranch branch = rft::AnalyticBranch::BEST;
  bool uncertainty = false;
  int uncertainty_mc = 0;
  std::uint64_t seed = 1;

  template <class Archive>
  void Describe(Archive& a) {
    rft.Describe(a);
    a.Visit("method", method,
            schema::Doc("numerical (Eq. 9) | analytic (region formulas, Eq. 15-28)"));
    a.Visit("analytic_branch", branch,
            schema::Doc("with --method analytic: best (asymptotes where sharper) | printed"));
    a.Visit("uncertainty", uncertainty,
            schema::Doc("standard error of eta from the set's [covariance] (linearised; see docs/fit.md)"));
    a.Visit("uncertainty_mc", uncertainty_mc,
            schema::Doc("with --uncertainty: also N Monte Carlo samples of the parameters").Range(0, 1000000));
    a.Visit("seed", seed, schema::Doc("seed of the Monte Carlo sampling"));
  }
};

// The options used, with the set's body filled in.
nlohmann::json Used(const PredictFlags& f, const RftSetup& s) {
  PredictFlags used = f;
  used.rft.swimmer = f.rft.swimmer.Resolved(s.set.body);
  return schema::ToJson(used);
}

// --method analytic: the region formulas of Sec. 2.5 (docs/analytic.md).
void RunAnalytic(const PredictFlags& f, const RftSetup& s) {
  if (s.options.head != rft::HeadModel::NONE || s.options.kinematics != rft::Kinematics::LATERAL ||
      s.options.body_force.scale != 1.0) {
    throw Error("--method analytic supports --head none, --kinematics lateral and "
                "--thrust-scale 1 only (the setting of Sec. 2.5)");
  }
  if (!f.rft.plot.empty()) throw Error("--plot is not available with --method analytic");
  rft::AnalyticOptions ao;
  ao.branch = f.branch;
  const rft::AnalyticResult a = rft::PredictAnalytic(s.set.law, s.wave, ao);
  if (a.status != rft::RegionStatus::OK) throw Error(a.message);
  if (f.rft.json) {
    nlohmann::json j{{"method", "analytic"},
                     {"branch", std::string(EnumName(f.branch))},
                     {"law", f.rft.law},
                     {"amplitude_ratio", s.wave.amplitude_ratio},
                     {"periods", s.wave.periods},
                     {"region", a.region},
                     {"formula", a.formula},
                     {"wave_efficiency", JsonNumber(a.wave_efficiency)},
                     {"expected_abs_error", JsonNumber(a.expected_abs_error)},
                     {"speed_per_cycle", JsonNumber(a.speed_per_cycle)},
                     {"message", a.message}};
    j["options"] = Used(f, s);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ostringstream os;
  os.precision(6);
  os << "law                       " << f.rft.law << " (" << s.set.name << ")\n"
     << "method                    analytic, " << EnumName(f.branch) << " branch: " << a.formula
     << " (region " << a.region << ")\n"
     << "waveform                  A/lambda = " << s.wave.amplitude_ratio << "\n"
     << "wave efficiency eta       " << a.wave_efficiency;
  if (std::isfinite(a.expected_abs_error)) os << " +- " << a.expected_abs_error << " (expected error)";
  os << "\n"
     << "speed per cycle           " << a.speed_per_cycle << " body lengths per cycle\n"
     << "note                      " << a.message << "\n";
  std::cout << os.str();
}

void RunPredict(const PredictFlags& f) {
  if (!f.rft.plot.empty()) CheckPlotPath(f.rft.plot);
  const RftSetup s = MakeRftSetup(f.rft, f.rft.swimmer.amplitude_ratio);
  if (f.method == Method::ANALYTIC) {
    RunAnalytic(f, s);
    return;
  }
  if (f.uncertainty_mc > 0 && !f.uncertainty)
    throw Error("--uncertainty-mc needs --uncertainty");
  const rft::Result r = rft::Solve(s.set.law, s.wave, s.options);
  std::optional<Uncertainty> u;
  if (f.uncertainty) u = ComputeUncertainty(s, f.uncertainty_mc, f.seed);
  if (!f.rft.plot.empty()) {
    std::vector<double> ratios;
    for (int i = 0; i <= 60; ++i) ratios.push_back(0.01 * i);
    const auto curve = SweepAmplitude(s, ratios);
    PlotEfficiencyAndSpeed(f.rft.plot,
                           s.set.name + " (" + std::string(EnumName(s.options.head)) +
                               " head): eta and speed per cycle",
                           ratios, curve, s.wave.amplitude_ratio, &r);
  }
  if (f.rft.json) {
    nlohmann::json j = ResultToJson(r);
    j["law"] = f.rft.law;
    j["model"] = forcelaw::ModelToString(s.set.law.model());
    j["amplitude_ratio"] = s.wave.amplitude_ratio;
    j["periods"] = s.wave.periods;
    j["body_length_m"] = s.wave.body_length_m;
    j["body_height_m"] = s.wave.body_height_m;
    j["head"] = std::string(EnumName(s.options.head));
    j["head_scale"] = s.options.head_scale;
    j["thrust_scale"] = s.options.body_force.scale;
    j["thrust_scale_mode"] = std::string(EnumName(s.options.body_force.mode));
    j["kinematics"] = std::string(EnumName(s.options.kinematics));
    if (!f.rft.plot.empty()) j["plot"] = f.rft.plot;
    if (u) AddUncertaintyJson(*u, &j);
    j["options"] = Used(f, s);
    std::cout << j.dump(2) << "\n";
  } else {
    std::ostringstream os;
    os.precision(6);
    os << "law                       " << f.rft.law << " (" << s.set.name << ", "
       << forcelaw::ModelToString(s.set.law.model()) << ")\n"
       << "waveform                  A/lambda = " << s.wave.amplitude_ratio
       << ", xi = " << s.wave.periods << ", L = " << s.wave.body_length_m
       << " m, h = " << s.wave.body_height_m << " m, " << EnumName(s.options.kinematics)
       << " kinematics\n"
       << "head                      " << EnumName(s.options.head) << " (scale "
       << s.options.head_scale << "), thrust scale " << s.options.body_force.scale << " ("
       << EnumName(s.options.body_force.mode) << ")\n"
       << "wave efficiency eta       " << r.wave_efficiency << "\n"
       << "speed per cycle           " << r.speed_per_cycle << " body lengths per cycle\n"
       << "lambda / L                " << r.wavelength_over_length << "  (lambda = "
       << r.wavelength_m << " m, A = " << r.amplitude_m << " m)\n"
       << "mean thrust               " << r.thrust_N << " N\n"
       << "mean body drag            " << r.body_drag_N << " N\n"
       << "mean head force           " << r.head_force_N << " N\n"
       << "status                    " << EnumName(r.status) << " (" << r.message
       << ")\n";
    if (u) os << UncertaintyText(*u);
    if (!f.rft.plot.empty()) os << "plot                      " << f.rft.plot << "\n";
    std::cout << os.str();
  }
  if (!r.IsUsable()) throw Error("solve did not converge: " + r.message);
}
}  // namespace

void AddPredictCommand(CLI::App& app) {
  auto f = std::make_shared<PredictFlags>();
  CLI::App* cmd = app.add_subcommand(
      "predict", "wave efficiency and speed per cycle of one waveform (cycle-averaged RFT, Eq. 9)");
  BindFlags(cmd, *f);
  cmd->add_flag("--json", f->rft.json, "print JSON instead of a table");
  cmd->add_option("--plot", f->rft.plot, "write a plot (FILE.png or FILE.svg) drawn by gnuplot");
  cmd->callback([f]() { RunPredict(*f); });
}

GRFT_REGISTER_COMMAND(AddPredictCommand, 10)

}  // namespace grft::cli
