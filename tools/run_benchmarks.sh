#!/usr/bin/env bash
# The benchmark suite in one command: builds build-bench (Release, the benchmarks and the plugins), waits for a
# quiet machine, runs every benchmark binary pinned to one core, and writes Google Benchmark's JSON and the markdown
# tables (tools/benchmark_table.py) to out/benchmarks/.
#
#   tools/run_benchmarks.sh                  # everything, 5 repetitions, core 1
#   tools/run_benchmarks.sh --quick          # one short repetition (checks that everything runs; numbers are rough)
#   tools/run_benchmarks.sh --filter 'pair/' # only the benchmarks matching a regex
#
# Options: --core N (default 1), --repetitions N (5), --jobs N (build jobs, 2), --filter REGEX, --quick,
# --no-wait (do not wait for the 1-minute load average to fall below 1.3; by default it waits up to 15 minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
arguments="$*"

core=1
repetitions=5
jobs=2
filter=""
quick=0
wait_for_load=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --core) core="$2"; shift 2 ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --no-wait) wait_for_load=0; shift ;;
    *) echo "run_benchmarks.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

binaries=(rmpkit_bench_core rmpkit_bench_plugins rmpkit_bench_collision rmpkit_bench_steps)
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DRMPKIT_BUILD_BENCHMARKS=ON >/dev/null
cmake --build build-bench -j"$jobs" --target "${binaries[@]}" rmpkit_plugins

load1() { cut -d' ' -f1 /proc/loadavg; }
if [[ $wait_for_load == 1 ]]; then
  # Other work on the machine skews the numbers: wait (in steps of 60 s, up to 15 minutes) for a quiet minute.
  for _ in $(seq 15); do
    awk -v load="$(load1)" 'BEGIN { exit !(load < 1.3) }' && break
    echo "load average $(load1): waiting 60 s for it to drop below 1.3"
    sleep 60
  done
fi

out=out/benchmarks
mkdir -p "$out"
flags=(--benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true)
[[ $quick == 1 ]] && flags=(--benchmark_repetitions=1 --benchmark_min_time=0.05)
[[ -n $filter ]] && flags+=(--benchmark_filter="$filter")
{
  echo "load average before: $(cat /proc/loadavg)"
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; pinned to core $core"
  echo "compiler: $(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' build-bench/CMakeCache.txt) $(c++ -dumpfullversion 2>/dev/null || true)"
  echo "flags: CMAKE_BUILD_TYPE=Release ($(sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:[A-Z]*=//p' build-bench/CMakeCache.txt)) -Wall -Wextra"
  echo "command: tools/run_benchmarks.sh $arguments"
} > "$out/machine.txt"
for binary in "${binaries[@]}"; do
  echo "== $binary"
  taskset -c "$core" "build-bench/bin/$binary" "${flags[@]}" \
    --benchmark_out="$out/$binary.json" --benchmark_out_format=json
done
echo "load average after: $(cat /proc/loadavg)" >> "$out/machine.txt"
results=()
for binary in "${binaries[@]}"; do results+=("$out/$binary.json"); done
python3 tools/benchmark_table.py "${results[@]}" > "$out/results.md"
cat "$out/machine.txt"
echo "tables: $out/results.md; JSON: $out/*.json"
