#!/usr/bin/env bash
# fuzz.sh TARGET SECONDS: build one libFuzzer target of tests/fuzz/ with clang-14 (ASan + UBSan,
# G4MOTION_FUZZ) in build/fuzz and run it for SECONDS seconds.
#   working corpus  build/fuzz/corpus/TARGET (new inputs go here, never into the source tree),
#                   seeded from tests/fuzz/corpus/TARGET (read, not written)
#   findings        build/fuzz/findings/TARGET/ (crash-*, timeout-*, oom-*, leak-*; also slow-unit-*,
#                   which are not counted)
#   log             build/fuzz/logs/TARGET.log
#   dictionary      tests/fuzz/TARGET.dict when there is one
# Runs at nice 5 (the machine is shared). The last line printed is the summary
#   fuzz: target=T seconds=S executions=N corpus=C findings=F
# (S the seconds it ran — less than SECONDS when it stopped at a finding; executions from libFuzzer's final stats, corpus = files in the working corpus). Exit status 1
# when there is a finding (or libFuzzer failed), 2 for bad arguments. G4MOTION_JOBS: build jobs
# (default 1).
# A finding worth keeping goes into tests/fuzz/corpus/TARGET/finding-<what> (the replay test
# fuzz_replay_TARGET then runs it in every test run).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
targets=(spec_solve motion_sample calc compare_spec results_csv)

usage() {
  echo "usage: scripts/fuzz.sh TARGET SECONDS  (TARGET: ${targets[*]})" >&2
  exit 2
}
[[ $# -eq 2 ]] || usage
target="$1" seconds="$2"
valid=0
for t in "${targets[@]}"; do [[ "$t" == "$target" ]] && valid=1; done
if [[ $valid -eq 0 ]]; then
  echo "fuzz.sh: unknown target '$target'; the targets are: ${targets[*]}" >&2
  exit 2
fi
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2; }

build="$root/build/fuzz"
seeds="$root/tests/fuzz/corpus/$target"
work="$build/corpus/$target"
findings="$build/findings/$target"
logs="$build/logs"
mkdir -p "$build" "$work" "$findings" "$logs"

# Configure once: clang-14, the fuzz option, only what the targets need (the comparison targets
# need g4motion::experiments, which is built with the command line).
if [[ ! -f "$build/build.ninja" ]]; then
  launcher=()
  if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g -DNDEBUG" \
    -DG4MOTION_FUZZ=ON -DG4MOTION_BUILD_TESTS=OFF -DG4MOTION_BUILD_BENCHMARKS=OFF \
    -DG4MOTION_BUILD_PYTHON=OFF -DG4MOTION_BUILD_CLI=ON -DG4MOTION_INSTALL=OFF \
    ${G4MOTION_FUZZ_CMAKE_ARGS:-} "${launcher[@]}" > "$build/configure.log" 2>&1 ||
    { cat "$build/configure.log" >&2; exit 1; }
fi
# G4MOTION_FUZZ_NO_BUILD=1 runs the executable as last built (e.g. while the tree is being edited).
if [[ "${G4MOTION_FUZZ_NO_BUILD:-0}" != 1 ]]; then
  nice -n 5 cmake --build "$build" -j "${G4MOTION_JOBS:-1}" --target "fuzz_$target"
fi

# -timeout: 10 s for one input. calc allows about a second of Release work per operation and a few
# seconds per program (io/calc.hpp, io/limits.hpp); the fuzz build's ASan + UBSan + coverage make
# that 10-20 times longer, so calc gets 60 s: an input past it does more than the stated limits.
timeout=10
[[ "$target" == calc ]] && timeout=60
args=(-max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -print_final_stats=1
      -artifact_prefix="$findings/")
case "$target" in
  calc) args+=(-max_len=1024) ;;
  results_csv) args+=(-max_len=8192) ;;
  *) args+=(-max_len=4096) ;;
esac
[[ -f "$root/tests/fuzz/$target.dict" ]] && args+=(-dict="$root/tests/fuzz/$target.dict")

marker="$build/.fuzz-start-$target"
touch "$marker"
log="$logs/$target.log"
status=0
started=$SECONDS
# The working corpus first: libFuzzer writes new inputs only into the first directory.
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
  nice -n 5 "$build/tests/fuzz/fuzz_$target" "${args[@]}" "$work" "$seeds" > "$log" 2>&1 || status=$?
elapsed=$((SECONDS - started))
tail -n 25 "$log"

executions="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*$' || true)"
corpus="$(find "$work" -type f | wc -l)"
# Findings: crash-*, timeout-*, oom-*, leak-* (slow-unit-* files are kept but are not findings).
list_findings() {
  find "$findings" -type f -newer "$marker" \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \)
}
new_findings="$(list_findings | wc -l)"
list_findings | sed 's/^/finding: /' >&2
rm -f "$marker"
echo "fuzz: target=$target seconds=$elapsed executions=${executions:-unknown} corpus=$corpus findings=$new_findings"
if [[ $new_findings -gt 0 || $status -ne 0 ]]; then exit 1; fi
