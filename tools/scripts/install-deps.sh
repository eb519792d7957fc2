#!/usr/bin/env bash
# Installs grft's build and test dependencies from Debian 12 packages.
# Run as root (or with sudo available). Idempotent.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config git ccache \
  libeigen3-dev libceres-dev libnlopt-dev libnlopt-cxx-dev libgsl-dev \
  libboost-dev libgtest-dev libgmock-dev googletest libbenchmark-dev \
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libassimp-dev gnuplot-nox \
  pybind11-dev python3-dev python3-numpy python3-pytest \
  libomp-dev lammps clang libclang-rt-14-dev >/dev/null
