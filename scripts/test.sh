#!/usr/bin/env bash
# The test command: installs what is missing, then builds (tests only, no benchmarks) and runs
# every test twice — the normal (Release) build and the AddressSanitizer/UBSan build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
mkdir -p build
bash scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release -DG4MOTION_BUILD_BENCHMARKS=OFF
(cd build/release && ctest --output-on-failure -j "$(nproc)")
# The sanitizer build at -O1 with line tables only (-g1): reports keep file:line stack traces, and
# it compiles faster than -O2 -g (CI budget); NDEBUG as in the Release build.
bash scripts/build.sh build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DG4MOTION_SANITIZE=ON \
  -DG4MOTION_BUILD_BENCHMARKS=OFF
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$(nproc)")
