# rmpkit_add_plugin(NAME SOURCES src... [TESTS test.cpp...] [LINK_LIBRARIES lib...])
#
# Builds the plugin library rmpkit_<NAME>.so into the plugin folder next to librmpkit (build tree:
# build/lib/rmpkit/plugins; install: <prefix>/<libdir>/rmpkit/plugins), where rmpkit finds it without any
# environment variable. TESTS become a Catch2 test binary registered with CTest.
function(rmpkit_add_plugin NAME)
  cmake_parse_arguments(PLUGIN "" "" "SOURCES;TESTS;LINK_LIBRARIES" ${ARGN})
  if(NOT PLUGIN_SOURCES)
    message(FATAL_ERROR "rmpkit_add_plugin(${NAME}): SOURCES is required")
  endif()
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
    # Installed next to librmpkit: <prefix>/lib/rmpkit/plugins, which finds librmpkit two levels up.
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    include(GNUInstallDirs)
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/rmpkit/plugins)
  endif()
  if(PLUGIN_TESTS AND RMPKIT_BUILD_TESTS)
    add_executable(test_${NAME} ${PLUGIN_TESTS})
    target_link_libraries(test_${NAME} PRIVATE rmpkit_test_support rmpkit_test_main)
    add_dependencies(test_${NAME} ${target})
    # --warn NoTests: an entry that matches no test case fails (see tests/CMakeLists.txt).
    catch_discover_tests(test_${NAME} TEST_PREFIX "${NAME}: " EXTRA_ARGS --warn NoTests)
  endif()
endfunction()
