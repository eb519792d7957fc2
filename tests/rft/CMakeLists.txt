add_grft_test(test_rft_cycle_averaged SOURCES cycle_averaged_test.cpp DEPENDS grft::rft)
add_grft_test(test_analytic_regions SOURCES analytic_regions_test.cpp DEPENDS grft::rft)
add_grft_test(test_rft_time_resolved SOURCES time_resolved_test.cpp DEPENDS grft::rft)
# End-to-end tests of `grft regions` and `grft swim`: only with the command.
if(TARGET grft_exe)
  add_grft_test(test_cmd_regions SOURCES cmd_regions_test.cpp DEPENDS grft::core)
  target_compile_definitions(test_cmd_regions PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_cmd_regions grft_exe)
  add_grft_test(test_rft_swim_cli SOURCES swim_cli_test.cpp DEPENDS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_rft_swim_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_rft_swim_cli grft_exe)
endif()
add_grft_test(test_rft_swimmer SOURCES swimmer_test.cpp DEPENDS grft::rft)
# The physics findings of issue 18: tail-first swimming, under-resolved
# bodies, non-dissipative laws, power per body mass.
add_grft_test(test_rft_swim_findings SOURCES swim_findings_test.cpp DEPENDS grft::rft)
# The η solve against the frozen solver it replaced (issue 21 item 4).
add_grft_test(test_rft_eta_solver SOURCES eta_solver_test.cpp DEPENDS grft::rft)
