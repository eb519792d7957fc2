// Flag helpers shared by the grft dem subcommands.
#pragma once

#include <string>

namespace grft::cli {

/// The range of each --box side, for help texts.
inline constexpr const char* kBoxRangeText = "each side in [1e-4, 100] m";

/// Parses --box "LXxLYxLZ" in metres, the one parser of every grft dem
/// subcommand with a --box (bed, repose, validate). Each side must be in
/// [1e-4, 100] m: the widest range any of them accepts, a check of the
/// flag's form and units only; the bed itself then needs each side >= 4
/// grain diameters and the height >= 2 (BedOptions::IsValid, which names
/// the medium's diameter). Throws grft::Error naming the flag otherwise.
void ParseBox(const std::string& s, double* lx, double* ly, double* lz);

/// Throws grft::Error unless `path` is set, its directory exists and it is
/// not itself a directory.
void CheckOutPath(const std::string& path, const std::string& flag);

}  // namespace grft::cli
