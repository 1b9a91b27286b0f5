rmpkit_add_plugin(damping
  SOURCES damping.cpp
  TESTS test_damping.cpp)
