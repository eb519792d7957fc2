cmake_minimum_required(VERSION 3.25)
project(grft VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Resistive forces and sand-swimming in dry granular media")

# ---------------------------------------------------------------------------
# Options (Ceres-style switches).
option(BUILD_TESTING "Build the GoogleTest suites" ON)
option(GRFT_BUILD_TOOLS "Build the grft command-line tool" ON)
option(GRFT_BUILD_BENCHMARKS "Build the Google Benchmark programs in tools/bench" ON)
option(GRFT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(GRFT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRFT_INITIALIZE_WITH_NAN "Initialise Eigen storage with NaN (debugging)" OFF)
option(GRFT_OPENMP "Use OpenMP in the DEM" ON)
option(GRFT_FUZZ "Build the libFuzzer harnesses of the input readers (clang; tests/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------
# Dependencies: all from Debian 12 packages (tools/scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt REQUIRED)
find_package(GSL REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp 5 REQUIRED)
if(GRFT_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# Warnings for grft's own targets only.
add_library(grft_warnings INTERFACE)
target_compile_options(grft_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion-null)
if(GRFT_WERROR)
  target_compile_options(grft_warnings INTERFACE -Werror)
endif()
# GCC 12 at -O3 reports false -Wrestrict/-Wstringop-overflow positives inside
# libstdc++'s std::string operator+ (GCC bug 105329/105651); they are not
# about grft's code, so they must not fail a -Werror build.
target_compile_options(grft_warnings INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
# GCC 12 with the sanitizers at -O2 reports a false -Wmaybe-uninitialized
# inside libstdc++'s <regex> (std::function moved in _NFA::_M_insert_subexpr_*,
# GCC bug 105562); only the ASan build needs the exemption.
if(GRFT_SANITIZE)
  target_compile_options(grft_warnings INTERFACE
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>)
endif()
if(GRFT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz build (preset "fuzz", tools/scripts/fuzz.sh): every library with
# libFuzzer's coverage instrumentation and ASan + UBSan; the harness links
# libFuzzer's main.
if(GRFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRFT_FUZZ needs clang (libFuzzer): configure with the \"fuzz\" preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRFT_INITIALIZE_WITH_NAN)
  add_compile_definitions(EIGEN_INITIALIZE_MATRICES_BY_NAN)
endif()
install(TARGETS grft_warnings EXPORT grftTargets)

include(GrftModule)

add_subdirectory(lib/grft)
# Every library module and nothing else: what -DGRFT_BUILD_TOOLS=OFF installs
# (tools/scripts/test-all.sh builds it in its library-only check).
add_custom_target(grft_libraries)
add_dependencies(grft_libraries ${GRFT_PRESENT_MODULES})

# The command; tests that run it exist only with it (tests/*/CMakeLists.txt
# check `if(TARGET grft_exe)`), so a library-only build configures with
# BUILD_TESTING on or off.
if(GRFT_BUILD_TOOLS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(tools/grft)
endif()

# The Python module (docs/python.md): on when Python 3's development files,
# NumPy and pybind11 are found. Debian's packages serve /usr/bin/python3,
# which is preferred over another python3 earlier on PATH (pyenv, conda).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG QUIET)
set(GRFT_PYTHON_DEFAULT OFF)
# Not under the sanitizers: the interpreter that would load the module is
# not built with them.
# Not in a library-only build (-DGRFT_BUILD_TOOLS=OFF): the module is a
# client of the library like the command.
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT GRFT_SANITIZE AND GRFT_BUILD_TOOLS)
  set(GRFT_PYTHON_DEFAULT ON)
endif()
option(GRFT_PYTHON "Build the grft Python module (pybind11)" ${GRFT_PYTHON_DEFAULT})
if(GRFT_PYTHON)
  if(NOT (Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "GRFT_PYTHON needs python3-dev, python3-numpy and pybind11-dev")
  endif()
  add_subdirectory(tools/python)
endif()

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# The fuzz preset builds no tests; with BUILD_TESTING tests/ adds tests/fuzz.
if(GRFT_FUZZ AND NOT BUILD_TESTING)
  add_subdirectory(tests/fuzz)
endif()

if(GRFT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tools/bench)
endif()

# ---------------------------------------------------------------------------
# Packaging: find_package(grft) + grft::grft for downstream projects.
install(EXPORT grftTargets NAMESPACE grft:: FILE grftTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
configure_package_config_file(cmake/grftConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/grftConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/grftConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/grftConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/grftConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grft)
install(DIRECTORY fits/ DESTINATION ${CMAKE_INSTALL_DATADIR}/grft/fits)
