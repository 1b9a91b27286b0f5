#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs missing packages, builds warning-free, runs ctest,
# then builds and runs the same suite under AddressSanitizer + UndefinedBehaviorSanitizer.
#   tools/run_tests.sh                 both builds (what CI runs)
#   tools/run_tests.sh --no-sanitize   the plain build only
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

build_and_test() {  # build_dir, extra cmake arguments...
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRMPKIT_BUILD_TESTS=ON \
        -DRMPKIT_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  (cd "$dir" && ctest -j "$jobs" --output-on-failure)
}

if [[ $sanitize -eq 1 ]]; then
  echo "== plain build =="
  build_and_test build
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build =="
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  build_and_test build-sanitize -DRMPKIT_SANITIZE=ON
else
  build_and_test build
fi
