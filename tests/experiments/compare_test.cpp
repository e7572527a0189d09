// The comparison experiment as a library (g4motion/experiments/compare.hpp): the method registry
// and its type-erased motion, every method's row on the paper's three examples (constraints met
// where the method claims it, energies against the optimum, bounds on the path metrics), failed
// rows instead of aborts, the suite's determinism and distribution, shards merged back into the
// unsharded run, and the results.csv round trip.
#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/compare_suite.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "g4motion/experiments/compare_shards.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/bezier.hpp"

namespace g4motion::experiments {
namespace {

namespace fs = std::filesystem;
using io::Json;

std::string source_dir() {
  if (const char* dir = std::getenv("G4MOTION_SOURCE_DIR")) return dir;
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

// The solve spec of a paper example, built from examples.json as tests/cli/solve_test.cpp does.
Json spec_of(const std::string& example) {
  static const Json doc =
      io::parse_spec_text(io::read_text_file(source_dir() + "/papers/mullineux2018/examples.json"));
  const Json& ex = doc["examples"][example];
  return Json{{"reference_point", ex["reference_point"]}, {"poses", ex["poses"]}};
}

CompareProblem example_problem(const std::string& example) {
  return problem_from_spec(io::parse_spec(spec_of(example)), example);
}

// The registered methods that claim `property`, and the holder of `role` ("" if none).
std::vector<std::string> claiming(MethodProperty property) {
  std::vector<std::string> out;
  for (const Method& m : method_registry())
    if (m.claims(property)) out.push_back(m.name);
  return out;
}
std::string holder(MethodRole role) {
  const Method* m = method_with(role);
  return m ? m->name : std::string();
}
std::vector<std::string> all_methods() {
  std::vector<std::string> out;
  for (const Method& m : method_registry()) out.push_back(m.name);
  return out;
}

const MethodRow& row_of(const ProblemResult& r, const std::string& method) {
  for (const MethodRow& row : r.rows)
    if (row.method == method) return row;
  throw std::runtime_error("no row for " + method);
}

std::vector<std::string> fast_methods() { return default_methods(); }

TEST(CompareRegistry, NamesAndLists) {
  const std::vector<std::string> all = all_methods();
  ASSERT_GE(all.size(), 2u);
  // The default list is every method that is not expensive, in registry order.
  std::vector<std::string> cheap;
  for (const Method& m : method_registry()) {
    EXPECT_EQ(&find_method(m.name), &m);
    EXPECT_FALSE(m.description.empty()) << m.name;
    if (!m.has(MethodRole::expensive)) cheap.push_back(m.name);
  }
  EXPECT_EQ(default_methods(), cheap);
  // The roles held once are held at most once.
  for (const MethodRole role : {MethodRole::reference_optimum, MethodRole::path_reference})
    EXPECT_LE(std::count_if(method_registry().begin(), method_registry().end(),
                            [&](const Method& m) { return m.has(role); }),
              1);
  EXPECT_EQ(parse_method_list(" " + all[1] + "," + all[0] + " "),
            (std::vector<std::string>{all[1], all[0]}));
  EXPECT_THROW(parse_method_list(all[0] + ",nonsense"), std::invalid_argument);
  EXPECT_THROW(parse_method_list(all[0] + "," + all[0]), std::invalid_argument);
  EXPECT_THROW(parse_method_list(all[0] + ",," + all[1]), std::invalid_argument);
  EXPECT_THROW(parse_method_list(""), std::invalid_argument);
  EXPECT_THROW(find_method("nonsense"), std::invalid_argument);
}

// The frame-changed problem (what the defects of motions without control poses are rebuilt
// from) carries the body's material points into the new frame.
TEST(CompareRows, ChangedProblemsGiveTheChangedMotions) {
  CompareProblem p = example_problem("example3");
  p.body = Body::box(Vector3<double>(1, 2, 3), 2.0, Vector3<double>(0.3, -0.2, 0.1));
  const Pose<double> gw = world_frame_change(), gb = body_frame_change();
  const CompareProblem w = changed_problem(p, gw, Frame::kWorld);
  const CompareProblem b = changed_problem(p, gb, Frame::kBody);
  // The body's material points: the centre is where G_b takes it, the inertia turns with G_b.
  EXPECT_LT((gb.transform_point(b.body.centre) - p.body.centre).norm(), 1e-14);
  EXPECT_LT((gb.transform_point(b.problem.reference_point) - p.problem.reference_point).norm(), 1e-14);
  const Matrix3<double> r = gb.rotation_matrix();
  EXPECT_LT((r * b.body.inertia * r.transpose() - p.body.inertia).norm(), 1e-14);
  EXPECT_NO_THROW(b.body.validate());
  // Every method claiming world or body invariance builds S(t) G_w and G_b S(t) from these:
  // tests/fitting/method_registry_test.cpp.
}

// The paper's examples: every method's row, its constraints, and the metrics' bounds.
class CompareExamples : public ::testing::TestWithParam<const char*> {};

TEST_P(CompareExamples, RowsMeetTheirConstraints) {
  const CompareProblem p = example_problem(GetParam());
  const std::vector<std::string> methods = all_methods();
  const std::string optimum = holder(MethodRole::reference_optimum);
  const ProblemResult r = compare_problem(p, methods);
  ASSERT_EQ(r.rows.size(), methods.size());
  EXPECT_TRUE(r.any_succeeded());

  // The methods that claim to meet every constraint (each pose, and the end velocity pairs — the
  // only ones the examples give) do, to the tolerance of meets_constraints.
  const std::vector<std::string> claim = claiming(MethodProperty::meets_constraints);
  for (const std::string& m : claim) {
    const MethodRow& row = row_of(r, m);
    ASSERT_TRUE(row.ok) << m << ": " << row.reason;
    EXPECT_TRUE(row.meets_constraints)
        << m << " pos " << row.residual_position << " rot " << row.residual_rotation << " vel "
        << row.residual_velocity << " ang " << row.residual_angular_velocity;
  }

  const auto& poses = p.problem.poses;
  const double duration = poses.back().t - poses.front().t;
  const Vector3<double> first = poses.front().pose.transform_point(p.problem.reference_point);
  const Vector3<double> last = poses.back().pose.transform_point(p.problem.reference_point);
  for (const MethodRow& row : r.rows) {
    if (!row.ok) continue;
    SCOPED_TRACE(row.method);
    EXPECT_GT(row.energy_acc, 0.0);
    EXPECT_GT(row.energy_swept, 0.0);
    // A path is no shorter than the chord and no longer than max speed × duration.
    if (row.residual_position < 1e-9) {  // through the end poses
      EXPECT_GE(row.path_length, (last - first).norm() * (1 - 1e-12));
    }
    EXPECT_LE(row.path_length, row.max_speed * duration * (1 + 1e-9));
    // The greatest speed is at least the speed the constraints give at the ends.
    if (row.meets_constraints)
      for (const auto& c : poses)
        if (c.twist) {
          EXPECT_GE(row.max_speed, c.twist->velocity.norm() * (1 - 1e-9));
          EXPECT_GE(row.max_angular_speed, c.twist->angular_velocity.norm() * (1 - 1e-9));
        }
    EXPECT_GT(row.construct_us, 0.0);
    EXPECT_GT(row.eval_ns, 0.0);
    ASSERT_TRUE(row.path_deviation.has_value());
  }
  // The path reference has no deviation from itself, and the frame-invariant methods have
  // defects at rounding.
  if (const std::string ref = holder(MethodRole::path_reference); !ref.empty()) {
    EXPECT_EQ(*row_of(r, ref).path_deviation, 0.0);
  }
  for (const std::string& m : claiming(MethodProperty::world_invariant))
    EXPECT_LT(row_of(r, m).world_frame_defect, 1e-8) << m;
  for (const std::string& m : claiming(MethodProperty::body_invariant))
    EXPECT_LT(row_of(r, m).body_frame_defect, 1e-8) << m;

  if (!optimum.empty()) {
    // The optimum's energy is below every method that meets the same constraints (beyond its
    // stated discretisation error), so each of their ratios is at least 1 − that error.
    const MethodRow& z = row_of(r, optimum);
    ASSERT_TRUE(z.energy_error.has_value());
    EXPECT_NEAR(*z.energy_ratio, 1.0, 1e-15);
    for (const std::string& m : claim) {
      const MethodRow& row = row_of(r, m);
      ASSERT_TRUE(row.energy_ratio.has_value()) << m;
      EXPECT_GE(*row.energy_ratio, 1.0 - 2 * *z.energy_error / z.energy_acc - 1e-6) << m;
    }
  } else {
    for (const MethodRow& row : r.rows) EXPECT_FALSE(row.energy_ratio.has_value());
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, CompareExamples,
                         ::testing::Values("example1", "example2", "example3"));

TEST(CompareRows, TheOptimumOfATurnIsOneWhicheverWayItIsWritten) {
  // A turn of 150° about z against Ω = −3 at both ends, written with 150° and with 510° (the same
  // rotation, the other rotor sign). The optimum goes the long way round (−210°: energy 0.885 for
  // the unit cube, against 63.1 the short way) whichever way the pose is written, its row says so
  // in homotopy_classes (which survives results.csv), and no method that meets the constraints is
  // below it beyond its error (the invariant), so every such ratio is ≥ 1 − that error.
  const double pi = 3.14159265358979323846;
  std::vector<double> energies;
  for (const double angle : {150 * pi / 180, 510 * pi / 180}) {
    const Json spec{{"poses",
                     {{{"t", 0},
                       {"position", {0, 0, 0}},
                       {"axis", {0, 0, 1}},
                       {"angle", 0},
                       {"velocity", {0, 0, 0}},
                       {"angular_velocity", {0, 0, -3}}},
                      {{"t", 1},
                       {"position", {0, 0, 0}},
                       {"axis", {0, 0, 1}},
                       {"angle", angle},
                       {"velocity", {0, 0, 0}},
                       {"angular_velocity", {0, 0, -3}}}}}};
    const ProblemResult r =
        compare_problem(problem_from_spec(io::parse_spec(spec), "turn"), all_methods());
    const std::string optimum = holder(MethodRole::reference_optimum);
    ASSERT_FALSE(optimum.empty());
    const MethodRow& z = row_of(r, optimum);
    ASSERT_TRUE(z.ok) << z.reason;
    ASSERT_TRUE(z.homotopy_classes.has_value());
    EXPECT_EQ(*z.homotopy_classes, "long");
    const double tolerance = *z.energy_error / z.energy_acc + kOptimumEnergyTolerance;
    for (const MethodRow& row : r.rows)
      if (row.ok && row.meets_constraints) {
        ASSERT_TRUE(row.energy_ratio.has_value()) << row.method;
        EXPECT_GE(*row.energy_ratio, 1 - tolerance) << row.method;
      }
    const std::vector<MethodRow> back = parse_results_csv(results_csv(r.rows), "results.csv");
    for (std::size_t i = 0; i < back.size(); ++i)
      EXPECT_EQ(back[i].homotopy_classes, r.rows[i].homotopy_classes);
    energies.push_back(z.energy_acc);
  }
  EXPECT_NEAR(energies[0], 0.8849592749, 1e-8);
  EXPECT_NEAR(energies[1], energies[0], 1e-8 * energies[0]);
}

TEST(CompareRows, AMethodThatCannotIsARowMarkedFailed) {
  // Example 3 with a start angular velocity that the cubic and B-spline methods on its parameters
  // cannot meet (|Omega| = 40 ≥ 2d/(knot interval)): each method that fails is a row marked
  // failed with its reason and no numbers; the others still run and succeed.
  Json spec = spec_of("example3");
  spec["poses"][0]["angular_velocity"] = {0.0, 0.0, 40.0};
  const CompareProblem p = problem_from_spec(io::parse_spec(spec), "fast_start");
  const ProblemResult r = compare_problem(p, fast_methods());
  std::size_t failed = 0;
  for (const MethodRow& row : r.rows) {
    if (row.ok) continue;
    ++failed;
    EXPECT_FALSE(row.reason.empty()) << row.method;
    EXPECT_EQ(row.energy_acc, 0.0) << row.method;
    EXPECT_FALSE(row.meets_constraints) << row.method;
  }
  EXPECT_GE(failed, 1u);
  EXPECT_TRUE(r.any_succeeded());
  EXPECT_THROW(compare_problem(p, {"nonsense"}), std::invalid_argument);
}

TEST(CompareRows, TheDefaultQuadratureIsConverged) {
  // CompareOptions' 8 panels per piece against metrics.hpp's 16, on the paper's examples.
  for (const char* ex : {"example1", "example2", "example3"}) {
    const CompareProblem p = example_problem(ex);
    CompareOptions fine;
    fine.quadrature = Quadrature{16, 8};
    const ProblemResult a = compare_problem(p, default_methods());
    const ProblemResult b = compare_problem(p, default_methods(), fine);
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      if (!a.rows[i].ok) continue;
      EXPECT_NEAR(a.rows[i].energy_acc, b.rows[i].energy_acc, 1e-8 * b.rows[i].energy_acc)
          << ex << " " << a.rows[i].method;
      EXPECT_NEAR(a.rows[i].energy_swept, b.rows[i].energy_swept, 1e-8 * b.rows[i].energy_swept)
          << ex << " " << a.rows[i].method;
    }
  }
}

TEST(CompareRows, TheBodyWeighsTheEnergies) {
  // A heavier box of the same shape scales both energies by the mass ratio (every term of both
  // densities is linear in m, and the inertia is proportional to m), and leaves the paths alone.
  CompareProblem p = example_problem("example1");
  const std::vector<std::string> first{method_registry().front().name};
  const ProblemResult light = compare_problem(p, first);
  p.body = Body::box(Vector3<double>::Ones(), 3.0, p.problem.reference_point);
  const ProblemResult heavy = compare_problem(p, first);
  EXPECT_NEAR(heavy.rows[0].energy_acc, 3 * light.rows[0].energy_acc,
              1e-12 * heavy.rows[0].energy_acc);
  EXPECT_NEAR(heavy.rows[0].energy_swept, 3 * light.rows[0].energy_swept,
              1e-12 * heavy.rows[0].energy_swept);
  EXPECT_EQ(heavy.rows[0].path_length, light.rows[0].path_length);
}

// ---- the suite --------------------------------------------------------------------------------

void expect_same_problem(const CompareProblem& a, const CompareProblem& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.problem.poses.size(), b.problem.poses.size());
  for (std::size_t k = 0; k < a.problem.poses.size(); ++k) {
    const auto &x = a.problem.poses[k], &y = b.problem.poses[k];
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(x.pose, y.pose);
    ASSERT_EQ(x.twist.has_value(), y.twist.has_value());
    if (x.twist) {
      EXPECT_EQ(x.twist->velocity, y.twist->velocity);
      EXPECT_EQ(x.twist->angular_velocity, y.twist->angular_velocity);
    }
  }
  EXPECT_EQ(a.problem.reference_point, b.problem.reference_point);
  EXPECT_EQ(a.body.mass, b.body.mass);
  EXPECT_EQ(a.body.inertia, b.body.inertia);
  EXPECT_EQ(a.body.centre, b.body.centre);
}

TEST(CompareSuite, SameSeedSameProblemsAndShardsAreInterleavedParts) {
  const auto a = draw_suite(12, 42), b = draw_suite(12, 42);
  ASSERT_EQ(a.size(), 12u);
  for (std::size_t i = 0; i < a.size(); ++i) expect_same_problem(a[i], b[i]);
  // Another seed gives other problems.
  const auto c = draw_suite(12, 43);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += !(a[i].problem.poses[0].pose == c[i].problem.poses[0].pose);
  EXPECT_EQ(differ, 12);
  // The shards 1/3, 2/3, 3/3 are the problems i mod 3 = K − 1, drawn alone.
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) {
    const auto s = draw_suite(12, 42, Shard{k, 3});
    total += s.size();
    for (const CompareProblem& p : s) {
      const std::size_t i = std::stoul(p.name);
      EXPECT_EQ(static_cast<int>(i % 3), k - 1);
      expect_same_problem(p, a[i]);
    }
  }
  EXPECT_EQ(total, 12u);
}

TEST(CompareSuite, TheDocumentedDistribution) {
  std::set<std::size_t> counts;
  int with_interior = 0, without_interior = 0;
  for (const CompareProblem& p : draw_suite(200, 7)) {
    const auto& poses = p.problem.poses;
    counts.insert(poses.size());
    ASSERT_GE(poses.size(), 2u);
    ASSERT_LE(poses.size(), 5u);
    EXPECT_EQ(poses.front().t, 0.0);
    for (std::size_t k = 1; k < poses.size(); ++k) {
      EXPECT_GE(poses[k].t - poses[k - 1].t, 0.5);
      EXPECT_LT(poses[k].t - poses[k - 1].t, 1.5);
    }
    EXPECT_NO_THROW(fitting::validate_constraints(poses));
    ASSERT_TRUE(poses.front().twist && poses.back().twist);
    bool interior = false;
    for (std::size_t k = 1; k + 1 < poses.size(); ++k) interior = interior || poses[k].twist.has_value();
    (interior ? with_interior : without_interior) += poses.size() >= 3;
    // |Ω| below 90 % of Theorem 5.1's bound for the counted degree.
    const double bound = 2.0 * fitting::counted_bezier_degree(poses) / (poses.back().t - poses.front().t);
    for (const auto& c : poses)
      if (c.twist) {
        EXPECT_LE(c.twist->angular_velocity.norm(), 0.9 * bound);
      }
    EXPECT_NO_THROW(p.body.validate());
    for (const auto& c : poses) EXPECT_NEAR(c.pose.norm().scalar, 1.0, 1e-12);
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{2, 3, 4, 5}));
  EXPECT_GT(with_interior, 20);
  EXPECT_GT(without_interior, 20);
}

