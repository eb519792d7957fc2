#include "grft/dem/averaging.hpp"

#include <cmath>

#include "grft/core/error.hpp"

namespace grft::dem {

BlockAverage BlockAverageInWindow(const std::vector<double>& times_s,
                                  const std::vector<double>& values, double t_start_s,
                                  double t_end_s, int blocks, const std::string& what) {
  if (times_s.size() != values.size())
    throw Error(what + ": " + std::to_string(times_s.size()) + " times but " +
                std::to_string(values.size()) + " values");
  if (blocks < 2) throw Error(what + ": blocks = " + std::to_string(blocks) + " must be >= 2");
  if (!(t_end_s > t_start_s))
    throw Error(what + ": the averaging window [" + FormatNumber(t_start_s) + ", " +
                FormatNumber(t_end_s) + "] s is empty");
  std::vector<double> w;
  double t0 = 0, t1 = 0;
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    if (!std::isfinite(times_s[k]) || !std::isfinite(values[k]))
      throw Error(what + ": sample " + std::to_string(k) + " is not finite");
    if (times_s[k] < t_start_s || times_s[k] > t_end_s) continue;
    if (w.empty()) t0 = times_s[k];
    t1 = times_s[k];
    w.push_back(values[k]);
  }
  const std::size_t per = w.size() / static_cast<std::size_t>(blocks);
  if (per < 2)
    throw Error(what + ": the window [" + FormatNumber(t_start_s) + ", " + FormatNumber(t_end_s) +
                "] s holds " + std::to_string(w.size()) + " samples, fewer than 2 per block for " +
                std::to_string(blocks) + " blocks");
  const std::size_t skip = w.size() - per * static_cast<std::size_t>(blocks);
  BlockAverage r;
  r.blocks = blocks;
  r.samples = static_cast<long>(per * static_cast<std::size_t>(blocks));
  r.t_end_s = t1;
  // First kept sample time: the window's start shifted by the dropped samples.
  std::size_t seen = 0;
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    if (times_s[k] < t_start_s || times_s[k] > t_end_s) continue;
    if (seen++ == skip) {
      r.t_start_s = times_s[k];
      break;
    }
  }
  (void)t0;
  std::vector<double> means(static_cast<std::size_t>(blocks), 0.0);
  double total = 0.0;
  for (int b = 0; b < blocks; ++b) {
    double s = 0.0;
    for (std::size_t q = 0; q < per; ++q) s += w[skip + static_cast<std::size_t>(b) * per + q];
    means[static_cast<std::size_t>(b)] = s / static_cast<double>(per);
    total += s;
  }
  r.mean = total / static_cast<double>(r.samples);
  double var = 0.0;
  for (double m : means) var += (m - r.mean) * (m - r.mean);
  var /= static_cast<double>(blocks - 1);
  r.standard_error = std::sqrt(var / static_cast<double>(blocks));
  return r;
}

}  // namespace grft::dem
