#include "plot.hpp"

#include <cmath>

#include <algorithm>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "grft/core/error.hpp"

namespace grft::cli {
namespace fs = std::filesystem;

namespace {
std::string Extension(const std::string& p) { return fs::path(p).extension().string(); }
}  // namespace

void CheckPlotPath(const std::string& path) {
  const std::string ext = Extension(path);
  if (ext != ".png" && ext != ".svg")
    throw Error("--plot " + path + ": the file must end in .png or .svg");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir))
    throw Error("--plot " + path + ": directory " + dir.string() + " does not exist");
}

void RunGnuplot(const std::string& path, const std::string& script,
                const std::vector<std::string>& data_blocks, int w, int h) {
  CheckPlotPath(path);
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) +
                        Extension(path));
  std::ostringstream gp;
  if (Extension(path) == ".png")
    gp << "set terminal pngcairo enhanced font 'Sans,11' size " << w << "," << h << "\n";
  else
    gp << "set terminal svg enhanced font 'Sans,11' size " << w << "," << h << "\n";
  gp << "set output '" << tmp.string() << "'\n";
  for (std::size_t i = 0; i < data_blocks.size(); ++i)
    gp << "$d" << i << " << EOD\n" << data_blocks[i] << "EOD\n";
  gp << script << "\nunset output\n";
  FILE* pipe = ::popen("gnuplot 2>&1", "w");
  if (!pipe) throw Error("--plot " + path + ": cannot start gnuplot");
  const std::string text = gp.str();
  std::fwrite(text.data(), 1, text.size(), pipe);
  const int status = ::pclose(pipe);
  std::error_code ec;
  if (status != 0 || !fs::exists(tmp) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw Error("--plot " + path + ": gnuplot is not installed (apt-get install gnuplot-nox)");
    throw Error("--plot " + path + ": gnuplot failed (exit status " + std::to_string(status) + ")");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("--plot " + path + ": cannot rename the plot into place: " + ec.message());
  }
}

ColourRange RobustColourRange(const std::vector<double>& values, double lo_fraction, double hi_fraction) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  ColourRange r;
  if (v.empty()) return r;
  std::sort(v.begin(), v.end());
  auto quantile = [&](double f) {
    const double pos = f * static_cast<double>(v.size() - 1);
    const auto k = static_cast<std::size_t>(std::floor(pos));
    const double t = pos - static_cast<double>(k);
    return k + 1 < v.size() ? v[k] + t * (v[k + 1] - v[k]) : v[k];
  };
  r.lo = quantile(lo_fraction);
  r.hi = quantile(hi_fraction);
  if (!(r.hi > r.lo)) {  // a flat map: the full range, widened if need be
    r.lo = v.front();
    r.hi = v.back() > v.front() ? v.back() : v.front() + 1;
    return r;
  }
  // Clip only when the tails stretch the scale: the full span more than
  // three times the quantiles' (an ordinary map keeps its full range).
  if (v.back() - v.front() > 3 * (r.hi - r.lo)) {
    r.clipped = true;
  } else {
    r.lo = v.front();
    r.hi = v.back();
  }
  return r;
}

std::string WrapTitle(const std::string& raw, std::size_t width) {
  std::string title;
  for (char c : raw) {
    if (c == '"' || c == '\\') title += '\\';
    title += c;
  }
  std::string out, line;
  std::size_t start = 0;
  while (start <= title.size()) {
    std::size_t end = title.find(' ', start);
    if (end == std::string::npos) end = title.size();
    const std::string word = title.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += (out.empty() ? "" : "\\n") + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\\n") + line;
  return out;
}

}  // namespace grft::cli
