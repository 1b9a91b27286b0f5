# Google Benchmark suite (not part of ctest: tests never assert times). Build and run everything, pinned to one
# core, with tools/run_benchmarks.sh; results and tables: docs/performance.md.
find_package(benchmark REQUIRED)

# Kinematics passes, frame Jacobians and a small reaching step, on the framework alone.
add_executable(rmpkit_bench_core bench_core.cpp)
target_link_libraries(rmpkit_bench_core PRIVATE rmpkit_core benchmark::benchmark_main)
target_compile_definitions(rmpkit_bench_core PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(rmpkit_bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/point_obstacles.hpp

# The benchmarks below load the in-tree plugins from the build's plugin folder.
# evaluate() of every registered leaf policy and task map (registered at run time from the registry).
add_executable(rmpkit_bench_plugins bench_plugins.cpp)
target_link_libraries(rmpkit_bench_plugins PRIVATE rmpkit_experiments rmpkit_core benchmark::benchmark yaml-cpp)

# Collision avoidance: per pair kind, worlds of 0 to 500 obstacles with culling on and off, issue #5's rows.
add_executable(rmpkit_bench_collision bench_collision.cpp)
target_link_libraries(rmpkit_bench_collision PRIVATE rmpkit_experiments rmpkit_core benchmark::benchmark_main)

# Full control steps, the inspection missions' closed loops, task adaptation, scaling, by rmpkit::Controller.
add_executable(rmpkit_bench_steps bench_steps.cpp)
target_link_libraries(rmpkit_bench_steps PRIVATE rmpkit_experiments rmpkit_core benchmark::benchmark_main)
target_include_directories(rmpkit_bench_steps PRIVATE ${PROJECT_SOURCE_DIR}/tests)

foreach(bench rmpkit_bench_plugins rmpkit_bench_collision rmpkit_bench_steps)
  target_compile_definitions(${bench} PRIVATE RMPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${bench} rmpkit_plugins)
endforeach()
