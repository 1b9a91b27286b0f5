# Framework tests (Catch2 v2). Plugin tests live next to their plugin.
find_package(Catch2 2 REQUIRED)
find_package(orocos_kdl REQUIRED)
include(Catch)

# Test binaries find robots/ and the CLI through these definitions.
set(RMPKIT_TEST_DEFINITIONS
  RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RMPKIT_CLI="$<TARGET_FILE:rmpkit>"
  RMPKIT_ROBOT_LOOP="$<TARGET_FILE:rmpkit_robot_loop>"
  RMPKIT_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/lib/rmpkit/test_plugins")

# Catch2's main, installed as rmpkit::test_main for out-of-tree plugin tests.
add_library(rmpkit_test_main STATIC main.cpp)
target_link_libraries(rmpkit_test_main PUBLIC Catch2::Catch2)
rmpkit_fast_build(rmpkit_test_main)
set_target_properties(rmpkit_test_main PROPERTIES EXPORT_NAME test_main)
add_library(rmpkit::test_main ALIAS rmpkit_test_main)

# The conformance kit, installed as rmpkit::conformance: the battery (conformance/) and the support code it and plugin
# tests use (allocation counter, random states, task-map finite differences, plugins from YAML). The in-tree battery
# (rmpkit_conformance below) and out-of-tree plugin tests link this same library.
set(RMPKIT_CONFORMANCE_HEADERS support/allocation_counter.hpp support/plugin_test.hpp support/random_state.hpp
    support/task_map_check.hpp)
add_library(rmpkit_conformance_kit STATIC conformance/conformance.cpp support/allocation_counter.cpp
  support/plugin_test.cpp support/random_state.cpp support/task_map_check.cpp)
target_include_directories(rmpkit_conformance_kit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rmpkit-testing>)
target_link_libraries(rmpkit_conformance_kit PUBLIC rmpkit_core Catch2::Catch2 PRIVATE yaml-cpp)
# Where "robot:<file>" parents of the battery are looked up: the source tree's robots/, or the installed copy.
target_compile_definitions(rmpkit_conformance_kit PUBLIC
  $<BUILD_INTERFACE:RMPKIT_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots">
  $<INSTALL_INTERFACE:RMPKIT_ROBOTS_DIR="$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/rmpkit/robots">)
set_target_properties(rmpkit_conformance_kit PROPERTIES EXPORT_NAME conformance)
add_library(rmpkit::conformance ALIAS rmpkit_conformance_kit)
install(TARGETS rmpkit_test_main rmpkit_conformance_kit EXPORT rmpkitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${RMPKIT_CONFORMANCE_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rmpkit-testing/support)
install(FILES conformance/conformance.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rmpkit-testing/conformance)
set(RMPKIT_WITH_CONFORMANCE_KIT ON PARENT_SCOPE)

# The framework's own test helpers (robots from the source tree, the built CLI, scratch paths), on top of the kit.
add_library(rmpkit_test_support STATIC support/test_support.cpp support/adapter_loop.cpp)
target_include_directories(rmpkit_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpkit_test_support PUBLIC rmpkit_conformance_kit rmpkit_experiments rmpkit_core Catch2::Catch2)
target_compile_definitions(rmpkit_test_support PUBLIC ${RMPKIT_TEST_DEFINITIONS})

# orocos KDL is a test-only oracle; its CMake config gives variables, so wrap them in a target here.
add_library(rmpkit_kdl_oracle INTERFACE)
target_include_directories(rmpkit_kdl_oracle INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(rmpkit_kdl_oracle INTERFACE ${orocos_kdl_LIBRARIES})

add_executable(rmpkit_tests
  test_allocation.cpp
  test_bad_configs.cpp
  test_closed_loop.cpp
  test_inspection.cpp
  test_study.cpp
  test_cli_experiment.cpp
  test_cli_new_plugin.cpp
  test_cli_robot.cpp
  test_cli_step.cpp
  test_config.cpp
  test_inverse_kinematics.cpp
  test_kdl_oracle.cpp
  test_kinematics.cpp
  test_lie.cpp
  test_mimic.cpp
  test_param_fields.cpp
  test_plugin_loader.cpp
  test_robot_application.cpp
  test_robot_model.cpp
  test_task_maps.cpp
  test_tree.cpp
  test_triple_buffer.cpp
)
target_link_libraries(rmpkit_tests PRIVATE rmpkit_test_main rmpkit_test_support rmpkit_kdl_oracle urdfdom::urdfdom_model)
rmpkit_fast_build(rmpkit_tests)
add_dependencies(rmpkit_tests rmpkit rmpkit_robot_loop)
add_subdirectory(plugins)
add_subdirectory(campaigns)
# The tests load the test plugins (and the in-tree ones, see the top-level CMakeLists.txt): build them first.
add_dependencies(rmpkit_tests rmpkit_plugin_test_kinds rmpkit_plugin_malformed_schema rmpkit_plugin_abi_mismatch rmpkit_plugin_duplicate_id
  rmpkit_plugin_missing_manifest rmpkit_plugin_not_a_plugin rmpkit_plugin_wrong_prefix)
# --warn NoTests: a ctest entry that matches no test case fails instead of passing with "No tests ran" (CMake
# splits a test name at ';' into entries that match nothing, so such a test never ran).
catch_discover_tests(rmpkit_tests TEST_PREFIX "core: " EXTRA_ARGS --warn NoTests)

# The live loop (rmpkit::live, `rmpkit live`): a binary of its own, with the test plugins of tests/plugins/live_devices.cpp.
add_executable(rmpkit_live_tests test_live.cpp test_live_cli.cpp)
target_link_libraries(rmpkit_live_tests PRIVATE rmpkit_test_main rmpkit_test_support rmpkit_live util)  # util: openpty
rmpkit_fast_build(rmpkit_live_tests)
add_dependencies(rmpkit_live_tests rmpkit rmpkit_plugins rmpkit_plugin_live_devices rmpkit_plugin_test_kinds)
catch_discover_tests(rmpkit_live_tests TEST_PREFIX "live: " EXTRA_ARGS --warn NoTests)

# The viewer's C++ side (rmpkit::view): the page's messages, the page template, run views, charts' drawings.
add_executable(rmpkit_view_tests test_view.cpp)
target_link_libraries(rmpkit_view_tests PRIVATE rmpkit_test_main rmpkit_test_support rmpkit_view)
rmpkit_fast_build(rmpkit_view_tests)
add_dependencies(rmpkit_view_tests rmpkit rmpkit_plugins)
if(TARGET rmpkit_viewer)
  add_dependencies(rmpkit_view_tests rmpkit_viewer)
endif()
catch_discover_tests(rmpkit_view_tests TEST_PREFIX "view: " EXTRA_ARGS --warn NoTests)

# After `cmake --install`, the installed CLI finds the installed plugins with no environment variable.
add_test(NAME "install: the installed rmpkit finds its plugins"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${PROJECT_BINARY_DIR}/install-test
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

# `rmpkit plot` (python3-matplotlib) renders every figure of short runs and a small study as valid PNGs.
add_test(NAME "plot: rmpkit plot writes valid PNG figures of runs and studies"
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rmpkit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${PROJECT_BINARY_DIR}/plot-test -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.cmake)

# `rmpkit study --slurm --submit` on a real one-node Slurm started by the test (munge, slurmctld, slurmd; root needed),
# its merged table against the local one, and a failed array task found by merge and rerun alone. It skips (exit 77,
# the reason in its output) where Slurm cannot start. The sanitizer build skips it too (the plain build runs it): its
# jobs run the same study code the study tests run there, at a minute and a half of the suite's time.
if(RMPKIT_SANITIZE)
  add_test(NAME "slurm: a study through a real Slurm job array equals the local one, and a failed shard is rerun alone"
    COMMAND sh -c "echo 'skipped: in the sanitizer build (the plain build runs it)'; exit 77")
else()
  add_test(NAME "slurm: a study through a real Slurm job array equals the local one, and a failed shard is rerun alone"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:rmpkit> ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR}/slurm-test)
endif()
set_tests_properties("slurm: a study through a real Slurm job array equals the local one, and a failed shard is rerun alone"
  PROPERTIES SKIP_RETURN_CODE 77 SKIP_REGULAR_EXPRESSION "^skipped: " TIMEOUT 300)

# The inspection study's configurations are what tools/inspection_configs.py writes.
add_test(NAME "configs: configs/inspection is what tools/inspection_configs.py writes"
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/inspection_configs.py --check ${PROJECT_SOURCE_DIR}/configs/inspection)

# docs/errors.md is generated from tests/bad_configs/ and must match it.
add_test(NAME "docs: docs/errors.md matches tests/bad_configs (tools/error_catalogue.cmake)"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCHECK=ON -P ${PROJECT_SOURCE_DIR}/tools/error_catalogue.cmake)

# Out-of-tree plugins against the installed package: the example plugin, the tutorial's commands (docs/
# writing_a_plugin.md: rmpkit new-plugin, its build and tests, a run), and the other kinds of rmpkit new-plugin. Under the sanitizers the out-of-tree build would
# mix instrumented and plain code, so there the entries skip themselves (the plain build runs them); they still
# register, so both builds list the same tests. Each builds with one job: ctest -j2 may run two at once.
foreach(mode example tutorial kinds)
  if(mode STREQUAL "example")
    set(name "out of tree: examples/out_of_tree/keep_out_box built against the installed package, tested and run")
  elseif(mode STREQUAL "tutorial")
    set(name "out of tree: the commands of docs/writing_a_plugin.md (rmpkit new-plugin, build, tests, run)")
  else()
    set(name "out of tree: rmpkit new-plugin --kind map, adapter and input built in one project, tested and run")
  endif()
  if(RMPKIT_SANITIZE OR RMPKIT_BUILD_FUZZERS)
    add_test(NAME "${name}" COMMAND sh -c "echo 'skipped in the sanitizer build: the plain build runs it'; exit 77")
  else()
    add_test(NAME "${name}"
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DMODE=${mode}
              -DJOBS=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_test.cmake)
  endif()
  set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# The conformance battery runs over every registered leaf policy and task map.
add_executable(rmpkit_conformance conformance/test_conformance.cpp)
target_link_libraries(rmpkit_conformance PRIVATE rmpkit_test_main rmpkit_test_support)
rmpkit_fast_build(rmpkit_conformance)
add_dependencies(rmpkit_conformance rmpkit_plugins)
catch_discover_tests(rmpkit_conformance TEST_PREFIX "conformance: " EXTRA_ARGS --warn NoTests)
