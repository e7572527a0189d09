// The streamed sample output (io/samples.hpp): SampleWriter writes, one sample at a time, exactly
// the text of the whole-vector formatters (JSON as nlohmann dumps the array, CSV, text), also
// across its buffer's flushes; write_samples into an AtomicFile leaves no file when a sample fails.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "g4motion/io/files.hpp"
#include "g4motion/io/samples.hpp"
#include "support/random.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::io;
namespace fs = std::filesystem;

// A degree-3 Bézier motion through random unit poses.
AnyMotion random_motion() {
  test::Rng rng(7);
  std::vector<Pose<double>> poses;
  for (int i = 0; i < 4; ++i) poses.push_back(test::random_pose<double>(rng));
  return BezierMotion<double>(poses, 0.0, 2.0);
}

std::string streamed(SampleFormat format, const AnyMotion& m, const SampleParameters& ts) {
  std::ostringstream out;
  write_samples(out, format, m, ts, Vector3<double>(0.5, -1, 2));
  return out.str();
}

TEST(SampleWriter, StreamsExactlyTheWholeVectorFormats) {
  const AnyMotion m = random_motion();
  for (const long long n : {1LL, 2LL, 7LL, 6000LL}) {  // 6000: JSON and CSV cross the 1 MiB buffer
    const SampleParameters ts = SampleParameters::uniform(0.0, 2.0, n);
    std::vector<MotionSample> all;
    for (long long i = 0; i < ts.size(); ++i)
      all.push_back(sample_motion(m, ts[i], Vector3<double>(0.5, -1, 2)));
    EXPECT_EQ(streamed(SampleFormat::json, m, ts), samples_json(all).dump(2) + "\n") << n;
    EXPECT_EQ(streamed(SampleFormat::csv, m, ts), samples_csv(all)) << n;
    std::ostringstream text;
    for (const auto& s : all) {
      // write_samples_text of one sample at a time: the text format has no frame around samples.
      write_samples_text(text, {s});
    }
    EXPECT_EQ(streamed(SampleFormat::text, m, ts), text.str()) << n;
    if (n == 6000) {
      EXPECT_GT(samples_json(all).dump(2).size(), std::size_t{4} << 20);
    }
  }
  // The JSON reads back as the samples, every number exactly.
  const SampleParameters ts = SampleParameters::list({0.0, 0.3, 2.0});
  const Json back = Json::parse(streamed(SampleFormat::json, m, ts));
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1]["t"].get<double>(), 0.3);
  EXPECT_EQ(back[1]["pose"][4].get<double>(),
            sample_motion(m, 0.3, Vector3<double>(0.5, -1, 2)).pose[4]);
}

TEST(SampleWriter, CsvRowsAreFullPrecisionShortestNumbers) {
  // Each field as fmt's run-time "{}" prints it (the shortest text that reads back as the same
  // double), against the writer's compiled formatting; extreme magnitudes included.
  MotionSample s{
      0.1, Pose<double>(1e-300, -2.5e300, 1.0 / 3.0, -0.0 + 0.0, 123456789.0, 5e-324, 1e16, -7.25),
      Vector3<double>(1e21, -1e-7, 0.5), Vector3<double>(2, 3, 4), Vector3<double>(0, 0, 1),
      Vector3<double>(-1.7976931348623157e308, 2.2250738585072014e-308, 9.999999999999999e22),
      3.141592653589793, false,
      // The longest numbers fmt prints (24 characters: sign, 17 digits, point, e-308)
      // in the last fields: the row's stack buffer, sized by the number of fields,
      // holds them.
      Vector3<double>(-2.2250738585072014e-308, -1.2345678901234567e-300, 4.9406564584124654e-324),
      Vector3<double>(-1.7976931348623157e308, -2.2250738585072019e-308, -1.0000000000000002e-300)};
  std::string expected = fmt::format("{}", s.t);
  for (int i = 0; i < 8; ++i) expected += fmt::format(",{}", s.pose[i]);
  for (const auto* v : {&s.position, &s.velocity, &s.axis})
    expected += fmt::format(",{},{},{}", v->x(), v->y(), v->z());
  expected += fmt::format(",0,{}", s.angle);
  for (const auto* v : {&s.angular_velocity, &s.acceleration, &s.angular_acceleration})
    expected += fmt::format(",{},{},{}", v->x(), v->y(), v->z());
  expected += "\n";
  const std::string csv = samples_csv({s});
  EXPECT_EQ(csv.substr(csv.find('\n') + 1), expected);
  // and every field reads back exactly, one per column of the header.
  std::istringstream row(expected);
  std::string field;
  std::vector<double> back;
  while (std::getline(row, field, ',')) back.push_back(std::strtod(field.c_str(), nullptr));
  const std::string header = csv.substr(0, csv.find('\n'));
  ASSERT_EQ(back.size(), 29u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1,
            back.size());
  EXPECT_EQ(back[2], -2.5e300);
  EXPECT_EQ(back[3], 1.0 / 3.0);
  EXPECT_EQ(back[6], 5e-324);
  EXPECT_EQ(back[20], -1.7976931348623157e308);
  EXPECT_EQ(back[23], -2.2250738585072014e-308);
  EXPECT_EQ(back[25], 4.9406564584124654e-324);
  EXPECT_EQ(back[26], -1.7976931348623157e308);
  EXPECT_EQ(back[28], -1.0000000000000002e-300);
}

