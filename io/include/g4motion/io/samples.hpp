// Sampling a motion as `g4motion sample` reports it: at each parameter t the pose S(t) as evaluated,
// the position, velocity and acceleration of a body point, the axis and angle of the rotation and
// the world-frame angular velocity and angular acceleration — all from exact derivatives
// (motion/kinematics.hpp; derivatives per unit parameter and per unit parameter squared) — and the
// three output formats (JSON array, CSV rows, text), written as the samples come, in constant
// memory.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "g4motion/io/json.hpp"
#include "g4motion/io/motion_file.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::io {

struct MotionSample {
  double t;
  Pose<double> pose;  ///< S(t) as evaluated (not normalized)
  Vector3<double> position, velocity, axis, angular_velocity;
  double angle;       ///< in [0, 2π], sin(γ/2) ≥ 0
  bool axis_defined;  ///< false at the identity rotation (axis printed as (0, 0, 1))
  /// d²/dt² of the body point's position, and dΩ/dt of the world angular velocity
  /// (Kinematics::acceleration, Kinematics::angular_acceleration_world).
  Vector3<double> acceleration, angular_acceleration;
};

/// The i-th of n ≥ 1 parameters equally spaced over [t0, t1], both ends exact (n = 1: t0).
double uniform_parameter(double t0, double t1, long long n, long long i);
/// All n of them.
std::vector<double> uniform_parameters(double t0, double t1, long long n);

/// The parameters a sampling visits, one at a time (constant memory for n equally spaced ones):
/// a list, or n equally spaced over [t0, t1] (uniform_parameter).
class SampleParameters {
 public:
  static SampleParameters list(std::vector<double> ts);
  static SampleParameters uniform(double t0, double t1, long long n);
  long long size() const { return list_ ? static_cast<long long>(ts_.size()) : n_; }
  double operator[](long long i) const {
    return list_ ? ts_[static_cast<std::size_t>(i)] : uniform_parameter(t0_, t1_, n_, i);
  }

 private:
  bool list_ = true;
  std::vector<double> ts_;
  double t0_ = 0, t1_ = 0;
  long long n_ = 0;
};

/// The sample at t of the body point `point`. Throws io::Error (invalid input) with a message that
/// names t when the motion cannot be evaluated there, its norm S̄(t)S(t) is (close to) zero
/// (kinematics() flags it degenerate), or a value is not finite.
MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point);

/// The scale of the norm S̄S of a motion (its reference_norm(): the largest S̄_i S_i of its control
/// poses), which kinematics() compares S̄(t)S(t) with. O(control poses): compute it once for many
/// samples of one motion.
double reference_norm(const AnyMotion& motion);
/// sample_motion with the motion's reference_norm given: O(degree) per sample, not O(control poses).
MotionSample sample_motion(const AnyMotion& motion, double t, const Vector3<double>& point, double norm_scale);

/// The sample at t from the kinematics of any motion there (kinematics(m, t, point)), with the
/// checks of sample_motion (io::Error naming t for a degenerate norm or a non-finite value) and its
/// output convention (no negative zeros).
MotionSample sample_from_kinematics(const Kinematics<double>& k, double t);

/// One sample as a JSON object {t, pose, position, velocity, axis, axis_defined, angle,
/// angular_velocity, acceleration, angular_acceleration} (nlohmann writes the keys sorted).
Json sample_json(const MotionSample& s);
/// The samples as a JSON array of sample_json objects.
Json samples_json(const std::vector<MotionSample>& samples);
/// The samples as CSV: a header line (t, pose_1 … pose_εω, position_x/y/z, velocity_x/y/z,
/// axis_x/y/z, axis_defined, angle, angular_velocity_x/y/z, acceleration_x/y/z,
/// angular_acceleration_x/y/z), then one row per sample, full precision.
std::string samples_csv(const std::vector<MotionSample>& samples);
/// The samples as text, 9 significant digits.
void write_samples_text(std::ostream& out, const std::vector<MotionSample>& samples);

/// The output formats of `g4motion sample`: text (9 digits), a JSON array (the text of
/// samples_json(...).dump(2)) and CSV (samples_csv).
enum class SampleFormat { text, json, csv };

/// Writes samples one at a time as they come, in constant memory: the text goes through a buffer
/// of about 1 MiB to `out`. The output is byte for byte what samples_json(all).dump(2) + "\n",
/// samples_csv(all) or write_samples_text(all) give. finish() ends it (the JSON array's "]") and
/// flushes; IoError if `out` failed.
class SampleWriter {
 public:
  SampleWriter(std::ostream& out, SampleFormat format);
  void write(const MotionSample& s);
  void finish();

 private:
  void flush_if_full();
  std::ostream& out_;
  SampleFormat format_;
  std::string buffer_;
  long long count_ = 0;
};

/// Checks that every sample can be computed (sample_motion at each parameter), throwing its
/// io::Error for the first that cannot — to be called before writing to a stream that cannot be
/// taken back (standard output). Constant memory; threads as write_samples.
void check_samples(const AnyMotion& motion, const SampleParameters& ts, const Vector3<double>& point,
                   int threads = 0);
/// Computes the sample of the body point `point` at each parameter and writes it, as
/// SampleWriter would, in blocks of 4096 samples computed and formatted on `threads` threads
/// (0: std::thread::hardware_concurrency(); at most 8) and written in order: memory
/// independent of the number of parameters (a few blocks in flight). On an io::Error (the first
/// sample, in order, that cannot be computed) the output written so far stays: write to an
/// AtomicFile, or call check_samples first.
void write_samples(std::ostream& out, SampleFormat format, const AnyMotion& motion, const SampleParameters& ts,
                   const Vector3<double>& point, int threads = 0);

}  // namespace g4motion::io
