# Three libraries, one per layer:
#   rmpkit::core         RMPs, the tree, robot model and kinematics, parameters, plugins and their registry, the
#                        configuration loader and the controller: everything a robot application links.
#   rmpkit::experiments  on top of the core: closed-loop simulation, the recorder (log.csv, summary.json), studies,
#                        JSON output and result tables.
#   rmpkit::live         on top of the experiments: the live loop paced by the wall clock (`rmpkit live`), the robot
#                        interface, the safe state, the device capability of input/gamepad and input/keyboard.
# The CLI links all three.
add_library(rmpkit_core SHARED
  core/src/config/input_sections.cpp
  core/src/config/overrides.cpp
  core/src/config/sections.cpp
  core/src/config/tree_section.cpp
  core/src/config/world_section.cpp
  core/src/config/yaml_reader.cpp
  core/src/assimp_mesh.cpp
  core/src/async_ik.cpp
  core/src/configuration.cpp
  core/src/controller.cpp
  core/src/errors.cpp
  core/src/input_space.cpp
  core/src/inverse_kinematics.cpp
  core/src/kinematics.cpp
  core/src/leaves.cpp
  core/src/lie.cpp
  core/src/parameters.cpp
  core/src/plugin_helpers.cpp
  core/src/plugin_registry.cpp
  core/src/relative_frame.cpp
  core/src/rmp.cpp
  core/src/package_resolver.cpp
  core/src/robot_model.cpp
  core/src/symmetric_eigen.cpp
  core/src/task_maps.cpp
  core/src/tree.cpp
  core/src/world.cpp
)
add_library(rmpkit::core ALIAS rmpkit_core)
if(RMPKIT_BUILD_FUZZERS)
  # The parsers tests/fuzz drives (the configuration loader, the URDF reader, the mesh reader): the only sources built
  # with libFuzzer's coverage feedback.
  set(RMPKIT_FUZZED_SOURCES
    core/src/config/input_sections.cpp core/src/config/overrides.cpp core/src/config/sections.cpp
    core/src/config/tree_section.cpp core/src/config/world_section.cpp core/src/config/yaml_reader.cpp
    core/src/configuration.cpp core/src/errors.cpp core/src/parameters.cpp core/src/robot_model.cpp core/src/world.cpp)
  set_source_files_properties(${RMPKIT_FUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
target_include_directories(rmpkit_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
  $<INSTALL_INTERFACE:include>)
# The YAML reader (core/src/config/yaml_reader.hpp) is internal: the loader's and the study reader's, not installed.
target_include_directories(rmpkit_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/src)
target_link_libraries(rmpkit_core
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge tinyxml yaml-cpp Boost::headers Threads::Threads assimp::assimp
          ${CMAKE_DL_LIBS})
# One std::filesystem setting for the host and every plugin (see Boost.DLL's STB_GNU_UNIQUE trap).
target_compile_definitions(rmpkit_core PUBLIC BOOST_DLL_USE_STD_FS)
set_target_properties(rmpkit_core PROPERTIES OUTPUT_NAME rmpkit EXPORT_NAME core)

add_library(rmpkit_experiments SHARED
  experiments/src/json.cpp
  experiments/src/recorder.cpp
  experiments/src/scene.cpp
  experiments/src/summary.cpp
  experiments/src/simulation.cpp
  experiments/src/study.cpp
  experiments/src/study_table.cpp
)
add_library(rmpkit::experiments ALIAS rmpkit_experiments)
target_include_directories(rmpkit_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/experiments/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rmpkit_experiments PUBLIC rmpkit_core PRIVATE yaml-cpp Threads::Threads)
target_include_directories(rmpkit_experiments PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/src)
set_target_properties(rmpkit_experiments PROPERTIES OUTPUT_NAME rmpkit_experiments EXPORT_NAME experiments)

add_library(rmpkit_live SHARED
  live/src/live_files.cpp
  live/src/live_loop.cpp
  live/src/robot_interface.cpp
  live/src/safety.cpp
  live/src/session_files.cpp
  live/src/status_line.cpp
  live/src/timing.cpp
)
add_library(rmpkit::live ALIAS rmpkit_live)
target_include_directories(rmpkit_live PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/live/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rmpkit_live PUBLIC rmpkit_experiments PRIVATE Threads::Threads)
set_target_properties(rmpkit_live PROPERTIES OUTPUT_NAME rmpkit_live EXPORT_NAME live)

# rmpkit::view, on top of the live loop: the viewer's page with a run's data in it (`rmpkit view`) and the live
# session's web server (`rmpkit live --serve`: HTTP and WebSocket with Boost.Beast). The page itself is built from
# web/ by the rmpkit_viewer target (../web/CMakeLists.txt).
add_library(rmpkit_view SHARED
  view/src/viewer_page.cpp
  view/src/web_server.cpp
)
add_library(rmpkit::view ALIAS rmpkit_view)
target_include_directories(rmpkit_view PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/view/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rmpkit_view PUBLIC rmpkit_live PRIVATE Boost::headers Threads::Threads ${CMAKE_DL_LIBS})
rmpkit_fast_build(rmpkit_view)
set_target_properties(rmpkit_view PROPERTIES OUTPUT_NAME rmpkit_view EXPORT_NAME view)

add_executable(rmpkit cli/main.cpp cli/arguments.cpp cli/robot_command.cpp cli/experiment_commands.cpp cli/study_command.cpp cli/slurm_study.cpp
  cli/plot_command.cpp cli/new_plugin_command.cpp cli/live_command.cpp cli/view_command.cpp)
target_link_libraries(rmpkit PRIVATE rmpkit_view rmpkit_live rmpkit_experiments rmpkit_core)
rmpkit_fast_build(rmpkit)
# RMPKIT_SOURCE_DIR: where `rmpkit plot` finds tools/rmpkit_plot.py when it is not installed next to the binary.
target_compile_definitions(rmpkit PRIVATE RMPKIT_VERSION="${PROJECT_VERSION}" RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Examples: trees built by hand in C++.
add_executable(rmpkit_reach_by_hand examples/reach_by_hand.cpp)
target_link_libraries(rmpkit_reach_by_hand PRIVATE rmpkit_core)
target_compile_definitions(rmpkit_reach_by_hand PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The robot application of docs/architecture.md: a configuration's controller in the application's own loop.
add_executable(rmpkit_robot_loop examples/robot_loop.cpp)
target_link_libraries(rmpkit_robot_loop PRIVATE rmpkit_core)

# Installation: <prefix>/bin/rmpkit, <prefix>/lib/librmpkit.so, librmpkit_experiments.so and librmpkit_live.so
# (exported as rmpkit::core, rmpkit::experiments and rmpkit::live), <prefix>/include/rmpkit/, and the plugins in <prefix>/lib/rmpkit/plugins, where an
# installed rmpkit finds them as the build tree's does.
set_target_properties(rmpkit PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The libraries find each other beside themselves: a plugin that links rmpkit::live, loaded into a program linked
# with the core only, still finds the experiments library (RUNPATH is not inherited by dependencies).
set_target_properties(rmpkit_experiments rmpkit_live rmpkit_view PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS rmpkit_core rmpkit_experiments rmpkit_live rmpkit_view EXPORT rmpkitTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rmpkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY core/include/rmpkit experiments/include/rmpkit live/include/rmpkit view/include/rmpkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# `rmpkit plot` runs <prefix>/share/rmpkit/rmpkit_plot.py.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/rmpkit_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rmpkit)
