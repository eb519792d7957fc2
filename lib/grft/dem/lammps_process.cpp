// Running LAMMPS as a subprocess (lammps.hpp): finding `lmp`, running a
// deck in its directory, and reading the loop time from its log.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

namespace {

bool IsExecutable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

std::string SearchPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::istringstream is(path);
  std::string dir;
  while (std::getline(is, dir, ':')) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + name;
    if (IsExecutable(p)) return p;
  }
  return "";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

using lammps_detail::Trim;

std::string FindLmpOrEmpty(const std::string& flag) {
  try {
    return FindLmp(flag);
  } catch (const Error&) {
    return "";
  }
}

std::string FindLmp(const std::string& flag) {
  auto resolve = [](const std::string& v, const std::string& what) {
    if (v.find('/') == std::string::npos) {
      const std::string p = SearchPath(v);
      if (p.empty())
        throw Error("LAMMPS executable not found: " + what + " = '" + v +
                    "' is not on PATH (install LAMMPS, e.g. apt install lammps, or pass --lmp "
                    "/path/to/lmp)");
      return p;
    }
    if (!IsExecutable(v))
      throw Error("LAMMPS executable not found: " + what + " = '" + v +
                  "' does not exist or is not executable");
    return v;
  };
  if (!flag.empty()) return resolve(flag, "--lmp");
  if (const char* env = std::getenv("GRFT_LMP"); env && *env) return resolve(env, "GRFT_LMP");
  const std::string p = SearchPath("lmp");
  if (p.empty())
    throw Error(
        "LAMMPS executable not found: no 'lmp' on PATH and GRFT_LMP is not set (install LAMMPS, "
        "e.g. apt install lammps, or pass --lmp /path/to/lmp)");
  return p;
}

LammpsRunInfo ParseLammpsLog(const std::string& log, const std::string& source) {
  static const std::regex re(
      "Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms");
  LammpsRunInfo info;
  info.log = log;
  bool found = false;
  // The regex admits "1.2.3" or a 30-digit count; each field is converted
  // with its range checked (std::stod/stoi would throw their own exceptions).
  auto number = [&](const std::string& text, const char* what, double hi) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v) || v < 0 || v > hi)
      throw Error(source + ": 'Loop time of ...' line: " + what + " '" + text.substr(0, 40) +
                  "' is not a number in [0, " + FormatNumber(hi) + "]");
    return v;
  };
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it) {
    info.loop_seconds = number((*it)[1], "loop time", 1e12);
    info.procs = static_cast<int>(number((*it)[2], "processes", 1e9));
    info.steps = static_cast<long>(number((*it)[3], "steps", 1e15));
    info.atoms = static_cast<long>(number((*it)[4], "atoms", 1e15));
    found = true;
  }
  if (!found)
    throw Error(source + ": no 'Loop time of ...' line (the LAMMPS run did not finish)");
  return info;
}

LammpsRunInfo RunLammps(const std::string& lmp, const fs::path& dir, const std::string& deck,
                        int mpi_np) {
  if (!fs::exists(dir / deck)) throw Error((dir / deck).string() + ": missing LAMMPS deck");
  fs::remove(dir / kLammpsLogFile);
  fs::remove(dir / kLammpsForceFile);
  std::string cmd = "cd " + ShellQuote(dir.string()) + " && ";
  if (mpi_np > 1) cmd += "mpirun -np " + std::to_string(mpi_np) + " ";
  cmd += ShellQuote(lmp) + " -in " + ShellQuote(deck) + " -log " + kLammpsLogFile +
         " -screen none -nocite > lmp.out 2>&1";
  const int rc = std::system(cmd.c_str());
  const fs::path logf = dir / kLammpsLogFile;
  const std::string log = fs::exists(logf) ? ReadFile(logf) : "";
  if (rc != 0) {
    std::string why;
    std::istringstream is(log + "\n" + (fs::exists(dir / "lmp.out") ? ReadFile(dir / "lmp.out") : ""));
    std::string line;
    while (std::getline(is, line))
      if (line.find("ERROR") != std::string::npos && why.empty()) why = Trim(line);
    if (why.empty()) why = log.substr(log.size() > 600 ? log.size() - 600 : 0);
    throw Error("LAMMPS failed in " + dir.string() + " (exit status " + std::to_string(rc) +
                "): " + why + " (see " + logf.string() + ")");
  }
  return ParseLammpsLog(log, logf.string());
}

}  // namespace grft::dem
