// The comparison's outputs (compare.hpp): results.csv (write and read back), summary.md,
// profiles.json, and the directory written all or nothing (run.json and the merge of shard
// directories: compare_merge.cpp).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_shards.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/experiments/reproduction.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/limits.hpp"

namespace g4motion::experiments {

namespace fs = std::filesystem;

namespace {

std::string csv_field(const std::string& s) {
  std::string clean = s;
  std::replace(clean.begin(), clean.end(), '\n', ' ');
  std::replace(clean.begin(), clean.end(), '\r', ' ');
  if (clean.find_first_of(",\"") == std::string::npos) return clean;
  std::string out = "\"";
  for (const char c : clean) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// One CSV line into fields (quoted fields with "" for a quote).
std::vector<std::string> split_csv(const std::string& line, bool& ok) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  ok = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) ok = false;
  return fields;
}

// Linear interpolation between the closest ranks (numpy's default): q = p (n − 1).
double quantile(const std::vector<double>& sorted, double p) {
  const double q = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(q));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (q - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

std::string results_csv(const std::vector<MethodRow>& rows) {
  std::string out;
  for (const std::string& c : results_columns()) out += (out.empty() ? "" : ",") + c;
  out += '\n';
  for (const MethodRow& r : rows) {
    out += csv_field(r.problem) + "," + csv_field(r.method);
    for (const auto& [column, v] : row_numbers(r)) {
      out += ',';
      if (v) out += fmt::format("{}", *v + 0.0);  // shortest round trip; -0 as 0
    }
    out += ',';
    if (r.ok && r.homotopy_classes) out += csv_field(*r.homotopy_classes);
    out += r.ok ? (r.meets_constraints ? ",1" : ",0") : ",";
    out += r.ok ? ",ok," : ",failed,";
    out += csv_field(r.reason) + '\n';
  }
  return out;
}

std::vector<MethodRow> parse_results_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 1;
  const auto error = [&](const std::string& what) {
    return io::InputError(name + ":" + std::to_string(line_no), what);
  };
  bool ok = true;
  if (!std::getline(in, line) || split_csv(line, ok) != results_columns())
    throw error("not a results.csv of this version (the header differs)");
  std::vector<MethodRow> rows;
  const std::size_t columns = results_columns().size();
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv(line, ok);
    if (!ok || f.size() != columns)
      throw error("expected " + std::to_string(columns) + " fields, got " + std::to_string(f.size()));
    MethodRow r;
    r.problem = f[0];
    r.method = f[1];
    const std::string& status = f[columns - 2];
    if (status != "ok" && status != "failed") throw error("status must be ok or failed");
    r.ok = status == "ok";
    r.reason = f[columns - 1];
    for (std::size_t k = 0; k < numeric_columns().size(); ++k) {
      const std::string& column = numeric_columns()[k];
      const std::string& v = f[2 + k];
      if (v.empty()) {
        set_row_number(r, column, std::nullopt);
        continue;
      }
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size() || !std::isfinite(x))
        throw error(column + ": expected a finite number, got '" + v + "'");
      set_row_number(r, column, x);
    }
    if (!f[columns - 4].empty()) r.homotopy_classes = f[columns - 4];
    const std::string& meets = f[columns - 3];
    r.meets_constraints = meets == "1";
    rows.push_back(std::move(r));
  }
  return rows;
}

CompareRun make_run(RunInfo info, std::vector<ProblemResult> problems) {
  CompareRun run;
  run.info = std::move(info);
  run.info.problems = problems.size();
  for (const ProblemResult& p : problems)
    for (const MethodRow& r : p.rows) run.rows.push_back(r);
  run.problems = std::move(problems);
  return run;
}

