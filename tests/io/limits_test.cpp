// The limits of io/limits.hpp, one test each: a value at the limit is accepted, one past it is
// refused with status 2 and a message naming the limit (the "Limits" table of docs/limits.md).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <string>

#include "g4motion/io/calc.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/json.hpp"
#include "g4motion/io/limits.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"

namespace {

using namespace g4motion::io;
using g4motion::app::solve;
namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The message of the io::Error `f` throws ("<none>" if it throws none), and that its status is 2.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), ExitStatus::invalid_input) << e.what();
    return e.what();
  }
  return "<none>";
}

// A stream of `size` spaces, produced on demand (nothing held in memory).
class Spaces : public std::streambuf {
 public:
  explicit Spaces(std::size_t size) : left_(size) {}

 protected:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const std::size_t n = std::min(left_, sizeof buf_);
    std::fill(buf_, buf_ + n, ' ');
    left_ -= n;
    setg(buf_, buf_, buf_ + n);
    return traits_type::to_int_type(buf_[0]);
  }

 private:
  std::size_t left_;
  char buf_[1 << 16];
};

TEST(Limits, InputBytes) {
  const fs::path dir =
      fs::temp_directory_path() / ("g4motion_limits_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path big = dir / "big.json";
  { std::ofstream(big) << "{}"; }
  fs::resize_file(big, limits::kMaxInputBytes + 1);  // sparse: nothing is written
  EXPECT_TRUE(contains(error_of([&] { (void)read_text_file(big.string()); }),
                       "more than the limit of 64 MiB"));
  fs::resize_file(big, limits::kMaxInputBytes);
  EXPECT_EQ(read_text_file(big.string()).size(), limits::kMaxInputBytes);
  fs::remove_all(dir);
  // A stream (standard input) stops being read at the limit.
  Spaces over(limits::kMaxInputBytes + 1), at(limits::kMaxInputBytes);
  std::istream over_in(&over), at_in(&at);
  EXPECT_TRUE(contains(error_of([&] { (void)read_stream(over_in); }), "more than the limit"));
  EXPECT_EQ(read_stream(at_in).size(), limits::kMaxInputBytes);
  // Text handed over directly (the Python module's load_motion) is measured by the parser.
  const std::string text(limits::kMaxInputBytes + 1, ' ');
  EXPECT_TRUE(contains(error_of([&] { (void)parse_json(text); }), "more than the limit of 64 MiB"));
}

TEST(Limits, PosesOfASpecAndControlPosesOfAMotionFile) {
  // The count is checked before the poses are read, so an array of nulls shows it.
  Json spec = {{"poses", Json::array()}};
  for (std::size_t i = 0; i <= limits::kMaxPoses; ++i) spec["poses"].push_back(nullptr);
  EXPECT_TRUE(contains(error_of([&] { (void)parse_spec(spec); }),
                       "/poses: 1000001 poses, more than the limit"));
  spec["poses"].erase(spec["poses"].size() - 1);
  EXPECT_TRUE(contains(error_of([&] { (void)parse_spec(spec); }), "/poses/0: expected an object"));
  Json file = {{"motion", "bspline"}, {"degree", 3}, {"control_poses", spec["poses"]}};
  EXPECT_TRUE(contains(error_of([&] { (void)parse_motion_file(file); }), "/control_poses/0"));
  file["control_poses"].push_back(nullptr);
  EXPECT_TRUE(contains(error_of([&] { (void)parse_motion_file(file); }),
                       "/control_poses: 1000001 control poses, more than the limit"));
}

TEST(Limits, Degree) {
  const auto bezier = [](int degree) {
    Json f = {{"motion", "bezier"}, {"degree", degree}, {"control_poses", Json::array()}};
    for (int i = 0; i <= degree; ++i) f["control_poses"].push_back({1, 0, 0, 0, 0, 0, 0, 0});
    return f;
  };
  EXPECT_EQ(parse_motion_file(bezier(limits::kMaxMotionDegree)).degree, 32);
  EXPECT_TRUE(
      contains(error_of([&] { (void)parse_motion_file(bezier(limits::kMaxMotionDegree + 1)); }),
               "/degree: must be between 1 and 32"));
  Json spec = {{"degree", limits::kMaxMotionDegree + 1},
               {"poses", {{{"t", 0}, {"position", {0, 0, 0}}, {"axis", {0, 0, 1}}, {"angle", 0}},
                          {{"t", 1}, {"position", {1, 0, 0}}, {"axis", {0, 0, 1}}, {"angle", 1}}}}};
  EXPECT_TRUE(
      contains(error_of([&] { (void)parse_spec(spec); }), "/degree: must be between 1 and 32"));
  spec["degree"] = limits::kMaxMotionDegree;
  EXPECT_EQ(solve(parse_spec(spec)).degree, 32);
}

TEST(Limits, KnotMultiplicity) {
  // A cubic B-spline with 8 control poses: 12 knots, the domain [knots[3], knots[8]]; a knot inside
  // it may repeat 3 times, an end knot 4 times.
  const auto file = [](std::vector<double> knots) {
    Json f = {
        {"motion", "bspline"}, {"degree", 3}, {"control_poses", Json::array()}, {"knots", knots}};
    for (int i = 0; i < 8; ++i) f["control_poses"].push_back({1, 0.1 * i, 0, 0, 0, 0, 0, 0});
    return f;
  };
  EXPECT_NO_THROW((void)parse_motion_file(file({0, 0, 0, 0, 1, 1, 1, 1.5, 2, 2, 2, 2})));
  EXPECT_TRUE(contains(error_of([&] {
                         (void)parse_motion_file(file({0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2}));
                       }),
                       "/knots: BSplineMotion: knot 4 has multiplicity 4"));
  EXPECT_TRUE(contains(error_of([&] {
                         (void)parse_motion_file(file({0, 0, 0, 0, 0, 1, 1.5, 1.7, 2, 2, 2, 2}));
                       }),
                       "/knots: BSplineMotion: knot 0 has multiplicity 5"));
}

TEST(Limits, CalcProgramLength) {
  std::string sum = "1";
  while (sum.size() + 2 <= limits::kMaxCalcProgramBytes) sum += "+1";
  EXPECT_NO_THROW((void)evaluate_calc(sum));
  sum += "+1";
  ASSERT_GT(sum.size(), limits::kMaxCalcProgramBytes);
  EXPECT_TRUE(
      contains(error_of([&] { (void)evaluate_calc(sum); }), "more than the limit of 65536 bytes"));
}

TEST(Limits, CalcProgramWork) {
  // a = (7^4096)^4 has about 46 000 bits (719 limbs): a product a·a is estimated at 719² ≈ 5.2·10⁵
  // coefficient-limb products, far under the limit of one product (4.2·10⁶) and quick (about a
  // millisecond), but 66 of them exceed the program's 8 × 4.2·10⁶.
  const auto program = [](int products) {
    std::string p = "b = 7^4096; a = b*b*b*b";
    for (int i = 0; i < products; ++i) p += "; y = a*a";
    return p;
  };
  EXPECT_NO_THROW((void)evaluate_calc(program(55)));
  const std::string message = error_of([&] { (void)evaluate_calc(program(70)); });
  EXPECT_TRUE(contains(message, "the program needs too much work")) << message;
}

TEST(Limits, CalcQuotientsBySeriesAndSumsAreCountedLikeProducts) {
  // A quotient by a non-monomial series with a 19 000-bit coefficient would keep 8 terms of about
  // 170 000 bits (it took seconds): refused before it is computed, at the '/'.
  const std::string program = "e0/(1/23020^1300*1^3000 -eps +300* 1)";
  const std::string message = error_of([&] { (void)evaluate_calc(program); });
  EXPECT_TRUE(contains(message, "result too large to compute (a quotient")) << message;
  // A sum of a 69 000-bit rational is bounded like a product (it took 1.2 s; found by fuzzing).
  const std::string sum = "10^300 - 6.0000000000000000000002000000100000000^700 - 300";
  EXPECT_TRUE(
      contains(error_of([&] { (void)evaluate_calc(sum); }), "result too large to compute (a sum"));
  EXPECT_NO_THROW((void)evaluate_calc("10^300 - 6.000000000002^70 - 300"));
  // Minus signs re-normalize a rational each: a chain of 40 on a 69 000-bit number exceeds the
  // program's budget (found by fuzzing: each took 40 ms).
  const std::string minus =
      "x = 6.0000000000000000000002000000100000000^700; " + std::string(40, '-') + "x";
  EXPECT_TRUE(
      contains(error_of([&] { (void)evaluate_calc(minus); }), "the program needs too much work"));
  EXPECT_NO_THROW((void)evaluate_calc("x = 6.0000000000000000000002000000100000000^700; " +
                                      std::string(4, '-') + "x"));
  // Ordinary quotients by series are untouched.
  EXPECT_NO_THROW((void)evaluate_calc("e2/(eps^3 + eps^4)"));
  EXPECT_NO_THROW((void)evaluate_calc("(1 + 10^20*e1)/(1 + 12345678901234567890*eps)"));
}

}  // namespace
