// libFuzzer entry points (tests/fuzz/fuzz_kinds.hpp): GRFT_FUZZ_KIND chooses
// the reader (libFuzzer owns the command line); GRFT_FUZZ_WRITE_SEEDS=DIR
// writes the generated seeds of that kind and exits.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_kinds.hpp"

namespace {
const grft::fuzz::Reader* g_reader = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* kind = std::getenv("GRFT_FUZZ_KIND");
  const auto& k = grft::fuzz::Kinds();
  const auto it = kind ? k.find(kind) : k.end();
  if (it == k.end()) {
    std::string names;
    for (const auto& [n, r] : k) names += (names.empty() ? "" : " | ") + n;
    std::fprintf(stderr, "grft_fuzz: set GRFT_FUZZ_KIND to one of: %s\n", names.c_str());
    std::exit(2);
  }
  g_reader = &it->second;
  if (const char* seeds = std::getenv("GRFT_FUZZ_WRITE_SEEDS")) {
    if (std::string(kind) == "state") grft::fuzz::WriteStateSeed(seeds);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grft::fuzz::RunOne(*g_reader, std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
