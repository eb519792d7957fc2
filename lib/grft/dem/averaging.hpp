// Steady-state averages of force time series with block-averaging standard
// errors (issue 8: "averaged over the steady part ... with standard errors
// from block averaging"; shared by grft's own experiments and by the LAMMPS
// import of issue 9, so both engines are reduced the same way).
//
// The window [t_start, t_end] is chosen by the experiment (experiment.hpp:
// after the intruder has travelled far enough for the force to level off,
// and before it nears the far wall). The samples inside it are split into B
// contiguous blocks of equal length (the first n mod B samples are dropped
// so that all blocks are equal); the mean is the mean of all kept samples
// and its standard error is the standard deviation of the block means over
// √B (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)). Blocks much
// longer than the force's correlation time make the block means independent;
// with B = 10 blocks over a travel of several intruder widths that holds for
// the drag experiments (docs/dem.md, "Averaging").
#pragma once

#include <string>
#include <vector>

namespace grft::dem {

struct BlockAverage {
  double mean = 0.0;
  double standard_error = 0.0;
  int blocks = 0;
  long samples = 0;          ///< samples used (inside the window, after trimming)
  double t_start_s = 0.0;    ///< window actually used
  double t_end_s = 0.0;
};

/// Block average of values[k] over the samples with t_start <= times[k] <= t_end.
/// Throws grft::Error (naming `what`) when the sizes differ, a value is not
/// finite, the window is empty or holds fewer than 2 samples per block, or
/// blocks < 2.
BlockAverage BlockAverageInWindow(const std::vector<double>& times_s,
                                  const std::vector<double>& values, double t_start_s,
                                  double t_end_s, int blocks, const std::string& what);

}  // namespace grft::dem
