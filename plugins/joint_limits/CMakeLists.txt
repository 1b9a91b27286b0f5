rmpkit_add_plugin(joint_limits
  SOURCES joint_limits.cpp
  TESTS test_joint_limits.cpp)
