#include "g4motion/io/samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <future>
#include <iterator>
#include <thread>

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

// ---- shortest round-trip numbers ------------------------------------------------------------
//
// A CSV number is the shortest decimal that reads back as the same double, laid out exactly as
// fmt's "{}" lays it out (the format of every earlier output): the digits are fmt's own Dragonbox
// decimal (fmt::detail::dragonbox, the internal API of fmt 9 that its "{}" calls: significand
// without trailing zeros, exponent); fixed notation for decimal exponents in
// [−4, 16), else d.ddde±XX (two exponent digits at least). fmt's general writer spends most of its
// time on the layout (specs, grouping, a digit loop whose every step waits for the last); this one
// writes the digits in independent 8-digit groups and the layout with fixed-size copies.

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324"
    "25262728293031323334353637383940414243444546474849"
    "50515253545556575859606162636465666768697071727374"
    "75767778798081828384858687888990919293949596979899";

// The 8 decimal digits of v < 10⁸, with leading zeros.
inline void eight_digits(char* p, std::uint32_t v) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  std::memcpy(p, kDigitPairs + 2 * (hi / 100), 2);
  std::memcpy(p + 2, kDigitPairs + 2 * (hi % 100), 2);
  std::memcpy(p + 4, kDigitPairs + 2 * (lo / 100), 2);
  std::memcpy(p + 6, kDigitPairs + 2 * (lo % 100), 2);
}

// The number of decimal digits of 0 < v < 10¹⁸.
inline int decimal_digits(std::uint64_t v) {
  static constexpr std::uint64_t kPowers[] = {1ULL,
                                              10ULL,
                                              100ULL,
                                              1000ULL,
                                              10000ULL,
                                              100000ULL,
                                              1000000ULL,
                                              10000000ULL,
                                              100000000ULL,
                                              1000000000ULL,
                                              10000000000ULL,
                                              100000000000ULL,
                                              1000000000000ULL,
                                              10000000000000ULL,
                                              100000000000000ULL,
                                              1000000000000000ULL,
                                              10000000000000000ULL,
                                              100000000000000000ULL,
                                              1000000000000000000ULL};
  const int guess = ((64 - __builtin_clzll(v)) * 1233) >> 12;  // ⌊log10⌋ or one more
  return guess + 1 - (v < kPowers[guess]);
}

// Room a shortest_number needs at `p`: it keeps at most 24 characters, but its fixed-size copies
// write up to 34 bytes.
constexpr std::size_t kNumberRoom = 40;

// Writes x (finite) as fmt::format("{}", x) does and returns the end; writes (not keeps) up to
// kNumberRoom bytes.
char* shortest_number(char* p, double x) {
  if (std::signbit(x)) *p++ = '-';
  if (x == 0) {
    *p++ = '0';
    return p;
  }
  const auto decimal = fmt::detail::dragonbox::to_decimal(std::abs(x));
  const std::uint64_t significand = decimal.significand;  // at most 17 digits
  const int n = decimal_digits(significand);
  // The 17-digit text of the significand (leading zeros) in digits[0, 17); its n significant
  // digits are d[0, n), followed by padding that the fixed-size copies may carry along.
  char digits[40] = {};
  digits[0] = static_cast<char>('0' + significand / 10000000000000000ULL);
  eight_digits(digits + 1, static_cast<std::uint32_t>(significand / 100000000 % 100000000));
  eight_digits(digits + 9, static_cast<std::uint32_t>(significand % 100000000));
  const char* d = digits + (17 - n);
  const int exponent = decimal.exponent;  // x = significand · 10^exponent
  const int e10 = exponent + n - 1;       // x = d.ddd · 10^e10
  if (e10 < -4 || e10 >= 16) {
    *p = d[0];
    if (n > 1) {
      p[1] = '.';
      std::memcpy(p + 2, d + 1, 16);
      p += n + 1;
    } else {
      p += 1;
    }
    int e = e10;
    *p++ = 'e';
    *p++ = e < 0 ? '-' : '+';
    if (e < 0) e = -e;
    if (e >= 100) {
      *p++ = static_cast<char>('0' + e / 100);
      e %= 100;
    }
    std::memcpy(p, kDigitPairs + 2 * e, 2);
    return p + 2;
  }
  if (exponent >= 0) {  // an integer: the digits, then `exponent` zeros (fewer than 16)
    std::memcpy(p, d, 17);
    std::memset(p + n, '0', 16);
    return p + n + exponent;
  }
  if (e10 >= 0) {  // e10 + 1 integer digits, the point, the others
    const int whole = e10 + 1;
    std::memcpy(p, d, 17);
    p[whole] = '.';
    std::memcpy(p + whole + 1, d + whole, 16);
    return p + n + 1;
  }
  // |x| < 1: "0.", −e10 − 1 zeros (at most 3), the digits.
  std::memcpy(p, "0.000", 5);
  p += 1 - e10;
  std::memcpy(p, d, 17);
  return p + n;
}