TEST(CompareSuite, ParseShard) {
  EXPECT_EQ(parse_shard("2/3").k, 2);
  EXPECT_EQ(parse_shard("2/3").m, 3);
  EXPECT_EQ(parse_shard("1/1").m, 1);
  for (const char* bad : {"0/3", "4/3", "3", "1/0", "-1/2", "a/b", "1/3/", "/3", "1 /3", ""})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

// ---- results on disk ----------------------------------------------------------------------------

class CompareFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("g4motion_compare_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

void expect_same_rows_but_timing(const std::vector<MethodRow>& a, const std::vector<MethodRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  // Compare the CSV fields, column by column, except the timing columns.
  const auto lines = [](const std::vector<MethodRow>& rows) {
    std::vector<MethodRow> untimed = rows;
    for (MethodRow& r : untimed) r.construct_us = r.eval_ns = 0;
    return results_csv(untimed);
  };
  EXPECT_EQ(lines(a), lines(b));
}

TEST_F(CompareFiles, ShardsMergedEqualTheUnshardedRun) {
  const std::size_t n = 9;
  const std::uint64_t seed = 2024;
  const std::vector<std::string> methods = fast_methods();
  const auto run_of = [&](Shard shard) {
    RunInfo info;
    info.kind = "suite";
    info.methods = methods;
    info.n = n;
    info.seed = seed;
    info.shards = {std::to_string(shard.k) + "/" + std::to_string(shard.m)};
    return make_run(info, compare_problems(draw_suite(n, seed, shard), methods, {}, 2));
  };
  const CompareRun whole = run_of({1, 1});
  std::vector<std::string> dirs;
  for (int k = 1; k <= 3; ++k) {
    dirs.push_back((dir_ / ("shard" + std::to_string(k))).string());
    write_comparison(run_of({k, 3}), dirs.back(), std::nullopt);
  }
  std::reverse(dirs.begin(), dirs.end());  // the order of the directories does not matter
  const CompareRun merged = merge_run_directories(dirs);
  expect_same_rows_but_timing(merged.rows, whole.rows);
  EXPECT_EQ(merged.info.shards, (std::vector<std::string>{"1/3", "2/3", "3/3"}));
  EXPECT_EQ(merged.info.methods, methods);
  // The same run twice gives the same rows (two threads, results in problem order).
  expect_same_rows_but_timing(run_of({1, 1}).rows, whole.rows);
  // Every problem of the suite has a row per method, in index then method order.
  ASSERT_EQ(whole.rows.size(), n * methods.size());
  for (std::size_t i = 0; i < whole.rows.size(); ++i) {
    EXPECT_EQ(whole.rows[i].problem, std::to_string(i / methods.size()));
    EXPECT_EQ(whole.rows[i].method, methods[i % methods.size()]);
  }
  // A shard merged twice, or runs of different seeds, are refused.
  EXPECT_THROW(merge_run_directories({dirs[0], dirs[0]}), io::InputError);
  RunInfo other = whole.info;
  other.seed = seed + 1;
  write_comparison(make_run(other, {}), (dir_ / "other").string(), std::nullopt);
  EXPECT_THROW(merge_run_directories({dirs[0], (dir_ / "other").string()}), io::InputError);
  EXPECT_THROW(merge_run_directories({(dir_ / "missing").string()}), io::IoError);
}

TEST_F(CompareFiles, ResultsCsvRoundTripAndColumns) {
  const std::vector<std::string> issue{
      "problem", "method", "residual_position", "residual_rotation", "residual_velocity",
      "residual_angular_velocity", "energy_acc", "energy_ratio", "energy_swept", "max_speed",
      "max_angular_speed", "path_length", "world_frame_defect", "body_frame_defect",
      "construct_us", "eval_ns"};
  ASSERT_GE(results_columns().size(), issue.size());
  EXPECT_TRUE(std::equal(issue.begin(), issue.end(), results_columns().begin()));

  Json spec = spec_of("example2");
  spec["poses"][1]["velocity"] = {0.5, 0.0, 0.0};
  spec["poses"][1]["angular_velocity"] = {0.0, 0.0, 0.5};
  std::vector<MethodRow> rows =
      compare_problem(problem_from_spec(io::parse_spec(spec), "a, \"quoted\" name"), fast_methods()).rows;
  const std::string csv = results_csv(rows);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const std::vector<MethodRow> back = parse_results_csv(csv, "results.csv");
  EXPECT_EQ(results_csv(back), csv);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].problem, rows[i].problem);
    EXPECT_EQ(back[i].ok, rows[i].ok);
    EXPECT_EQ(back[i].reason, rows[i].reason);
    if (rows[i].ok) {
      EXPECT_EQ(back[i].energy_acc, rows[i].energy_acc);  // exactly
    }
  }
  EXPECT_THROW(parse_results_csv("a,b\n", "x.csv"), io::InputError);
  EXPECT_THROW(parse_results_csv(csv + "1," + rows[0].method + ",zz\n", "x.csv"), io::InputError);
}

