// grft dem repose: the angle of repose of a DEM medium by tilting the
// container (thesis Sec. 4.5; lib/grft/dem/repose.hpp).
//   grft dem repose --medium M.toml --box LXxLYxLZ [--seeds 1,2,3] [--tilt-deg 30]
//                   [--rate-deg-s 20] [--hold-s 4] [--threads N] [--series S.csv]
//                   [--plot P.png] [--json] [--quiet]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "dem_cli_util.hpp"
#include "dem_schema_cli.hpp"
#include "commands.hpp"
#include "grft/core/error.hpp"
#include "grft/core/progress.hpp"
#include "grft/core/files.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/repose.hpp"
#include "grft/dem/run.hpp"
#include "plot.hpp"

namespace grft::cli {

namespace {

struct ReposeFlags {
  std::string medium, box, seeds = "1", series, plot;
  dem::ReposeOptions options;  // --tilt-deg, --rate-deg-s, ..., --threads, --relax (declared)
  double x_t = 0.0;  // --tangential-damping-ratio, when x_t_set
  bool x_t_set = false;
  bool json = false, quiet = false;
};

// "1,2,3" or "1:6" (inclusive range).
std::vector<std::uint64_t> ParseSeeds(const std::string& s) {
  std::vector<std::uint64_t> out;
  auto num = [&](const std::string& t) {
    std::size_t pos = 0;
    unsigned long long v = 0;
    try {
      v = std::stoull(t, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (t.empty() || pos != t.size() || t[0] == '-')
      throw Error("--seeds = '" + s + "': '" + t + "' is not a non-negative integer");
    return static_cast<std::uint64_t>(v);
  };
  const auto colon = s.find(':');
  if (colon != std::string::npos) {
    const std::uint64_t a = num(s.substr(0, colon)), b = num(s.substr(colon + 1));
    if (b < a || b - a > 999) throw Error("--seeds = '" + s + "': need FROM:TO with FROM <= TO, at most 1000 seeds");
    for (std::uint64_t v = a; v <= b; ++v) out.push_back(v);
    return out;
  }
  std::stringstream is(s);
  std::string t;
  while (std::getline(is, t, ',')) out.push_back(num(t));
  if (out.empty()) throw Error("--seeds is empty");
  return out;
}

struct Summary {
  int n = 0;
  double mean = NAN, sem = NAN, sd = NAN;
};

Summary Summarize(const std::vector<dem::ReposeResult>& rs) {
  Summary s;
  std::vector<double> a;
  for (const auto& r : rs)
    if (r.stopped) a.push_back(r.angle_deg);
  s.n = static_cast<int>(a.size());
  if (a.empty()) return s;
  s.mean = std::accumulate(a.begin(), a.end(), 0.0) / s.n;
  if (s.n > 1) {
    double q = 0;
    for (double v : a) q += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(q / (s.n - 1));
    s.sem = s.sd / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

void Plot(const std::string& path, const std::vector<std::uint64_t>& seeds,
          const std::vector<dem::ReposeResult>& rs, const std::string& medium, double x_t) {
  std::vector<std::string> blocks;
  std::ostringstream gp;
  gp << "set title 'Angle of repose by tilting (" << medium << ", friction x_t = "
     << FormatNumber(x_t) << " during the tilt): surface angle to the horizontal'\n"
     << "set xlabel 'time since the tilt started (s)'\nset ylabel 'angle (deg)'\n"
     << "set yrange [0:32]\nset key outside right\nset grid\n"
     << "set object 1 rect from graph 0, first 12 to graph 1, first 14 fc rgb '#ffe0b0' fs solid 0.5 noborder behind\n"
     << "set object 2 rect from graph 0, first 18 to graph 1, first 22 fc rgb '#d0e4ff' fs solid 0.5 noborder behind\n"
     ;
  std::ostringstream stops;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    std::ostringstream d;
    for (const auto& q : rs[k].series) d << q.t_s << " " << q.angle_deg << " " << q.tilt_deg << "\n";
    blocks.push_back(d.str());
    if (rs[k].stopped) stops << rs[k].t_stop_s << " " << rs[k].angle_deg << "\n";
  }
  blocks.push_back(stops.str().empty() ? std::string("nan nan\n") : stops.str());
  gp << "plot ";
  for (std::size_t k = 0; k < rs.size(); ++k)
    gp << "$d" << k << " using 1:2 with lines lw 1.5 title 'seed " << seeds[k] << "', ";
  gp << "$d0 using 1:3 with lines dt 2 lc rgb 'gray' title 'container tilt', "
     << "$d" << rs.size() << " using 1:2 with points pt 7 ps 1.5 lc rgb 'black' "
     << "title 'post-avalanche reading', "
     << "NaN with boxes fs solid 0.5 noborder fc rgb '#d0e4ff' title 'thesis, experiment: 20 +- 2 deg', "
     << "NaN with boxes fs solid 0.5 noborder fc rgb '#ffe0b0' title 'thesis, simulated: 13 +- 1 deg'\n";
  RunGnuplot(path, gp.str(), blocks, 1100, 600);
}

void RunRepose(const ReposeFlags& f) {
  // Validate everything before computing.
  dem::ReposeOptions o = f.options;
  o.bed.medium = dem::LoadMedium(f.medium);
  if (f.x_t_set) {
    RequireInRange(f.x_t, 0.0, 1e6, "--tangential-damping-ratio");
    o.tilt_tangential_damping_ratio = f.x_t;
  }
  ParseBox(f.box, &o.bed.lx_m, &o.bed.ly_m, &o.bed.height_m);
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  const std::vector<std::uint64_t> seeds = ParseSeeds(f.seeds);
  if (!f.series.empty()) CheckOutPath(f.series, "--series");
  if (!f.plot.empty()) CheckPlotPath(f.plot);
  dem::InstallInterruptHandlers();
  // The configuration of the result: the options with the first seed, and
  // the seeds of the runs.
  o.bed.seed = seeds.front();
  nlohmann::json options = schema::ToJson(o);
  options["seeds"] = seeds;

  std::vector<dem::ReposeResult> rs;
  for (std::uint64_t seed : seeds) {
    o.bed.seed = seed;
    ProgressLine line;  // in place on a terminal, whole lines every 10 s in a log
    auto progress = [&](const dem::ReposeSample& q) {
      if (dem::InterruptRequested()) {  // nothing to keep: no file is written before the end
        std::fprintf(stderr, "\n");  // end the progress line; main() prints the message
        throw ExitRequest(kInterruptedExitStatus, "interrupted; nothing was written");
      }
      if (f.quiet || !line.Due()) return;
      char buf[256];
      std::snprintf(buf, sizeof buf, "seed %llu: t = %5.2f / %.2f s, tilt %5.2f deg, surface %6.2f deg, KE %.2e m g d",
                    static_cast<unsigned long long>(seed), q.t_s, o.tilt_deg / o.rate_deg_s + o.hold_s,
                    q.tilt_deg, q.angle_deg, q.ke_mgd);
      line.Print(buf);
    };
    rs.push_back(dem::MeasureAngleOfRepose(o, progress));
    if (!f.quiet) line.Finish();
  }
  const Summary s = Summarize(rs);

  if (!f.series.empty()) {
    std::ostringstream csv;
    csv << "# grft dem repose --medium " << f.medium << " --box " << f.box << " --seeds " << f.seeds
        << " --tilt-deg " << FormatNumber(o.tilt_deg) << " --rate-deg-s " << FormatNumber(o.rate_deg_s)
        << " --hold-s " << FormatNumber(o.hold_s) << (o.bed.relax_with_medium_law ? " --relax" : "")
        << (f.x_t_set ? " --tangential-damping-ratio " + FormatNumber(f.x_t) : std::string())
        << "\n"
        << "seed,t_s,tilt_deg,angle_deg,ke_mgd\n";
    for (std::size_t k = 0; k < rs.size(); ++k)
      for (const auto& q : rs[k].series)
        csv << seeds[k] << "," << FormatNumber(q.t_s) << "," << FormatNumber(q.tilt_deg) << ","
            << FormatNumber(q.angle_deg) << "," << FormatNumber(q.ke_mgd) << "\n";
    WriteFileAtomic(f.series, csv.str());
  }
  if (!f.plot.empty())
    Plot(f.plot, seeds, rs, o.bed.medium.name,
         f.x_t_set ? f.x_t : o.bed.medium.tangential_damping_ratio);

  if (f.json) {
    nlohmann::json j;
    j["medium"] = o.bed.medium.name;
    j["box"] = f.box;
    j["tilt_deg"] = o.tilt_deg;
    j["rate_deg_s"] = o.rate_deg_s;
    j["hold_s"] = o.hold_s;
    j["tangential_damping_ratio"] =
        f.x_t_set ? f.x_t : o.bed.medium.tangential_damping_ratio;  // during the tilt
    nlohmann::json runs = nlohmann::json::array();
    for (std::size_t k = 0; k < rs.size(); ++k) {
      const auto& r = rs[k];
      runs.push_back({{"seed", seeds[k]},
                      {"grains", r.grains},
                      {"volume_fraction", JsonNumber(r.bed.info.volume_fraction)},
                      {"initial_angle_deg", JsonNumber(r.initial_angle_deg)},
                      {"avalanche_seen", r.avalanche_seen},
                      {"stopped", r.stopped},
                      {"t_stop_s", r.stopped ? JsonNumber(r.t_stop_s) : nlohmann::json()},
                      {"angle_deg", r.stopped ? JsonNumber(r.angle_deg) : nlohmann::json()},
                      {"final_angle_deg", JsonNumber(r.final_angle_deg)}});
    }
    j["runs"] = runs;
    j["stopped_runs"] = s.n;
    j["mean_angle_deg"] = JsonNumber(s.mean);
    j["standard_error_deg"] = JsonNumber(s.sem);
    j["thesis_simulated_deg"] = {{"value", 13.0}, {"uncertainty", 1.0}};
    j["options"] = options;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("angle of repose by tilting: %s (x_t = %g), box %s, tilt to %g deg at %g deg/s, "
              "hold %g s\n", o.bed.medium.name.c_str(),
              f.x_t_set ? f.x_t : o.bed.medium.tangential_damping_ratio,
              f.box.c_str(), o.tilt_deg, o.rate_deg_s, o.hold_s);
  std::printf("%6s %7s %6s %10s %12s %10s %10s\n", "seed", "grains", "phi", "initial", "post-aval.",
              "at t (s)", "end of hold");
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const auto& r = rs[k];
    char post[32], at[32];
    if (r.stopped) {
      std::snprintf(post, sizeof post, "%.2f", r.angle_deg);
      std::snprintf(at, sizeof at, "%.2f", r.t_stop_s);
    } else {
      std::snprintf(post, sizeof post, "%s", r.avalanche_seen ? "not met" : "no aval.");
      std::snprintf(at, sizeof at, "-");
    }
    std::printf("%6llu %7zu %6.3f %10.2f %12s %10s %10.2f\n", static_cast<unsigned long long>(seeds[k]),
                r.grains, r.bed.info.volume_fraction, r.initial_angle_deg, post, at, r.final_angle_deg);
  }
  if (s.n == 0)
    std::printf("no run met the post-avalanche rule\n");
  else if (s.n == 1)
    std::printf("post-avalanche angle %.2f deg (1 run; thesis, simulated: 13 +- 1 deg)\n", s.mean);
  else
    std::printf("post-avalanche angle %.2f +- %.2f deg (mean +- standard error of %d runs, sd %.2f); "
                "thesis, simulated: 13 +- 1 deg\n", s.mean, s.sem, s.n, s.sd);
  if (!f.series.empty()) std::printf("wrote %s\n", f.series.c_str());
  if (!f.plot.empty()) std::printf("wrote %s\n", f.plot.c_str());
}

}  // namespace

void AddDemReposeCommand(CLI::App& app) {
  CLI::App* dem = app.get_subcommand("dem");
  auto f = std::make_shared<ReposeFlags>();
  CLI::App* c = dem->add_subcommand(
      "repose", "angle of repose of a medium by tilting the container (thesis Sec. 4.5)");
  c->add_option("--medium", f->medium, "medium TOML (data/media/*.toml)")->required();
  c->add_option("--box", f->box, "container LXxLYxLZ in metres (LZ: fill height); tilted about y")
      ->required();
  c->add_option("--seeds", f->seeds, "bed seeds, 1,2,3 or FROM:TO (one run each; default 1)");
  // Help, defaults and ranges from dem::ReposeOptions's declaration.
  BindFlagsOf(c, f->options, {"tilt_deg", "rate_deg_s", "hold_s", "sample_every_s", "still_window_s", "still_deg"});
  BindFlagsOf(c, f->options.bed, {"threads"});
  AddDeclaredFlag(c, "--relax", f->options.bed.relax_with_medium_law, f->options.bed, "relax_with_medium_law");
  // Hand-bound: its name does not follow tilt_tangential_damping_ratio, and
  // on the command line it is [0, 1e6] (not giving it: the medium's).
  c->add_option("--tangential-damping-ratio", f->x_t,
                "the friction regularisation x_t during the tilt (the bed is prepared with the "
                "medium's; docs/dem.md); large x_t approaches Eq. 29's literal F_s = mu F_n")
      ->each([f](const std::string&) { f->x_t_set = true; });
  c->add_option("--series", f->series, "write the angle and kinetic energy time series (CSV)");
  c->add_option("--plot", f->plot, "plot of the angle versus time (.png or .svg)");
  c->add_flag("--json", f->json, "print the result as JSON");
  c->add_flag("--quiet", f->quiet, "no progress line");
  c->callback([f]() { RunRepose(*f); });
}

GRFT_REGISTER_COMMAND(AddDemReposeCommand, 72)

}  // namespace grft::cli
