// Flag helpers shared by the grft dem subcommands.
#pragma once

#include <string>

namespace grft::cli {

/// Parses --box "LXxLYxLZ" (metres, each side in [1e-4, 100]); throws
/// grft::Error naming the flag otherwise.
void ParseBox(const std::string& s, double* lx, double* ly, double* lz);

/// Throws grft::Error unless `path` is set, its directory exists and it is
/// not itself a directory.
void CheckOutPath(const std::string& path, const std::string& flag);

}  // namespace grft::cli
