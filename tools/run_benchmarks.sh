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
# Busy share (%) of the cores other than the pinned one over the next $1 seconds, from /proc/stat. On this VM a busy
# neighbour slows the pinned core's own work (shared core resources), not only its wall-clock time.
others_busy() {
  local before after
  before=$(grep -E '^cpu[0-9]+ ' /proc/stat | grep -v "^cpu$core ")
  sleep "$1"
  after=$(grep -E '^cpu[0-9]+ ' /proc/stat | grep -v "^cpu$core ")
  paste <(echo "$before") <(echo "$after") | awk '{
    n = (NF - 2) / 2; idle0 = $5 + $6; idle1 = $(n + 6) + $(n + 7); t0 = 0; t1 = 0
    for (i = 2; i <= n + 1; ++i) t0 += $i
    for (i = n + 3; i <= NF; ++i) t1 += $i
    busy += (t1 - t0) - (idle1 - idle0); total += t1 - t0
  } END { printf "%.0f", (total > 0 ? 100 * busy / total : 0) }'
}
if [[ $wait_for_load == 1 ]]; then
  # Other work on the machine skews the numbers: wait (in steps of 60 s, up to 15 minutes) for a quiet minute and
  # quiet other cores.
  for _ in $(seq 15); do
    busy=$(others_busy 10)
    awk -v load="$(load1)" -v busy="$busy" 'BEGIN { exit !(load < 1.3 && busy < 25) }' && break
    echo "load average $(load1), other cores ${busy}% busy: waiting 60 s for below 1.3 and 25%"
    sleep 50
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
# While the suite runs, the other cores' busy share every 10 s (what the tables were measured next to).
( while true; do others_busy 10 >> "$out/others_busy.txt"; echo >> "$out/others_busy.txt"; done ) &
sampler=$!
: > "$out/others_busy.txt"
for binary in "${binaries[@]}"; do
  echo "== $binary"
  taskset -c "$core" "build-bench/bin/$binary" "${flags[@]}" \
    --benchmark_out="$out/$binary.json" --benchmark_out_format=json
done
kill "$sampler"
echo "load average after: $(cat /proc/loadavg)" >> "$out/machine.txt"
awk 'NF { s += $1; n += 1; if ($1 > m) m = $1 } END { printf "other cores busy during the run: mean %.0f%%, max %.0f%% (10 s samples)\n", n ? s / n : 0, m }' \
  "$out/others_busy.txt" >> "$out/machine.txt"
results=()
for binary in "${binaries[@]}"; do results+=("$out/$binary.json"); done
python3 tools/benchmark_table.py "${results[@]}" > "$out/results.md"
cat "$out/machine.txt"
echo "tables: $out/results.md; JSON: $out/*.json"