std::string summary_markdown(const CompareRun& run) {
  // A partial merge says so in its title (compare_shards.hpp).
  std::string s = "# g4motion compare: summary" +
                  (run.info.partial ? " (" + partial_note(run.info) + ")" : std::string()) + "\n\n";
  if (run.info.kind == "suite") {
    s += fmt::format("Suite of {} problems, seed {}", run.info.n, run.info.seed);
    if (!run.info.shards.empty()) {
      s += ", shards";
      for (const std::string& k : run.info.shards) s += " " + k;
    }
    s += ".\n\n";
  }
  std::set<std::string> problems;
  for (const MethodRow& r : run.rows) problems.insert(r.problem);
  s += fmt::format(
      "{} problems, {} rows. Per method: the median, 90th percentile (linear between ranks) and "
      "worst (largest) of each metric over the rows that succeeded. **✓** marks the methods whose "
      "every row succeeded and met every constraint (relative tolerance {:g}).\n\n",
      problems.size(), run.rows.size(), kConstraintTolerance);

  s += "| method | rows | failed | meets every constraint |\n|---|---|---|---|\n";
  for (const std::string& m : run.info.methods) {
    std::size_t n = 0, failed = 0, meeting = 0;
    for (const MethodRow& r : run.rows)
      if (r.method == m) {
        ++n;
        failed += !r.ok;
        meeting += r.ok && r.meets_constraints;
      }
    s += fmt::format("| {} | {} | {} | {} |\n", m, n, failed,
                     n > 0 && meeting == n ? "**✓**" : fmt::format("{} of {}", meeting, n));
  }
  for (std::size_t k = 0; k < numeric_columns().size(); ++k) {
    std::string table;
    for (const std::string& m : run.info.methods) {
      std::vector<double> v;
      for (const MethodRow& r : run.rows)
        if (r.method == m && r.ok)
          if (const auto x = row_numbers(r)[k].second) v.push_back(*x);
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      table += fmt::format("| {} | {} | {:.4g} | {:.4g} | {:.4g} |\n", m, v.size(), quantile(v, 0.5),
                           quantile(v, 0.9), v.back());
    }
    if (table.empty()) continue;
    s += fmt::format("\n## {}\n\n| method | n | median | p90 | worst |\n|---|---|---|---|---|\n{}",
                     numeric_columns()[k], table);
  }
  bool any_failed = false;
  for (const MethodRow& r : run.rows)
    if (!r.ok) {
      if (!any_failed) s += "\n## Failed rows\n\n| problem | method | reason |\n|---|---|---|\n";
      any_failed = true;
      std::string reason = r.reason;
      std::replace(reason.begin(), reason.end(), '|', '/');
      s += fmt::format("| {} | {} | {} |\n", r.problem, r.method, reason);
    }
  return s;
}

io::Json profiles_json(const std::vector<ProblemResult>& problems) {
  const auto point = [](const Vector3<double>& p) { return io::Json::array({p.x(), p.y(), p.z()}); };
  io::Json out{{"problems", io::Json::array()}};
  for (const ProblemResult& pr : problems) {
    if (pr.profiles.empty()) continue;
    io::Json methods = io::Json::array();
    for (const MethodProfile& mp : pr.profiles) {
      io::Json pos = io::Json::array(), axes = io::Json::array();
      for (const auto& p : mp.paths.reference) pos.push_back(point(p));
      for (const auto& axis : mp.paths.axes) {
        io::Json a = io::Json::array();
        for (const auto& p : axis) a.push_back(point(p));
        axes.push_back(a);
      }
      methods.push_back({{"method", mp.method},
                         {"t", mp.paths.t},
                         {"position", pos},
                         {"axes", axes},
                         {"speed", mp.speed},
                         {"angular_speed", mp.angular_speed}});
    }
    out["problems"].push_back({{"problem", pr.problem}, {"methods", methods}});
  }
  return out;
}

io::Json sign_rules_of(const std::vector<fitting::CompareProblem>& problems) {
  const fitting::PoseSignRule first =
      problems.empty() ? fitting::PoseSignRule::least_energy : problems.front().sign_rule;
  const bool same = std::all_of(problems.begin(), problems.end(),
                                [&](const fitting::CompareProblem& p) { return p.sign_rule == first; });
  if (same) return fitting::sign_rule_name(first);
  io::Json out = io::Json::object();
  for (const fitting::CompareProblem& p : problems) out[p.name] = fitting::sign_rule_name(p.sign_rule);
  return out;
}

std::string default_compare_figures_script() { return find_script("compare_figures.py"); }

WrittenComparison write_comparison(const CompareRun& run, const std::string& dir,
                                   const std::optional<std::string>& figures_script) {
  if (figures_script) check_figures_prerequisites(*figures_script);
  io::StagedDirectory stage(dir, ".compare-staging-");
  std::vector<std::string> files{"results.csv", "summary.md", "run.json"};
  stage.write("results.csv", results_csv(run.rows));
  stage.write("summary.md", summary_markdown(run));
  stage.write("run.json", run_info_json(run.info).dump(1) + "\n");
  const io::Json profiles = profiles_json(run.problems);
  if (!profiles["problems"].empty()) {
    stage.write("profiles.json", profiles.dump() + "\n");
    files.push_back("profiles.json");
  }
  if (figures_script) {
    stage.create_directory("figures");
    const std::string staged = stage.staged_path("");
    const std::string cmd = "/usr/bin/python3 '" + *figures_script + "' '" + staged + "'";
    if (std::system(cmd.c_str()) != 0)
      throw io::IoError("the figures script failed: " + cmd + "; nothing written");
    std::vector<std::string> expected{"energy_ratios.png"};
    for (const io::Json& p : profiles["problems"])
      expected.push_back(p["problem"].get<std::string>() + ".png");
    for (const std::string& png : expected) {
      if (!fs::exists(fs::path(stage.staged_path("figures")) / png))
        throw io::IoError("the figures script did not write figures/" + png + "; nothing written");
      files.push_back("figures/" + png);
    }
  }
  stage.commit(files);
  return {dir, files};
}

}  // namespace g4motion::experiments
