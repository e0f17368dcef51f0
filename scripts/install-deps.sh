#!/usr/bin/env bash
# Installs everything raildyn needs to build, test and benchmark, from Debian 12 packages.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libfftw3-dev libspectra-dev
  libceres-dev               # raildyn calibrate (solver/least_squares.cpp)
  libgtest-dev libgmock-dev libbenchmark-dev
  libhdf5-dev pybind11-dev python3-dev python3-numpy python3-pytest python3-h5py
  python3-matplotlib libopenmpi-dev openmpi-bin
  clang-format              # scripts/check-format.sh (CI)
  clang libclang-rt-14-dev   # libFuzzer + sanitizer runtimes for fuzz/ (scripts/fuzz.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
