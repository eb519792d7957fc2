// The content-keyed bed cache (bed_cache.hpp).
#include "grft/dem/bed_cache.hpp"

#include <cstdio>
#include <sstream>
#include <system_error>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

std::string BedCacheKey(const BedOptions& o) {
  std::ostringstream os;
  os.precision(17);
  const Medium& m = o.medium;
  os << "v" << kStateFormatVersion << ";p" << kBedPreparationVersion << ";" << m.name << ";"
     << m.hardness_k << ";" << m.damping_gn << ";" << m.mu_pp << ";" << m.mu_body << ";"
     << m.mu_wall << ";" << m.tangential_damping_ratio << ";" << m.density_kg_m3 << ";"
     << m.diameter_small_m << ";" << m.diameter_large_m << ";" << m.fraction_large << ";"
     << o.lx_m << ";" << o.ly_m << ";" << o.height_m << ";" << PackingToString(o.packing) << ";"
     << o.seed << ";" << o.ke_threshold << ";" << o.max_settle_time_s << ";"
     << o.steps_per_contact << ";relax" << (o.relax_with_medium_law ? 1 : 0);
  // The options the first keys did not name, only where they differ from
  // the defaults (so that those keys, and their cached beds, stay valid).
  const BedOptions d;
  auto extra = [&](const char* name, double v, double v0) {
    if (v != v0) os << ";" << name << "=" << v;
  };
  extra("place_fraction", o.place_fraction, d.place_fraction);
  extra("mu_settle_loose", o.mu_settle_loose, d.mu_settle_loose);
  extra("mu_settle_close", o.mu_settle_close, d.mu_settle_close);
  extra("background_damping_per_s", o.background_damping_per_s, d.background_damping_per_s);
  extra("settle_spring_ratio", o.settle_spring_ratio, d.settle_spring_ratio);
  return m.name + "-" + PackingToString(o.packing) + "-" + Fnv1a64Hex(os.str());
}

fs::path BedCacheFile(const BedOptions& options, const fs::path& dir) {
  return dir / (BedCacheKey(options) + ".grftbed");
}

Simulation LoadOrPrepareCachedBed(const BedOptions& options, const fs::path& dir,
                                  const std::string& label, std::string* path) {
  if (path) path->clear();
  const fs::path file = dir.empty() ? fs::path() : BedCacheFile(options, dir);
  if (path) *path = file.string();
  if (!file.empty() && fs::exists(file)) return RestoreSimulation(LoadState(file), options.threads);
  if (!file.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir))
      throw Error("bed cache: cannot create the folder " + dir.string() + " (" + ec.message() + ")");
  }
  BedResult br;
  Simulation sim = PrepareBed(options, &br);
  if (file.empty()) return sim;
  if (InterruptRequested())
    throw Error("bed preparation for " + label + " was interrupted; nothing was cached");
  SaveState(sim, StateKind::BED, file);  // atomic
  if (options.progress)
    std::fprintf(stderr, "[%s] bed: %s; cached as %s\n", label.c_str(),
                 std::string(EnumName(br.status)).c_str(), file.string().c_str());
  return sim;
}

}  // namespace grft::dem
