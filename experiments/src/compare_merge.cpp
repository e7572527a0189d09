// The record of a run (run.json) and the merge of shard directories (compare_shards.hpp): a merge
// refuses directories of different runs, directories that lack problems of their shards, and,
// unless partial, a suite with missing shards.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_shards.hpp"
#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/fitting/sign_rule.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/limits.hpp"

#ifndef G4MOTION_VERSION
#error "G4MOTION_VERSION must be defined (experiments/CMakeLists.txt)"
#endif

namespace g4motion::experiments {

namespace fs = std::filesystem;

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// Problem order: indices numerically when every name is one, else by name.
bool problem_less(const std::string& a, const std::string& b, bool numeric) {
  if (numeric) return a.size() != b.size() ? a.size() < b.size() : a < b;
  return a < b;
}

std::string joined(const std::vector<std::string>& items, const std::string& separator = ",") {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

// The shard count M of a suite run's shards; io::InputError if they do not share one.
int shard_count(const RunInfo& info, const std::string& where) {
  int m = 0;
  for (const std::string& text : info.shards) {
    Shard s;
    try {
      s = parse_shard(text);
    } catch (const std::invalid_argument&) {
      throw io::InputError(where, "/shards: '" + text + "' is not K/M");
    }
    if (m != 0 && s.m != m)
      throw io::InputError(
          where, "/shards: shards of different counts (" + joined(info.shards, ", ") + ")");
    m = s.m;
  }
  if (m == 0) throw io::InputError(where, "/shards: no shard");
  return m;
}

// "a and b", "a, b and c", or the first `shown` and how many in all.
std::string listing(const std::vector<std::string>& items, std::size_t shown = 10) {
  if (items.size() == 1) return items.front();
  if (items.size() <= shown) {
    std::vector<std::string> head(items.begin(), items.end() - 1);
    return joined(head, ", ") + " and " + items.back();
  }
  return joined(std::vector<std::string>(items.begin(),
                                         items.begin() + static_cast<std::ptrdiff_t>(shown)),
                ", ") +
         " … (" + std::to_string(items.size()) + " in all)";
}

}  // namespace

std::string program_version() { return G4MOTION_VERSION; }

std::string partial_note(const RunInfo& info) {
  return fmt::format("partial: {} of {} problems", info.problems, info.n);
}

io::Json run_info_json(const RunInfo& info) {
  io::Json j{{"kind", info.kind},
             {"methods", info.methods},
             {"version", info.version},
             {"problems", info.problems},
             {"partial", info.partial}};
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

RunInfo read_run_info(const std::string& dir) {
  const std::string path = (fs::path(dir) / "run.json").string();
  const io::Json j = io::parse_json(io::read_text_file(path));
  const auto bad = [&](const std::string& ptr, const std::string& what) {
    return io::InputError(ptr, what).under(path + ":");
  };
  const auto has = [&](const char* key, bool (io::Json::*is)() const) {
    return j.contains(key) && (j[key].*is)();
  };
  RunInfo info;
  if (!j.is_object() || !has("kind", &io::Json::is_string))
    throw bad("/kind", "expected \"specs\" or \"suite\"");
  info.kind = j["kind"].get<std::string>();
  if (!has("methods", &io::Json::is_array)) throw bad("/methods", "expected an array");
  for (const io::Json& m : j["methods"]) {
    if (!m.is_string()) throw bad("/methods", "expected method names");
    info.methods.push_back(m.get<std::string>());
  }
  if (!has("version", &io::Json::is_string))
    throw bad("/version", "expected the version of the program that ran it (written since 0.1.0)");
  info.version = j["version"].get<std::string>();
  if (!has("problems", &io::Json::is_number_unsigned)) throw bad("/problems", "expected a count");
  info.problems = j["problems"].get<std::size_t>();
  if (!has("partial", &io::Json::is_boolean)) throw bad("/partial", "expected true or false");
  info.partial = j["partial"].get<bool>();
  if (info.kind == "suite") {
    if (!has("n", &io::Json::is_number_unsigned)) throw bad("/n", "expected a count");
    if (!has("seed", &io::Json::is_number_unsigned)) throw bad("/seed", "expected a seed");
    if (!has("shards", &io::Json::is_array)) throw bad("/shards", "expected an array");
    info.n = j["n"].get<std::size_t>();
    info.seed = j["seed"].get<std::uint64_t>();
    for (const io::Json& k : j["shards"]) {
      if (!k.is_string()) throw bad("/shards", "expected K/M strings");
      info.shards.push_back(k.get<std::string>());
    }
    (void)shard_count(info, path);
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
    if (!ok)
      throw bad("/sign_rule",
                "expected a sign rule name or an object of problem names to sign rules");
    info.sign_rule = r;
  }
  return info;
}

CompareRun merge_run_directories(const std::vector<std::string>& dirs, bool partial) {
  if (dirs.empty()) throw io::InputError("--merge", "no directory to merge");
  CompareRun run;
  std::map<std::string, std::string> owner;  // problem -> directory
  std::map<std::string, std::string> shard_owner;
  int m = 0;
  for (const std::string& dir : dirs) {
    const std::string journal = (fs::path(dir) / kJournalDirectory).string();
    if (fs::exists(journal))
      throw io::InputError(dir, "holds an interrupted run (" + journal +
                                    "): run it again with --resume to complete it");
    const RunInfo info = read_run_info(dir);
    const std::string json_path = dir + "/run.json";
    if (&dir == &dirs.front()) {
      run.info = info;
      run.info.shards.clear();
    } else {
      // Everything that makes the rows of one run: the error names the field and both values.
      const std::string first = dirs.front() + "/run.json";
      const auto differs = [&](const std::string& field, const std::string& here,
                               const std::string& there) {
        if (here != there)
          throw io::InputError(json_path, fmt::format("a different run: {} {} here, {} in {}",
                                                      field, here, there, first));
      };
      differs("kind", info.kind, run.info.kind);
      differs("methods", joined(info.methods), joined(run.info.methods));
      differs("version", info.version, run.info.version);
      if (info.sign_rule != run.info.sign_rule) {
        // One rule for every problem must agree; rules per problem are merged.
        if (!info.sign_rule.is_object() || !run.info.sign_rule.is_object())
          throw io::InputError(json_path, "a different run: sign_rule " + info.sign_rule.dump() +
                                              " here, " + run.info.sign_rule.dump() + " in " +
                                              first);
        run.info.sign_rule.update(info.sign_rule);
      }
      if (info.kind == "suite") {
        differs("suite size n", std::to_string(info.n), std::to_string(run.info.n));
        differs("seed", std::to_string(info.seed), std::to_string(run.info.seed));
      }
    }
    std::set<std::size_t> held;  // the shards' problems, for a suite
    if (info.kind == "suite") {
      const int mine = shard_count(info, json_path);
      if (m != 0 && mine != m)
        throw io::InputError(
            json_path, fmt::format("a different run: shard count M = {} here ({}), {} in {}", mine,
                                   joined(info.shards, ", "), m, dirs.front() + "/run.json"));
      m = mine;
      for (const std::string& k : info.shards) {
        if (!shard_owner.emplace(k, dir).second)
          throw io::InputError(json_path,
                               "shard " + k + " is merged twice (also in " + shard_owner[k] + ")");
        const Shard s = parse_shard(k);
        for (std::size_t i = static_cast<std::size_t>(s.k - 1); i < info.n;
             i += static_cast<std::size_t>(s.m))
          held.insert(i);
      }
    }
    run.info.shards.insert(run.info.shards.end(), info.shards.begin(), info.shards.end());

    // The rows: one per method for each problem, each problem of this directory's shards.
    const std::string csv = (fs::path(dir) / "results.csv").string();
    std::map<std::string, std::vector<std::string>> methods_of;
    for (MethodRow& r :
         parse_results_csv(io::read_text_file(csv, io::limits::kMaxResultsCsvBytes), csv)) {
      if (const auto it = owner.find(r.problem); it != owner.end() && it->second != dir)
        throw io::InputError(csv, "problem " + r.problem + " is also in " + it->second);
      owner.emplace(r.problem, dir);
      methods_of[r.problem].push_back(r.method);
      run.rows.push_back(std::move(r));
    }
    for (const auto& [problem, methods] : methods_of) {
      std::vector<std::string> sorted = methods, wanted = info.methods;
      std::sort(sorted.begin(), sorted.end());
      std::sort(wanted.begin(), wanted.end());
      if (sorted != wanted)
        throw io::InputError(csv, "problem " + problem + " has rows of " + joined(methods) +
                                      ", not one of each method of run.json (" +
                                      joined(info.methods) + ")");
      if (info.kind == "suite" &&
          (!all_digits(problem) || problem.size() > 18 || !held.count(std::stoull(problem))))
        throw io::InputError(csv, "problem " + problem + " is not of the shards of run.json (" +
                                      joined(info.shards, ", ") + ")");
    }
    if (methods_of.size() != info.problems)
      throw io::InputError(csv, fmt::format("{} problems, but run.json says {} (a truncated or "
                                            "replaced results.csv?)",
                                            methods_of.size(), info.problems));
    // (A partial merge lists only the shards it holds whole, so this holds for it too.)
    if (info.kind == "suite" && methods_of.size() != held.size())
      throw io::InputError(
          csv, fmt::format("{} of the {} problems of its shards ({})", methods_of.size(),
                           held.size(), joined(info.shards, ", ")));
    if (owner.size() > static_cast<std::size_t>(io::limits::kMaxSuiteProblems))
      throw io::InputError(csv, "the merged run has more than " +
                                    std::to_string(io::limits::kMaxSuiteProblems) +
                                    " problems, the limit of one suite");
  }

  run.info.problems = owner.size();
  run.info.partial = false;
  if (run.info.kind == "suite") {
    std::vector<std::string> missing;
    for (int k = 1; k <= m; ++k) {
      const std::string name = std::to_string(k) + "/" + std::to_string(m);
      if (!shard_owner.count(name)) missing.push_back(name);
    }
    if (!missing.empty()) {
      if (!partial)
        throw io::InputError(
            "--merge",
            fmt::format("incomplete suite: {} {} missing ({} of {} problems present); "
                        "merge every shard, or pass --partial to merge what is there",
                        (missing.size() == 1 ? "shard " : "shards ") + listing(missing),
                        missing.size() == 1 ? "is" : "are", run.info.problems, run.info.n));
      run.info.partial = true;
    }
    // Every shard there, each with every problem it holds: then every problem 0 … n − 1 is.
    if (!run.info.partial && run.info.problems != run.info.n)
      throw io::InputError("--merge",
                           fmt::format("{} of {} problems present", run.info.problems, run.info.n));
  }

  bool numeric = true;
  for (const MethodRow& r : run.rows) numeric = numeric && all_digits(r.problem);
  std::map<std::string, std::size_t> method_rank;
  for (std::size_t k = 0; k < run.info.methods.size(); ++k) method_rank[run.info.methods[k]] = k;
  std::stable_sort(run.rows.begin(), run.rows.end(), [&](const MethodRow& a, const MethodRow& b) {
    if (a.problem != b.problem) return problem_less(a.problem, b.problem, numeric);
    return method_rank[a.method] < method_rank[b.method];
  });
  std::sort(run.info.shards.begin(), run.info.shards.end(),
            [](const std::string& a, const std::string& b) {
              const Shard x = parse_shard(a), y = parse_shard(b);
              return x.m != y.m ? x.m < y.m : x.k < y.k;
            });
  return run;
}

}  // namespace g4motion::experiments
