#!/usr/bin/env bash
# The main job from a fresh clone: installs missing packages, builds, runs the default experiment.
# Until the surface-inspection experiment lands (issue #6), the default is the hand-built Panda reach
# example: a closed-loop run whose log and summary go to out/reach_by_hand/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)" --target rmpkit rmpkit_reach_by_hand
build/bin/rmpkit_reach_by_hand --out out/reach_by_hand "$@"
