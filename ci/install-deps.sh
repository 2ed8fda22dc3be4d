#!/usr/bin/env bash
# Installs every Debian 12 package gaitgen needs to build, test, benchmark and report, and only
# what is missing. Safe to run again. Needs root (or sudo) the first time.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config ccache
  # libraries
  libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  libbullet-dev liburdfdom-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing (libFuzzer) and sanitizers
  clang libclang-rt-14-dev
  # formatting and static checks (ci/lint)
  clang-format clang-tidy
  # performance gate and reports
  valgrind gnuplot-nox python3
  # the Python module, its tests and tools/paper-figures; python3-yaml also for the CI templates test
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-yaml
  # report rendering test and distributed runs; three.js for the reports' 3D replay
  chromium slurm-wlm munge libjs-three
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
