// Suites that cannot silently lose data (what `g4motion compare --merge` and `--resume` call): the
// record of a run (run.json), the merge of shard directories that refuses an incomplete or
// inconsistent set, and the journal that lets a killed shard continue where it stopped.
//
// RUN.JSON. Every output directory records what was run: "kind" ("specs" or "suite"), "methods",
// "version" (of the program that computed the rows), "problems" (how many problems the directory
// holds), "partial" (true only for a merge given --partial that lacks problems) and, for a suite,
// "n" (the suite's size), "seed" and "shards" (the shards it holds as "K/M").
//
// MERGE. The directories must be of one run: the same kind, methods, version, n, seed and shard
// count M (the error names the field and both values). Each directory must hold exactly the
// problems of its shards (each with one row per method; a partial merge lists only the shards it
// holds), no shard or problem may come twice, and no directory may hold the journal of an
// interrupted run. A suite merge must hold every shard 1/M … M/M: otherwise it is refused, naming
// the missing shards, unless `partial`; the merged run is then marked partial and its titles say
// "partial: X of N problems". A partial merge merged with the missing shards is complete.
//
// THE JOURNAL (DIR/.compare-partial/ of a suite run into DIR): run.json of the run, then rows.csv,
// the header of results.csv followed by the rows of each completed problem, one write() per
// problem (all its methods' rows), so that a process killed at any instant leaves whole problems
// and at most one torn last record. The kernel keeps what was written when the process is killed;
// against the loss of the machine the file is also flushed to disk (fdatasync) at most once a
// second, so a crash loses at most that second's problems. A run with `resume` reads the complete
// problems back (a torn or incomplete last record is dropped and cut off), checks that the journal
// is of the same run, and computes only the problems it lacks; a run without `resume` refuses to
// overwrite a journal. The rows of the output are the rows as the journal holds them, for an
// uninterrupted run as for a resumed one, so both end with the same files apart from the timing
// columns (construct_us, eval_ns: wall times, measured anew for the problems of the second
// process) and the timing sections of summary.md. The journal is removed once the output is
// committed (and when the run ends with an error it handles); only a killed run leaves it.
#pragma once

#include <cstddef>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/io/json.hpp"

namespace g4motion::experiments {

/// The version of this program, recorded in run.json (the project's version).
std::string program_version();

/// "partial: X of N problems" for a partial merge (the titles of summary.md and the figures).
std::string partial_note(const RunInfo& info);

/// DIR/run.json as a RunInfo; io::IoError if unreadable, io::InputError naming the file and the
/// JSON pointer if it is not a run.json of this version.
RunInfo read_run_info(const std::string& dir);

/// The directory name of the journal inside a run's output directory.
inline constexpr const char* kJournalDirectory = ".compare-partial";

/// Reads DIR/results.csv and DIR/run.json of each directory and merges them (file comment):
/// io::IoError if unreadable, io::InputError if inconsistent, incomplete without `partial`, or
/// interrupted. Rows sorted by problem (suite indices numerically), then in the methods' order.
CompareRun merge_run_directories(const std::vector<std::string>& dirs, bool partial = false);

/// The journal of a suite run into `dir` (file comment). Not thread-safe: the caller serialises
/// append() (compare_problems calls its `completed` callback under its lock).
class SuiteJournal {
 public:
  /// Opens DIR/.compare-partial for the run `info` (kind "suite"), creating DIR if needed. An
  /// existing journal: without `resume` io::InputError ("… holds an interrupted run …: --resume
  /// continues it"); with `resume`, io::InputError naming what differs if it is of another run,
  /// else its complete problems are read back. io::IoError if it cannot be created or read.
  SuiteJournal(const std::string& dir, const RunInfo& info, bool resume);
  ~SuiteJournal();
  SuiteJournal(const SuiteJournal&) = delete;
  SuiteJournal& operator=(const SuiteJournal&) = delete;

  /// Whether problem `name` is complete in the journal.
  bool holds(const std::string& name) const { return done_.count(name) > 0; }
  /// How many problems are complete.
  std::size_t size() const { return results_.size(); }
  /// Appends the rows of one problem (io::IoError if they cannot be written) and keeps them as
  /// read back from their text.
  void append(const ProblemResult& result);
  /// The complete problems, in problem order (suite indices numerically).
  std::vector<ProblemResult> results() const;
  /// Removes the journal, and DIR if this object created it and it is then empty.
  void remove() noexcept;

 private:
  std::string dir_, path_;
  RunInfo info_;
  int fd_ = -1;
  bool created_dir_ = false;
  double last_sync_ = 0;
  std::set<std::string> done_;
  std::vector<ProblemResult> results_;
};

/// The problems of the suite run `info` (kind "suite", its n, seed, methods and the single shard
/// `shard`) that `journal` lacks, computed by compare_problems and appended to the journal as each
/// completes; returns the results of every problem of the shard, as the journal holds them, in
/// problem order. The caller writes the output, then removes the journal.
std::vector<ProblemResult> run_journaled_suite(
    SuiteJournal& journal, const RunInfo& info, Shard shard, const CompareOptions& options,
    int threads, const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace g4motion::experiments
