// Helpers shared by the motion tests: reproducible random poses and pose distances.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "g4motion/algebra/pose.hpp"

namespace g4motion::test {

inline double max_abs_diff(const Pose<double>& a, const Pose<double>& b) {
  double m = 0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
inline double max_abs(const Pose<double>& a) { return max_abs_diff(a, Pose<double>::zero()); }

/// A random unit pose: position in [−s, s]³, uniform axis, angle in [0, max_angle).
inline Pose<double> random_pose(std::mt19937& rng, double s = 3.0, double max_angle = 2.5) {
  std::uniform_real_distribution<double> pos(-s, s), ang(0.0, max_angle);
  std::normal_distribution<double> g(0.0, 1.0);
  Vector3<double> a(g(rng), g(rng), g(rng));
  a.normalize();
  return Pose<double>::from_position_axis_angle(Vector3<double>(pos(rng), pos(rng), pos(rng)), a, ang(rng));
}

/// n + 1 poses that wander smoothly (each a modest step from the previous), as a designer would
/// place control poses; `scale` multiplies each by a random positive factor (non-unit poses).
inline std::vector<Pose<double>> random_poses(std::mt19937& rng, int count, bool scale = false) {
  std::vector<Pose<double>> out;
  std::uniform_real_distribution<double> f(0.6, 1.6);
  Pose<double> p = random_pose(rng);
  for (int i = 0; i < count; ++i) {
    out.push_back(scale ? p * f(rng) : p);
    p = p * random_pose(rng, 1.0, 1.0);
  }
  return out;
}

}  // namespace g4motion::test
