# The framework library: RMP core, robot model and kinematics.
add_library(rmpkit_core SHARED
  src/config.cpp
  src/errors.cpp
  src/input_space.cpp
  src/json.cpp
  src/parameters.cpp
  src/plugin_helpers.cpp
  src/plugin_registry.cpp
  src/relative_frame.cpp
  src/simulation.cpp
  src/study.cpp
  src/kinematics.cpp
  src/leaves.cpp
  src/lie.cpp
  src/rmp.cpp
  src/robot_model.cpp
  src/symmetric_eigen.cpp
  src/task_maps.cpp
  src/tree.cpp
  src/world.cpp
)
add_library(rmpkit::core ALIAS rmpkit_core)
target_include_directories(rmpkit_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rmpkit_core
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge tinyxml yaml-cpp Boost::headers Threads::Threads ${CMAKE_DL_LIBS})
# One std::filesystem setting for the host and every plugin (see Boost.DLL's STB_GNU_UNIQUE trap).
target_compile_definitions(rmpkit_core PUBLIC BOOST_DLL_USE_STD_FS)
set_target_properties(rmpkit_core PROPERTIES OUTPUT_NAME rmpkit EXPORT_NAME core)

add_executable(rmpkit cli/main.cpp cli/robot_command.cpp cli/experiment_commands.cpp cli/study_command.cpp
  cli/plot_command.cpp cli/new_plugin_command.cpp)
target_link_libraries(rmpkit PRIVATE rmpkit_core)
# RMPKIT_SOURCE_DIR: where `rmpkit plot` finds tools/rmpkit_plot.py when it is not installed next to the binary.
target_compile_definitions(rmpkit PRIVATE RMPKIT_VERSION="${PROJECT_VERSION}" RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Examples: trees built by hand in C++.
add_executable(rmpkit_reach_by_hand examples/reach_by_hand.cpp)
target_link_libraries(rmpkit_reach_by_hand PRIVATE rmpkit_core)
target_compile_definitions(rmpkit_reach_by_hand PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Installation: <prefix>/bin/rmpkit, <prefix>/lib/librmpkit.so (exported as rmpkit::core), <prefix>/include/rmpkit/,
# and the plugins in <prefix>/lib/rmpkit/plugins, where an installed rmpkit finds them as the build tree's does.
set_target_properties(rmpkit PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS rmpkit_core EXPORT rmpkitTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rmpkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/rmpkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# `rmpkit plot` runs <prefix>/share/rmpkit/rmpkit_plot.py.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/rmpkit_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rmpkit)
