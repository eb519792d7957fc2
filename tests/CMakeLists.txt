# One folder per module (tests/<module>/CMakeLists.txt calling add_grft_test),
# plus tests/cli for end-to-end tests of the grft command and tests/python
# for the Python module.
foreach(m core kinematics forcelaw rft lift rft3d fit optimize dem cli fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
# pytest suites of the Python module (they compare it with the command).
if(GRFT_PYTHON AND TARGET grft_exe)
  add_subdirectory(python)
endif()
