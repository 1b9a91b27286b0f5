#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs missing packages, builds warning-free (GCC) and runs
# ctest, then builds the same suite with clang under AddressSanitizer + UndefinedBehaviorSanitizer and runs
# it, and fuzzes the configuration loader for a bounded time with the same build (libFuzzer).
#   tools/run_tests.sh                 everything (what CI runs)
#   tools/run_tests.sh --no-sanitize   the plain build only (no fuzzing, no sanitizers)
#   RMPKIT_FUZZ_SECONDS=N              fuzzing time in seconds, split over the three fuzzers (default 40; 0 skips it)
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=1
for arg in "$@"; do
  case "$arg" in
    --no-sanitize) sanitize=0 ;;
    *) echo "usage: tools/run_tests.sh [--no-sanitize]" >&2; exit 2 ;;
  esac
done

tools/install_dependencies.sh --tests
jobs=$(nproc)
root=$(pwd)

# The plain build also compiles the benchmarks (not run: tools/run_benchmarks.sh times them), so that an interface
# change that breaks them fails here.
build_and_test() {  # build_dir, extra cmake arguments...
  local dir=$1; shift
  # Release at -O2 without debug information unless the caller says otherwise: -g costs about a third of the
  # compile time of the Eigen-heavy files, and CI needs no debugger.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DRMPKIT_BUILD_TESTS=ON \
        -DRMPKIT_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  # Catch2's test discovery runs each test binary; one that cannot start registers no tests without failing
  # the build, so the suite must register as many tests as the first build did.
  local registered
  registered=$(cd "$dir" && ctest -N | sed -n 's/^Total Tests: //p')
  if [[ -n ${expected_tests:-} && $registered -ne $expected_tests ]]; then
    echo "error: $dir registers $registered tests, the first build $expected_tests: a test binary could not list its tests" >&2
    (cd "$dir" && for t in bin/rmpkit_tests bin/rmpkit_conformance bin/test_*; do
       "./$t" --list-test-names-only >/dev/null 2>&1 || echo "  $t does not start" >&2; done)
    return 1
  fi
  expected_tests=$registered
  (cd "$dir" && ctest -j "$jobs" --output-on-failure)
}

fuzz_one() {  # target, corpus folder, seconds: one libFuzzer target of build-sanitize, from a copy of its corpus
  local target=$1 corpus=$2 seconds=$3
  echo "== fuzzing ${target} for ${seconds} s =="
  local work
  work=$(mktemp -d)
  cp "tests/fuzz/$corpus"/* "$work"/
  # -timeout: an input that takes over 10 s is reported as a hang (libFuzzer's default is 20 minutes).
  # Crash reproducers, if any, are written to build-sanitize/.
  (cd build-sanitize && "$root/build-sanitize/bin/rmpkit_${target}_fuzzer" "$work" -max_total_time="$seconds" \
       -timeout=10 -max_len=4096 -rss_limit_mb=4096 -print_final_stats=1 > "fuzz-$target.log" 2>&1) || {
    tail -n 60 "build-sanitize/fuzz-$target.log"; rm -rf "$work"
    echo "fuzzing found a problem (build-sanitize/fuzz-$target.log)" >&2; return 1; }
  grep -E "^Done|stat::number_of_executed_units" "build-sanitize/fuzz-$target.log" || true
  rm -rf "$work"
}

fuzz() {  # the fuzzers built in build-sanitize: half the time on the configuration loader, a quarter each on URDF and mesh
  local seconds=${RMPKIT_FUZZ_SECONDS:-40}
  [[ $seconds -gt 0 ]] || return 0
  fuzz_one config config_corpus $(( seconds / 2 ))
  fuzz_one urdf urdf_corpus $(( (seconds + 3) / 4 ))
  fuzz_one mesh mesh_corpus $(( (seconds + 3) / 4 ))
}

if [[ $sanitize -eq 1 ]]; then
  echo "== plain build (GCC, -Werror) =="
  build_and_test build -DRMPKIT_BUILD_BENCHMARKS=ON
  # One clang build serves both the sanitizers and libFuzzer (which needs clang): the suite under ASan + UBSan,
  # then the fuzzer. Warnings are enforced by the GCC build.
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (clang), with the fuzzer =="
  # -O1 and line tables only: the sanitizers' usual setting, with file:line in their stack traces; the tests' own
  # code, the Python bindings, the CLI and the viewer's server at -O0 with their inline functions hidden
  # (RMPKIT_FAST_BUILD_FLAGS, CMakeLists.txt: clang compiles them instrumented 2.5 to 3 times faster so; the control
  # step's code keeps -O1). The long
  # closed-loop tests draw fewer samples here (RMPKIT_QUICK_TESTS, tests/support/test_support.hpp): this pass
  # looks for memory and undefined-behaviour errors; the plain pass checked the statistics on the full counts.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export RMPKIT_QUICK_TESTS=1
  build_and_test build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DRMPKIT_SANITIZE=ON -DRMPKIT_BUILD_FUZZERS=ON \
                 -DRMPKIT_WARNINGS_AS_ERRORS=OFF -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
                 -DRMPKIT_FAST_BUILD_FLAGS="-O0 -fvisibility-inlines-hidden"
  fuzz
else
  build_and_test build -DRMPKIT_BUILD_BENCHMARKS=ON
fi
