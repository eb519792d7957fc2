// grft sweep: η and speed per cycle over a range of A/λ, as CSV.
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/table.hpp"
#include "plot.hpp"
#include "schema_cli.hpp"

namespace grft::cli {

namespace {
struct SweepFlags {
  RftFlags rft;  // all but the single amplitude_ratio, which the range replaces
  std::string range = "0.02:0.6:0.02";
  std::string out;
};

// The options used: the swimmer with the set's body, and the A/λ range.
nlohmann::json Used(const SweepFlags& f, const RftSetup& s) {
  RftFlags used = f.rft;
  used.swimmer = f.rft.swimmer.Resolved(s.set.body);
  nlohmann::json j = schema::ToJson(used);
  j["amplitude_ratio"] = f.range;
  return j;
}

void RunSweep(const SweepFlags& f) {
  if (!f.rft.plot.empty()) CheckPlotPath(f.rft.plot);
  const std::vector<double> ratios = ParseRange(f.range, "--amplitude-ratio");
  for (double q : ratios)
    RequireInRange(q, kinematics::kMinAmplitudeRatio, kinematics::kMaxAmplitudeRatio, "--amplitude-ratio");
  const RftSetup s = MakeRftSetup(f.rft, ratios.front());
  const auto results = SweepAmplitude(s, ratios);

  Table t({"amplitude_ratio", "wave_efficiency", "speed_per_cycle", "wavelength_over_length",
           "thrust_N", "body_drag_N", "head_force_N", "converged"});
  t.SetMeta("generator", "grft sweep " GRFT_VERSION);
  t.SetMeta("law", f.rft.law);
  t.SetMeta("model", forcelaw::ModelToString(s.set.law.model()));
  const std::string head(EnumName(s.options.head));
  t.SetMeta("head", head + " (scale " + FormatNumber(s.options.head_scale) + ")");
  t.SetMeta("thrust_scale", FormatNumber(s.options.body_force.scale) + " (" +
                                std::string(EnumName(s.options.body_force.mode)) + ")");
  t.SetMeta("kinematics", std::string(EnumName(s.options.kinematics)));
  t.SetMeta("periods", FormatNumber(s.wave.periods));
  t.SetMeta("body_length_m", FormatNumber(s.wave.body_length_m));
  t.SetMeta("body_height_m", FormatNumber(s.wave.body_height_m));
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    const auto& r = results[i];
    t.AddRow({ratios[i], r.wave_efficiency, r.speed_per_cycle, r.wavelength_over_length,
              r.thrust_N, r.body_drag_N, r.head_force_N, r.IsUsable() ? 1.0 : 0.0});
  }
  if (!f.rft.plot.empty()) {
    PlotEfficiencyAndSpeed(f.rft.plot, s.set.name + " (" + head + " head)", ratios,
                           results, std::nan(""), nullptr);
  }
  if (f.rft.json) {
    nlohmann::json arr = nlohmann::json::array();
    for (std::size_t i = 0; i < ratios.size(); ++i) {
      nlohmann::json j = ResultToJson(results[i]);
      j["amplitude_ratio"] = ratios[i];
      arr.push_back(j);
    }
    nlohmann::json j{{"law", f.rft.law},         {"head", head},
                     {"periods", s.wave.periods}, {"body_length_m", s.wave.body_length_m},
                     {"points", arr}};
    j["options"] = Used(f, s);
    if (!f.out.empty()) WriteCsv(t, f.out);
    std::cout << j.dump(2) << "\n";
    return;
  }
  if (f.out.empty()) {
    std::cout << t.ToCsv();
  } else {
    WriteCsv(t, f.out);
    std::cout << "wrote " << ratios.size() << " points to " << f.out << "\n";
  }
}
}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto f = std::make_shared<SweepFlags>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "eta and speed per cycle over a range of A/lambda (CSV)");
  AddRftFlags(cmd, f->rft, {"amplitude_ratio"});
  cmd->add_option("--amplitude-ratio", f->range,
                  FlagHelp(schema::Doc("A/lambda range FROM:TO:STEP"), f->range));
  cmd->add_option("--out", f->out, "write the CSV table here (default: stdout)");
  cmd->callback([f]() { RunSweep(*f); });
}

GRFT_REGISTER_COMMAND(AddSweepCommand, 20)

}  // namespace grft::cli
