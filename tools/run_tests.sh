#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs missing packages, builds warning-free (GCC) and runs
# ctest, then builds the same suite with clang under AddressSanitizer + UndefinedBehaviorSanitizer and runs
# it (the sanitizer build compiles at the lowest priority beside the plain build and tests), and fuzzes the configuration
# loader, the URDF reader and the mesh reader for a bounded time with the same build (libFuzzer).
#   tools/run_tests.sh                 everything (what CI runs)
#   tools/run_tests.sh --no-sanitize   the plain build only (no fuzzing, no sanitizers)
#   RMPKIT_FUZZ_SECONDS=N              fuzzing time in seconds, split over the three fuzzers (default 40; 0 skips it)
#   RMPKIT_SERIAL_BUILDS=1             the sanitizer build after the plain tests, not beside (also below 8 GiB free)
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
configure_and_build() {  # build_dir, extra cmake arguments...
  local dir=$1; shift
  # Release at -O2 without debug information unless the caller says otherwise: -g costs about a third of the
  # compile time of the Eigen-heavy files, and CI needs no debugger. `|| return 1`: called in `||` and in the
  # background, where `set -e` does not stop a function.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DRMPKIT_BUILD_TESTS=ON \
        -DRMPKIT_WARNINGS_AS_ERRORS=ON "$@" >/dev/null || return 1
  ${build_priority:-} cmake --build "$dir" -j "$jobs" || return 1
}

# Catch2's test discovery runs each test binary; one that cannot start registers no tests without failing the
# build, so the sanitizer build must register as many tests as the plain one.
check_test_count() {  # build_dir, expected count
  local dir=$1 expected=$2 registered
  registered=$(cd "$dir" && ctest -N | sed -n 's/^Total Tests: //p')
  [[ $registered -eq $expected ]] && return 0
  echo "error: $dir registers $registered tests, the plain build $expected: a test binary could not list its tests" >&2
  (cd "$dir" && for t in bin/rmpkit_tests bin/rmpkit_conformance bin/test_*; do
     "./$t" --list-test-names-only >/dev/null 2>&1 || echo "  $t does not start" >&2; done)
  return 1
}

run_ctest() {  # build_dir
  (cd "$1" && ctest -j "$jobs" --output-on-failure)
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

fuzz() {  # the fuzzers built in build-sanitize: half the time on the configuration loader, a quarter each on URDF and
          # mesh; the loader in one lane, URDF then mesh in another (each fuzzer is one process on one core)
  local seconds=${RMPKIT_FUZZ_SECONDS:-40}
  [[ $seconds -gt 0 ]] || return 0
  fuzz_one config config_corpus $(( seconds / 2 )) > build-sanitize/fuzz-lane-config.out 2>&1 &
  local config_lane=$!
  local other_rc=0 config_rc=0
  { fuzz_one urdf urdf_corpus $(( (seconds + 3) / 4 )) && fuzz_one mesh mesh_corpus $(( (seconds + 3) / 4 )); } || other_rc=$?
  wait "$config_lane" || config_rc=$?
  cat build-sanitize/fuzz-lane-config.out
  [[ $other_rc -eq 0 && $config_rc -eq 0 ]]
}

# One clang build serves both the sanitizers and libFuzzer (which needs clang); warnings are enforced by the GCC
# build. -O1 and line tables only: the sanitizers' usual setting, with file:line in their stack traces; the tests' own
# code, the Python bindings, the CLI and the viewer's server at -O0 with their inline functions hidden
# (RMPKIT_FAST_BUILD_FLAGS, CMakeLists.txt: clang compiles them instrumented 2.5 to 3 times faster so; the control
# step's code keeps -O1). Its tests draw fewer samples in the long closed loops (RMPKIT_QUICK_TESTS,
# tests/support/test_support.hpp): this pass looks for memory and undefined-behaviour errors; the plain pass checked
# the statistics on the full counts.
sanitizer_build() {
  configure_and_build build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DRMPKIT_SANITIZE=ON -DRMPKIT_BUILD_FUZZERS=ON \
      -DRMPKIT_WARNINGS_AS_ERRORS=OFF -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" \
      -DRMPKIT_FAST_BUILD_FLAGS="-O0 -fvisibility-inlines-hidden"
}

if [[ $sanitize -eq 1 ]]; then
  # The sanitizer build runs from the start at the lowest priority, beside the plain build and then the plain tests
  # (which use about two thirds of two cores: processes starting, waiting on pipes, sockets and timers): it takes
  # only the time they leave. Not with less than 8 GiB available (four compilers at once need up to about 6) or with
  # RMPKIT_SERIAL_BUILDS=1: then one after the other.
  available_kib=$(awk '/^MemAvailable:/ {print $2}' /proc/meminfo 2>/dev/null || echo 0)
  beside=1
  [[ ${RMPKIT_SERIAL_BUILDS:-0} == 1 || ${available_kib:-0} -lt $((8 * 1024 * 1024)) ]] && beside=0
  if [[ $beside -eq 1 ]]; then
    echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (clang, with the fuzzers), at the lowest priority" \
         "beside what follows; its output in build-sanitize/build.log =="
    mkdir -p build-sanitize
    set -m  # the background build in a process group of its own, stopped as a whole if this script stops
    build_priority="nice -n 19" sanitizer_build > build-sanitize/build.log 2>&1 &
    sanitizer_pid=$!
    set +m
    trap 'kill -- "-$sanitizer_pid" 2>/dev/null || true' EXIT
  fi
  echo "== plain build (GCC, -Werror) =="
  configure_and_build build -DRMPKIT_BUILD_BENCHMARKS=ON
  run_ctest build
  plain_tests=$(cd build && ctest -N | sed -n 's/^Total Tests: //p')
  if [[ $beside -eq 1 ]]; then
    echo "== waiting for the sanitizer build =="
    sanitizer_build_rc=0
    wait "$sanitizer_pid" || sanitizer_build_rc=$?
    trap - EXIT
    tail -n 3 build-sanitize/build.log
    [[ $sanitizer_build_rc -eq 0 ]] || { tail -n 80 build-sanitize/build.log
      echo "error: the sanitizer build failed (build-sanitize/build.log)" >&2; exit 1; }
  else
    echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (clang), with the fuzzers =="
    sanitizer_build
  fi
  check_test_count build-sanitize "$plain_tests"
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer tests =="
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export RMPKIT_QUICK_TESTS=1
  run_ctest build-sanitize
  fuzz
else
  configure_and_build build -DRMPKIT_BUILD_BENCHMARKS=ON
  run_ctest build
fi
