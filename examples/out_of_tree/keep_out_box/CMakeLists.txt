# An rmpkit plugin built out of tree, against the installed package only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<rmpkit prefix> && cmake --build build && (cd build && ctest)
#   RMPKIT_PLUGIN_PATH=build/lib/rmpkit/plugins <rmpkit prefix>/bin/rmpkit run keep_out_box.yaml
cmake_minimum_required(VERSION 3.22)
project(keep_out_box LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rmpkit 0.1 REQUIRED)
enable_testing()

rmpkit_add_plugin(keep_out_box
  SOURCES keep_out_box.cpp
  TESTS test_keep_out_box.cpp)
