#!/usr/bin/env bash
# The main job from a fresh clone: installs missing packages, builds the CLI and its plugins, and runs the
# default experiment with `rmpkit run`, which writes out/<experiment>/log.csv and summary.json.
# Until the surface-inspection study lands (issue #6), the default experiment is the Panda reach
# configuration, configs/examples/panda_reach.yaml. Extra arguments go to `rmpkit run` (e.g. --set ...).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRMPKIT_BUILD_TESTS=ON -DRMPKIT_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$(nproc)" --target rmpkit rmpkit_plugins
build/bin/rmpkit run configs/examples/panda_reach.yaml --out out/panda_reach "$@"
echo "summary:"
cat out/panda_reach/summary.json
