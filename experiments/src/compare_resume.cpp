// The journal of a suite run (compare_shards.hpp, "THE JOURNAL"): DIR/.compare-partial/run.json
// and rows.csv, one write() per completed problem, read back by --resume.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_shards.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/limits.hpp"

namespace g4motion::experiments {

namespace fs = std::filesystem;

namespace {

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The header line of results.csv (and of the journal).
std::string header_line() { return results_csv({}); }

// Writes all of `text` to `fd` (write() may write less than asked).
void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw io::IoError("cannot write '" + path + "': " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

// What differs between the run of a journal and the run asked for ("" when they agree).
std::string difference(const RunInfo& journal, const RunInfo& asked) {
  const auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  const std::vector<std::array<std::string, 3>> fields{
      {"suite size n", std::to_string(journal.n), std::to_string(asked.n)},
      {"seed", std::to_string(journal.seed), std::to_string(asked.seed)},
      {"methods", list(journal.methods), list(asked.methods)},
      {"shard", list(journal.shards), list(asked.shards)},
      {"version", journal.version, asked.version}};
  std::string out;
  for (const auto& [field, there, here] : fields)
    if (there != here)
      out += fmt::format("{}{} {} there, {} here", out.empty() ? "" : "; ", field, there, here);
  return out;
}

}  // namespace

SuiteJournal::SuiteJournal(const std::string& dir, const RunInfo& info, bool resume)
    : dir_(dir), path_((fs::path(dir) / kJournalDirectory).string()), info_(info) {
  std::error_code ec;
  const std::string rows_path = path_ + "/rows.csv";
  std::string kept = header_line();  // the journal's text up to its last complete problem
  bool kept_is_prefix = false;       // rows.csv begins with `kept`
  if (fs::exists(path_)) {
    if (!resume)
      throw io::InputError(dir, "holds an interrupted run (" + path_ +
                                    "): --resume continues it; remove it to start over");
    // A journal killed before its run.json was complete holds no problem: it starts anew.
    if (fs::exists(path_ + "/run.json")) {
      const RunInfo there = read_run_info(path_);
      if (const std::string d = difference(there, info); !d.empty())
        throw io::InputError(path_ + "/run.json", "the interrupted run is another run (" + d +
                                                      "): remove it to start over");
      std::string text = fs::exists(rows_path)
                             ? io::read_text_file(rows_path, io::limits::kMaxResultsCsvBytes)
                             : std::string();
      // Whole lines only, then whole problems only (one row per method, in their order).
      text.resize(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
      if (text.size() >= kept.size() && text.compare(0, kept.size(), kept) == 0) {
        kept_is_prefix = true;
        std::vector<std::size_t> line_end;
        for (std::size_t p = kept.size(); p < text.size(); p = text.find('\n', p) + 1)
          line_end.push_back(text.find('\n', p) + 1);
        const std::vector<MethodRow> rows = parse_results_csv(text, rows_path);
        if (rows.size() != line_end.size())
          throw io::InputError(rows_path, "not a journal of this version (empty lines)");
        const std::size_t per = info.methods.size();
        std::size_t whole = 0;  // rows of complete problems
        for (std::size_t start = 0; start + per <= rows.size(); start += per) {
          ProblemResult p;
          p.problem = rows[start].problem;
          for (std::size_t k = 0; k < per; ++k) {
            const MethodRow& r = rows[start + k];
            if (r.problem != p.problem || r.method != info.methods[k])
              throw io::InputError(rows_path + ":" + std::to_string(start + k + 2),
                                   "not the journal of whole problems (problem " + r.problem +
                                       ", method " + r.method + ")");
            p.rows.push_back(r);
          }
          if (!done_.insert(p.problem).second)
            throw io::InputError(rows_path, "problem " + p.problem + " is journaled twice");
          results_.push_back(std::move(p));
          whole = start + per;
        }
        if (whole > 0) kept = text.substr(0, line_end[whole - 1]);
      }
    }
  } else {
    created_dir_ = !fs::exists(dir);
    fs::create_directories(path_, ec);
    if (ec) {
      remove();
      throw io::IoError("cannot create '" + path_ + "': " + ec.message());
    }
  }
  // run.json (written whole, renamed into place), then rows.csv cut after its last complete
  // problem: cut, never rewritten, so that a kill at any point keeps the complete problems.
  try {
    io::write_file_atomically(path_ + "/run.json", run_info_json(info).dump(1) + "\n");
    fd_ = ::open(rows_path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io::IoError("cannot open '" + rows_path + "': " + std::strerror(errno));
    const auto size = static_cast<off_t>(kept_is_prefix ? kept.size() : 0);
    if (::ftruncate(fd_, size) != 0 || ::lseek(fd_, 0, SEEK_END) != size)
      throw io::IoError("cannot cut '" + rows_path + "': " + std::strerror(errno));
    if (!kept_is_prefix) write_all(fd_, kept, rows_path);
    if (::fdatasync(fd_) != 0)
      throw io::IoError("cannot write '" + rows_path + "': " + std::strerror(errno));
  } catch (...) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw;
  }
  last_sync_ = seconds_now();
}

SuiteJournal::~SuiteJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void SuiteJournal::append(const ProblemResult& result) {
  const std::string header = header_line();
  const std::string csv = results_csv(result.rows);
  write_all(fd_, csv.substr(header.size()), path_ + "/rows.csv");
  // The process may be killed at any time after the write (the kernel keeps it); a lost machine
  // loses at most the last second.
  if (const double now = seconds_now(); now - last_sync_ >= 1.0) {
    if (::fdatasync(fd_) != 0)
      throw io::IoError("cannot write '" + path_ + "/rows.csv': " + std::strerror(errno));
    last_sync_ = now;
  }
  ProblemResult kept;
  kept.problem = result.problem;
  kept.rows = parse_results_csv(csv, path_ + "/rows.csv");  // the rows as the journal holds them
  done_.insert(kept.problem);
  results_.push_back(std::move(kept));
}

std::vector<ProblemResult> SuiteJournal::results() const {
  std::vector<ProblemResult> out = results_;
  std::sort(out.begin(), out.end(), [](const ProblemResult& a, const ProblemResult& b) {
    return a.problem.size() != b.problem.size() ? a.problem.size() < b.problem.size()
                                                : a.problem < b.problem;
  });
  return out;
}

void SuiteJournal::remove() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove_all(path_, ec);
  if (created_dir_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

std::vector<ProblemResult> run_journaled_suite(
    SuiteJournal& journal, const RunInfo& info, Shard shard, const CompareOptions& options,
    int threads, const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<CompareProblem> todo;
  for (CompareProblem& p : draw_suite(info.n, info.seed, shard))
    if (!journal.holds(p.name)) todo.push_back(std::move(p));
  (void)compare_problems(todo, info.methods, options, threads, progress,
                         [&](const ProblemResult& r) { journal.append(r); });
  return journal.results();
}

}  // namespace g4motion::experiments
