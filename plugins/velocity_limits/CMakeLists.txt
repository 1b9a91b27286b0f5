rmpkit_add_plugin(velocity_limits
  SOURCES velocity_limits.cpp
  TESTS test_velocity_limits.cpp)
