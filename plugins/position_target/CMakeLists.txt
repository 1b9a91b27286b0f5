rmpkit_add_plugin(position_target
  SOURCES position_target.cpp
  TESTS test_position_target.cpp)
