add_grft_test(test_lift
  SOURCES monotone_cubic_test.cpp plate_law_test.cpp wedge_model_test.cpp li2013_test.cpp
          shape_integral_test.cpp law_setup_test.cpp
  DEPENDS grft::lift GSL::gsl)

# End-to-end tests of `grft lift` (run the binary).
if(TARGET grft_exe)
  add_grft_test(test_lift_cli SOURCES lift_cli_test.cpp DEPENDS grft::lift nlohmann_json::nlohmann_json)
  target_compile_definitions(test_lift_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_lift_cli grft_exe)
endif()
