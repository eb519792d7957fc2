// The fuzz kinds (fuzz_kinds.hpp): every reader of user input (issue 18,
// "Fuzzing in CI"). The libFuzzer executable (fuzz_main.cpp) runs one kind,
// chosen by the environment variable GRFT_FUZZ_KIND:
//
//   GRFT_FUZZ_KIND=csv            ParseCsv, then as a drag table (with and
//                                 without repeats, merged) and as a plate table
//   GRFT_FUZZ_KIND=parameter-set  ParseParameterSet (Eq. 10-13 sets), round trip
//   GRFT_FUZZ_KIND=rft3d-set      ParseRft3dSet (Li 2013 coefficient sets), round trip
//   GRFT_FUZZ_KIND=scene          DEM experiment scenes (dem run / dem table)
//   GRFT_FUZZ_KIND=medium         DEM media
//   GRFT_FUZZ_KIND=swim-scene     DEM swimmer scenes (dem swim: [swimmer], [body], [bed], [run])
//   GRFT_FUZZ_KIND=state          DEM beds and checkpoints; the input is the
//                                 body between the magic and the checksum, which
//                                 the harness re-seals (a mutated file would
//                                 otherwise stop at the checksum); a state that
//                                 parses is restored and stepped
//   GRFT_FUZZ_KIND=lammps-forces  LAMMPS fix ave/time force output
//   GRFT_FUZZ_KIND=lammps-log     LAMMPS log ("Loop time of ...")
//   GRFT_FUZZ_KIND=lammps-meta    grft-export.toml of a LAMMPS export
//
// The contract every reader must keep: return, or throw grft::Error. Any
// other exception, a crash, a sanitizer report, a hang (-timeout) or a
// memory blow-up (-rss_limit_mb) is a finding. A value that parses must
// also round-trip through the matching writer where there is one.
//
// tools/scripts/fuzz.sh builds the seed corpora and runs every kind;
// docs/fuzzing.md says how to reproduce a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <unistd.h>

#include "fuzz_kinds.hpp"

#include "grft/core/error.hpp"
#include "grft/core/table.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/swim_run.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/lift/plate_law.hpp"
#include "grft/rft3d/law.hpp"

namespace fs = std::filesystem;

namespace grft::fuzz {

namespace {

// Relative paths in scenes (bed.medium = "../media/...") resolve against the
// scene's folder: the shipped scenes' folder, so mutated seeds still reach
// the medium reader.
const std::string kSceneSource = std::string(GRFT_SOURCE_DIR) + "/data/scenes/fuzz-input.toml";
const std::string kSwimSceneSource = std::string(GRFT_SOURCE_DIR) + "/data/swimmers/fuzz-input.toml";

[[noreturn]] void Finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "grft fuzz finding: %s: %s\n", what, detail.c_str());
  std::abort();
}

void CsvTables(const std::string& text) {
  const grft::Table t = grft::ParseCsv(text, "fuzz.csv");
  for (bool repeats : {false, true}) {
    try {
      const grft::fit::DragTable d = grft::fit::DragTableFromTable(t, repeats);
      std::vector<grft::fit::MergedAngle> merged;
      const grft::fit::DragTable m = grft::fit::MergeRepeatedAngles(d, &merged);
      if (m.size() > d.size()) Finding("MergeRepeatedAngles", "more rows after merging");
      (void)grft::fit::ToTable(m).ToCsv();
    } catch (const grft::Error&) {
    }
  }
  try {
    (void)grft::lift::PlateTableFrom(t);
  } catch (const grft::Error&) {
  }
  // A table that parsed must read back from what it writes.
  const std::string again = t.ToCsv();
  const grft::Table t2 = grft::ParseCsv(again, "fuzz-roundtrip.csv");
  if (t2.rows() != t.rows() || t2.columns() != t.columns() || t2.metadata() != t.metadata())
    Finding("ParseCsv(ToCsv(t))", "rows, columns or metadata changed");
  for (std::size_t c = 0; c < t.columns().size(); ++c)
    for (std::size_t r = 0; r < t.rows(); ++r)
      if (t2.At(r, c) != t.At(r, c)) Finding("ParseCsv(ToCsv(t))", "a value changed");
}

void ParameterSets(const std::string& text) {
  const grft::forcelaw::ParameterSet s = grft::forcelaw::ParseParameterSet(text, "fuzz.toml");
  const std::string out = grft::forcelaw::ToToml(s);
  try {
    (void)grft::forcelaw::ParseParameterSet(out, "fuzz-roundtrip.toml");
  } catch (const grft::Error& e) {
    Finding("ParseParameterSet(ToToml(set))", e.what());
  }
}

