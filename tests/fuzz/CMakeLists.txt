# libFuzzer targets (need clang): see docs/testing.md. Each parser of user files has one.
foreach(target config urdf mesh)
  add_executable(rmpkit_${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(rmpkit_${target}_fuzzer PRIVATE rmpkit_core)
  target_link_options(rmpkit_${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(rmpkit_config_fuzzer PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
