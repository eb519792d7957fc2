// Replays tests/fuzz/corpus/KIND/* (the malformed seeds and every input a
// fuzz run found; docs/fuzzing.md) and the shipped files through the fuzz
// kinds, without libFuzzer: each input must pass or be refused with
// grft::Error, so a fixed finding cannot come back unnoticed in the ordinary
// or the sanitizer build.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fuzz_kinds.hpp"

namespace fs = std::filesystem;

namespace {

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

// Runs every file of dir through the kind; with `must_parse` the reader
// must accept it (a shipped file), else a grft::Error is a pass.
int ReplayDir(const std::string& kind, const fs::path& dir, bool must_parse = false) {
  int n = 0;
  if (!fs::is_directory(dir)) return 0;
  const grft::fuzz::Reader& reader = grft::fuzz::Kinds().at(kind);
  for (const auto& e : fs::directory_iterator(dir)) {
    // Shipped folders hold other files too (data/synthetic/generate.sh).
    if (!e.is_regular_file() || (must_parse && e.path().extension() != ".csv" &&
                                 e.path().extension() != ".toml" && kind != "state"))
      continue;
    SCOPED_TRACE(e.path().string());
    if (must_parse)
      EXPECT_NO_THROW(reader(Slurp(e.path())));
    else
      grft::fuzz::RunOne(reader, Slurp(e.path()));
    ++n;
  }
  return n;
}

const fs::path kSource = GRFT_SOURCE_DIR;

}  // namespace

TEST(FuzzReplay, EveryKindHasCommittedInputs) {
  for (const auto& [kind, reader] : grft::fuzz::Kinds()) {
    SCOPED_TRACE(kind);
    EXPECT_GT(ReplayDir(kind, kSource / "tests/fuzz/corpus" / kind), 0)
        << "tests/fuzz/corpus/" << kind << " is empty";
  }
}

// The well-formed seeds are read without an error (else the fuzzer would
// start from refusals only).
TEST(FuzzReplay, ShippedFilesAreRead) {
  EXPECT_GT(ReplayDir("medium", kSource / "data/media", true), 0);
  EXPECT_GT(ReplayDir("scene", kSource / "data/scenes", true), 0);
  EXPECT_GT(ReplayDir("swim-scene", kSource / "data/swimmers", true), 0);
  EXPECT_GT(ReplayDir("csv", kSource / "data/synthetic", true), 0);
  for (const auto& e : fs::directory_iterator(kSource / "fits")) {
    SCOPED_TRACE(e.path().string());
    const bool li = e.path().filename().string().find("rft3d") != std::string::npos;
    EXPECT_NO_THROW(grft::fuzz::Kinds().at(li ? "rft3d-set" : "parameter-set")(Slurp(e.path())));
  }
}

TEST(FuzzReplay, GeneratedStateSeedIsAValidBed) {
  const fs::path d = fs::temp_directory_path() / "grft_fuzz_replay_state";
  fs::remove_all(d);
  grft::fuzz::WriteStateSeed(d);
  EXPECT_EQ(ReplayDir("state", d, true), 1);
  fs::remove_all(d);
}
