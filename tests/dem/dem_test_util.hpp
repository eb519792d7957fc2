// Shared scenes for the DEM tests.
#pragma once

#include <cstdio>
#include <string>

#include <sys/wait.h>

#include "grft/dem/medium.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem::testing {

inline std::string MediumPath(const std::string& name) {
  return std::string(GRFT_SOURCE_DIR) + "/data/media/" + name + ".toml";
}

/// A scene with one species (the medium's small diameter), no walls, no
/// gravity.
inline Scene OneSpeciesScene(const Medium& m) {
  Scene sc;
  sc.medium = m;
  sc.species.push_back({0.5 * m.diameter_small_m, m.MassOf(m.diameter_small_m)});
  sc.gravity = {0, 0, 0};
  return sc;
}

#ifdef GRFT_EXE
/// Exit status and combined stdout + stderr of `grft ARGS`.
struct CommandOutput {
  int rc;
  std::string text;
};

inline CommandOutput RunGrft(const std::string& args) {
  const std::string cmd = std::string(GRFT_EXE) + " " + args + " 2>&1";
  CommandOutput o{0, ""};
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return {-1, "popen failed: " + cmd};
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f)) o.text += buf;
  const int st = pclose(f);
  o.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}
#endif

}  // namespace grft::dem::testing
