// One cache of prepared beds for every DEM set-up (experiments, the LAMMPS
// validations): a bed is stored under a key made of everything that
// determines it (the medium's values, the box, packing, seed and settling
// options, the state format and the preparation procedure's version), so a
// changed option never reuses a stale bed and equal options share one file.
#pragma once

#include <filesystem>
#include <string>

#include "grft/dem/bed.hpp"

namespace grft::dem {

/// "<medium>-<packing>-<16 hex digits>": the FNV-1a hash of every option
/// that determines the bed PrepareBed makes (threads, progress and
/// min_rows_per_thread do not: results do not depend on them). Options left
/// at BedOptions's defaults that older keys did not name (place_fraction,
/// the settling friction, damping and spring) add nothing, so keys of
/// earlier caches stay valid.
std::string BedCacheKey(const BedOptions& options);

/// dir / (BedCacheKey + ".grftbed").
std::filesystem::path BedCacheFile(const BedOptions& options, const std::filesystem::path& dir);

/// The bed for `options`: loaded from the cache folder when it holds one,
/// else prepared (PrepareBed with options.progress) and saved there
/// (atomically; the folder is created). An empty folder: prepared, not
/// cached. `label` names the set-up in messages (a progress line once a bed
/// is cached; "bed preparation for LABEL was interrupted; nothing was
/// cached" when SIGINT/SIGTERM stopped it). The file used goes to *path
/// ("" when not cached) when not null.
Simulation LoadOrPrepareCachedBed(const BedOptions& options, const std::filesystem::path& dir,
                                  const std::string& label, std::string* path = nullptr);

}  // namespace grft::dem
