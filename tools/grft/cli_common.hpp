// Flags and helpers shared by the RFT subcommands.
#pragma once

#include <limits>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "grft/core/schema.hpp"
#include "grft/core/schema_json.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/swimmer.hpp"

namespace grft::cli {

/// The parameter-set flag every RFT command takes (--law).
inline constexpr schema::Spec kLawSpec =
    schema::Doc("parameter set (TOML), e.g. fits/glass-3mm-lp.toml").Required();

/// The flags of the cycle-averaged commands (predict, sweep): the parameter
/// set, the shared swimmer (rft/swimmer.hpp) and the element kinematics.
struct RftFlags {
  std::string law;
  rft::SwimmerOptions swimmer;
  rft::Kinematics kinematics = rft::Kinematics::LATERAL;
  bool json = false;
  std::string plot;

  template <class Archive>
  void Describe(Archive& a) {
    a.Visit("law", law, kLawSpec);
    swimmer.Describe(a);
    a.Visit("kinematics", kinematics,
            schema::Doc("element velocities: lateral (the thesis, elements at fixed x) | "
                        "inextensible (material points slide along the curve)"));
  }
};

/// Binds RftFlags' declared fields (less `skip`) and --json, --plot.
void AddRftFlags(CLI::App* cmd, RftFlags& f, const std::set<std::string, std::less<>>& skip = {});

/// The cycle-averaged inputs of a command (rft::MakeCycleAveragedSetup).
using RftSetup = rft::CycleAveragedSetup;

/// Loads the law and builds waveform and options at A/λ = amplitude_ratio;
/// throws grft::Error naming the flag for any bad value.
RftSetup MakeRftSetup(const RftFlags& f, double amplitude_ratio);

/// Loads a parameter set for predict, sweep, swim and optimize and prints
/// one `grft: warning:` line on stderr when its stress scale is orders of
/// magnitude off rho g z at the depth its [provenance] states (a unit slip;
/// forcelaw/plausibility.hpp). Quiet for sets that state no depth.
forcelaw::ParameterSet LoadParameterSetChecked(const std::string& path);

/// Refuses a head model the law has no cap for, naming the flags:
/// "--head flat: the law in FILE (eq10) has no head-cap forces; use --head none".
void CheckHeadCap(rft::HeadModel head, const forcelaw::ParameterSet& set, const std::string& law_path);

/// A number for JSON output: the value when finite, null otherwise (JSON has
/// no NaN or infinity).
nlohmann::json JsonNumber(double v);

/// JSON object with the result's fields under their names.
nlohmann::json ResultToJson(const rft::Result& r);

/// Parses "from:to:step" (step > 0, from <= to) into the list of values.
std::vector<double> ParseRange(const std::string& spec, const std::string& flag);

/// CLI11 check for a number the user gives: finite and within [lo, hi]
/// (CLI::Range lets NaN through: its comparisons are false for NaN).
CLI::Validator FiniteIn(double lo, double hi);

/// Prints text to stdout, or writes it atomically to a file when path is set.
void Emit(const std::string& text, const std::string& path);

}  // namespace grft::cli

namespace grft::cli {
/// Solves at each A/λ in `ratios` with the setup's law, body and options.
std::vector<rft::Result> SweepAmplitude(const RftSetup& s, const std::vector<double>& ratios);

/// gnuplot plot of η and speed per cycle versus A/λ (two axes), with an
/// optional marked point (NaN to omit).
void PlotEfficiencyAndSpeed(const std::string& path, const std::string& title,
                            const std::vector<double>& ratios,
                            const std::vector<rft::Result>& results, double mark_ratio,
                            const rft::Result* mark);
}  // namespace grft::cli
