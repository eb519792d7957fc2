# The grft command. Each subcommand is a cmd_*.cpp that registers itself
# with GRFT_REGISTER_COMMAND (commands.hpp); helpers shared by subcommands
# live in the other .cpp files here.
file(GLOB GRFT_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB GRFT_CLI_HELPERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GRFT_CLI_HELPERS ${GRFT_CMD_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(grft_cli STATIC ${GRFT_CLI_HELPERS})
target_include_directories(grft_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# One version string for --version and every file's provenance metadata.
target_compile_definitions(grft_cli PUBLIC GRFT_VERSION="${PROJECT_VERSION}")
target_link_libraries(grft_cli PUBLIC grft::grft CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE grft_warnings)
add_executable(grft_exe main.cpp ${GRFT_CMD_SOURCES})
set_target_properties(grft_exe PROPERTIES OUTPUT_NAME grft)
target_link_libraries(grft_exe PRIVATE grft_cli grft_warnings)
install(TARGETS grft_exe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
