rmpkit_add_plugin(posture
  SOURCES posture.cpp
  TESTS test_posture.cpp)
