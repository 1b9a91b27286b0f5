rmpkit_add_plugin(frame_orientation_map
  SOURCES frame_orientation_map.cpp
  TESTS test_frame_orientation_map.cpp)
