#!/usr/bin/env bash
# Installs the Debian packages g4motion needs, only those that are missing. Idempotent.
set -euo pipefail
packages=(cmake ninja-build g++ libeigen3-dev libceres-dev libboost-dev libgtest-dev
          libbenchmark-dev nlohmann-json3-dev libcli11-dev libfmt-dev python3-matplotlib
          pybind11-dev python3-dev python3-numpy python3-pytest clang-14 libclang-rt-14-dev
          slurm-wlm munge)
# (slurm-wlm and munge: the single-node Slurm of the "slurm" CTest test, tests/slurm/; their
# services are not started by the packages here, the test starts its own daemons.)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