TEST(SampleWriter, CsvNumbersAreFmtsShortestTextOfEveryKindOfDouble) {
  // The CSV writer's own shortest formatting against fmt's run-time "{}" (what every earlier
  // output printed) field by field: random bit patterns (every exponent, subnormals), d-digit
  // significands for d = 1..17 at decimal exponents across the fixed/exponent switch (−5, −4,
  // 15, 16) and the three-digit exponents, powers of ten and their neighbours, both signs.
  std::vector<double> xs{0.0,   5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                         1e100, 1e-100};
  test::Rng rng(2026);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t b = bits(rng);
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  for (int d = 1; d <= 17; ++d) {
    std::uniform_int_distribution<std::uint64_t> digits(
        1, static_cast<std::uint64_t>(std::pow(10.0, d)) - 1);
    for (int e = -30; e <= 30; ++e)
      for (int k = 0; k < 8; ++k)
        xs.push_back(static_cast<double>(digits(rng)) * std::pow(10.0, e - d));
  }
  for (int e = -320; e <= 308; ++e) {
    const double p = std::pow(10.0, e);
    xs.insert(xs.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, 2 * p)});
  }
  const std::size_t base = xs.size();
  for (std::size_t i = 0; i < base; ++i) xs.push_back(-xs[i]);
  // 28 numbers a row (the 29th field is axis_defined).
  std::vector<MotionSample> rows;
  for (std::size_t i = 0; i + 28 <= xs.size(); i += 28) {
    const double* x = &xs[i];
    rows.push_back({x[0], Pose<double>(x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]),
                    Vector3<double>(x[9], x[10], x[11]), Vector3<double>(x[12], x[13], x[14]),
                    Vector3<double>(x[15], x[16], x[17]), Vector3<double>(x[18], x[19], x[20]),
                    x[21], true, Vector3<double>(x[22], x[23], x[24]),
                    Vector3<double>(x[25], x[26], x[27])});
  }
  const std::string csv = samples_csv(rows);
  std::istringstream lines(csv.substr(csv.find('\n') + 1));
  std::string line;
  std::size_t row = 0, mismatches = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(row, rows.size());
    std::istringstream fields(line);
    std::string field;
    std::vector<std::string> got;
    while (std::getline(fields, field, ',')) got.push_back(field);
    ASSERT_EQ(got.size(), 29u) << line;
    got.erase(got.begin() + 18);  // axis_defined
    const double* x = &xs[28 * row];
    // The CSV's column order: t, pose, position, velocity, axis, angle, Ω, acceleration, dΩ/dt.
    const int order[28] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13,
                           14, 15, 16, 17, 21, 18, 19, 20, 22, 23, 24, 25, 26, 27};
    for (int f = 0; f < 28; ++f) {
      const double want = x[order[f]];
      if (got[static_cast<std::size_t>(f)] != fmt::format("{}", want) && ++mismatches <= 10)
        ADD_FAILURE() << got[static_cast<std::size_t>(f)] << " for " << fmt::format("{}", want);
      EXPECT_EQ(std::strtod(got[static_cast<std::size_t>(f)].c_str(), nullptr), want);
    }
    ++row;
  }
  EXPECT_EQ(row, rows.size());
  EXPECT_EQ(mismatches, 0u) << "of " << 28 * rows.size();
}

