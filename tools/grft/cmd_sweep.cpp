// grft sweep: η and speed per cycle over a range of A/λ, as CSV.
#include <algorithm>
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
  std::string heads;  // comma list of head models, side by side (replaces --head)
  bool head_given = false;
};

// --heads LIST: the head models, each once, in the order given.
std::vector<rft::HeadModel> ParseHeads(const std::string& list) {
  std::vector<rft::HeadModel> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const rft::HeadModel h = ParseEnum<rft::HeadModel>(list.substr(start, comma - start), "--heads");
    if (std::find(out.begin(), out.end(), h) != out.end())
      throw Error("--heads: " + std::string(EnumName(h)) + " appears twice");
    out.push_back(h);
    start = comma + 1;
  }
  return out;
}

// Column-name form of a head model: cylinder-constant -> cylinder_constant.
std::string HeadColumn(rft::HeadModel h) {
  std::string n(EnumName(h));
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

// --heads: η, speed per cycle and head force of every head model side by
// side, one row per A/λ (CSV), or one point list per head (JSON, by_head).
void RunSweepHeads(const SweepFlags& f, const std::vector<double>& ratios) {
  if (f.head_given) throw Error("--heads replaces --head; give one of them");
  if (!f.rft.plot.empty()) throw Error("--plot draws one head model; use --head instead of --heads");
  const std::vector<rft::HeadModel> heads = ParseHeads(f.heads);
  std::vector<RftSetup> setups;
  std::vector<std::vector<rft::Result>> results;
  for (rft::HeadModel h : heads) {
    RftFlags one = f.rft;
    one.swimmer.head = h;
    setups.push_back(MakeRftSetup(one, ratios.front()));
  }
  for (const RftSetup& s : setups) results.push_back(SweepAmplitude(s, ratios));
  const RftSetup& s0 = setups.front();
  std::vector<std::string> cols{"amplitude_ratio", "wavelength_over_length"};
  for (rft::HeadModel h : heads)
    for (const char* c : {"wave_efficiency_", "speed_per_cycle_", "head_force_N_", "converged_"})
      cols.push_back(c + HeadColumn(h));
  Table t(cols);
  t.SetMeta("generator", "grft sweep " GRFT_VERSION);
  t.SetMeta("law", f.rft.law);
  t.SetMeta("model", forcelaw::ModelToString(s0.set.law.model()));
  t.SetMeta("heads", f.heads + " (scale " + FormatNumber(s0.options.head_scale) + ")");
  t.SetMeta("thrust_scale", FormatNumber(s0.options.body_force.scale) + " (" +
                                std::string(EnumName(s0.options.body_force.mode)) + ")");
  t.SetMeta("kinematics", std::string(EnumName(s0.options.kinematics)));
  t.SetMeta("periods", FormatNumber(s0.wave.periods));
  t.SetMeta("body_length_m", FormatNumber(s0.wave.body_length_m));
  t.SetMeta("body_height_m", FormatNumber(s0.wave.body_height_m));
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    std::vector<double> row{ratios[i], results.front()[i].wavelength_over_length};
    for (const auto& res : results) {
      const rft::Result& r = res[i];
      row.insert(row.end(), {r.wave_efficiency, r.speed_per_cycle, r.head_force_N, r.IsUsable() ? 1.0 : 0.0});
    }
    t.AddRow(row);
  }
  if (f.rft.json) {
    nlohmann::json by = nlohmann::json::object();
    for (std::size_t k = 0; k < heads.size(); ++k) {
      nlohmann::json arr = nlohmann::json::array();
      for (std::size_t i = 0; i < ratios.size(); ++i) {
        nlohmann::json j = ResultToJson(results[k][i]);
        j["amplitude_ratio"] = ratios[i];
        arr.push_back(j);
      }
      by[std::string(EnumName(heads[k]))] = arr;
    }
    nlohmann::json names = nlohmann::json::array();
    for (rft::HeadModel h : heads) names.push_back(std::string(EnumName(h)));
    nlohmann::json j{{"law", f.rft.law},          {"heads", names},
                     {"periods", s0.wave.periods}, {"body_length_m", s0.wave.body_length_m},
                     {"by_head", by}};
    RftFlags used = f.rft;
    used.swimmer = f.rft.swimmer.Resolved(s0.set.body);
    nlohmann::json o = schema::ToJson(used);
    o["amplitude_ratio"] = f.range;
    o["head"] = names;
    j["options"] = o;
    if (!f.out.empty()) WriteCsv(t, f.out);
    std::cout << j.dump(2) << "\n";
    return;
  }
  if (f.out.empty()) {
    std::cout << t.ToCsv();
  } else {
    WriteCsv(t, f.out);
    std::cout << "wrote " << ratios.size() << " points for " << heads.size() << " head models to "
              << f.out << "\n";
  }
}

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
  if (!f.heads.empty()) return RunSweepHeads(f, ratios);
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
  cmd->add_option("--heads", f->heads,
                  "head models side by side, a comma list (e.g. none,flat,cylinder,cylinder-constant; "
                  "replaces --head): columns wave_efficiency_H, speed_per_cycle_H, head_force_N_H, "
                  "converged_H per head H (- becomes _); JSON: by_head");
  cmd->callback([f, cmd]() {
    f->head_given = cmd->count("--head") > 0;
    RunSweep(*f);
  });
}

GRFT_REGISTER_COMMAND(AddSweepCommand, 20)

}  // namespace grft::cli
