#include "dem_cli_util.hpp"

#include <filesystem>
#include <sstream>

#include "grft/core/error.hpp"

namespace grft::cli {

void ParseBox(const std::string& s, double* lx, double* ly, double* lz) {
  double v[3];
  char x1 = 0, x2 = 0;
  std::istringstream is(s);
  is >> v[0] >> x1 >> v[1] >> x2 >> v[2];
  if (!is || x1 != 'x' || x2 != 'x' || !is.eof() || (is >> std::ws, !is.eof()))
    throw Error("--box = '" + s + "' must be LXxLYxLZ in metres, e.g. 0.30x0.15x0.12");
  for (double d : v) RequireInRange(d, 1e-4, 100.0, "--box side (m)");
  *lx = v[0];
  *ly = v[1];
  *lz = v[2];
}

void CheckOutPath(const std::string& path, const std::string& flag) {
  if (path.empty()) throw Error(flag + " is required");
  const auto dir = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(dir))
    throw Error(flag + " = '" + path + "': directory " + dir.string() + " does not exist");
  if (std::filesystem::is_directory(path)) throw Error(flag + " = '" + path + "': is a directory");
}

}  // namespace grft::cli
