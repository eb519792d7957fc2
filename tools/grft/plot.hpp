// Plots drawn by gnuplot, written atomically to FILE.png or FILE.svg.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace grft::cli {

/// Throws grft::Error unless the path ends in .png or .svg and its
/// directory exists. Call before any computation.
void CheckPlotPath(const std::string& path);

/// Runs a gnuplot script. `data_blocks` are inline datablocks named
/// $d0, $d1, ... (rows of whitespace-separated numbers). The script must not
/// set the terminal or output; this function does, to a temporary renamed
/// over `path` on success.
void RunGnuplot(const std::string& path, const std::string& script,
                const std::vector<std::string>& data_blocks, int width_px = 900,
                int height_px = 600);

/// A colour range for a map that one extreme cell must not set: the
/// [lo_fraction, hi_fraction] quantiles of the finite values (linear
/// interpolation between order statistics) when the full span is more than
/// three times theirs (`clipped`), else the full range. Empty or all-NaN
/// input: {0, 1}; a flat map: [v, v + 1].
struct ColourRange {
  double lo = 0, hi = 1;
  bool clipped = false;
};
ColourRange RobustColourRange(const std::vector<double>& values, double lo_fraction = 0.02,
                              double hi_fraction = 0.98);

/// A title broken at spaces into lines of at most `width` characters
/// (gnuplot's "\n" inside a single-quoted string is literal, so the lines
/// are joined with a real newline for a double-quoted title).
std::string WrapTitle(const std::string& title, std::size_t width = 70);

}  // namespace grft::cli
