// The reproduction as library functions (g4motion/experiments/reproduction.hpp, report.hpp): the
// three examples of Section 6 reproduce the printed control poses to the printed rounding, the
// exact derived properties meet the constraints while the h = 0.001 finite differences do not, the
// variants and the report notes come from the examples document (no example is special by name),
// the placeholder substitution, every new key of the document is validated with a JSON pointer, and
// the comparison methods of `g4motion compare` run on each example with their metrics (the
// optimum least, the energies those of the motions); the extension beyond the paper (example 1 with
// zero end accelerations) meets its constraints by the exact kinematics.
#include "g4motion/experiments/reproduction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/experiments/report.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion::experiments {
namespace {

using io::Json;

std::string source_dir() {
  if (const char* dir = std::getenv("G4MOTION_SOURCE_DIR")) return dir;
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

const Json& examples_doc() {
  static const Json doc =
      io::parse_spec_text(io::read_text_file(source_dir() + "/papers/mullineux2018/examples.json"));
  return doc;
}

const ReproductionResult& reproduction() {
  static const ReproductionResult r = reproduce_examples(examples_doc(), "examples.json");
  return r;
}

double vdiff(const Json& a, const Json& b) {
  double worst = 0;
  for (std::size_t k = 0; k < 3; ++k)
    worst = std::max(worst, std::abs(a[k].get<double>() - b[k].get<double>()));
  return worst;
}

// The pointer of the io::InputError that `f` throws ("<none>" when it does not throw one).
std::string error_pointer(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.pointer();
  }
  return "<none>";
}

std::string reproduce_error(const Json& doc) {
  return error_pointer([&] { reproduce_examples(doc, "x.json"); });
}

TEST(Reproduction, PrintedControlPosesAreRoundingsOfTheComputedOnes) {
  const Json& ex = reproduction().results["examples"];
  for (const char* name : {"example1", "example3"}) {
    const Json& c = ex[name]["control_poses"];
    const Json& p = examples_doc()["examples"][name]["printed_control_poses"];  // the document's
    ASSERT_EQ(c.size(), p.size()) << name;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t k = 0; k < 8; ++k)
        EXPECT_LE(std::abs(c[i][k].get<double>() - p[i][k].get<double>()), 0.0005 + 1e-9)
            << name << " S" << i << " coefficient " << k;
    EXPECT_LE(ex[name]["worst_control_pose_difference"].get<double>(), 0.0005 + 1e-9) << name;
    EXPECT_GT(ex[name]["worst_control_pose_difference"].get<double>(), 1e-5)
        << name;  // the print is rounded
  }
  EXPECT_TRUE(ex["example2"]["printed_control_poses"].is_null());
  ASSERT_EQ(ex["example2"]["control_poses"].size(), 5u);
  // Example 2's unprinted poses: the Bézier motion on them passes through the mid pose at t = 1/2.
  std::vector<Pose<double>> cp;
  for (const Json& p : ex["example2"]["control_poses"]) {
    Pose<double> s;
    for (int k = 0; k < 8; ++k) s[k] = p[static_cast<std::size_t>(k)].get<double>();
    cp.push_back(s);
  }
  const Vector3<double> mid =
      BezierMotion<double>(cp).evaluate(0.5).transform_point(Vector3<double>::Zero());
  EXPECT_LT((mid - Vector3<double>(12, 4, 0)).norm(), 1e-9);
}

