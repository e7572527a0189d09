// The motion-file reader and writer (io/motion_file.hpp): bit-exact round trip, the atomic writer's
// I/O errors, JSON-pointer errors, and the motions a file makes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "g4motion/io/motion_file.hpp"

namespace {

using json = g4motion::io::Json;
namespace fs = std::filesystem;
using g4motion::Pose;
using V = g4motion::Vector3<double>;

TEST(MotionFile, WriterRoundTripAndErrors) {
  using namespace g4motion::io;
  MotionFile m;
  m.kind = "bspline";
  m.degree = 2;
  m.control_poses = {Pose<double>(), Pose<double>::translation(V(1, 2, 3)),
                     Pose<double>::rotation(V(1, 0, 0), 0.3),
                     Pose<double>(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)};
  m.knots = {0, 0, 0, 0.3, 2, 2, 2};
  m.t0 = 0;
  m.t1 = 2;
  m.reference_point = V(0.5, -1, 1.0 / 3.0);
  const MotionFile back = parse_motion_file(json::parse(to_json(m).dump()));
  EXPECT_EQ(back.kind, m.kind);
  EXPECT_EQ(back.degree, m.degree);
  EXPECT_EQ(back.knots, m.knots);
  EXPECT_EQ(back.t0, 0.0);
  EXPECT_EQ(back.t1, 2.0);
  EXPECT_EQ(back.reference_point, m.reference_point);  // bit-exact doubles
  ASSERT_EQ(back.control_poses.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back.control_poses[i], m.control_poses[i]);
  const auto dir = fs::temp_directory_path() / ("g4motion_mf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_motion_file((dir / "m.json").string(), m);
  EXPECT_EQ(read_motion_file((dir / "m.json").string()).knots, m.knots);
  EXPECT_THROW(write_motion_file((dir / "nope/m.json").string(), m), IoError);
  fs::remove_all(dir);
  try {
    parse_motion_file(json{
        {"motion", "bezier"}, {"degree", 1}, {"control_poses", {{1, 0, 0, 0, 0, 0, 0, 0}, {1}}}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/control_poses/1");
  }
}

TEST(MotionFile, TextSyntaxErrorsAndDomainRules) {
  using namespace g4motion::io;
  EXPECT_THROW(parse_motion_file_text("{\"motion\": "), InputError);
  try {
    parse_motion_file_text(
        "{\"motion\": \"bezier\", \"degree\": 1, \"control_poses\": "
        "[[1,0,0,0,0,0,0,0],[1,0,0,0,0,0,0,0]], \"domain\": [1, 1]}");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/domain");
    EXPECT_EQ(e.status(), ExitStatus::invalid_input);
  }
  try {
    parse_motion_file(
        json{{"motion", "bezier"}, {"degree", 1}, {"control_poses", json::array()}, {"a/b", 1}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/a~1b");  // the key escaped as RFC 6901 says
  }
  const MotionFile m = parse_motion_file(
      json{{"motion", "slerp"},
           {"degree", 1},
           {"control_poses", {{1, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 1, 0, 0, 0}}},
           {"domain", {2, 4}}});
  const g4motion::AnyMotion motion = make_motion(m);
  ASSERT_NE(motion.target<g4motion::SlerpMotion<double>>(), nullptr);
  EXPECT_EQ(motion.target<g4motion::SlerpMotion<double>>()->t1(), 4.0);
  EXPECT_THROW(read_motion_file("/nonexistent/dir/m.json"), IoError);
}

}  // namespace