TEST_F(CompareFiles, SummaryAndAllOrNothing) {
  RunInfo info;
  // A method that claims to meet the constraints and one that does not.
  const std::vector<std::string> meeting = claiming(MethodProperty::meets_constraints);
  std::string missing;
  for (const Method& m : method_registry())
    if (!m.claims(MethodProperty::meets_constraints) && missing.empty()) missing = m.name;
  ASSERT_FALSE(meeting.empty());
  ASSERT_FALSE(missing.empty());
  info.methods = {meeting.front(), missing};
  CompareOptions options;
  options.profiles = true;
  const CompareRun run =
      make_run(info, {compare_problem(example_problem("example1"), info.methods, options)});
  const std::string md = summary_markdown(run);
  EXPECT_NE(md.find("| " + meeting.front() + " | 1 | 0 | **✓** |"), std::string::npos) << md;
  const bool met = run.rows[1].ok && run.rows[1].meets_constraints;
  EXPECT_NE(md.find("| " + missing + " | 1 | 0 | " + (met ? "**✓**" : "0 of 1") + " |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## energy_acc"), std::string::npos);
  const Json prof = profiles_json(run.problems);
  ASSERT_EQ(prof["problems"].size(), 1u);
  EXPECT_EQ(prof["problems"][0]["methods"].size(), 2u);
  EXPECT_EQ(prof["problems"][0]["methods"][0]["speed"].size(), 101u);

  const WrittenComparison w = write_comparison(run, dir_.string(), std::nullopt);
  for (const char* f : {"results.csv", "summary.md", "run.json", "profiles.json"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  // A figures script that is missing is found before anything is written.
  const fs::path other = dir_ / "other";
  EXPECT_THROW(write_comparison(run, other.string(), std::string("/nonexistent/compare_figures.py")),
               io::IoError);
  EXPECT_FALSE(fs::exists(other));
  int staging = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    staging += e.path().filename().string().starts_with(".compare-staging-");
  EXPECT_EQ(staging, 0);
}

}  // namespace
}  // namespace g4motion::experiments
