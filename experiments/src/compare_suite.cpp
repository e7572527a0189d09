// The seeded suite of the comparison and its shards (compare_suite.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "g4motion/experiments/compare_suite.hpp"
#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::experiments {

using fitting::CompareProblem;

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform numbers from the engine's bits, by this code only (std::mt19937_64 is specified
// exactly by the standard; the std::*_distribution algorithms are not).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  /// U[0, 1): the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  /// 0 … k − 1 (bits mod k).
  std::uint64_t below(std::uint64_t k) { return engine_() % k; }
  /// A uniformly distributed unit vector (z uniform in [−1, 1], longitude uniform).
  Vector3<double> direction() {
    const double z = uniform(-1.0, 1.0);  // (two statements: z is drawn first)
    const double phi = uniform(0.0, 2.0 * std::numbers::pi);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {rho * std::cos(phi), rho * std::sin(phi), z};
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

CompareProblem draw_problem(std::uint64_t seed, std::size_t index) {
  Draw d(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(index))));
  CompareProblem p;
  p.name = std::to_string(index);
  const int n_poses = 2 + static_cast<int>(d.below(4));

  std::vector<double> t{0.0};
  for (int k = 1; k < n_poses; ++k) t.push_back(t.back() + d.uniform(0.5, 1.5));

  Vector3<double> sides;
  for (int k = 0; k < 3; ++k) sides[k] = d.uniform(0.5, 2.0);
  const double mass = d.uniform(0.5, 2.0);
  p.body = Body::box(sides, mass, Vector3<double>::Zero());
  const double size = sides.maxCoeff();

  const double scale = size * std::pow(10.0, d.uniform(-1.0, 1.5));
  std::vector<Vector3<double>> positions{Vector3<double>::Zero()};
  // (Every draw is its own statement: the order in which the operands of one expression or the
  // arguments of one call are evaluated is unspecified in C++.)
  for (int k = 1; k < n_poses; ++k) {
    const double length = scale * d.uniform(0.5, 1.5);
    const Vector3<double> towards = d.direction();
    positions.push_back(positions.back() + length * towards);
  }

  const Vector3<double> axis0 = d.direction();
  const double angle0 = d.uniform(0.0, std::numbers::pi);
  Pose<double> rotation = Pose<double>::rotation(axis0, angle0);
  for (int k = 0; k < n_poses; ++k) {
    if (k > 0) {
      const Vector3<double> axis = d.direction();
      const double angle = d.uniform(0.0, 2.0);
      rotation = rotation * Pose<double>::rotation(axis, angle);
    }
    fitting::PoseConstraint c;
    c.t = t[static_cast<std::size_t>(k)];
    c.pose = rotation * Pose<double>::translation(positions[static_cast<std::size_t>(k)]);
    p.problem.poses.push_back(c);
  }

  const bool interior = n_poses >= 3 && d.below(2) == 1;
  const int pairs = interior ? n_poses : 2;
  const double duration = t.back() - t.front();
  const double bound = 2.0 * ((n_poses - 1) + pairs) / duration;  // Theorem 5.1, counted degree
  const double speed = (positions.back() - positions.front()).norm() / duration;
  for (int k = 0; k < n_poses; ++k) {
    if (!(k == 0 || k == n_poses - 1 || interior)) continue;
    fitting::Twist w;
    const double v = speed * d.uniform(0.5, 1.5);
    const Vector3<double> v_dir = d.direction();
    const double omega = d.uniform(0.0, 0.9) * bound;
    const Vector3<double> omega_dir = d.direction();
    w.velocity = v * v_dir;
    w.angular_velocity = omega * omega_dir;
    p.problem.poses[static_cast<std::size_t>(k)].twist = w;
  }
  return p;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--shard must be K/M with integers 1 <= K <= M, got '" + text +
                                  "'");
    return std::stoi(s);
  };
  if (slash == std::string::npos)
    throw std::invalid_argument("--shard must be K/M with integers 1 <= K <= M, got '" + text + "'");
  Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.k < 1 || s.m < 1 || s.k > s.m)
    throw std::invalid_argument("--shard must be K/M with integers 1 <= K <= M, got '" + text + "'");
  return s;
}

std::vector<CompareProblem> draw_suite(std::size_t n, std::uint64_t seed, Shard shard) {
  std::vector<CompareProblem> out;
  for (std::size_t i = 0; i < n; ++i)
    if (shard.holds(i)) out.push_back(draw_problem(seed, i));
  return out;
}

}  // namespace g4motion::experiments
