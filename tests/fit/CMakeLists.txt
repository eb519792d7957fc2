add_grft_test(test_fit SOURCES drag_table_test.cpp fit_test.cpp propagate_test.cpp checked_fit_test.cpp repeated_angles_test.cpp plausibility_test.cpp
              DEPENDS grft::fit)
# End-to-end tests of `grft fit`, run against the built executable.
if(TARGET grft_exe)
  add_grft_test(test_fit_cli SOURCES fit_cli_test.cpp DEPENDS grft::fit nlohmann_json::nlohmann_json)
  target_compile_definitions(test_fit_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_fit_cli grft_exe)
  # The --uncertainty helpers for grft predict (tools/grft/uncertainty.hpp).
  target_link_libraries(test_fit_cli PRIVATE grft_cli)
endif()
