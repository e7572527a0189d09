#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the exact-algebra demonstration (Lemma 2.4)
# and regenerates the paper's reproduction package (papers/mullineux2018: report, results, figures).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
mkdir -p build
bash scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release
build/release/experiments/g4motion demo
build/release/experiments/g4motion reproduce --figures
echo "main: wrote papers/mullineux2018/report.md, results.json and figures/"
