#!/usr/bin/env bash
# The main job from a fresh clone: installs missing packages, builds the CLI and its plugins, and runs the
# surface-inspection study, configs/inspection/study.yaml: the free-flying robot and the 7-DoF arm visit six
# inspection poses on a tank while task adaptation (and its baselines) infers each task from a simulated
# operator's joystick, over 10 seeds (about 2.5 minutes on 2 cores). It writes out/inspection/study.csv and study.md (medians per transition) and every run's log.csv
# and summary.json under out/inspection/runs/, and prints the table; then `rmpkit plot` draws the study's figures
# (out/inspection/plots/) and those of one run, task adaptation's seed 1 (out/inspection/runs/ours-free_flyer-1/plots/).
# Extra arguments go to `rmpkit study` (e.g. --seeds 50, --jobs 8, --shard 1/4).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_dependencies.sh
# The same configuration as tools/run_tests.sh, so that running both builds once.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DRMPKIT_BUILD_TESTS=ON -DRMPKIT_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$(nproc)" --target rmpkit rmpkit_plugins
build/bin/rmpkit study configs/inspection/study.yaml --out out/inspection "$@"
# The figures (a shard has no study.csv, and may not hold seed 1).
if [[ -f out/inspection/study.csv ]]; then build/bin/rmpkit plot out/inspection; fi
if [[ -f out/inspection/runs/ours-free_flyer-1/log.csv ]]; then build/bin/rmpkit plot out/inspection/runs/ours-free_flyer-1; fi
