#!/usr/bin/env bash
# The one place that lists retractbench's Debian 12 packages. Safe to rerun.
# Usage: sudo ci/install-deps.sh   (as root on a fresh Debian 12 machine)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # math, physics, optimisation
  libeigen3-dev libbullet-dev libsimbody-dev libceres-dev
  # images: only the OpenCV modules we use, and offscreen GL
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libosmesa6-dev
  # configs, machine output, command line
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # independent encoder for the ML-Agents .demo import test
  libprotobuf-dev protobuf-compiler
  # figures
  gnuplot-nox
  # cluster executor and its integration test
  slurm-wlm munge
  # the Python module (pybind11), its tests, and the torch example
  python3-dev pybind11-dev python3-numpy python3-pytest python3-torch
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