// One CSV row at p, its end returned: every number in the shortest text that reads back as the
// same double (shortest_number). Writes (not keeps) up to kCsvRowRoom bytes.
constexpr std::size_t kCsvRowRoom = kCsvFields * 25 + kNumberRoom;  // 24 characters and a comma
char* csv_row(char* p, const MotionSample& s) {
  const auto number = [&](double x) {
    p = shortest_number(p, x);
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
  return p;
}

void append_csv_row(std::string& text, const MotionSample& s) {
  char row[kCsvRowRoom];
  text.append(row, static_cast<std::size_t>(csv_row(row, s) - row));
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

// The text of a block of samples, text[0, size): a buffer each block in flight reuses, so that
// the text is written where it is formatted, into memory already touched.
struct Block {
  std::string text;
  std::size_t size = 0;
};

// Samples [begin, end) of `ts` into `block`, computed and, unless `format` is null, formatted.
void sample_block(Block& block, const AnyMotion& motion, double norm_scale,
                  const SampleParameters& ts, const Vector3<double>& point,
                  const SampleFormat* format, long long begin, long long end) {
  const auto rows = static_cast<std::size_t>(end - begin);
  if (format && *format == SampleFormat::csv) {
    // A CSV row has at most kCsvFields · 25 characters: the rows go straight into the buffer.
    if (block.text.size() < rows * kCsvRowRoom) block.text.resize(rows * kCsvRowRoom);
    char* const start = block.text.data();
    char* p = start;
    for (long long i = begin; i < end; ++i)
      p = csv_row(p, sample_motion(motion, ts[i], point, norm_scale));
    block.size = static_cast<std::size_t>(p - start);
    return;
  }
  block.text.clear();
  if (format) block.text.reserve(rows * (*format == SampleFormat::json ? 4096 : 768));
  for (long long i = begin; i < end; ++i) {
    const MotionSample s = sample_motion(motion, ts[i], point, norm_scale);
    if (format) append_sample(block.text, *format, s, i);
  }
  block.size = block.text.size();
}

void write_block(std::ostream& out, const Block& block) {
  out.write(block.text.data(), static_cast<std::streamsize>(block.size));
  if (!out) throw IoError("cannot write the samples");
}

// Computes (and formats) the samples in blocks of kBlockSamples, on `threads` threads (0: the
// hardware's, at most 8) with at most 2·threads blocks in flight, each in its own buffer (memory
// independent of the number of samples), and writes the blocks in order; the first failing sample
// in order is the error reported.
constexpr long long kBlockSamples = 4096;

void sample_in_blocks(std::ostream* out, const SampleFormat* format, const AnyMotion& motion,
                      const SampleParameters& ts, const Vector3<double>& point, int threads) {
  const unsigned hardware = std::thread::hardware_concurrency();
  const std::size_t workers = threads > 0 ? static_cast<std::size_t>(std::min(threads, 8))
                                          : std::clamp<unsigned>(hardware, 1u, 8u);
  const double norm_scale = reference_norm(motion);  // O(control poses): once
  if (workers == 1 || ts.size() <= kBlockSamples) {
    Block block;
    for (long long begin = 0; begin < ts.size(); begin += kBlockSamples) {
      sample_block(block, motion, norm_scale, ts, point, format, begin,
                   std::min(ts.size(), begin + kBlockSamples));
      if (out) write_block(*out, block);
    }
    return;
  }
  // Block k is formatted into blocks[k mod 2·workers]: that buffer's previous block is the
  // oldest in flight, written before block k starts. (The futures, whose destructors wait for
  // their tasks, are declared after the buffers those tasks write, so destroyed before them.)
  std::vector<Block> blocks(2 * workers);
  std::deque<std::future<void>> in_flight;
  std::size_t next = 0, oldest = 0;
  const auto take_front = [&] {
    in_flight.front().get();
    in_flight.pop_front();
    if (out) write_block(*out, blocks[oldest]);
    oldest = (oldest + 1) % blocks.size();
  };
  for (long long begin = 0; begin < ts.size(); begin += kBlockSamples) {
    const long long end = std::min(ts.size(), begin + kBlockSamples);
    if (in_flight.size() >= blocks.size()) take_front();
    Block* block = &blocks[next];
    next = (next + 1) % blocks.size();
    in_flight.push_back(std::async(
        std::launch::async, [block, &motion, norm_scale, &ts, &point, format, begin, end] {
          sample_block(*block, motion, norm_scale, ts, point, format, begin, end);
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
