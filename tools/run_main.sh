#!/usr/bin/env bash
# The main job from a fresh clone: installs missing packages, builds the CLI and its plugins, and runs the
# surface-inspection study, configs/inspection/study.yaml: the free-flying robot and the 7-DoF arm, six inspection
# poses on a tank, every method (task adaptation, shared control, manual 2D and 3D, Sota with and without rotation)
# on every ordered pair of tasks with the human operator model, 2 seeds (1440 transitions, a few minutes on 2
# cores). It writes out/inspection/study.csv and study.md (median [quartiles] per method, pooled over the pairs) and
# every run's log.csv and summary.json under out/inspection/runs/, and prints the table; `rmpkit plot` draws the
# study's figures (out/inspection/plots/) and `rmpkit view` the 3-D replay of every seed-1 run (out/inspection/index.html).
# Then one whole mission of task adaptation on the free flyer (tasks 1, 2, 3, 5, 4, 0) with its figures and its replay:
# out/inspection/mission/, its plots/ and view.html.
# Extra arguments go to `rmpkit study` (e.g. --seeds 20, --jobs 8, --shard 1/4). The full protocol:
# tools/run_study.sh (docs/task_adaptation.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_dependencies.sh
# The same configuration as tools/run_tests.sh, so that running both builds once.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DRMPKIT_BUILD_TESTS=ON -DRMPKIT_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$(nproc)" --target rmpkit rmpkit_plugins rmpkit_viewer
build/bin/rmpkit study configs/inspection/study.yaml --out out/inspection "$@"
# The figures (a shard has no study.csv).
if [[ -f out/inspection/study.csv ]]; then build/bin/rmpkit plot out/inspection; fi
# The 3-D replays (rmpkit view): every seed-1 run of the study, with out/inspection/index.html linking them.
if [[ -d out/inspection/runs ]]; then build/bin/rmpkit view out/inspection --seed 1; fi
build/bin/rmpkit run configs/inspection/free_flyer.yaml --out out/inspection/mission --quiet
build/bin/rmpkit plot out/inspection/mission
build/bin/rmpkit view out/inspection/mission
echo "The study: out/inspection/study.md, its figures: out/inspection/plots/; one mission: out/inspection/mission/plots/"
echo "The viewer, offline in a browser: file://$(pwd)/out/inspection/index.html (the study's seed-1 runs) and"
echo "  file://$(pwd)/out/inspection/mission/view.html (the mission)"
