rmpkit_add_plugin(identity_map
  SOURCES identity_map.cpp
  TESTS test_identity_map.cpp)
