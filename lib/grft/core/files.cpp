#include "grft/core/files.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "grft/core/error.hpp"

namespace grft {
namespace fs = std::filesystem;

namespace {
fs::path TemporaryBeside(const fs::path& path) {
  std::random_device rd;
  std::ostringstream name;
  name << "." << path.filename().string() << ".tmp." << ::getpid() << "." << std::hex << rd();
  return path.parent_path() / name.str();
}
}  // namespace

void RemoveStaleTemporaries(const fs::path& path) {
  // ".NAME.tmp.PID.HEX" beside the target, left by a writer that was killed
  // (SIGKILL, a crash): removed when that process no longer exists.
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const std::string prefix = "." + path.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string digits = rest.substr(0, dot);  // (named: endp points into it)
    char* endp = nullptr;
    const long pid = std::strtol(digits.c_str(), &endp, 10);
    if (!endp || *endp != '\0' || pid <= 0) continue;
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

void WriteFileAtomic(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir)) {
    throw Error("cannot write " + path.string() + ": directory " + dir.string() +
                " does not exist");
  }
  // Only regular files are replaced: renaming over a symbolic link would
  // replace the link (not its target), and over a device node (as root,
  // --out /dev/null) the device itself.
  std::error_code sec;
  const fs::file_status st = fs::symlink_status(path, sec);
  if (!sec && fs::exists(st) && !fs::is_regular_file(st)) {
    const char* what = fs::is_symlink(st)     ? "a symbolic link"
                       : fs::is_directory(st) ? "a directory"
                                              : "a device or other special file";
    throw Error("cannot write " + path.string() + ": it is " + what +
                ", and grft only writes or replaces regular files (write to a regular file instead)");
  }
  RemoveStaleTemporaries(path);
  const fs::path tmp = TemporaryBeside(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        throw Error("cannot write " + path.string() + ": " + std::strerror(errno));
      }
      writer(out);
      out.flush();
      if (!out) throw Error("cannot write " + path.string() + ": write failed");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw Error("cannot write " + path.string() + ": " + ec.message());
  } catch (...) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw;
  }
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  WriteFileAtomic(path, [&](std::ostream& os) { os << content; });
}

std::string ReadFile(const fs::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error("cannot read " + path.string() + ": it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string() + ": " + std::strerror(errno));
  // Read in chunks up to the limit, so that /dev/zero or a wrong multi-GB
  // file is refused after max_bytes instead of exhausting the memory.
  std::string out;
  // A small file needs no 1 MiB buffer (the fuzzer reads ~10^5 of them).
  std::size_t chunk = std::size_t{1} << 20;
  if (const auto size = fs::file_size(path, ec); !ec && size < chunk)
    chunk = std::max<std::size_t>(4096, static_cast<std::size_t>(size) + 1);
  std::vector<char> buf(chunk);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (out.size() + n > max_bytes)
      throw Error("cannot read " + path.string() + ": larger than " +
                  std::to_string(max_bytes >> 20) + " MiB, grft's limit for this kind of input (is it the right file?)");
    out.append(buf.data(), n);
  }
  if (in.bad()) throw Error("cannot read " + path.string() + ": read error");
  return out;
}

std::string Fnv1a64Hex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;  // FNV offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string StripUtf8Bom(const std::string& text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    return text.substr(3);
  return text;
}

}  // namespace grft