TEST(Reproduction, ExactPropertiesMeetTheConstraintsFiniteDifferencesDoNot) {
  for (const auto& [name, e] : reproduction().results["examples"].items()) {
    for (const char* end : {"t0", "t1"}) {
      const Json& x = e["derived"]["exact"][end];
      const Json& c = e["constraints"][end];
      for (const char* q : {"r", "a", "v", "Omega"})
        EXPECT_LE(vdiff(x[q], c[q]), 1e-9) << name << end << q;
      EXPECT_LE(std::abs(x["gamma"].get<double>() - c["gamma"].get<double>()), 1e-9) << name << end;
    }
    EXPECT_LE(e["worst_exact_vs_printed_table"].get<double>(), 5e-6 + 1e-9) << name;
    const Json& d = e["deviations_from_constraints"];
    const double fb = d["forward_backward"]["worst_v_Omega"].get<double>();
    const double tp = d["three_point"]["worst_v_Omega"].get<double>();
    const double c = d["central"]["worst_v_Omega"].get<double>();
    EXPECT_GT(fb, 1e-3) << name;
    EXPECT_GT(fb, tp) << name;
    EXPECT_GT(fb, c) << name;
    EXPECT_GT(c, d["exact"]["worst_v_Omega"].get<double>()) << name;
    // The figures conventions.md reports, which the document carries, agree to 10%.
    for (const auto& [scheme, v] : examples_doc()["examples"][name]["errata_fd_deviations"].items())
      EXPECT_NEAR(d[scheme]["worst_v_Omega"].get<double>(), v.get<double>(), 0.1 * v.get<double>())
          << name << " " << scheme;
    const Json& cmp = e["comparison"];
    EXPECT_LE(cmp["bezier"]["worst_end_error"].get<double>(), 1e-9) << name;
    EXPECT_GT(cmp["matrix"]["worst_end_error"].get<double>(), 1e-6) << name;
    EXPECT_LE(cmp["matrix"]["derivative_check_vs_central_fd"].get<double>(), 1e-5) << name;
  }
  EXPECT_NE(reproduction().report.find("**Our measurements agree**"), std::string::npos);
}

TEST(Reproduction, EveryComparisonMethodRunsAndTheOptimumHasTheLeastEnergy) {
  for (const auto& [name, e] : reproduction().results["examples"].items()) {
    const Json& methods = e["methods"];
    ASSERT_EQ(methods.size(), method_registry().size()) << name;
    for (const Method& entry : method_registry()) {
      ASSERT_TRUE(methods.contains(entry.name)) << name << " " << entry.name;
      EXPECT_EQ(methods[entry.name]["status"], "ok") << name << " " << entry.name;
      EXPECT_FALSE(methods[entry.name].contains("construct_us")) << "timings vary between runs";
    }
    const Method* optimum = method_with(MethodRole::reference_optimum);
    ASSERT_NE(optimum, nullptr);
    const Json& opt = methods[optimum->name];
    const double e_opt = opt["energy_acc"].get<double>();
    const double err = opt["energy_error"].get<double>();
    EXPECT_DOUBLE_EQ(opt["energy_ratio"].get<double>(), 1.0) << name;
    EXPECT_LE(err, 1e-4 * e_opt) << name;
    for (const auto& [method, m] : methods.items()) {
      EXPECT_DOUBLE_EQ(m["energy_ratio"].get<double>(),
                       m["energy_acc"].get<double>() / e_opt) << name << " " << method;
      // Every method that claims to meet the constraints does (the others — the slerp on the
      // Bézier control poses, the paper's own comparison — miss the end velocities).
      const bool claims = find_method(method).claims(MethodProperty::meets_constraints);
      EXPECT_EQ(m["meets_constraints"].get<bool>(), claims) << name << " " << method;
      if (!claims) {
        EXPECT_GT(m["residual_velocity"].get<double>(), 1e-3) << name;
      }
      // Nothing that meets the constraints has less energy than the optimum beyond its
      // discretisation error.
      if (claims) {
        EXPECT_GE(m["energy_acc"].get<double>(), e_opt - 2 * err) << name << " " << method;
      }
      EXPECT_LE(m["world_frame_defect"].get<double>(), 1e-9) << name << " " << method;
    }
    // The path reference is the paper's motion, the motion of the reproduction: its row is that
    // motion's (independent of the compare path: the energy by metrics.hpp's default quadrature
    // on the solved control poses).
    const Json& bz = methods[method_with(MethodRole::path_reference)->name];
    std::vector<Pose<double>> poses;
    for (const Json& p : e["control_poses"]) {
      Pose<double> q;
      for (int k = 0; k < 8; ++k) q[k] = p[static_cast<std::size_t>(k)].get<double>();
      poses.push_back(q);
    }
    const BezierMotion<double> bez(poses, e["domain"][0].get<double>(), e["domain"][1].get<double>());
    const io::SolveSpec spec = io::parse_spec(example_solve_spec(examples_doc()["examples"][name]));
    const Body body = io::body_or_default(spec);
    EXPECT_NEAR(bz["energy_acc"].get<double>(), covariant_acceleration_energy(bez, body),
                1e-7 * bz["energy_acc"].get<double>()) << name;
    EXPECT_NEAR(bz["path_length"].get<double>(), e["comparison"]["bezier"]["path_length"].get<double>(),
                1e-3 * bz["path_length"].get<double>()) << name;
    EXPECT_EQ(bz["path_deviation"].get<double>(), 0.0) << name;
    EXPECT_NEAR(e["body"]["mass"].get<double>(), body.mass, 0.0) << name;
    // The figures get the paths of the methods the paper compares with.
    for (const Method& m : method_registry()) {
      if (!m.has(MethodRole::paper_comparison)) continue;
      EXPECT_EQ(e["samples"][m.name]["reference"].size(),
                e["samples"]["bezier"]["reference"].size())
          << name << " " << m.name;
    }
  }
  // Example 1's block is the document's (sides 1, 2, 3, mass 1): I = m/12 (b² + c², a² + c², a² + b²).
  const Json& inertia = reproduction().results["examples"]["example1"]["body"]["inertia"];
  EXPECT_NEAR(inertia[0][0].get<double>(), 13.0 / 12.0, 1e-15);
  EXPECT_NEAR(inertia[2][2].get<double>(), 5.0 / 12.0, 1e-15);
  EXPECT_NE(reproduction().report.find("### Every comparison method"), std::string::npos);
}

