#!/usr/bin/env bash
# Installs the Debian 12 packages rmpkit needs that are not installed yet (nothing if all are there).
#   tools/install_dependencies.sh           what building and running rmpkit needs (tools/run_main.sh)
#   tools/install_dependencies.sh --tests   also what the test command needs (tools/run_tests.sh)
set -euo pipefail

tests=0
for arg in "$@"; do
  case "$arg" in
    --tests) tests=1 ;;
    *) echo "usage: tools/install_dependencies.sh [--tests]" >&2; exit 2 ;;
  esac
done

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libboost-dev libyaml-cpp-dev
  libfcl-dev libccd-dev liboctomap-dev
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev libtinyxml-dev
  catch2 libbenchmark-dev
  libassimp-dev          # mesh files other than STL and OBJ (Collada .dae of ROS robots, PLY, ...), read by assimp
  libqhull-dev           # convex hulls of mesh collision bodies and obstacles (map/collision's meshes: hull, hull: true)
  python3-matplotlib     # rmpkit plot: the figures of runs and studies (tools/rmpkit_plot.py)
  libsdl2-dev            # input/gamepad: joysticks, gamepads and space mice for rmpkit live (SDL2 2.26)
  pybind11-dev python3-dev  # the Python module (python/): pybind11's headers and Python's (pybind11-dev does not pull them)
  python3-numpy          # the Python module's arrays (also a dependency of python3-matplotlib; named for the module)
  liborocos-kdl-dev      # tests only: an independent kinematics oracle
)
# The viewer (rmpkit view, rmpkit live --serve) is bundled from web/ with node and npm at build time: Debian's nodejs and
# npm, unless the machine already has both commands (a Node.js from elsewhere conflicts with Debian's npm package).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi
if [[ $tests -eq 1 ]]; then
  # The browser tests of the viewer (web/tests): Debian's Chromium, driven headless by puppeteer-core.
  packages+=(chromium)
  # The sanitizer build and the fuzzer: clang, and its sanitizer and libFuzzer runtimes (only a Recommends of
  # clang, which --no-install-recommends below leaves out).
  packages+=(clang libclang-rt-14-dev)
  # The Python module's tests (python/tests, run by ctest with Debian's /usr/bin/python3).
  packages+=(python3-pytest)
  # rmpkit study --slurm's test (tests/slurm_test.sh): a one-node Slurm cluster started on this machine, its daemons,
  # the client commands (sbatch, squeue) and munge, Slurm's authentication.
  packages+=(slurmctld slurmd slurm-client munge)
fi

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "rmpkit: all ${#packages[@]} Debian packages are installed"
  exit 0
fi

echo "rmpkit: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "rmpkit: error: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2; exit 2; }
  sudo=(sudo)
fi
"${sudo[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
