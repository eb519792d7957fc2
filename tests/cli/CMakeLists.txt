# End-to-end tests of the grft command and unit tests of its flag binding:
# only with the command (-DGRFT_BUILD_TOOLS=OFF builds the library alone).
if(TARGET grft_exe)
  add_grft_test(test_cli SOURCES cli_test.cpp DEPENDS grft::core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  target_include_directories(test_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_cli grft_exe)
  # The shared swimmer flags of predict, sweep, swim and optimize (rft/swimmer.hpp).
  add_grft_test(test_swimmer_cli SOURCES swimmer_cli_test.cpp DEPENDS grft::core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_swimmer_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  target_include_directories(test_swimmer_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_swimmer_cli grft_exe)
  # The physics findings of issue 18 (refusals and warnings of predict, swim).
  add_grft_test(test_findings_cli SOURCES findings_cli_test.cpp DEPENDS grft::core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_findings_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  target_include_directories(test_findings_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_findings_cli grft_exe)
  # Every `grft ...` command in README.md and docs/*.md: the fast ones run, the
  # slow ones (`<!-- slow -->` before the block, DEM beds and runs) parse-checked
  # against --help (issue 18).
  add_test(NAME cli.docs_commands
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_test.py
                   $<TARGET_FILE:grft_exe> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.docs_commands PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  # The numbers docs/validation.md quotes from fast commands, rerun and compared
  # to the digits quoted, so a stale number fails.
  add_test(NAME cli.validation_numbers
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/validation-numbers.py
                   $<TARGET_FILE:grft_exe> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.validation_numbers PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
if(TARGET grft_cli)
  # The command's flag binding from declared schemas (unit test of grft_cli).
  add_grft_test(test_schema_cli SOURCES schema_cli_test.cpp plot_test.cpp DEPENDS grft_cli)
endif()
