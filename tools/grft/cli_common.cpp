#include "cli_common.hpp"

#include <charconv>
#include <cmath>
#include <iostream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/forcelaw/plausibility.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

void AddRftFlags(CLI::App* cmd, RftFlags& f, const std::set<std::string, std::less<>>& skip) {
  BindSelection sel;
  sel.skip = skip;
  BindFlags(cmd, f, sel);
  cmd->add_flag("--json", f.json, "print JSON instead of a table");
  cmd->add_option("--plot", f.plot, "write a plot (FILE.png or FILE.svg) drawn by gnuplot");
}

void CheckHeadCap(rft::HeadModel head, const forcelaw::ParameterSet& set, const std::string& law_path) {
  if (head != rft::HeadModel::NONE && !set.law.has_head_cap()) {
    throw Error("--head " + std::string(EnumName(head)) + ": the law in " + law_path + " (" +
                forcelaw::ModelToString(set.law.model()) + ") has no head-cap forces; use --head none");
  }
  if (rft::IsCylinderHead(head) && !set.law.has_cylinder_total()) {
    throw Error("--head " + std::string(EnumName(head)) +
                " is the whole measured cylinder of Eq. 11: the law in " + law_path + " (" +
                forcelaw::ModelToString(set.law.model()) + ") is not eq12; use --head flat");
  }
}

forcelaw::ParameterSet LoadParameterSetChecked(const std::string& path) {
  forcelaw::ParameterSet set = forcelaw::LoadParameterSet(path);
  const std::string w = forcelaw::ParameterSetUnitSlipWarning(set, path);
  if (!w.empty()) std::cerr << "grft: warning: " << OneLineMessage(w) << "\n";
  return set;
}

RftSetup MakeRftSetup(const RftFlags& f, double amplitude_ratio) {
  RequireInRange(amplitude_ratio, kinematics::kMinAmplitudeRatio, kinematics::kMaxAmplitudeRatio,
                 "--amplitude-ratio");
  rft::SwimmerOptions swimmer = f.swimmer;
  swimmer.amplitude_ratio = amplitude_ratio;
  const forcelaw::ParameterSet set = LoadParameterSetChecked(f.law);
  CheckHeadCap(swimmer.head, set, f.law);
  rft::Options base;
  base.kinematics = f.kinematics;
  return rft::MakeCycleAveragedSetup(set, swimmer, base);
}

nlohmann::json JsonNumber(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

nlohmann::json ResultToJson(const rft::Result& r) {
  return {{"status", std::string(EnumName(r.status))},
          {"message", r.message},
          {"wave_efficiency", JsonNumber(r.wave_efficiency)},
          {"speed_per_cycle", JsonNumber(r.speed_per_cycle)},
          {"wavelength_over_length", JsonNumber(r.wavelength_over_length)},
          {"wavelength_m", JsonNumber(r.wavelength_m)},
          {"amplitude_m", JsonNumber(r.amplitude_m)},
          {"thrust_N", JsonNumber(r.thrust_N)},
          {"body_drag_N", JsonNumber(r.body_drag_N)},
          {"head_force_N", JsonNumber(r.head_force_N)},
          {"net_force_N", JsonNumber(r.net_force_N)},
          {"iterations", r.iterations},
          {"force_evaluations", r.force_evaluations}};
}

std::vector<double> ParseRange(const std::string& spec, const std::string& flag) {
  double v[3];
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    std::size_t end = i < 2 ? spec.find(':', start) : spec.size();
    if (end == std::string::npos)
      throw Error(flag + " " + spec + ": expected FROM:TO:STEP, e.g. 0.05:0.6:0.05");
    const std::string part = spec.substr(start, end - start);
    auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), v[i]);
    if (part.empty() || ec != std::errc() || p != part.data() + part.size() || !std::isfinite(v[i]))
      throw Error(flag + " " + spec + ": '" + part + "' is not a number (expected FROM:TO:STEP)");
    start = end + 1;
  }
  if (!(v[2] > 0)) throw Error(flag + " " + spec + ": STEP must be > 0");
  if (!(v[0] <= v[1])) throw Error(flag + " " + spec + ": FROM must be <= TO");
  const double n = std::floor((v[1] - v[0]) / v[2] + 1e-9) + 1;
  if (n > 100000) throw Error(flag + " " + spec + ": more than 100000 points");
  std::vector<double> out;
  for (int i = 0; i < static_cast<int>(n); ++i) out.push_back(v[0] + i * v[2]);
  return out;
}

CLI::Validator FiniteIn(double lo, double hi) {
  return SpecCheck(schema::Doc("").Range(lo, hi), false);  // one finite-number check (schema_cli)
}

void Emit(const std::string& text, const std::string& path) {
  if (path.empty() || path == "-") {
    std::cout << text;
  } else {
    WriteFileAtomic(path, text);
  }
}

}  // namespace grft::cli

#include <sstream>

#include "plot.hpp"

namespace grft::cli {

std::vector<rft::Result> SweepAmplitude(const RftSetup& s, const std::vector<double>& ratios) {
  std::vector<rft::Result> out;
  out.reserve(ratios.size());
  for (double q : ratios) {
    rft::Waveform w = s.wave;
    w.amplitude_ratio = q;
    out.push_back(rft::Solve(s.set.law, w, s.options));
  }
  return out;
}

void PlotEfficiencyAndSpeed(const std::string& path, const std::string& title,
                            const std::vector<double>& ratios,
                            const std::vector<rft::Result>& results, double mark_ratio,
                            const rft::Result* mark) {
  std::ostringstream d0, d1;
  d0.precision(10);
  d1.precision(10);
  for (std::size_t i = 0; i < ratios.size(); ++i)
    d0 << ratios[i] << " " << results[i].wave_efficiency << " " << results[i].speed_per_cycle
       << "\n";
  std::vector<std::string> blocks{d0.str()};
  std::ostringstream gp;
  gp << "set title \"" << title << "\" noenhanced\n"
     << "set xlabel 'A/{/Symbol l}'\nset ylabel 'wave efficiency {/Symbol h} = v_x/v_w'\n"
     << "set y2label 'speed per cycle {/Symbol h}{/Symbol l}/L (body lengths)'\n"
     << "set ytics nomirror\nset y2tics\nset grid\nset key bottom right\n"
     << "set yrange [0:*]\nset y2range [0:*]\n";
  gp << "plot $d0 using 1:2 with lines lw 2 lc rgb '#1f77b4' title '{/Symbol h}', "
     << "$d0 using 1:3 axes x1y2 with lines lw 2 dt 2 lc rgb '#d62728' title 'speed per cycle'";
  if (mark && std::isfinite(mark_ratio)) {
    d1 << mark_ratio << " " << mark->wave_efficiency << " " << mark->speed_per_cycle << "\n";
    blocks.push_back(d1.str());
    gp << ", $d1 using 1:2 with points pt 7 ps 1.5 lc rgb '#1f77b4' title 'this waveform', "
       << "$d1 using 1:3 axes x1y2 with points pt 5 ps 1.5 lc rgb '#d62728' notitle";
  }
  gp << "\n";
  RunGnuplot(path, gp.str(), blocks);
}

}  // namespace grft::cli
