add_grft_test(test_optimize SOURCES optimize_test.cpp DEPENDS grft::optimize)
add_grft_test(test_optimize_gait SOURCES gait_test.cpp DEPENDS grft::optimize)
# End-to-end tests of `grft optimize`: only with the command.
if(TARGET grft_exe)
  add_grft_test(test_optimize_cli SOURCES cli_optimize_test.cpp
                DEPENDS grft::core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_optimize_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  target_include_directories(test_optimize_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(test_optimize_cli grft_exe)
endif()
