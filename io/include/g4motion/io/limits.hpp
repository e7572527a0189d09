// The limits that protect the machine from what a user can write: every reader and command of
// g4motion (and the Python module, which calls the same readers) enforces these, each with a clear
// message and exit status 2 (io::InputError, or io::SourceError for calc). They are the one place
// the "Limits" table of docs/limits.md is taken from; tests/io/limits_test.cpp has a test per
// limit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "g4motion/io/calc_limits.hpp"
#include "g4motion/motion/common.hpp"

namespace g4motion::io::limits {

/// Bytes of one input file or stream (a spec, a motion file, a comparison run's run.json): its
/// parsed JSON takes at most about 10× this in memory.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;  // 64 MiB
/// Bytes of a comparison run's results.csv read by `g4motion compare --merge` (a large suite's
/// results are bigger than any hand-written input; they are read one row at a time into rows of
/// about 0.5 KB).
inline constexpr std::size_t kMaxResultsCsvBytes = std::size_t{1} << 30;  // 1 GiB
/// Poses of a spec, and control poses of a motion file.
inline constexpr std::size_t kMaxPoses = 1'000'000;
/// Degree of a Bézier, B-spline or slerp motion (motion/common.hpp).
inline constexpr int kMaxMotionDegree = g4motion::kMaxDegree;
/// Samples of one `g4motion sample` call (--n, or items of --t) or one Python sample() call.
inline constexpr long long kMaxSamples = 10'000'000;
// kMaxCalcProgramBytes, the bytes of one `g4motion calc` program: calc_limits.hpp (included above).
/// Problems of one `g4motion compare --suite N` suite, and of a merged run (`--merge`): a run keeps
/// its results until it writes them, and a merge holds every shard's (--shard k/m splits the work
/// between processes, not the memory of the merge).
inline constexpr long long kMaxSuiteProblems = 1'000'000;

// Not limits but rules, refused in the same way: a B-spline knot may repeat at most `degree` times
// inside the domain and `degree + 1` times at its ends (B-spline motions, motion/bspline.hpp);
// JSON nests at most kMaxJsonDepth levels (json.hpp); calc expressions at most calc::kMaxDepth.

}  // namespace g4motion::io::limits