std::vector<Pose<double>> poses_of(const Json& a) {
  std::vector<Pose<double>> out;
  for (const Json& p : a) {
    Pose<double> q;
    for (int k = 0; k < 8; ++k) q[k] = p[static_cast<std::size_t>(k)].get<double>();
    out.push_back(q);
  }
  return out;
}
Vector3<double> v3_of(const Json& a) {
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

// The extension beyond the paper: example 1 with zero end accelerations. Its motion (rebuilt from
// results.json's control poses) meets example 1's poses and velocities and has a = α = 0 at both
// ends by its exact kinematics, at the degree minimal_bezier_degree gives for those constraints;
// the paper's own motion has clearly non-zero end accelerations (so the section shows a change);
// the recorded samples, slopes and peaks are those of the two motions.
TEST(Reproduction, ZeroEndAccelerationExtensionMeetsEveryConstraintAndChangesTheEnds) {
  const Json& results = reproduction().results;
  ASSERT_TRUE(results["extensions"].contains("zero_end_accelerations"));
  const Json& x = results["extensions"]["zero_end_accelerations"];
  EXPECT_EQ(x["example"], "example1");
  EXPECT_EQ(x["figure"], "example1_accelerations.png");
  const Json& ex1 = results["examples"]["example1"];
  const io::SolveSpec spec =
      io::parse_spec(example_solve_spec(examples_doc()["examples"]["example1"]));
  ASSERT_EQ(spec.poses.size(), 2u);
  const Vector3<double> ref = spec.reference_point;
  const double t0 = ex1["domain"][0].get<double>(), t1 = ex1["domain"][1].get<double>();

  // The original is the example's motion; the new one has the default degree for the
  // constraints with zero accelerations added (counted: 1 + 2 twists + 2 accelerations = 5).
  EXPECT_EQ(x["original"]["control_poses"], ex1["control_poses"]);
  EXPECT_EQ(x["original"]["degree"], ex1["degree"]);
  std::vector<fitting::PoseConstraint> zero = spec.poses;
  for (fitting::PoseConstraint& c : zero) c.rate = fitting::TwistRate{};
  const int degree = fitting::minimal_bezier_degree(zero);
  EXPECT_GE(degree, 5);
  EXPECT_EQ(x["zero_end_accelerations"]["degree"].get<int>(), degree);
  const BezierMotion<double> orig(poses_of(ex1["control_poses"]), t0, t1);
  const BezierMotion<double> smooth(poses_of(x["zero_end_accelerations"]["control_poses"]), t0, t1);
  ASSERT_EQ(static_cast<int>(smooth.control_poses().size()), degree + 1);

  // The original motion's end accelerations: non-zero, and what results.json records.
  double orig_a = 0, orig_alpha = 0;
  for (int i = 0; i < 2; ++i) {
    const char* end = i == 0 ? "t0" : "t1";
    const Kinematics<double> k = kinematics(orig, i == 0 ? t0 : t1, ref);
    const Json& rec = x["original"]["end_accelerations"][end];
    EXPECT_LE((v3_of(rec["acceleration"]) - k.acceleration).norm(), 1e-12 * k.acceleration.norm());
    EXPECT_LE((v3_of(rec["angular_acceleration"]) - k.angular_acceleration_world).norm(),
              1e-12 * k.angular_acceleration_world.norm());
    EXPECT_GT(k.acceleration.norm(), 1.0) << end;
    EXPECT_GT(k.angular_acceleration_world.norm(), 1.0) << end;
    orig_a = std::max(orig_a, k.acceleration.norm());
    orig_alpha = std::max(orig_alpha, k.angular_acceleration_world.norm());
  }
  EXPECT_DOUBLE_EQ(x["worst_end_acceleration"]["original"]["acceleration"].get<double>(), orig_a);

  // The new motion meets the poses and velocities and has zero end accelerations (1e-9 relative:
  // to the pose's scale, the velocities, and the original motion's end accelerations).
  for (int i = 0; i < 2; ++i) {
    const fitting::PoseConstraint& c = spec.poses[static_cast<std::size_t>(i)];
    ASSERT_TRUE(c.twist.has_value());
    const Kinematics<double> k = kinematics(smooth, c.t, ref);
    const Vector3<double> r = c.pose.transform_point(ref);
    EXPECT_LE((k.position - r).norm(), 1e-9 * (1 + r.norm())) << i;
    EXPECT_LE(rotation_angle_between_poses(k.pose, c.pose), 1e-9) << i;
    EXPECT_LE((k.velocity - c.twist->velocity).norm(), 1e-9 * c.twist->velocity.norm()) << i;
    EXPECT_LE((k.angular_velocity_world - c.twist->angular_velocity).norm(),
              1e-9 * c.twist->angular_velocity.norm()) << i;
    EXPECT_LE(k.acceleration.norm(), 1e-9 * orig_a) << i;
    EXPECT_LE(k.angular_acceleration_world.norm(), 1e-9 * orig_alpha) << i;
    // Hence the speed profiles start and stop flat (the recorded slopes).
    const Json& slope = x["zero_end_accelerations"]["end_slopes"][i == 0 ? "t0" : "t1"];
    EXPECT_LE(std::abs(slope["speed"].get<double>()), 1e-9 * orig_a) << i;
    EXPECT_LE(std::abs(slope["angular_speed"].get<double>()), 1e-9 * orig_alpha) << i;
  }
  EXPECT_LE(x["worst_end_acceleration"]["zero_end_accelerations"]["acceleration"].get<double>(),
            1e-9 * orig_a);
  EXPECT_LE(x["zero_end_accelerations"]["residuals"]["acceleration"].get<double>(), 1e-9 * orig_a);

  // The samples: 101 parameters, |v| and |Ω| of each motion there, the same end values for both
  // (the end velocities are kept), and peaks no lower than any sample.
  ASSERT_EQ(x["t"].size(), 101u);
  for (const auto& [key, motion] :
       {std::pair<const char*, const BezierMotion<double>*>{"original", &orig},
        std::pair<const char*, const BezierMotion<double>*>{"zero_end_accelerations", &smooth}}) {
    const Json& m = x[key];
    ASSERT_EQ(m["speed"].size(), 101u) << key;
    ASSERT_EQ(m["angular_speed"].size(), 101u) << key;
    double vmax = 0, wmax = 0;
    for (std::size_t i = 0; i < 101; ++i) {
      const double t = x["t"][i].get<double>();
      EXPECT_NEAR(t, t0 + (t1 - t0) * static_cast<double>(i) / 100, 1e-15);
      const Kinematics<double> k = kinematics(*motion, t, ref);
      const double v = m["speed"][i].get<double>(), w = m["angular_speed"][i].get<double>();
      EXPECT_NEAR(v, k.velocity.norm(), 1e-12 * (1 + v)) << key << " " << i;
      EXPECT_NEAR(w, k.angular_velocity_world.norm(), 1e-12 * (1 + w)) << key << " " << i;
      vmax = std::max(vmax, v);
      wmax = std::max(wmax, w);
    }
    EXPECT_NEAR(m["speed"][0].get<double>(), std::sqrt(3.0), 1e-9) << key;
    EXPECT_NEAR(m["speed"][100].get<double>(), std::sqrt(35.0), 1e-9) << key;
    EXPECT_NEAR(m["angular_speed"][0].get<double>(), std::sqrt(14.0), 1e-9) << key;
    EXPECT_NEAR(m["angular_speed"][100].get<double>(), std::sqrt(6.0), 1e-9) << key;
    const Json& pv = m["peak_speed"];
    const Json& pw = m["peak_angular_speed"];
    EXPECT_GE(pv["value"].get<double>(), vmax - 1e-12) << key;
    EXPECT_GE(pw["value"].get<double>(), wmax - 1e-12) << key;
    EXPECT_NEAR(pv["value"].get<double>(),
                kinematics(*motion, pv["t"].get<double>(), ref).velocity.norm(), 1e-12 * vmax);
    EXPECT_NEAR(pw["value"].get<double>(),
                kinematics(*motion, pw["t"].get<double>(), ref).angular_velocity_world.norm(),
                1e-12 * wmax);
  }
  // The two motions differ (the accelerations changed the interior, not only the ends).
  double biggest_change = 0;
  for (std::size_t i = 0; i < 101; ++i)
    biggest_change = std::max(biggest_change,
                              std::abs(x["original"]["speed"][i].get<double>() -
                                       x["zero_end_accelerations"]["speed"][i].get<double>()));
  EXPECT_GT(biggest_change, 0.1);

  // The report's section, marked as an extension, with its figure.
  const std::string& report = reproduction().report;
  EXPECT_NE(report.find("## Extension beyond the paper: example1 with zero end accelerations"),
            std::string::npos);
  EXPECT_NE(report.find("This section is not a reproduction"), std::string::npos);
  EXPECT_NE(report.find("(figures/example1_accelerations.png)"), std::string::npos);
  EXPECT_NE(report.find("| degree | 3 | " + std::to_string(degree) + " |"), std::string::npos);
}

TEST(Reproduction, TheFiguresScriptsAreFoundFromAnyWorkingDirectory) {
  // Without G4MOTION_SOURCE_DIR and from a directory that has no scripts/, the scripts are found
  // (here: in the source tree the library was built from).
  const char* saved = std::getenv("G4MOTION_SOURCE_DIR");
  const std::string saved_value = saved ? saved : "";
  ::unsetenv("G4MOTION_SOURCE_DIR");
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::filesystem::path elsewhere = std::filesystem::temp_directory_path();
  std::filesystem::current_path(elsewhere);
  const std::string figures = default_figures_script();
  const std::string compare_figures = default_compare_figures_script();
  std::filesystem::current_path(cwd);
  if (saved) ::setenv("G4MOTION_SOURCE_DIR", saved_value.c_str(), 1);
  EXPECT_TRUE(std::filesystem::is_regular_file(figures)) << figures;
  EXPECT_TRUE(std::filesystem::is_regular_file(compare_figures)) << compare_figures;
  EXPECT_EQ(std::filesystem::path(figures).filename(), "figures.py");
  EXPECT_EQ(std::filesystem::path(compare_figures).filename(), "compare_figures.py");
  // The variable, when set, decides (even if it names a tree without the script).
  ::setenv("G4MOTION_SOURCE_DIR", "/nonexistent", 1);
  EXPECT_EQ(find_script("figures.py"), "/nonexistent/scripts/figures.py");
  if (saved) {
    ::setenv("G4MOTION_SOURCE_DIR", saved_value.c_str(), 1);
  } else {
    ::unsetenv("G4MOTION_SOURCE_DIR");
  }
}

TEST(Reproduction, AUsersExampleGetsNoClaimAboutThePaperAndItsOwnAngleUnit) {
  // Example 1 as a user would write it: angles in degrees, nothing printed to compare with, no
  // notes. The motion is the same; the report shows γ in degrees and says nothing that holds only
  // for the paper's examples.
  const Json& ex1 = examples_doc()["examples"]["example1"];
  Json mine = example_solve_spec(ex1);
  mine["angle_unit"] = "deg";
  constexpr double kPi = 3.14159265358979323846;
  for (Json& p : mine["poses"]) {
    p["angle"] = p["angle"].get<double>() * 180 / kPi;  // every angular quantity in degrees
    if (p.contains("angular_velocity"))
      for (Json& w : p["angular_velocity"]) w = w.get<double>() * 180 / kPi;
  }
  const Json doc = {{"examples", {{"mine", mine}}}};
  const ReproductionResult r = reproduce_examples(doc, "mine.json");
  const Json& e = r.results["examples"]["mine"];
  EXPECT_EQ(e["angle_unit"], "deg");
  EXPECT_TRUE(e["worst_control_pose_difference"].is_null());
  const Json& ours = reproduction().results["examples"]["example1"]["control_poses"];
  for (std::size_t i = 0; i < ours.size(); ++i)
    for (std::size_t k = 0; k < 8; ++k)
      EXPECT_NEAR(e["control_poses"][i][k].get<double>(), ours[i][k].get<double>(), 1e-12);
  // γ1 = π√14/6 rad = 30√14 degrees = 112.24972°.
  EXPECT_NE(r.report.find("| t1 | γ (deg) | 112.24972 | 112.24972 |"), std::string::npos) << r.report;
  EXPECT_NE(r.report.find("| γ (deg) | v | Ω |"), std::string::npos);
  EXPECT_EQ(r.report.find("The paper does not print"), std::string::npos);
  EXPECT_EQ(r.report.find("printed tables agree"), std::string::npos);
  EXPECT_NE(r.report.find("gives no printed control poses"), std::string::npos);
  EXPECT_EQ(r.report.find("Section 6 says"), std::string::npos);
  EXPECT_EQ(r.report.find("visually"), std::string::npos);
  // The extension is about the paper's example 1, which this document does not have.
  EXPECT_TRUE(r.results["extensions"].empty());
  EXPECT_EQ(r.report.find("Extension beyond the paper"), std::string::npos);
}

TEST(Reproduction, TheReadySpecsAreTheExamplesSolveSpecs) {
  // papers/mullineux2018/specs/NAME.json are ready `g4motion solve` inputs: exactly the solve spec
  // of each example (so they cannot drift from examples.json), and they solve to its control poses.
  for (const auto& [name, e] : examples_doc()["examples"].items()) {
    const Json ready = io::parse_spec_text(
        io::read_text_file(source_dir() + "/papers/mullineux2018/specs/" + name + ".json"));
    EXPECT_EQ(ready, example_solve_spec(e)) << name;
    const io::MotionFile file = app::solve(io::parse_spec(ready));
    const Json& cp = reproduction().results["examples"][name]["control_poses"];
    ASSERT_EQ(file.control_poses.size(), cp.size()) << name;
    for (std::size_t i = 0; i < cp.size(); ++i)
      for (int k = 0; k < 8; ++k)
        EXPECT_EQ(file.control_poses[i][k], cp[i][static_cast<std::size_t>(k)].get<double>())
            << name << " " << i << " " << k;
  }
}

TEST(Reproduction, VariantIsAnExtraSolveComparedWithThePrintedPoses) {
  const Json& n = reproduction().results["examples"]["example1"]["notes"]["text_rounded_end_pose"];
  EXPECT_EQ(n["angle"], Json(1.959));
  EXPECT_EQ(n["axis"], Json::parse("[0.267, 0.535, 0.802]"));
  // Independently: solve the spec with pose 1's axis and angle replaced.
  Json spec = example_solve_spec(examples_doc()["examples"]["example1"]);
  spec["poses"][1]["axis"] = Json::parse("[0.267, 0.535, 0.802]");
  spec["poses"][1]["angle"] = 1.959;
  const io::MotionFile f = app::solve(io::parse_spec(spec));
  const Json& printed = examples_doc()["examples"]["example1"]["printed_control_poses"];
  double worst = 0;
  for (std::size_t i = 0; i < f.control_poses.size(); ++i)
    for (int k = 0; k < 8; ++k)
      worst = std::max(worst, std::abs(printed[i][static_cast<std::size_t>(k)].get<double>() -
                                       f.control_poses[i][k]));
  EXPECT_EQ(n["worst_control_pose_difference"].get<double>(), worst);
  EXPECT_GT(worst, 0.0005);  // the rounded end pose does not give the printed poses
}

TEST(Reproduction, TheSolveSpecLeavesOutTheNonSolveKeys) {
  const Json spec = example_solve_spec(examples_doc()["examples"]["example1"]);
  for (const char* k :
       {"printed_control_poses", "printed_table", "source", "variants", "errata_fd_deviations"})
    EXPECT_FALSE(spec.contains(k)) << k;
  EXPECT_EQ(spec["motion"], "bezier");
  EXPECT_EQ(spec["poses"], examples_doc()["examples"]["example1"]["poses"]);
  EXPECT_NO_THROW(io::parse_spec(spec));
}

TEST(Reproduction, NoExampleIsSpecialByName) {
  Json doc = examples_doc();
  doc["examples"]["first"] = doc["examples"]["example1"];
  doc["examples"].erase("example1");
  for (Json& note : doc["report_notes"]) {
    std::string s = note.get<std::string>();
    for (std::size_t at; (at = s.find("/examples/example1/")) != std::string::npos;)
      s.replace(at, 19, "/examples/first/");
    note = s;
  }
  const ReproductionResult r = reproduce_examples(doc, "examples.json");
  EXPECT_EQ(r.results["examples"]["first"], reproduction().results["examples"]["example1"]);
  EXPECT_EQ(r.results["examples"]["example3"], reproduction().results["examples"]["example3"]);
  // The report says the same about it: the variant's note and the errata comparison.
  const std::string note =
      "miss the printed ones by up to " +
      substitute_placeholders(
          "{/examples/example1/notes/text_rounded_end_pose/worst_control_pose_difference:.6f}",
          reproduction().results, "");
  EXPECT_NE(r.report.find(note), std::string::npos) << note;
  EXPECT_NE(r.report.find("| first | 3.80e-02 |"), std::string::npos);
  EXPECT_NE(r.report.find("**Our measurements agree**"), std::string::npos);
}

TEST(Reproduction, ReportNotesAreNumberedDataAndTheErrataAreCompared) {
  const std::string& report = reproduction().report;
  EXPECT_NE(report.find("\n2. **Example 2's control poses are not printed**"), std::string::npos);
  EXPECT_NE(report.find("\n4. **Example 1's end pose is reconstructed.**"), std::string::npos);
  EXPECT_NE(report.find("with the reconstruction they agree to 0.000490."), std::string::npos);

  Json doc = examples_doc();
  doc.erase("report_notes");
  doc.erase("errata_fd_note");
  doc["examples"]["example2"]["errata_fd_deviations"]["central"] = 3.8e-3;  // 10× what is measured
  const ReproductionResult r = reproduce_examples(doc, "examples.json");
  EXPECT_EQ(r.results, reproduction().results);  // the report data changes the report only
  EXPECT_EQ(r.report.find("\n2. "), std::string::npos);
  EXPECT_EQ(r.report.find("The project's conventions (papers/mullineux2018/conventions.md"), std::string::npos);
  EXPECT_NE(r.report.find("**Our measurements do not all agree**"), std::string::npos);
  for (const char* name : {"example1", "example2", "example3"})
    doc["examples"][name].erase("errata_fd_deviations");
  const std::string plain = reproduce_examples(doc, "examples.json").report;
  EXPECT_EQ(plain.find("Our measurements"), std::string::npos);
}

TEST(Reproduction, PlaceholderSubstitution) {
  const Json v =
      Json::parse(R"({"a": {"x": 0.00012345, "n": 4, "s": "text", "v": [1.5, -0.0], "o": {}},
                                 "k~/": 2.5})");
  EXPECT_EQ(substitute_placeholders("x = {/a/x:.2e}, n = {/a/n}, s = {/a/s}.", v, "/t"),
            "x = 1.23e-04, n = 4, s = text.");
  EXPECT_EQ(substitute_placeholders("{/a/v/0:.3f} {/a/v/1:.1f} {/a/v/0} {/k~0~1:g}", v, "/t"),
            "1.500 0.0 1.5 2.5");
  EXPECT_EQ(substitute_placeholders("{{literal}} {/a/n:03d}", v, "/t"), "{literal} 004");
  EXPECT_EQ(substitute_placeholders("no placeholders", v, "/t"), "no placeholders");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("{/a/missing}", v, "/t/1"); }), "/t/1");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("{/a/x", v, "/t"); }), "/t");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("a } b", v, "/t"); }), "/t");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("{a/x}", v, "/t"); }), "/t");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("{/a/o}", v, "/t"); }), "/t");
  EXPECT_EQ(error_pointer([&] { substitute_placeholders("{/a/x:.2q}", v, "/t"); }), "/t");
}

