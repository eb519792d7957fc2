# One folder per module (tests/<module>/CMakeLists.txt calling add_grft_test),
# plus tests/cli for end-to-end tests of the grft command.
foreach(m core kinematics forcelaw rft lift rft3d fit optimize dem cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
