# rmpkit_add_plugin(NAME SOURCES src... [TESTS test.cpp...] [LINK_LIBRARIES lib...])
#
# Builds the plugin library rmpkit_<NAME>.so. In rmpkit's own tree it lands in the plugin folder next to librmpkit
# (build/lib/rmpkit/plugins; installed: <prefix>/<libdir>/rmpkit/plugins), where rmpkit finds it without any
# environment variable. Out of tree (after find_package(rmpkit)) it lands in <build>/lib/rmpkit/plugins
# (RMPKIT_PLUGIN_OUTPUT_DIRECTORY), which RMPKIT_PLUGIN_PATH or a configuration's `plugins:` list names.
#
# TESTS become a Catch2 test binary test_<NAME> registered with CTest, linked against the conformance kit
# (rmpkit::conformance: RMPKIT_CONFORMANCE_TESTS("id") runs the battery with the folder's conformance.yaml) and
# Catch2's main; out of tree its tests run with RMPKIT_PLUGIN_PATH set to the plugin's folder.
function(rmpkit_add_plugin NAME)
  cmake_parse_arguments(PLUGIN "" "" "SOURCES;TESTS;LINK_LIBRARIES" ${ARGN})
  if(NOT PLUGIN_SOURCES)
    message(FATAL_ERROR "rmpkit_add_plugin(${NAME}): SOURCES is required")
  endif()
  if(NOT TARGET rmpkit::core)
    message(FATAL_ERROR "rmpkit_add_plugin(${NAME}): rmpkit::core is not defined; call find_package(rmpkit) first")
  endif()
  get_target_property(out_of_tree rmpkit::core IMPORTED)
  set(target rmpkit_plugin_${NAME})
  add_library(${target} MODULE ${PLUGIN_SOURCES})
  target_link_libraries(${target} PRIVATE rmpkit::core ${PLUGIN_LINK_LIBRARIES})
  if(NOT DEFINED RMPKIT_PLUGIN_OUTPUT_DIRECTORY)
    set(RMPKIT_PLUGIN_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/rmpkit/plugins)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME rmpkit_${NAME}
    LIBRARY_OUTPUT_DIRECTORY ${RMPKIT_PLUGIN_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  set_property(GLOBAL APPEND PROPERTY RMPKIT_PLUGIN_TARGETS ${target})
  if(NOT RMPKIT_PLUGIN_NO_INSTALL)
    include(GNUInstallDirs)
    if(out_of_tree)  # installed into the project's own prefix: it finds librmpkit where rmpkit is installed
      set_target_properties(${target} PROPERTIES INSTALL_RPATH "${RMPKIT_LIBRARY_DIR}")
    else()  # next to librmpkit: <prefix>/lib/rmpkit/plugins, which finds librmpkit two levels up
      set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/rmpkit/plugins)
  endif()
  if(PLUGIN_TESTS AND (RMPKIT_BUILD_TESTS OR (out_of_tree AND NOT DEFINED RMPKIT_BUILD_TESTS)))
    add_executable(test_${NAME} ${PLUGIN_TESTS})
    if(out_of_tree)
      if(NOT TARGET rmpkit::conformance)
        message(FATAL_ERROR "rmpkit_add_plugin(${NAME}): TESTS need the conformance kit, but this rmpkit was "
                            "installed without it (configure rmpkit with RMPKIT_BUILD_TESTS=ON)")
      endif()
      target_link_libraries(test_${NAME} PRIVATE rmpkit::conformance rmpkit::test_main)
    else()  # in tree: the framework's test helpers too (robots from the source tree, the built CLI)
      target_link_libraries(test_${NAME} PRIVATE rmpkit_test_support rmpkit_test_main)
    endif()
    target_compile_definitions(test_${NAME} PRIVATE RMPKIT_PLUGIN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    # rmpkit's own tree only (CMakeLists.txt: RMPKIT_FAST_BUILD_FLAGS), and only a test binary of test code alone: one
    # that compiles plugin sources or links a static library of the plugin would run that code with the test files'
    # -O0 copies of the inline functions they share (the linker keeps one of each, the first it sees).
    set(test_code_only TRUE)
    foreach(source IN LISTS PLUGIN_TESTS)
      get_filename_component(file ${source} NAME)
      if(NOT file MATCHES "^test_")
        set(test_code_only FALSE)
      endif()
    endforeach()
    foreach(library IN LISTS PLUGIN_LINK_LIBRARIES)
      if(TARGET ${library})
        get_target_property(kind ${library} TYPE)
        if(kind STREQUAL "STATIC_LIBRARY")
          set(test_code_only FALSE)
        endif()
      endif()
    endforeach()
    if(COMMAND rmpkit_fast_build AND test_code_only)
      rmpkit_fast_build(test_${NAME})
    endif()
    add_dependencies(test_${NAME} ${target})
    # --warn NoTests: an entry that matches no test case fails (see tests/CMakeLists.txt).
    if(out_of_tree)
      catch_discover_tests(test_${NAME} TEST_PREFIX "${NAME}: " EXTRA_ARGS --warn NoTests
                           PROPERTIES ENVIRONMENT "RMPKIT_PLUGIN_PATH=${RMPKIT_PLUGIN_OUTPUT_DIRECTORY}")
    else()
      catch_discover_tests(test_${NAME} TEST_PREFIX "${NAME}: " EXTRA_ARGS --warn NoTests)
    endif()
  endif()
endfunction()
