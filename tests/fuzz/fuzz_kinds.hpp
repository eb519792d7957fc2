// The input kinds of the reader fuzzing (issue 18): each runs one reader of
// user input, and, where there is one, its writer, on arbitrary bytes.
// fuzz_main.cpp drives them with libFuzzer (tools/scripts/fuzz.sh); the
// replay test (replay_test.cpp) runs the committed corpus through them in the
// ordinary and sanitizer test builds, so every finding stays a regression test.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace grft::fuzz {

using Reader = std::function<void(const std::string&)>;

/// Every kind by name (csv, parameter-set, rft3d-set, scene, medium, swim-scene, state,
/// lammps-forces, lammps-log, lammps-meta; see fuzz_kinds.cpp).
const std::map<std::string, Reader>& Kinds();

/// Runs one input: a return or a grft::Error is a pass; any other exception
/// aborts with "grft fuzz finding: ..." (and so does a failed round trip
/// inside the reader).
void RunOne(const Reader& reader, const std::string& input);

/// Writes the seed of the state kind (a small bed written by SerializeState,
/// as the harness reads it: without magic and checksum) into dir.
void WriteStateSeed(const std::filesystem::path& dir);

}  // namespace grft::fuzz
