#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the exact-algebra demonstration (Lemma 2.4)
# and regenerates the paper's reproduction package (papers/mullineux2018: report, results, figures).
# It builds only what it runs — the g4motion executable (and the layers it links) — in its own
# directory build/main, configured without tests, benchmarks and the Python module (build/release
# stays the full tree of scripts/test.sh and scripts/bench.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
dir=build/main
mkdir -p "$dir"
cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DG4MOTION_BUILD_TESTS=OFF \
  -DG4MOTION_BUILD_BENCHMARKS=OFF -DG4MOTION_BUILD_PYTHON=OFF > "$dir/configure.log" 2>&1 \
  || { cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" --target g4motion -j "${G4MOTION_JOBS:-$(nproc)}"
"$dir/experiments/g4motion" demo
"$dir/experiments/g4motion" reproduce --figures
echo "main: wrote papers/mullineux2018/report.md, results.json and figures/"
