# Fuzzing the input readers (issue 18, docs/fuzzing.md). The kinds
# (fuzz_kinds.cpp) are one library; with -DGRFT_FUZZ=ON (the "fuzz" preset,
# clang) they get libFuzzer's main (grft_fuzz, run by tools/scripts/fuzz.sh),
# and in every test build the replay test runs the committed corpus.
add_library(grft_fuzz_kinds STATIC fuzz_kinds.cpp)
target_link_libraries(grft_fuzz_kinds PUBLIC grft::core grft::forcelaw grft::fit grft::lift
                      grft::rft3d grft::dem PRIVATE grft_warnings)
target_compile_definitions(grft_fuzz_kinds PRIVATE GRFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(GRFT_FUZZ)
  add_executable(grft_fuzz fuzz_main.cpp)
  target_link_libraries(grft_fuzz PRIVATE grft_fuzz_kinds grft_warnings)
  target_link_options(grft_fuzz PRIVATE -fsanitize=fuzzer)
endif()
if(BUILD_TESTING)
  add_grft_test(test_fuzz_replay SOURCES replay_test.cpp DEPENDS grft_fuzz_kinds)
endif()