TEST(SampleMotion, AccelerationsAreTheExactKinematics) {
  // The new fields are the kinematics' point acceleration and world angular acceleration (not the
  // body ones), for the body point asked for, in every output format.
  const AnyMotion m = random_motion();
  const Vector3<double> point(0.5, -1, 2);
  const auto& bezier = *m.target<BezierMotion<double>>();
  for (const double t : {0.0, 0.7, 2.0}) {
    const MotionSample s = sample_motion(m, t, point);
    const Kinematics<double> k = kinematics(bezier, t, point);
    EXPECT_EQ(s.acceleration, k.acceleration) << t;
    EXPECT_EQ(s.angular_acceleration, k.angular_acceleration_world) << t;
    EXPECT_GT((k.angular_acceleration_world - k.angular_acceleration_body).norm(), 1e-6)
        << t;  // not the body one
    const Json j = sample_json(s);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(j["acceleration"][i].get<double>(), s.acceleration[i]);
      EXPECT_EQ(j["angular_acceleration"][i].get<double>(), s.angular_acceleration[i]);
    }
    std::ostringstream text;
    write_samples_text(text, {s});
    EXPECT_NE(
        text.str().find(fmt::format("\n  acceleration     ({:.9g}, {:.9g}, {:.9g})\n",
                                    s.acceleration.x(), s.acceleration.y(), s.acceleration.z())),
        std::string::npos)
        << text.str();
    EXPECT_NE(text.str().find(fmt::format("\n  angular_acceleration ({:.9g}, {:.9g}, {:.9g})\n",
                                          s.angular_acceleration.x(), s.angular_acceleration.y(),
                                          s.angular_acceleration.z())),
              std::string::npos)
        << text.str();
  }
}

TEST(SampleMotion, AnAccelerationBeyondDoubleIsAnError) {
  // A quadratic over a domain of 1e-200: S' ~ 1e200 (finite), S'' ~ 1e400 (not). Position and
  // velocity are finite; the acceleration is not, and the sample says so as for the others.
  const AnyMotion m = BezierMotion<double>(
      {Pose<double>(1, 0, 0, 0, 0, 0, 0, 0), Pose<double>(1, 1, 0, 0, 0, 0, 0, 0),
       Pose<double>(1, 0, 0, 0, 0, 0, 0, 0)},
      0.0, 1e-200);
  const auto& bezier = *m.target<BezierMotion<double>>();
  const Kinematics<double> k = kinematics(bezier, 0.0, Vector3<double>(Vector3<double>::Zero()));
  ASSERT_TRUE(k.position.allFinite() && k.velocity.allFinite() &&
              k.angular_velocity_world.allFinite());
  ASSERT_FALSE(k.acceleration.allFinite() && k.angular_acceleration_world.allFinite());
  try {
    (void)sample_motion(m, 0.0, Vector3<double>::Zero());
    FAIL() << "a non-finite acceleration was sampled";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "the motion overflows or is undefined at t = 0");
  }
}

TEST(SampleMotion, NoFieldIsANegativeZero) {
  // sample_from_kinematics turns every −0 into +0, the accelerations included, so that no output
  // prints "-0": kinematics with a negative zero in every vector and the angle.
  const AnyMotion m = random_motion();
  Kinematics<double> k =
      kinematics(*m.target<BezierMotion<double>>(), 0.7, Vector3<double>(0.5, -1, 2));
  const Vector3<double> minus_zero(-0.0, -0.0, -0.0);
  k.pose[0] = 1.0;
  for (int i = 1; i < 8; ++i) k.pose[i] = -0.0;
  k.position = k.velocity = k.acceleration = minus_zero;
  k.axis_angle.axis = k.angular_velocity_world = k.angular_acceleration_world = minus_zero;
  k.axis_angle.angle = -0.0;
  const MotionSample s = sample_from_kinematics(k, -0.0);
  EXPECT_FALSE(std::signbit(s.t));
  EXPECT_FALSE(std::signbit(s.angle));
  for (int i = 1; i < 8; ++i) EXPECT_FALSE(std::signbit(s.pose[i])) << i;
  for (const Vector3<double>* v : {&s.position, &s.velocity, &s.axis, &s.angular_velocity,
                                   &s.acceleration, &s.angular_acceleration})
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(std::signbit((*v)[i])) << i;
  EXPECT_EQ(samples_csv({s}).find("-0"), std::string::npos) << samples_csv({s});
}

