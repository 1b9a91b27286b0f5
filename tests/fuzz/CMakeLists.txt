# libFuzzer target (needs clang): see docs/testing.md.
add_executable(rmpkit_config_fuzzer config_fuzzer.cpp)
target_link_libraries(rmpkit_config_fuzzer PRIVATE rmpkit_core)
target_link_options(rmpkit_config_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(rmpkit_config_fuzzer PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
