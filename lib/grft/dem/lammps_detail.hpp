// Helpers shared by the LAMMPS files (lammps_deck.cpp, lammps_import.cpp,
// lammps_process.cpp, lammps_compare.cpp, lammps_experiment.cpp); not part
// of the API of lammps.hpp.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "grft/dem/vec3.hpp"

namespace grft::dem::lammps_detail {

/// A number as the deck and grft-export.toml write it (17 digits).
inline std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

inline Vec3 Normalized(Vec3 a) {
  const double n = Norm(a);
  return n > 0 ? (1.0 / n) * a : Vec3{};
}

inline std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) s += (s.empty() ? "" : " ") + w;
  return s;
}

inline std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Columns of intruder-force.txt: a fixed prefix (TimeStep, v_gt, the total
/// force, contacts, position, velocity), then the force on each face
/// (v_gF<face>x, y, z), as many faces as the body's shape has. The deck
/// writes them (lammps_deck.cpp), the import reads them (lammps_import.cpp).
std::vector<std::string> ForceColumns(int faces);

/// Rows of a fix ave/time file (mode scalar) whose column header is
/// `columns` (TimeStep first); the file line of each row goes to *lines when
/// not null. Throws grft::Error "source:line: ..." on malformed input.
std::vector<std::vector<double>> ParseAveTime(const std::string& text, const std::string& source,
                                              const std::vector<std::string>& columns,
                                              std::vector<int>* lines);

}  // namespace grft::dem::lammps_detail
