// The comparison's outputs (compare.hpp): results.csv (write and read back), summary.md,
// profiles.json, run.json, merging shard directories, and the directory written all or nothing.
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
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/experiments/reproduction.hpp"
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

bool all_digits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// Problem order: indices numerically when every name is one, else by name.
bool problem_less(const std::string& a, const std::string& b, bool numeric) {
  if (numeric) return a.size() != b.size() ? a.size() < b.size() : a < b;
  return a < b;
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
  for (const ProblemResult& p : problems)
    for (const MethodRow& r : p.rows) run.rows.push_back(r);
  run.problems = std::move(problems);
  return run;
}

std::string summary_markdown(const CompareRun& run) {
  std::string s = "# g4motion compare: summary\n\n";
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

io::Json run_info_json(const RunInfo& info) {
  io::Json j{{"kind", info.kind}, {"methods", info.methods}};
  // The roles of the run's methods (methods.hpp), for the figures script.
  io::Json roles = io::Json::object();
  for (const MethodRole role : fitting::kMethodRoles) {
    io::Json holders = io::Json::array();
    for (const std::string& name : info.methods)
      for (const Method& m : method_registry())
        if (m.name == name && m.has(role)) holders.push_back(name);
    roles[std::string(fitting::to_string(role))] = holders;
  }
  j["roles"] = roles;
  if (info.kind == "suite") {
    j["n"] = info.n;
    j["seed"] = info.seed;
    j["shards"] = info.shards;
  }
  if (!info.sign_rule.is_null()) j["sign_rule"] = info.sign_rule;
  return j;
}

namespace {

RunInfo read_run_info(const std::string& dir) {
  const std::string path = (fs::path(dir) / "run.json").string();
  const io::Json j = io::parse_json(io::read_text_file(path));
  const auto bad = [&](const std::string& ptr, const std::string& what) {
    return io::InputError(ptr, what).under(path + ":");
  };
  RunInfo info;
  if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string())
    throw bad("/kind", "expected \"specs\" or \"suite\"");
  info.kind = j["kind"].get<std::string>();
  if (!j.contains("methods") || !j["methods"].is_array()) throw bad("/methods", "expected an array");
  for (const io::Json& m : j["methods"]) {
    if (!m.is_string()) throw bad("/methods", "expected method names");
    info.methods.push_back(m.get<std::string>());
  }
  if (info.kind == "suite") {
    if (!j.contains("n") || !j["n"].is_number_unsigned()) throw bad("/n", "expected a count");
    if (!j.contains("seed") || !j["seed"].is_number_unsigned()) throw bad("/seed", "expected a seed");
    if (!j.contains("shards") || !j["shards"].is_array()) throw bad("/shards", "expected an array");
    info.n = j["n"].get<std::size_t>();
    info.seed = j["seed"].get<std::uint64_t>();
    for (const io::Json& k : j["shards"]) {
      if (!k.is_string()) throw bad("/shards", "expected K/M strings");
      info.shards.push_back(k.get<std::string>());
    }
  } else if (info.kind != "specs") {
    throw bad("/kind", "expected \"specs\" or \"suite\"");
  }
  if (j.contains("sign_rule")) {
    const io::Json& r = j["sign_rule"];
    const auto known = [](const io::Json& x) {
      return x.is_string() && fitting::sign_rule_of_name(x.get<std::string>()).has_value();
    };
    bool ok = known(r) || r.is_object();
    if (r.is_object())
      for (const auto& item : r.items()) ok = ok && known(item.value());
    if (!ok) throw bad("/sign_rule", "expected a sign rule name or an object of problem names to sign rules");
    info.sign_rule = r;
  }
  return info;
}

}  // namespace

CompareRun merge_run_directories(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw io::InputError("", "no directory to merge");
  CompareRun run;
  std::set<std::string> seen;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const RunInfo info = read_run_info(dirs[d]);
    const std::string csv = (fs::path(dirs[d]) / "results.csv").string();
    if (d == 0) {
      run.info = info;
      run.info.shards.clear();
    } else if (info.kind != run.info.kind || info.methods != run.info.methods ||
               info.n != run.info.n || info.seed != run.info.seed) {
      throw io::InputError(dirs[d] + "/run.json",
                           "a different run from " + dirs[0] +
                               " (kind, methods, suite size and seed must agree)");
    } else if (info.sign_rule != run.info.sign_rule) {
      // One rule for every problem must agree; rules per problem are merged.
      if (!info.sign_rule.is_object() || !run.info.sign_rule.is_object())
        throw io::InputError(dirs[d] + "/run.json", "a different sign_rule from " + dirs[0]);
      run.info.sign_rule.update(info.sign_rule);
    }
    for (const std::string& k : info.shards)
      if (std::find(run.info.shards.begin(), run.info.shards.end(), k) != run.info.shards.end())
        throw io::InputError(dirs[d] + "/run.json", "shard " + k + " is merged twice");
    run.info.shards.insert(run.info.shards.end(), info.shards.begin(), info.shards.end());
    std::set<std::string> mine;
    for (MethodRow& r : parse_results_csv(io::read_text_file(csv, io::limits::kMaxResultsCsvBytes), csv)) {
      if (seen.count(r.problem))
        throw io::InputError(csv, "problem " + r.problem + " is in more than one directory");
      mine.insert(r.problem);
      run.rows.push_back(std::move(r));
    }
    seen.insert(mine.begin(), mine.end());
    if (seen.size() > static_cast<std::size_t>(io::limits::kMaxSuiteProblems))
      throw io::InputError(csv, "the merged run has more than " + std::to_string(io::limits::kMaxSuiteProblems) +
                                    " problems, the limit of one suite");
  }
  bool numeric = true;
  for (const MethodRow& r : run.rows) numeric = numeric && all_digits(r.problem);
  std::map<std::string, std::size_t> method_rank;
  for (std::size_t k = 0; k < run.info.methods.size(); ++k) method_rank[run.info.methods[k]] = k;
  std::stable_sort(run.rows.begin(), run.rows.end(), [&](const MethodRow& a, const MethodRow& b) {
    if (a.problem != b.problem) return problem_less(a.problem, b.problem, numeric);
    return method_rank[a.method] < method_rank[b.method];
  });
  std::sort(run.info.shards.begin(), run.info.shards.end(), [](const std::string& a, const std::string& b) {
    const Shard x = parse_shard(a), y = parse_shard(b);
    return x.m != y.m ? x.m < y.m : x.k < y.k;
  });
  return run;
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