void Rft3dSets(const std::string& text) {
  const grft::rft3d::Rft3dSet s = grft::rft3d::ParseRft3dSet(text, "fuzz.toml");
  const std::string out = grft::rft3d::ToToml(s);
  try {
    (void)grft::rft3d::ParseRft3dSet(out, "fuzz-roundtrip.toml");
  } catch (const grft::Error& e) {
    Finding("ParseRft3dSet(ToToml(set))", e.what());
  }
}

void Scenes(const std::string& text) {
  (void)grft::dem::ExperimentSceneFromToml(grft::TomlDoc::FromString(text, kSceneSource));
}

void SwimScenes(const std::string& text) {
  (void)grft::dem::SwimSceneFromToml(grft::TomlDoc::FromString(text, kSwimSceneSource));
}

void Media(const std::string& text) {
  (void)grft::dem::MediumFromToml(grft::TomlDoc::FromString(text, "fuzz-medium.toml"));
}

std::string Seal(const std::string& body) {
  std::string b("GRFTDEM\0", 8);
  b += body;
  const std::uint64_t h = grft::dem::StateChecksum(b);
  b.append(reinterpret_cast<const char*>(&h), sizeof h);
  return b;
}

void States(const std::string& body) {
  const grft::dem::LoadedState s = grft::dem::ParseState(Seal(body), "fuzz.grftbed");
  // Restoring builds the neighbour grid from the state's box and particles
  // (where a far particle once overflowed it); stepping runs the contact law,
  // the walls and the guard. Small states only, so each input stays fast.
  if (s.particles.size() > 64) return;
  grft::dem::Simulation sim = grft::dem::RestoreSimulation(s, 1);
  sim.Advance(3);
}

void LammpsForces(const std::string& in) {
  if (in.size() < 2) return;
  // The first two bytes choose the body's face count and which faces are caps.
  const int faces = 1 + static_cast<unsigned char>(in[0]) % 8;
  std::vector<int> caps;
  for (int f = 0; f < faces; ++f)
    if ((static_cast<unsigned char>(in[1]) >> f) & 1) caps.push_back(f);
  (void)grft::dem::ParseLammpsForces(in.substr(2), "intruder-force.txt", 0, faces, caps);
}

void LammpsLogs(const std::string& text) { (void)grft::dem::ParseLammpsLog(text, "log.lammps"); }

void LammpsMeta(const std::string& text) {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("grft-fuzz-meta." + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  {
    std::ofstream f(dir / grft::dem::kLammpsMetaFile, std::ios::binary | std::ios::trunc);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  (void)grft::dem::ReadLammpsExportMeta(dir);
}

}  // namespace

const std::map<std::string, Reader>& Kinds() {
  static const std::map<std::string, Reader> k{
      {"csv", CsvTables},          {"parameter-set", ParameterSets},
      {"rft3d-set", Rft3dSets},    {"scene", Scenes},
      {"medium", Media},           {"swim-scene", SwimScenes},
      {"state", States},
      {"lammps-forces", LammpsForces}, {"lammps-log", LammpsLogs},
      {"lammps-meta", LammpsMeta}};
  return k;
}

// A state seed written by the real writer: a few grains of the shipped 6 mm
// medium on a floor, stepped so that forces and the neighbour list are set.
void WriteStateSeed(const fs::path& dir) {
  using namespace grft::dem;
  Scene sc;
  sc.medium = LoadMedium(std::string(GRFT_SOURCE_DIR) + "/data/media/plastic-6mm.toml");
  AddMediumSpecies(&sc);
  const double d = sc.medium.diameter_large_m, l = 4 * d;
  AddBoxWalls(&sc, l, l, sc.medium.mu_wall, sc.medium.mu_wall);
  sc.box_m = {l, l, l};
  Particles p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      p.Add({(i + 0.7) * d, (j + 0.7) * d, 0.6 * d + 0.01 * d * (i + j)}, {0, 0, 0},
            static_cast<std::uint8_t>((i + j) % 2));
  EngineOptions o;
  o.dt_s = ChooseTimeStep(sc, o.max_impact_speed_m_s, o.min_steps_per_contact);
  Simulation sim(sc, p, o);
  sim.Advance(20);
  const std::string b = SerializeState(sim, StateKind::BED);
  fs::create_directories(dir);
  std::ofstream f(dir / "nine-grains.state-body", std::ios::binary | std::ios::trunc);
  f.write(b.data() + 8, static_cast<std::streamsize>(b.size() - 16));
}

void RunOne(const Reader& reader, const std::string& input) {
  try {
    reader(input);
  } catch (const grft::Error&) {
    // A clean refusal.
  } catch (const std::exception& e) {
    Finding("an exception other than grft::Error escaped", e.what());
  }
}

}  // namespace grft::fuzz