TEST(SampleMotion, AnAngularAccelerationBeyondDoubleIsAnError) {
  // Each vector is checked on its own: an angular acceleration that overflows, with every other
  // field finite, is the overflow error naming t (not an "inf" in the output).
  const AnyMotion m = random_motion();
  const Kinematics<double> k =
      kinematics(*m.target<BezierMotion<double>>(), 0.7, Vector3<double>(0.5, -1, 2));
  EXPECT_NO_THROW(sample_from_kinematics(k, 0.7));
  for (const double bad : {std::numeric_limits<double>::infinity(), std::nan("")}) {
    Kinematics<double> b = k;
    b.angular_acceleration_world.z() = bad;
    try {
      sample_from_kinematics(b, 0.7);
      ADD_FAILURE() << "accepted an angular acceleration of " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("overflows or is undefined at t = 0.7"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SampleWriter, ManyBlocksOnSeveralThreadsAreWrittenInOrder) {
  // More blocks than the 2·threads buffers in flight (9 blocks of 4096 and a partial one): every
  // buffer is reused several times, and the output is still the whole-vector CSV and JSON.
  const AnyMotion m = random_motion();
  const Vector3<double> point(0.5, -1, 2);
  const SampleParameters ts = SampleParameters::uniform(0.0, 2.0, 9 * 4096 + 17);
  std::vector<MotionSample> all;
  for (long long i = 0; i < ts.size(); ++i) all.push_back(sample_motion(m, ts[i], point));
  const std::string csv = samples_csv(all);
  for (const int threads : {1, 2, 3}) {
    std::ostringstream out;
    write_samples(out, SampleFormat::csv, m, ts, point, threads);
    EXPECT_TRUE(out.str() == csv) << threads << " threads";
  }
  std::ostringstream json;
  write_samples(json, SampleFormat::json, m, ts, point, 2);
  EXPECT_TRUE(json.str() == samples_json(all).dump(2) + "\n");
}

TEST(SampleParameters, UniformIsComputedOneAtATime) {
  const SampleParameters u = SampleParameters::uniform(-1.0, 3.0, 9);
  const std::vector<double> all = uniform_parameters(-1.0, 3.0, 9);
  ASSERT_EQ(u.size(), 9);
  for (long long i = 0; i < 9; ++i) EXPECT_EQ(u[i], all[static_cast<std::size_t>(i)]);
  EXPECT_EQ(u[0], -1.0);
  EXPECT_EQ(u[8], 3.0);
  EXPECT_EQ(SampleParameters::uniform(-1.0, 3.0, 1)[0], -1.0);
}

TEST(AtomicFile, WholeOrNothing) {
  const fs::path dir =
      fs::temp_directory_path() / ("g4motion_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "out.csv").string();
  write_file_atomically(path, "old\n");
  {
    AtomicFile f(path);
    f.stream() << "partial";
    // No commit: the destructor removes the temporary file, the old content stays.
  }
  EXPECT_EQ(read_text_file(path), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  // A sample that fails half way (the norm vanishes at t = 1/2) leaves the old content.
  const AnyMotion degenerate = BezierMotion<double>(
      {Pose<double>(1, 0, 0, 0, 0, 0, 0, 0), Pose<double>(-1, 0, 0, 0, 0, 0, 0, 0)}, 0.0, 1.0);
  EXPECT_THROW(
      {
        AtomicFile f(path);
        write_samples(f.stream(), SampleFormat::csv, degenerate, SampleParameters::uniform(0, 1, 3),
                      Vector3<double>::Zero());
        f.commit();
      },
      Error);
  EXPECT_EQ(read_text_file(path), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_THROW(
      check_samples(degenerate, SampleParameters::uniform(0, 1, 3), Vector3<double>::Zero()),
      Error);
  {
    AtomicFile f(path);
    f.stream() << "new\n";
    f.commit();
  }
  EXPECT_EQ(read_text_file(path), "new\n");
  // A device is written into, not replaced by a renamed file (as root, renaming over /dev/null
  // would replace the device).
  {
    AtomicFile f("/dev/null");
    f.stream() << "discarded\n";
    f.commit();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_FALSE(fs::exists("/dev/null.tmp." + std::to_string(::getpid())));
  // A directory that does not exist: IoError, nothing created.
  EXPECT_THROW(AtomicFile((dir / "missing" / "x.csv").string()), IoError);
  fs::remove_all(dir);
}

}  // namespace
