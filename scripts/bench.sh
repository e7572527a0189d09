#!/usr/bin/env bash
# Runs every Google Benchmark of g4motion once (3 repetitions, medians) in a Release build and
# writes build/bench/benchmarks.json (Google Benchmark JSON) and build/bench/report.md (the
# targets of the issues as ratios measured in this one run), then the algebra benchmarks again
# with the kernels limited to AVX2 and to generic code (build/bench/benchmarks_isa_*.json).
# Usage: scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=pose_]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release -DG4MOTION_BUILD_BENCHMARKS=ON > /dev/null
mkdir -p build/bench
build/release/experiments/g4motion_bench \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out=build/bench/benchmarks.json --benchmark_out_format=json "$@"
# The algebra targets again with the run-time kernels limited (docs/speed.md), so that the
# ratios of machines without AVX-512 (or without AVX2) can be read off this one.
limited=()
for isa in avx2 generic; do
  G4MOTION_ISA=$isa build/release/experiments/g4motion_bench \
    --benchmark_filter='^(pose_product|point_transform_batch)/' \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out="build/bench/benchmarks_isa_$isa.json" --benchmark_out_format=json > /dev/null
  limited+=("build/bench/benchmarks_isa_$isa.json")
done
/usr/bin/python3 scripts/bench_report.py build/bench/benchmarks.json "${limited[@]}" | tee build/bench/report.md
