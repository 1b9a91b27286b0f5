rmpkit_add_plugin(joint_subset_map
  SOURCES joint_subset_map.cpp
  TESTS test_joint_subset_map.cpp)
