#!/usr/bin/env bash
# Installs exactly the Debian packages Footfall builds, tests and benchmarks with.
# Run as root (or with sudo). Safe to run again: apt skips what is already there.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtbb-dev libopenexr-dev libdeflate-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libfast-float-dev libssl-dev libzip-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  assimp-utils libassimp-dev openexr openimageio-tools python3-openimageio python3-numpy
  pybind11-dev python3-dev python3-pytest
  python3-torch python3-scipy python3-tqdm  # HumanML3D's own code, the oracle of tests/python/test_humanml3d.py
  slurm-wlm python3-yaml  # tests/cluster: a private single-node Slurm; the Kubernetes manifest's check
  chromium  # renders report.html headless in tests/tools/nightly_test.py (the browser test)
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
