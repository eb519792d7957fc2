# pytest suites of the Python module, run by ctest (one test per file so
# ctest -j spreads them). They compare the module with the command's --json
# output, so they need the executable.
file(GLOB GRFT_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${GRFT_PY_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRFT_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRFT_EXE=$<TARGET_FILE:grft_exe>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
