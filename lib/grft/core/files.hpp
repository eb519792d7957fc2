// Files are written whole or not at all: content goes to a temporary in the
// target's directory, is flushed, then renamed over the target. On any error
// the temporary is removed and the target (if it existed) is untouched.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace grft {

/// Writes `content` to `path` atomically. Throws grft::Error naming the path.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

/// Calls `writer` with a stream to a temporary; renames it over `path` only if
/// `writer` returns normally and the stream is good. Exceptions propagate
/// after the temporary is removed.
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& writer);

/// Reads a whole file; throws grft::Error("cannot read FILE: reason").
std::string ReadFile(const std::filesystem::path& path);

/// SHA-256-free content fingerprint (FNV-1a 64-bit, hex) for provenance.
std::string Fnv1a64Hex(const std::string& bytes);

/// `text` without a leading UTF-8 byte-order mark (EF BB BF), if it has one.
std::string StripUtf8Bom(const std::string& text);

}  // namespace grft
