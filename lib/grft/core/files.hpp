// Files are written whole or not at all: content goes to a temporary in the
// target's directory, is flushed, then renamed over the target. On any error
// the temporary is removed and the target (if it existed) is untouched.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace grft {

/// Writes `content` to `path` atomically. Throws grft::Error naming the path;
/// refuses to replace anything but a regular file (a symbolic link, a device
/// node such as /dev/null, a directory).
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

/// Calls `writer` with a stream to a temporary; renames it over `path` only if
/// `writer` returns normally and the stream is good. Exceptions propagate
/// after the temporary is removed.
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& writer);

/// Removes the temporaries ".NAME.tmp.PID.*" that a killed writer of `path`
/// left beside it (their process no longer exists). WriteFileAtomic calls it.
void RemoveStaleTemporaries(const std::filesystem::path& path);

/// Limits on what one input file may hold (a wrong file, /dev/zero or a
/// runaway export is refused with a message instead of filling the memory).
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;      ///< beds, checkpoints, LAMMPS output
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{64} << 20;  ///< CSV tables, TOML files

/// Reads a whole file of at most max_bytes; throws grft::Error("cannot read
/// FILE: reason") for a missing or unreadable file, a directory, or a file
/// larger than the limit.
std::string ReadFile(const std::filesystem::path& path, std::size_t max_bytes = kMaxInputBytes);

/// SHA-256-free content fingerprint (FNV-1a 64-bit, hex) for provenance.
std::string Fnv1a64Hex(const std::string& bytes);

/// `text` without a leading UTF-8 byte-order mark (EF BB BF), if it has one.
std::string StripUtf8Bom(const std::string& text);

}  // namespace grft
