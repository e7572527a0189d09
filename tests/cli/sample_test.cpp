// g4motion sample and the motion file: values against the library and hand
// computations, --n spacing, --point, --csv written whole, every malformed field and argument
// exiting 2 with its name, the degenerate-norm error naming t.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"
#include "g4motion/motion/motion.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using g4motion::Pose;
using V = g4motion::Vector3<double>;

using Result = g4motion::cli::test::CommandResult;

Result sample(const std::vector<std::string>& args) {
  return g4motion::cli::test::run_command(g4motion::cli::run_sample, args);
}

json pose_json(const Pose<double>& p) {
  json a = json::array();
  for (int i = 0; i < 8; ++i) a.push_back(p[i]);
  return a;
}

class SampleCommand : public g4motion::cli::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // A quadratic Bézier motion on [2, 4]: identity, a translation by (2,0,0), a rotation of 1 rad
    // about z.
    s0_ = Pose<double>();
    s1_ = Pose<double>::translation(V(2, 0, 0));
    s2_ = Pose<double>::rotation(V(0, 0, 1), 1.0);
    bezier_ = {{"motion", "bezier"},
               {"degree", 2},
               {"control_poses", {pose_json(s0_), pose_json(s1_), pose_json(s2_)}},
               {"domain", {2.0, 4.0}}};
  }
  std::string write(const json& j, const std::string& name = "motion.json") {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << j.dump();
    return p;
  }
  Pose<double> s0_, s1_, s2_;
  json bezier_;
};

