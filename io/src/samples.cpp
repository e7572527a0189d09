#include "g4motion/io/samples.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <future>
#include <iterator>
#include <thread>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "g4motion/io/errors.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::io {

namespace {

bool finite(const Vector3<double>& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string fmt_t(double t) { return fmt::format("{}", t); }

Json vec(const Vector3<double>& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

double uniform_parameter(double t0, double t1, long long n, long long i) {
  if (n == 1) return t0;
  if (i + 1 == n) return t1;
  return t0 + (t1 - t0) * (static_cast<double>(i) / static_cast<double>(n - 1));
}

std::vector<double> uniform_parameters(double t0, double t1, long long n) {
  std::vector<double> ts;
  ts.reserve(static_cast<std::size_t>(n));
  for (long long i = 0; i < n; ++i) ts.push_back(uniform_parameter(t0, t1, n, i));
  return ts;
}

SampleParameters SampleParameters::list(std::vector<double> ts) {
  SampleParameters p;
  p.ts_ = std::move(ts);
  return p;
}

SampleParameters SampleParameters::uniform(double t0, double t1, long long n) {
  SampleParameters p;
  p.list_ = false;
  p.t0_ = t0;
  p.t1_ = t1;
  p.n_ = n;
  return p;
}

double reference_norm(const AnyMotion& motion) {
  return motion.reference_norm();
}

MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point) {
  return sample_motion(motion, t, point, reference_norm(motion));
}

MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point, double norm_scale) {
  Kinematics<double> k;
  try {
    k = kinematics_from_derivatives(t, motion.evaluate_with_derivatives(t), point, norm_scale);
  } catch (const std::exception& e) {
    throw Error(ExitStatus::invalid_input,
                "the motion cannot be evaluated at t = " + fmt_t(t) + ": " + e.what());
  }
  return sample_from_kinematics(k, t);
}

MotionSample sample_from_kinematics(const Kinematics<double>& k, double t) {
  // An overflow (a weight of 1e600, a derivative over a knot span of 1e-323) makes the relative
  // weight NaN or infinite: that is said as such, not as a degenerate weight of "nan".
  if (!std::isfinite(k.relative_norm) || !k.pose.is_finite())
    throw Error(ExitStatus::invalid_input, "the motion overflows or is undefined at t = " + fmt_t(t));
  if (k.degenerate)
    throw Error(ExitStatus::invalid_input,
                "the weight S~S of the motion is (close to) zero at t = " + fmt_t(t) + " (relative weight " +
                    fmt::format("{:.3g}", k.relative_norm) +
                    "): the pose is degenerate there; check the signs of neighbouring control poses");
  // x + 0.0 is x except that −0 becomes +0: no output prints a negative zero.
  const auto unsigned_zero = [](Vector3<double> v) { return Vector3<double>(v.array() + 0.0); };
  Pose<double> pose = k.pose;
  for (int i = 0; i < 8; ++i) pose[i] += 0.0;
  MotionSample s{t + 0.0,
                 pose,
                 unsigned_zero(k.position),
                 unsigned_zero(k.velocity),
                 unsigned_zero(k.axis_angle.axis),
                 unsigned_zero(k.angular_velocity_world),
                 k.axis_angle.angle + 0.0,
                 k.axis_angle.axis_defined,
                 unsigned_zero(k.acceleration),
                 unsigned_zero(k.angular_acceleration_world)};
  if (!s.pose.is_finite() || !finite(s.position) || !finite(s.velocity) || !finite(s.axis) ||
      !finite(s.angular_velocity) || !std::isfinite(s.angle) || !finite(s.acceleration) ||
      !finite(s.angular_acceleration))
    throw Error(ExitStatus::invalid_input, "the motion overflows or is undefined at t = " + fmt_t(t));
  return s;
}

Json sample_json(const MotionSample& s) {
  Json pose = Json::array();
  for (int i = 0; i < 8; ++i) pose.push_back(s.pose[i]);
  return {{"t", s.t},
          {"pose", pose},
          {"position", vec(s.position)},
          {"velocity", vec(s.velocity)},
          {"axis", vec(s.axis)},
          {"axis_defined", s.axis_defined},
          {"angle", s.angle},
          {"angular_velocity", vec(s.angular_velocity)},
          {"acceleration", vec(s.acceleration)},
          {"angular_acceleration", vec(s.angular_acceleration)}};
}

Json samples_json(const std::vector<MotionSample>& samples) {
  Json arr = Json::array();
  for (const auto& s : samples) arr.push_back(sample_json(s));
  return arr;
}

namespace {

constexpr const char* kCsvHeader =
    "t,pose_1,pose_εe01,pose_εe02,pose_εe03,pose_e12,pose_e13,pose_e23,pose_εω,"
    "position_x,position_y,position_z,velocity_x,velocity_y,velocity_z,"
    "axis_x,axis_y,axis_z,axis_defined,angle,angular_velocity_x,angular_velocity_y,angular_velocity_z,"
    "acceleration_x,acceleration_y,acceleration_z,"
    "angular_acceleration_x,angular_acceleration_y,angular_acceleration_z\n";
// The fields of a row (those of the header): t, 8 pose coefficients, position, velocity, axis,
// axis_defined, angle, angular velocity, acceleration, angular acceleration.
constexpr std::size_t kCsvFields = 1 + 8 + 3 * 3 + 2 + 3 + 3 + 3;
static_assert(kCsvFields == 29);

// One CSV row: every number in the shortest text that reads back as the same double (fmt's "{}",
// compiled; formatted into a stack buffer, then appended at once).
void append_csv_row(std::string& text, const MotionSample& s) {
  char row[kCsvFields * 32];  // kCsvFields fields of at most 24 characters and a separator each
  char* p = row;
  const auto number = [&](double x) {
    p = fmt::format_to(p, FMT_COMPILE("{}"), x);
    *p++ = ',';
  };
  number(s.t);
  for (int i = 0; i < 8; ++i) number(s.pose[i]);
  for (const auto* v : {&s.position, &s.velocity, &s.axis}) {
    number(v->x());
    number(v->y());
    number(v->z());
  }
  *p++ = s.axis_defined ? '1' : '0';
  *p++ = ',';
  number(s.angle);
  for (const auto* v : {&s.angular_velocity, &s.acceleration, &s.angular_acceleration}) {
    number(v->x());
    number(v->y());
    number(v->z());
  }
  p[-1] = '\n';
  text.append(row, static_cast<std::size_t>(p - row));
}

void append_text(std::string& text, const MotionSample& s) {
  auto out = std::back_inserter(text);
  const auto v3 = [&](const Vector3<double>& v) { fmt::format_to(out, "({:.9g}, {:.9g}, {:.9g})", v.x(), v.y(), v.z()); };
  fmt::format_to(out, "t = {:.9g}\n  pose             ", s.t);
  for (int i = 0; i < 8; ++i) fmt::format_to(out, "{}{:.9g}", i ? " " : "", s.pose[i]);
  text += "\n  position         ";
  v3(s.position);
  text += "\n  velocity         ";
  v3(s.velocity);
  text += "\n  axis             ";
  v3(s.axis);
  if (!s.axis_defined) text += " (undefined: no rotation)";
  fmt::format_to(out, "\n  angle            {:.9g}", s.angle);
  text += "\n  angular_velocity ";
  v3(s.angular_velocity);
  text += "\n  acceleration     ";
  v3(s.acceleration);
  text += "\n  angular_acceleration ";
  v3(s.angular_acceleration);
  text += '\n';
}

// The JSON of one sample as an element of samples_json(...).dump(2): indented one level more.
void append_json_element(std::string& text, const MotionSample& s) {
  const std::string element = sample_json(s).dump(2);
  text += "  ";
  for (char c : element) {
    text += c;
    if (c == '\n') text += "  ";
  }
}

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

// The header of a format's output, and what ends it after `count` samples.
const char* header_of(SampleFormat format) {
  return format == SampleFormat::csv ? kCsvHeader : format == SampleFormat::json ? "[" : "";
}
const char* footer_of(SampleFormat format, long long count) {
  // nlohmann writes an empty array as "[]", a non-empty one with its "]" on a line of its own.
  return format == SampleFormat::json ? (count ? "\n]\n" : "]\n") : "";
}

// The text of the sample number `index` of an output.
void append_sample(std::string& text, SampleFormat format, const MotionSample& s, long long index) {
  switch (format) {
    case SampleFormat::csv: append_csv_row(text, s); break;
    case SampleFormat::text: append_text(text, s); break;
    case SampleFormat::json:
      text += index ? ",\n" : "\n";
      append_json_element(text, s);
      break;
  }
}

void write_all(std::ostream& out, const std::string& text) {
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw IoError("cannot write the samples");
}

// Samples [begin, end) of `ts`, computed and, unless `format` is null, formatted.
std::string sample_block(const AnyMotion& motion, double norm_scale, const SampleParameters& ts,
                         const Vector3<double>& point, const SampleFormat* format, long long begin, long long end) {
  std::string text;
  if (format) text.reserve(static_cast<std::size_t>(end - begin) * (*format == SampleFormat::json ? 4096 : 768));
  for (long long i = begin; i < end; ++i) {
    const MotionSample s = sample_motion(motion, ts[i], point, norm_scale);
    if (format) append_sample(text, *format, s, i);
  }
  return text;
}

// Computes (and formats) the samples in blocks of kBlockSamples, on `threads` threads (0: the
// hardware's, at most 8) with at most 2·threads blocks in flight (memory independent of the number
// of samples), and writes the blocks in order; the first failing sample in order is the error
// reported.
constexpr long long kBlockSamples = 4096;

void sample_in_blocks(std::ostream* out, const SampleFormat* format, const AnyMotion& motion,
                      const SampleParameters& ts, const Vector3<double>& point, int threads) {
  const unsigned hardware = std::thread::hardware_concurrency();
  const std::size_t workers = threads > 0 ? static_cast<std::size_t>(std::min(threads, 8))
                                          : std::clamp<unsigned>(hardware, 1u, 8u);
  std::deque<std::future<std::string>> in_flight;
  const double norm_scale = reference_norm(motion);  // O(control poses): once
  const auto take_front = [&] {
    const std::string text = in_flight.front().get();
    in_flight.pop_front();
    if (out) write_all(*out, text);
  };
  for (long long begin = 0; begin < ts.size(); begin += kBlockSamples) {
    const long long end = std::min(ts.size(), begin + kBlockSamples);
    if (workers == 1 || ts.size() <= kBlockSamples) {
      const std::string text = sample_block(motion, norm_scale, ts, point, format, begin, end);
      if (out) write_all(*out, text);
      continue;
    }
    if (in_flight.size() >= 2 * workers) take_front();
    in_flight.push_back(std::async(std::launch::async, [&motion, norm_scale, &ts, &point, format, begin, end] {
      return sample_block(motion, norm_scale, ts, point, format, begin, end);
    }));
  }
  while (!in_flight.empty()) take_front();
}

}  // namespace

std::string samples_csv(const std::vector<MotionSample>& samples) {
  std::string text = kCsvHeader;
  for (const auto& s : samples) append_csv_row(text, s);
  return text;
}

void write_samples_text(std::ostream& out, const std::vector<MotionSample>& samples) {
  SampleWriter writer(out, SampleFormat::text);
  for (const auto& s : samples) writer.write(s);
  writer.finish();
}

SampleWriter::SampleWriter(std::ostream& out, SampleFormat format) : out_(out), format_(format) {
  buffer_.reserve(kBufferBytes + 4096);
  buffer_ += header_of(format_);
}

void SampleWriter::write(const MotionSample& s) {
  append_sample(buffer_, format_, s, count_);
  ++count_;
  flush_if_full();
}

void SampleWriter::flush_if_full() {
  if (buffer_.size() < kBufferBytes) return;
  write_all(out_, buffer_);
  buffer_.clear();
}

void SampleWriter::finish() {
  buffer_ += footer_of(format_, count_);
  write_all(out_, buffer_);
  buffer_.clear();
  out_.flush();
  if (!out_) throw IoError("cannot write the samples");
}

void check_samples(const AnyMotion& motion, const SampleParameters& ts, const Vector3<double>& point,
                   int threads) {
  sample_in_blocks(nullptr, nullptr, motion, ts, point, threads);
}

void write_samples(std::ostream& out, SampleFormat format, const AnyMotion& motion, const SampleParameters& ts,
                   const Vector3<double>& point, int threads) {
  write_all(out, header_of(format));
  sample_in_blocks(&out, &format, motion, ts, point, threads);
  write_all(out, footer_of(format, ts.size()));
  out.flush();
  if (!out) throw IoError("cannot write the samples");
}

}  // namespace g4motion::io
