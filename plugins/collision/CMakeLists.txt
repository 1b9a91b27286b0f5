# map/collision. Everything but the registration is built once into a static library that the plugin and its tests
# share (the tests call the geometry, FCL and the pair planning directly). FCL is included by fcl_distance.cpp
# alone. rmp/collision_avoidance, which needs no FCL, is its own library (plugins/collision_avoidance).
find_package(fcl 0.7 REQUIRED)
find_package(Qhull REQUIRED)  # libqhull-dev: the convex hulls of mesh bodies (solid_mesh.cpp, reentrant libqhull_r)
add_library(rmpkit_collision_map STATIC
  geometry.cpp support_distance.cpp polytope_distance.cpp solid_mesh.cpp fcl_distance.cpp collision_bodies.cpp pair_planning.cpp collision_map.cpp collision_evaluation.cpp)
set_target_properties(rmpkit_collision_map PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(rmpkit_collision_map PUBLIC rmpkit::core PRIVATE fcl Qhull::qhull_r)
target_include_directories(rmpkit_collision_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

rmpkit_add_plugin(collision
  SOURCES plugin.cpp
  TESTS test_collision.cpp test_collision_loop.cpp test_fcl_distance.cpp test_solid_meshes.cpp test_pair_planning.cpp test_package_meshes.cpp test_support_distance.cpp test_polytope_distance.cpp
  LINK_LIBRARIES rmpkit_collision_map)
if(TARGET test_collision)
  target_link_libraries(test_collision PRIVATE rmpkit_collision_map)
  # The trees of the tests hang rmp/collision_avoidance (loaded by id) below the map.
  add_dependencies(test_collision rmpkit_plugin_collision_avoidance)
endif()
