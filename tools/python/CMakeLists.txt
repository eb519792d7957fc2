# The grft Python module (docs/python.md): _grft (pybind11) inside the pure-
# Python package grft/. In the build tree it lands in ${PROJECT_BINARY_DIR}/python,
# so `PYTHONPATH=build/release/python python3 -c "import grft"` works;
# `cmake --install` puts the package into the prefix's site-packages.
set(GRFT_PY_DIR ${PROJECT_BINARY_DIR}/python/grft)
file(GLOB GRFT_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation (minutes of linking on 2 cores for
# little gain: the time is spent in the library, not in the glue).
pybind11_add_module(grft_python MODULE NO_EXTRAS ${GRFT_PY_SOURCES})
set_target_properties(grft_python PROPERTIES OUTPUT_NAME _grft
                      LIBRARY_OUTPUT_DIRECTORY ${GRFT_PY_DIR})
target_include_directories(grft_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(grft_python PRIVATE grft::grft grft_warnings)
# The pure-Python part, copied next to the extension whenever a file changes.
file(GLOB GRFT_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/grft/*.py)
set(GRFT_PY_COPIES)
foreach(f ${GRFT_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${GRFT_PY_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${GRFT_PY_DIR}/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND GRFT_PY_COPIES ${GRFT_PY_DIR}/${name})
endforeach()
add_custom_target(grft_python_files ALL DEPENDS ${GRFT_PY_COPIES})
add_dependencies(grft_python grft_python_files)
# Install: the interpreter's platlib relative to the install prefix
# (lib/python3.11/dist-packages with Debian's python3, so --prefix /usr/local
# lands on its sys.path), or GRFT_PYTHON_INSTALL_DIR. Debian's default scheme
# (posix_local) writes {platbase}/local/lib/...: that "local/" is the
# /usr -> /usr/local step, which the install prefix already makes, so it is
# dropped (kept, --prefix /usr/local installed into /usr/local/local/lib/...).
if(NOT GRFT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'})[3:]; print(p[6:] if p.startswith('local/') else p)"
    OUTPUT_VARIABLE GRFT_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS grft_python LIBRARY DESTINATION ${GRFT_PYTHON_INSTALL_DIR}/grft)
install(FILES ${GRFT_PY_FILES} DESTINATION ${GRFT_PYTHON_INSTALL_DIR}/grft)
