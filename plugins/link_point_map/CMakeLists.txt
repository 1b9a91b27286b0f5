rmpkit_add_plugin(link_point_map
  SOURCES link_point_map.cpp
  TESTS test_link_point_map.cpp)
