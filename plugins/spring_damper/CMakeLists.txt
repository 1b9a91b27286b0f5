rmpkit_add_plugin(spring_damper
  SOURCES spring_damper.cpp
  TESTS test_spring_damper.cpp)
