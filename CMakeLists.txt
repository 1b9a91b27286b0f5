cmake_minimum_required(VERSION 3.22)
project(rmpkit VERSION 0.1.0 LANGUAGES CXX)

option(RMPKIT_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RMPKIT_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(RMPKIT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RMPKIT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(RMPKIT_BUILD_FUZZERS "Build the libFuzzer targets (clang only; implies ASan)" OFF)
# Code for this machine's CPU (AVX2, AVX-512, FMA) instead of the x86-64 baseline (docs/performance.md, issue #22):
# the binaries then run only on CPUs with the same instruction sets, every plugin must be built the same way (Eigen's
# alignment and vector types differ), and FMA changes results in their last bits. Off: portable, reproducible builds.
option(RMPKIT_NATIVE "Compile everything with -march=native (not portable; see docs/performance.md)" OFF)
# The Python module (python/, docs/python.md): on by default and then required (pybind11-dev, python3-dev and
# python3-numpy, installed by tools/install_dependencies.sh), so a test build never skips its tests silently.
option(RMPKIT_BUILD_PYTHON "Build the Python module rmpkit (pybind11) for /usr/bin/python3" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Every executable in build/bin, every library (framework and plugins) in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
if(RMPKIT_NATIVE)
  add_compile_options(-march=native)
endif()
if(RMPKIT_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
if(RMPKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12's -Wmaybe-uninitialized gives false positives inside libstdc++'s <regex> (used by Catch2)
  # once ASan instruments it; the plain build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Compile options, after the build type's, for what is slow to compile and not part of the control step: the test
# binaries' own code (their test cases and Catch2's main), the Python bindings, the CLI and the viewer's server.
# tools/run_tests.sh gives its sanitizer build "-O0 -fvisibility-inlines-hidden" there (clang compiles them
# instrumented 2.5 to 3 times faster than at -O1); the framework's core, the plugins, the conformance kit and the test
# support keep -O1. The inline functions must be hidden: an executable's -O0 copies of Eigen's inline functions
# otherwise take the place of the libraries' own (ELF interposition), and the closed loops ran 5 to 7 times slower.
# A binary that links a static library of product code (the collision plugin's, the campaigns') is not fast-built:
# there the linker keeps one copy of each inline function, the test files' -O0 one.
set(RMPKIT_FAST_BUILD_FLAGS "" CACHE STRING "Compile options for the tests, bindings, CLI and viewer server, e.g. -O0")
separate_arguments(RMPKIT_FAST_BUILD_OPTIONS UNIX_COMMAND "${RMPKIT_FAST_BUILD_FLAGS}")
# rmpkit_fast_build(target): RMPKIT_FAST_BUILD_OPTIONS for the target's sources.
function(rmpkit_fast_build target)
  target_compile_options(${target} PRIVATE ${RMPKIT_FAST_BUILD_OPTIONS})
endfunction()

if(RMPKIT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RMPKIT_BUILD_FUZZERS needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback (fuzzer-no-link) only where the fuzzers' inputs are parsed (RMPKIT_FUZZED_SOURCES in
  # framework/CMakeLists.txt): instrumenting everything made the sanitizer pass's closed-loop tests 3x slower.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp 5 REQUIRED)  # mesh formats other than STL and OBJ (Collada .dae): libassimp-dev

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(RmpkitPlugin)

if(RMPKIT_BUILD_TESTS)
  enable_testing()  # before web/, whose browser tests register there
endif()
add_subdirectory(framework)
add_subdirectory(web)

if(RMPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(plugins)
if(RMPKIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
# `cmake --build build --target rmpkit_plugins` builds every plugin.
get_property(plugin_targets GLOBAL PROPERTY RMPKIT_PLUGIN_TARGETS)
add_custom_target(rmpkit_plugins)
add_dependencies(rmpkit_plugins ${plugin_targets})
if(RMPKIT_BUILD_TESTS)
  add_dependencies(rmpkit_tests rmpkit_plugins)
endif()

# The CMake package: find_package(rmpkit) gives rmpkit::core, rmpkit::experiments, rmpkit_add_plugin() and, with the tests built, the
# conformance kit (rmpkit::conformance, rmpkit::test_main); the robots are installed for the kit's robot parents.
include(CMakePackageConfigHelpers)
set(RMPKIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rmpkit)
set(RMPKIT_INSTALL_ROBOTSDIR ${CMAKE_INSTALL_DATADIR}/rmpkit/robots)
if(NOT RMPKIT_WITH_CONFORMANCE_KIT)
  set(RMPKIT_WITH_CONFORMANCE_KIT OFF)
endif()
configure_package_config_file(cmake/rmpkitConfig.cmake.in ${PROJECT_BINARY_DIR}/rmpkitConfig.cmake
  INSTALL_DESTINATION ${RMPKIT_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR RMPKIT_INSTALL_ROBOTSDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rmpkitConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(EXPORT rmpkitTargets NAMESPACE rmpkit:: DESTINATION ${RMPKIT_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_BINARY_DIR}/rmpkitConfig.cmake ${PROJECT_BINARY_DIR}/rmpkitConfigVersion.cmake
              cmake/RmpkitPlugin.cmake DESTINATION ${RMPKIT_INSTALL_CMAKEDIR})
install(DIRECTORY robots/ DESTINATION ${RMPKIT_INSTALL_ROBOTSDIR})

if(RMPKIT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# After the framework, the plugins and the tests: the module links the libraries, its tests run with the plugins.
if(RMPKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
