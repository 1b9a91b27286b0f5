#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs missing packages, builds warning-free and runs ctest,
# fuzzes the configuration loader for a bounded time (clang + libFuzzer), then builds and runs the same
# suite under AddressSanitizer + UndefinedBehaviorSanitizer, ending with ctest's summary.
#   tools/run_tests.sh                 everything (what CI runs)
#   tools/run_tests.sh --no-sanitize   the plain build only (no fuzzing, no sanitizers)
#   RMPKIT_FUZZ_SECONDS=N              fuzzing time in seconds (default 30; 0 skips it)
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=1
for arg in "$@"; do
  case "$arg" in
    --no-sanitize) sanitize=0 ;;
    *) echo "usage: tools/run_tests.sh [--no-sanitize]" >&2; exit 2 ;;
  esac
done

tools/install_dependencies.sh
jobs=$(nproc)
root=$(pwd)

build_and_test() {  # build_dir, extra cmake arguments...
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRMPKIT_BUILD_TESTS=ON \
        -DRMPKIT_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  (cd "$dir" && ctest -j "$jobs" --output-on-failure)
}

fuzz() {
  local seconds=${RMPKIT_FUZZ_SECONDS:-30}
  [[ $seconds -gt 0 ]] || return 0
  echo "== fuzzing the configuration loader for ${seconds} s =="
  cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DRMPKIT_BUILD_TESTS=OFF -DRMPKIT_BUILD_FUZZERS=ON >/dev/null
  cmake --build build-fuzz -j "$jobs"
  local work
  work=$(mktemp -d)
  cp tests/fuzz/corpus/* "$work"/
  # Crash reproducers, if any, are written to build-fuzz/.
  (cd build-fuzz && "$root/build-fuzz/bin/rmpkit_config_fuzzer" "$work" -max_total_time="$seconds" \
       -max_len=4096 -rss_limit_mb=4096 -print_final_stats=1 > fuzz.log 2>&1) || {
    tail -n 60 build-fuzz/fuzz.log; rm -rf "$work"; echo "fuzzing found a problem (build-fuzz/fuzz.log)" >&2; return 1; }
  grep -E "^Done|stat::number_of_executed_units" build-fuzz/fuzz.log || true
  rm -rf "$work"
}

if [[ $sanitize -eq 1 ]]; then
  echo "== plain build =="
  build_and_test build
  fuzz
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build =="
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  build_and_test build-sanitize -DRMPKIT_SANITIZE=ON
else
  build_and_test build
fi
