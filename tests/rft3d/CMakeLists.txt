add_grft_test(test_rft3d
  SOURCES body_test.cpp mesh_io_test.cpp law_test.cpp rft3d_test.cpp motion_test.cpp
          alpha_fit_test.cpp dem_fit_test.cpp set_schema_test.cpp setup_test.cpp
  DEPENDS grft::rft3d Boost::boost)

# End-to-end tests of `grft rft3d` (run the binary).
if(TARGET grft_exe)
  add_grft_test(test_rft3d_cli SOURCES rft3d_cli_test.cpp DEPENDS nlohmann_json::nlohmann_json)
  target_include_directories(test_rft3d_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  target_compile_definitions(test_rft3d_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_rft3d_cli grft_exe)
endif()
