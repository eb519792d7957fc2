// Flag helpers shared by the grft dem subcommands.
#pragma once

#include <string>

namespace grft::cli {

/// Parses --box "LXxLYxLZ" (metres, each side in [1e-4, 100]); throws
/// grft::Error naming the flag otherwise.
void ParseBox(const std::string& s, double* lx, double* ly, double* lz);

/// Throws grft::Error unless `path` is set and its directory exists.
void CheckOutPath(const std::string& path, const std::string& flag);

}  // namespace grft::cli
