#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the demonstration of the exact algebra.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
mkdir -p build
bash scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release
build/release/experiments/g4motion demo