TEST_F(SampleCommand, JsonValuesMatchHandComputationAndLibrary) {
  const std::string f = write(bezier_);
  const Result r = sample({f, "--t", "2,3,4", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json a = json::parse(r.out);
  ASSERT_EQ(a.size(), 3u);
  // t = 3 is u = ½: S = ¼ s0 + ½ s1 + ¼ s2 (hand value: scalar ¾ + ¼cos½, εe01 = ½, e12 = ¼ sin½).
  const json& mid = a[1];
  EXPECT_EQ(mid["t"], 3.0);
  EXPECT_NEAR(mid["pose"][0].get<double>(), 0.75 + 0.25 * std::cos(0.5), 1e-15);
  EXPECT_NEAR(mid["pose"][1].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(mid["pose"][4].get<double>(), 0.25 * std::sin(0.5), 1e-15);
  for (const char* key : {"t", "pose", "position", "velocity", "axis", "angle", "angular_velocity", "acceleration",
                          "angular_acceleration"})
    EXPECT_TRUE(mid.contains(key)) << key;
  EXPECT_EQ(mid.size(), 10u);
  const g4motion::BezierMotion<double> m({s0_, s1_, s2_}, 2.0, 4.0);
  const auto k = g4motion::kinematics(m, 3.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mid["position"][i].get<double>(), k.position[i], 1e-14);
    EXPECT_NEAR(mid["velocity"][i].get<double>(), k.velocity[i], 1e-14);
    EXPECT_NEAR(mid["angular_velocity"][i].get<double>(), k.angular_velocity_world[i], 1e-14);
    EXPECT_NEAR(mid["axis"][i].get<double>(), k.axis_angle.axis[i], 1e-14);
    EXPECT_NEAR(mid["acceleration"][i].get<double>(), k.acceleration[i], 1e-14);
    EXPECT_NEAR(mid["angular_acceleration"][i].get<double>(), k.angular_acceleration_world[i], 1e-14);
  }
  // Ends: t = 2 is the identity (axis undefined, angle 0), t = 4 a rotation of 1 rad about z.
  EXPECT_EQ(a[0]["angle"], 0.0);
  EXPECT_EQ(a[0]["axis_defined"], false);
  EXPECT_NEAR(a[2]["angle"].get<double>(), 1.0, 1e-15);
  EXPECT_NEAR(a[2]["axis"][2].get<double>(), 1.0, 1e-15);
  // Velocity at t = 2 of the origin: dS/dt = (s1 − s0)·2/(t1 − t0) → v = (2, 0, 0).
  EXPECT_NEAR(a[0]["velocity"][0].get<double>(), 2.0, 1e-14);
}

TEST_F(SampleCommand, EquallySpacedPointAndTextOutput) {
  const std::string f = write(bezier_);
  const Result r = sample({f, "--n", "5", "--point=1,0,0", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json a = json::parse(r.out);
  ASSERT_EQ(a.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(a[i]["t"].get<double>(), 2.0 + 0.5 * i);
  // At t = 4 the point (1,0,0) has been rotated 1 rad about z.
  EXPECT_NEAR(a[4]["position"][0].get<double>(), std::cos(1.0), 1e-14);
  EXPECT_NEAR(a[4]["position"][1].get<double>(), std::sin(1.0), 1e-14);
  const Result text = sample({f, "--n", "1"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("t = 2"), std::string::npos);
  EXPECT_NE(text.out.find("angular_velocity"), std::string::npos);
  // The reference point of the file is used when --point is absent.
  json withref = bezier_;
  withref["reference_point"] = {1, 0, 0};
  const Result r2 = sample({write(withref, "ref.json"), "--t", "4", "--json"});
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NEAR(json::parse(r2.out)[0]["position"][1].get<double>(), std::sin(1.0), 1e-14);
}

TEST_F(SampleCommand, CsvIsWrittenWhole) {
  const std::string f = write(bezier_);
  const std::string csv = (dir_ / "out.csv").string();
  const Result r = sample({f, "--n", "11", "--csv", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::string line;
  int lines = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,pose_1,", 0), 0u);
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 28);
    EXPECT_EQ(line.find("nan"), std::string::npos);
  }
  EXPECT_EQ(lines, 11);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary file left: " << e.path();
  // A directory that does not exist: I/O error, status 1, nothing written.
  EXPECT_EQ(sample({f, "--n", "2", "--csv", (dir_ / "no/such/dir/x.csv").string()}).status, 1);
}

TEST_F(SampleCommand, NoOutputPrintsANegativeZero) {
  // Control poses whose zeros are negative zeros (−0 · Bernstein sums stay −0): before the outputs
  // normalized them, `sample` printed "-0" in the pose, position and axis.
  const json m = {{"motion", "bezier"},
                  {"degree", 1},
                  {"control_poses",
                   {{1, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0},
                    {1, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0}}}};
  const std::string f = write(m);
  const std::string csv = (dir_ / "negzero.csv").string();
  const Result text = sample({f, "--t", "0,0.5,1"});
  const Result js = sample({f, "--t", "0,0.5,1", "--json"});
  ASSERT_EQ(text.status, 0) << text.err;
  ASSERT_EQ(js.status, 0) << js.err;
  ASSERT_EQ(sample({f, "--t", "0,0.5,1", "--csv", csv}).status, 0);
  std::ifstream in(csv);
  const std::string csv_text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string* out : {&text.out, &js.out, &csv_text}) {
    // Every number that starts "-0" must be non-zero (−0.5 is fine, −0 and −0.0 are not).
    for (std::size_t p = out->find("-0"); p != std::string::npos; p = out->find("-0", p + 1))
      EXPECT_NE(std::strtod(out->c_str() + p, nullptr), 0.0)
          << "negative zero in output: ..." << out->substr(p > 20 ? p - 20 : 0, 40);
  }
  // The header names the pose coefficients as the paper does, and the accelerations come last.
  EXPECT_EQ(csv_text.substr(0, csv_text.find('\n') + 1),
            "t,pose_1,pose_εe01,pose_εe02,pose_εe03,pose_e12,pose_e13,pose_e23,pose_εω,"
            "position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,"
            "axis_x,axis_y,axis_z,axis_defined,angle,angular_velocity_x,angular_velocity_y,angular_velocity_z,"
            "acceleration_x,acceleration_y,acceleration_z,"
            "angular_acceleration_x,angular_acceleration_y,angular_acceleration_z\n");
}

// The CSV file `path` as its header's column names and rows of numbers.
std::pair<std::vector<std::string>, std::vector<std::vector<double>>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line, field;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, field, ',');) names.push_back(field);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    rows.emplace_back();
    for (std::istringstream r(line); std::getline(r, field, ',');) rows.back().push_back(std::strtod(field.c_str(), nullptr));
  }
  return {names, rows};
}

TEST_F(SampleCommand, AccelerationsAgreeWithCentralDifferencesOfTheVelocities) {
  // A cubic through rotations and translations, sampled at t and t ± h for the body point
  // (1, −0.5, 2): acceleration ≈ (v(t + h) − v(t − h))/2h and angular acceleration ≈
  // (Ω(t + h) − Ω(t − h))/2h. The central difference errs by h²/6·|third derivative| (≈ 1e-10
  // here with h = 1e-5, the derivatives being O(10–100)) plus rounding ε|v|/h (≈ 1e-10); the
  // tolerance 1e-6·(1 + |a|) is far above both and far below any wrong formula.
  const json cubic = {{"motion", "bezier"},
                      {"degree", 3},
                      {"control_poses",
                       {pose_json(s0_), pose_json(Pose<double>::from_position_axis_angle(V(1, 2, 0), V(1, 0, 0), 0.7)),
                        pose_json(Pose<double>::from_position_axis_angle(V(-1, 0, 3), V(0, 1, 1).normalized(), 1.9)),
                        pose_json(s2_)}},
                      {"domain", {2.0, 4.0}}};
  const std::string f = write(cubic);
  const double h = 1e-5;
  std::string ts;
  for (const double t : {2.3, 3.0, 3.7})
    ts += fmt::format("{}{},{},{}", ts.empty() ? "" : ",", t - h, t, t + h);
  const Result r = sample({f, "--t", ts, "--point", "1,-0.5,2", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json a = json::parse(r.out);
  ASSERT_EQ(a.size(), 9u);
  const auto at = [&](std::size_t i, const char* key) {
    return V(a[i][key][0].get<double>(), a[i][key][1].get<double>(), a[i][key][2].get<double>());
  };
  for (std::size_t j = 0; j < 3; ++j) {
    const std::size_t minus = 3 * j, mid = 3 * j + 1, plus = 3 * j + 2;
    const V dv = (at(plus, "velocity") - at(minus, "velocity")) / (2 * h);
    const V dw = (at(plus, "angular_velocity") - at(minus, "angular_velocity")) / (2 * h);
    const V acc = at(mid, "acceleration"), alpha = at(mid, "angular_acceleration");
    EXPECT_GT(acc.norm(), 0.1) << j;  // a real check: neither is zero here
    EXPECT_GT(alpha.norm(), 0.1) << j;
    EXPECT_LE((acc - dv).norm(), 1e-6 * (1 + acc.norm())) << j << ": " << acc.transpose() << " vs " << dv.transpose();
    EXPECT_LE((alpha - dw).norm(), 1e-6 * (1 + alpha.norm())) << j << ": " << alpha.transpose() << " vs " << dw.transpose();
  }
  // The CSV has the same numbers in the columns of the header (shortest round-trip text, so
  // exactly), and the text output two more lines.
  const std::string csv = (dir_ / "acc.csv").string();
  ASSERT_EQ(sample({f, "--t", ts, "--point", "1,-0.5,2", "--csv", csv}).status, 0);
  const auto [names, rows] = read_csv(csv);
  ASSERT_EQ(rows.size(), 9u);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<std::size_t>(it - names.begin());
  };
  for (std::size_t i = 0; i < 9; ++i) {
    ASSERT_EQ(rows[i].size(), names.size());
    for (int k = 0; k < 3; ++k) {
      const std::string axis(1, "xyz"[k]);
      EXPECT_EQ(rows[i][column("acceleration_" + axis)], a[i]["acceleration"][k].get<double>()) << i;
      EXPECT_EQ(rows[i][column("angular_acceleration_" + axis)], a[i]["angular_acceleration"][k].get<double>()) << i;
      EXPECT_EQ(rows[i][column("velocity_" + axis)], a[i]["velocity"][k].get<double>()) << i;
    }
  }
  const Result text = sample({f, "--t", "3"});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("\n  acceleration     ("), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("\n  angular_acceleration ("), std::string::npos) << text.out;
}

TEST_F(SampleCommand, BSplineAndSlerpFiles) {
  const json bs = {{"motion", "bspline"},
                   {"degree", 2},
                   {"control_poses", {pose_json(s0_), pose_json(s1_), pose_json(s2_), pose_json(s1_)}},
                   {"knots", {0, 0, 0, 0.5, 1, 1, 1}}};
  const Result r = sample({write(bs, "bs.json"), "--t", "0,0.25,1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json::parse(r.out)[2]["position"][0].get<double>(), 2.0, 1e-14);  // clamped: ends at s1
  json sl = bezier_;
  sl["motion"] = "slerp";
  const Result s = sample({write(sl, "sl.json"), "--t", "2,4", "--json"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NEAR(json::parse(s.out)[1]["angle"].get<double>(), 1.0, 1e-14);
}

TEST_F(SampleCommand, MalformedFilesExit2NamingTheField) {
  struct Case {
    const char* pointer;
    json file;
  };
  std::vector<Case> cases;
  auto with = [&](const char* key, json v) {
    json j = bezier_;
    j[key] = std::move(v);
    return j;
  };
  json no_motion = bezier_;
  no_motion.erase("motion");
  cases.push_back({"/motion", no_motion});
  cases.push_back({"/motion", with("motion", "nurbs")});
  cases.push_back({"/degree", with("degree", 2.5)});
  cases.push_back({"/degree", with("degree", 0)});
  cases.push_back({"/degree", with("degree", 40)});
  cases.push_back({"/control_poses", with("degree", 3)});
  cases.push_back({"/control_poses", with("control_poses", "x")});
  json bad_coef = bezier_;
  bad_coef["control_poses"][1][3] = "a";
  cases.push_back({"/control_poses/1/3", bad_coef});
  json short_pose = bezier_;
  short_pose["control_poses"][2] = {1, 0, 0};
  cases.push_back({"/control_poses/2", short_pose});
  cases.push_back({"/knots", with("knots", json::array({0, 1}))});
  cases.push_back({"/domain", with("domain", {1, 1})});
  cases.push_back({"/domain", with("domain", {1})});
  cases.push_back({"/reference_point/1", with("reference_point", {1, "y", 2})});
  cases.push_back({"/colour", with("colour", "red")});
  json bs = {{"motion", "bspline"},
             {"degree", 2},
             {"control_poses", {pose_json(s0_), pose_json(s1_), pose_json(s2_)}},
             {"knots", {0, 0, 0, 1, 1, 1, 2}}};
  cases.push_back({"/knots", bs});
  bs["knots"] = {0, 0, 1, 0.5, 1, 1};
  cases.push_back({"/knots/3", bs});
  json sl = with("motion", "slerp");
  sl["control_poses"][1] = {0, 1, 0, 0, 0, 0, 0, 0};
  cases.push_back({"/control_poses/1", sl});
  for (const auto& c : cases) {
    const Result r = sample({write(c.file), "--n", "3"});
    EXPECT_EQ(r.status, 2) << c.pointer << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(c.pointer) + ":"), std::string::npos) << c.pointer << " not in: " << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // A key given twice (the last one would silently win).
  {
    std::string text = bezier_.dump();
    text.insert(1, "\"degree\": 4, ");
    std::ofstream(dir_ / "duplicate.json") << text;
    const Result r = sample({(dir_ / "duplicate.json").string(), "--n", "3"});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("/degree: duplicate key"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // Not JSON at all.
  std::ofstream(dir_ / "broken.json") << "{\"motion\": ";
  EXPECT_EQ(sample({(dir_ / "broken.json").string(), "--n", "3"}).status, 2);
  // Missing file: I/O error.
  EXPECT_EQ(sample({(dir_ / "missing.json").string(), "--n", "3"}).status, 1);
}

TEST_F(SampleCommand, MalformedArgumentsExit2NamingTheArgument) {
  const std::string f = write(bezier_);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{f}, "--t and --n"},
      {{f, "--t", "2", "--n", "3"}, "--t and --n"},
      {{f, "--n", "0"}, "--n"},
      {{f, "--n", "10000001"}, "--n: must be between 1 and 10000000"},  // limits::kMaxSamples
      {{f, "--n", "3x"}, "--n"},
      {{f, "--n"}, "--n"},
      {{f, "--t", "2,abc"}, "--t (item 2)"},
      {{f, "--t", "2,,3"}, "--t (item 2)"},
      {{f, "--t", "1.5"}, "outside the domain"},
      {{f, "--t", "nan"}, "--t"},
      {{f, "--t", "2", "--point", "1,2"}, "--point"},
      {{f, "--t", "2", "--json", "--csv", "x.csv"}, "--json and --csv"},
      {{f, "--t", "2", "--frobnicate"}, "--frobnicate"},
      {{"--t", "2"}, "MOTION.json"},
      {{f, f, "--t", "2"}, "unexpected argument"},
  };
  for (const auto& [args, name] : cases) {
    const Result r = sample(args);
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << " not in: " << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_EQ(sample({"--help"}).status, 0);
}

TEST_F(SampleCommand, DegenerateWeightIsAnErrorNamingT) {
  // S and −S: the additive motion passes through 0 at t = ½.
  const Pose<double> s = Pose<double>::from_position_axis_angle(V(1, 2, 3), V(0, 1, 0), 0.8);
  const json j = {{"motion", "bezier"}, {"degree", 1}, {"control_poses", {pose_json(s), pose_json(-s)}}};
  const std::string f = write(j);
  const Result r = sample({f, "--n", "3", "--json"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("t = 0.5"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(sample({f, "--t", "0,0.25", "--json"}).status, 0);
}

}  // namespace
