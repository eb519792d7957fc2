add_grft_test(test_dem_contact SOURCES contact_test.cpp DEPENDS grft::dem)
add_grft_test(test_dem_engine SOURCES engine_test.cpp DEPENDS grft::dem)
add_grft_test(test_dem_bed SOURCES bed_test.cpp DEPENDS grft::dem)
add_grft_test(test_dem_intruder SOURCES intruder_test.cpp DEPENDS grft::dem)
# The articulated swimmer (issue 15): geometry, kinematics, mechanics, a tiny bed.
add_grft_test(test_dem_swimmer_body SOURCES swimmer_body_test.cpp DEPENDS grft::dem)
# RunSwimmer: the swimmer in a (tiny) bed, its wave efficiency, yaw, power (item 3).
add_grft_test(test_dem_swim_run SOURCES swim_run_test.cpp DEPENDS grft::dem)
add_grft_test(test_dem_repose SOURCES repose_test.cpp DEPENDS grft::dem)
# The declared schemas of scenes and media, the enum tables (issue 16).
add_grft_test(test_dem_schema SOURCES schema_test.cpp DEPENDS grft::dem)
if(TARGET grft_exe)
  add_grft_test(test_dem_schema_cli SOURCES schema_cli_test.cpp DEPENDS grft::dem nlohmann_json::nlohmann_json)
  target_compile_definitions(test_dem_schema_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_dem_schema_cli grft_exe)
endif()
if(TARGET grft_exe)
  add_grft_test(test_dem_repose_cli SOURCES repose_cli_test.cpp DEPENDS grft::dem nlohmann_json::nlohmann_json)
  target_compile_definitions(test_dem_repose_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_dem_repose_cli grft_exe)
endif()
if(TARGET grft_exe)
  add_grft_test(test_dem_cli SOURCES cli_test.cpp DEPENDS grft::dem nlohmann_json::nlohmann_json)
  target_compile_definitions(test_dem_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>")
  add_dependencies(test_dem_cli grft_exe)
endif()
# Experiments (issue 8): CI-size scenes of data/scenes/, beds cached in the build dir.
add_grft_test(test_dem_experiment SOURCES experiment_test.cpp DEPENDS grft::dem)
target_compile_definitions(test_dem_experiment PRIVATE
  GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
if(TARGET grft_exe)
  add_grft_test(test_dem_experiment_cli SOURCES experiment_cli_test.cpp
                DEPENDS grft::dem grft::fit nlohmann_json::nlohmann_json)
  target_compile_definitions(test_dem_experiment_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>"
    GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
  add_dependencies(test_dem_experiment_cli grft_exe)
  # grft dem swim SCENE.toml (issue 15 item 3): the CI-size sandfish scene.
  add_grft_test(test_dem_swim_cli SOURCES swim_cli_test.cpp DEPENDS grft::dem nlohmann_json::nlohmann_json)
  target_compile_definitions(test_dem_swim_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>"
    GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
  add_dependencies(test_dem_swim_cli grft_exe)
endif()
add_grft_test(test_dem_lammps SOURCES lammps_test.cpp DEPENDS grft::dem)
target_compile_definitions(test_dem_lammps PRIVATE
  GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
if(TARGET grft_exe)
  add_grft_test(test_dem_lammps_cli SOURCES lammps_cli_test.cpp DEPENDS grft::dem)
  target_compile_definitions(test_dem_lammps_cli PRIVATE GRFT_EXE="$<TARGET_FILE:grft_exe>"
    GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
  add_dependencies(test_dem_lammps_cli grft_exe)
endif()
# The drag table in the library (issue 16): layout, resumable sweep, import
# in the same layout; the content-keyed bed cache; the time-step rule.
add_grft_test(test_dem_drag_table SOURCES drag_table_test.cpp DEPENDS grft::dem)
target_compile_definitions(test_dem_drag_table PRIVATE
  GRFT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/dem-test-cache")