TEST(Reproduction, InvalidNewKeysAreInputErrorsAtTheirPointer) {
  const Json good = examples_doc();
  auto with = [&](const std::function<void(Json&)>& edit) {
    Json d = good;
    edit(d);
    return d;
  };
  const std::string e1 = "/examples/example1";
  EXPECT_EQ(reproduce_error(with([](Json& d) { d["examples"]["example1"]["variants"] = 3; })),
            e1 + "/variants");
  EXPECT_EQ(
      reproduce_error(with([](Json& d) { d["examples"]["example1"]["variants"][0]["pose"] = 2; })),
      e1 + "/variants/0/pose");
  EXPECT_EQ(reproduce_error(
                with([](Json& d) { d["examples"]["example1"]["variants"][0]["pose"] = 0.5; })),
            e1 + "/variants/0/pose");
  EXPECT_EQ(
      reproduce_error(with([](Json& d) { d["examples"]["example1"]["variants"][0]["bogus"] = 1; })),
      e1 + "/variants/0/bogus");
  EXPECT_EQ(reproduce_error(
                with([](Json& d) { d["examples"]["example1"]["variants"][0].erase("name"); })),
            e1 + "/variants/0/name");
  EXPECT_EQ(reproduce_error(with([](Json& d) {
              d["examples"]["example1"]["variants"][0]["name"] =
                  "interior_positions_from_printed_poses";
            })),
            e1 + "/variants/0/name");
  EXPECT_EQ(reproduce_error(with([](Json& d) {
              d["examples"]["example1"]["variants"][0]["axis"] = {1, 2};
            })),
            e1 + "/variants/0/axis");
  EXPECT_EQ(reproduce_error(
                with([](Json& d) { d["examples"]["example1"]["variants"][0]["angle"] = "x"; })),
            e1 + "/variants/0/angle");
  EXPECT_EQ(reproduce_error(with([](Json& d) {
              d["examples"]["example2"]["variants"] = d["examples"]["example1"]["variants"];
            })),
            "/examples/example2/variants");  // example 2 has no printed poses to compare with
  EXPECT_EQ(reproduce_error(with([](Json& d) {
              d["examples"]["example3"]["errata_fd_deviations"]["central"] = -1;
            })),
            "/examples/example3/errata_fd_deviations/central");
  EXPECT_EQ(reproduce_error(with(
                [](Json& d) { d["examples"]["example3"]["errata_fd_deviations"]["bogus"] = 1; })),
            "/examples/example3/errata_fd_deviations/bogus");
  EXPECT_EQ(reproduce_error(
                with([](Json& d) { d["examples"]["example3"]["errata_fd_deviations"] = {1}; })),
            "/examples/example3/errata_fd_deviations");
  EXPECT_EQ(reproduce_error(with([](Json& d) { d["report_notes"] = "text"; })), "/report_notes");
  EXPECT_EQ(reproduce_error(with([](Json& d) { d["report_notes"][1] = 7; })), "/report_notes/1");
  EXPECT_EQ(
      reproduce_error(with([](Json& d) { d["report_notes"][2] = "{/examples/example9/degree}"; })),
      "/report_notes/2");
  EXPECT_EQ(reproduce_error(with([](Json& d) { d["errata_fd_note"] = Json::array(); })),
            "/errata_fd_note");
  // The existing keys keep their pointers.
  EXPECT_EQ(reproduce_error(with(
                [](Json& d) { d["examples"]["example1"]["printed_control_poses"][2][5] = "x"; })),
            e1 + "/printed_control_poses/2/5");
  EXPECT_EQ(reproduce_error(with([](Json& d) {
              d["examples"]["example3"]["poses"][0]["velocity"] = {1, 2};
            })),
            "/examples/example3/poses/0/velocity");
  EXPECT_EQ(reproduce_error(Json::parse(R"({"examples": {}})")), "/examples");
  EXPECT_EQ(reproduce_error(Json::array()), "");
}

}  // namespace
}  // namespace g4motion::experiments
