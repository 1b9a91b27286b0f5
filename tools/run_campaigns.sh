#!/usr/bin/env bash
# The campaigns of issue #21 at the issue's sizes (docs/testing.md#campaigns): builds rmpkit_campaign and the plugins
# in build/ (Release; configured if missing), then runs 1000 seeded random-world runs and the 1 000 000-step long
# run, writing their outputs and the per-run CSV to out/campaigns/. Exits non-zero if either finds a failure.
#
#   tools/run_campaigns.sh                    # both, random worlds with 2 jobs
#   tools/run_campaigns.sh --jobs 4           # more threads for the random worlds
#   tools/run_campaigns.sh --build build-x    # another build directory
#
# Everything runs under nice -n 19 (the machine may be shared); the wall times it reports depend on that.
set -euo pipefail
cd "$(dirname "$0")/.."

jobs=2
build=build
runs=1000
steps=1000000
while [[ $# -gt 0 ]]; do
  case "$1" in
    --jobs) jobs="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    *) echo "run_campaigns.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  nice -n 19 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRMPKIT_BUILD_TESTS=ON >/dev/null
fi
nice -n 19 cmake --build "$build" -j2 --target rmpkit_campaign rmpkit_plugins

out=out/campaigns
mkdir -p "$out"
status=0
echo "== random-worlds --runs $runs --seed 1 --jobs $jobs"
nice -n 19 "$build/bin/rmpkit_campaign" random-worlds --runs "$runs" --seed 1 --jobs "$jobs" \
  --csv "$out/random_worlds.csv" | tee "$out/random_worlds.txt" || status=1
echo "== long-run --steps $steps"
nice -n 19 "$build/bin/rmpkit_campaign" long-run --steps "$steps" | tee "$out/long_run.txt" || status=1
exit "$status"
