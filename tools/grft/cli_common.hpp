// Flags and helpers shared by the RFT subcommands.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace grft::cli {

struct RftFlags {
  std::string law;
  double periods = 1.0;
  std::string head = "none";
  double head_scale = 1.0;
  double thrust_scale = 1.0;
  std::string thrust_scale_mode = "element";
  std::string kinematics = "lateral";
  double body_length_m = std::numeric_limits<double>::quiet_NaN();
  double body_height_m = std::numeric_limits<double>::quiet_NaN();
  bool body_length_given = false;
  bool body_height_given = false;
  bool json = false;
  std::string plot;
};

/// Adds --law, --periods, --head, --head-scale, --thrust-scale,
/// --thrust-scale-mode, --kinematics, --body-length-m, --body-height-m,
/// --json, --plot.
void AddRftFlags(CLI::App* cmd, RftFlags& f);

struct RftSetup {
  forcelaw::ParameterSet set;
  rft::Waveform wave;
  rft::Options options;
};

/// Loads the law and builds waveform and options; throws grft::Error naming
/// the flag for any bad value. amplitude_ratio is range-checked here.
RftSetup MakeRftSetup(const RftFlags& f, double amplitude_ratio);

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
