# One library per module; dependencies point one way:
#   core <- kinematics <- forcelaw <- rft/lift <- fit/optimize;
#   rft3d uses core and lift; dem uses core and kinematics (the swimmer, issue 15).
# A module is a folder with a CMakeLists.txt calling grft_module().
set(GRFT_MODULES core kinematics forcelaw rft lift rft3d fit optimize dem)
set(GRFT_PRESENT_MODULES "")
foreach(m IN LISTS GRFT_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
    list(APPEND GRFT_PRESENT_MODULES grft_${m})
  endif()
endforeach()
set(GRFT_PRESENT_MODULES ${GRFT_PRESENT_MODULES} PARENT_SCOPE)

# grft::grft: everything, for downstream users.
add_library(grft INTERFACE)
add_library(grft::grft ALIAS grft)
set_target_properties(grft PROPERTIES EXPORT_NAME grft)
target_link_libraries(grft INTERFACE ${GRFT_PRESENT_MODULES})
install(TARGETS grft EXPORT grftTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grft
        FILES_MATCHING PATTERN "*.hpp")
