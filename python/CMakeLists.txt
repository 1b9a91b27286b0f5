# The Python package `rmpkit` (docs/python.md): a pybind11 extension (rmpkit_native) over rmpkit::core and
# rmpkit::experiments, and the pure-Python part of the package beside it. The core knows nothing of Python.
#
# Built for Debian's interpreter, /usr/bin/python3 (RMPKIT_PYTHON_EXECUTABLE): a pyenv or conda python3 first on PATH
# has neither Debian's NumPy nor its pytest, and an extension built for another interpreter does not import.
#
#   build/python/rmpkit/        the package as the build tree has it: PYTHONPATH=build/python /usr/bin/python3
#   <prefix>/RMPKIT_PYTHON_INSTALL_DIR/rmpkit/   after cmake --install (see below)
set(RMPKIT_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for and tested with")
set(Python3_EXECUTABLE ${RMPKIT_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
set(PYTHON_EXECUTABLE ${RMPKIT_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)  # pybind11's legacy variable, kept in step
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python3_FOUND)
  message(FATAL_ERROR "RMPKIT_BUILD_PYTHON: no Python 3 development files for ${RMPKIT_PYTHON_EXECUTABLE}; install "
                      "python3-dev (tools/install_dependencies.sh) or configure with -DRMPKIT_BUILD_PYTHON=OFF")
endif()
set(PYBIND11_FINDPYTHON ON)  # pybind11 takes the Python3 found above, never one of its own search
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "RMPKIT_BUILD_PYTHON: pybind11 not found; install pybind11-dev (tools/install_dependencies.sh) "
                      "or configure with -DRMPKIT_BUILD_PYTHON=OFF")
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(numpy_missing)
  message(FATAL_ERROR "RMPKIT_BUILD_PYTHON: ${Python3_EXECUTABLE} cannot import numpy; install python3-numpy "
                      "(tools/install_dependencies.sh) or configure with -DRMPKIT_BUILD_PYTHON=OFF")
endif()
message(STATUS "rmpkit Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

set(RMPKIT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/rmpkit)

# NO_EXTRAS: no link-time optimisation and no stripping, so the module is built like the libraries it links (and
# like them under the sanitizers).
pybind11_add_module(rmpkit_python MODULE NO_EXTRAS
  src/config_bindings.cpp
  src/controller.cpp
  src/controller_bindings.cpp
  src/conversions.cpp
  src/errors.cpp
  src/module.cpp
  src/python_plugins.cpp
  src/plugin_slots.cpp
  src/robot_bindings.cpp
  src/tree_bindings.cpp
)
rmpkit_fast_build(rmpkit_python)  # CMakeLists.txt: RMPKIT_FAST_BUILD_FLAGS
target_link_libraries(rmpkit_python PRIVATE rmpkit_experiments rmpkit_core ${CMAKE_DL_LIBS})
target_compile_definitions(rmpkit_python PRIVATE RMPKIT_VERSION="${PROJECT_VERSION}")
set_target_properties(rmpkit_python PROPERTIES
  OUTPUT_NAME rmpkit_native
  LIBRARY_OUTPUT_DIRECTORY ${RMPKIT_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied next to the extension at every build (edits in python/rmpkit/ show up after a build).
set(RMPKIT_PYTHON_SOURCES __init__.py _api.py _errors.py _yaml.py plugins.py testing.py)
set(copied)
foreach(file ${RMPKIT_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${RMPKIT_PYTHON_PACKAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/rmpkit/${file} ${RMPKIT_PYTHON_PACKAGE_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rmpkit/${file})
  list(APPEND copied ${RMPKIT_PYTHON_PACKAGE_DIR}/${file})
endforeach()
add_custom_target(rmpkit_python_files ALL DEPENDS ${copied})
add_dependencies(rmpkit_python rmpkit_python_files)

# Installation. Debian's python3 searches /usr/lib/python3/dist-packages (the distribution's own packages, every
# Python 3 version) and /usr/local/lib/python3.X/dist-packages (what is installed locally, per version), not
# <prefix>/lib/python3/dist-packages for any other prefix. So: prefix /usr -> lib/python3/dist-packages, every other
# prefix (the default /usr/local among them) -> lib/python3.X/dist-packages; below any prefix but /usr and /usr/local,
# PYTHONPATH=<prefix>/lib/python3.X/dist-packages. The extension finds librmpkit by a relative RPATH, and librmpkit
# its plugins next to itself, so the installed module needs no environment variable.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_python_dir lib/python3/dist-packages)
else()
  set(default_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(RMPKIT_PYTHON_INSTALL_DIR ${default_python_dir} CACHE STRING "Where the rmpkit package is installed, relative to the prefix")
file(RELATIVE_PATH rpath_to_lib ${CMAKE_INSTALL_PREFIX}/${RMPKIT_PYTHON_INSTALL_DIR}/rmpkit
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(rmpkit_python PROPERTIES INSTALL_RPATH "$ORIGIN/${rpath_to_lib}")
install(TARGETS rmpkit_python LIBRARY DESTINATION ${RMPKIT_PYTHON_INSTALL_DIR}/rmpkit)
list(TRANSFORM RMPKIT_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/rmpkit/ OUTPUT_VARIABLE installed_sources)
install(FILES ${installed_sources} DESTINATION ${RMPKIT_PYTHON_INSTALL_DIR}/rmpkit)

# The benchmark of docs/performance.md ("rmpkit from Python"): cmake --build build --target rmpkit_python_benchmark
add_custom_target(rmpkit_python_benchmark
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_python.py --source-dir ${PROJECT_SOURCE_DIR}
  DEPENDS rmpkit_python rmpkit_plugins
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  USES_TERMINAL)

if(RMPKIT_BUILD_TESTS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/register_tests.cmake)
endif()
