// Measures of the path a body point sweeps under a motion, for comparing motion methods on the same
// control poses (the reproduction of Mullineux, Cripps & Cross 2018, Section 6, compares the Bézier
// motion with the slerp and matrix-method baselines): the length of the path of a body point, the
// greatest distance between two motions' paths, the rotation angle between two rotations, and the
// path sampled for plotting. Templated on any motion with evaluate(t) (EvaluableMotion,
// concepts.hpp); a motion that knows its points more directly than through its pose (as
// MatrixBlendMotion::point, R x + p) supplies point(t, x), which is then used instead of
// evaluate(t).transform_point(x).
//
// Parameters are sampled equally: t_i = t0 + (t1 − t0)·i/(samples − 1), i = 0 … samples − 1.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/concepts.hpp"

namespace g4motion {

/// Samples of a polyline for path_length and max_path_deviation.
inline constexpr int kPathLengthSamples = 2001;
/// Samples of sampled_paths (the figures).
inline constexpr int kPathPlotSamples = 101;

/// The world position of the body point x at t: m.point(t, x) where the motion offers it, else
/// m.evaluate(t).transform_point(x).
template <EvaluableMotion M, class T = typename M::Scalar>
Vector3<T> body_point_at(const M& m, const T& t, const std::type_identity_t<Vector3<T>>& x) {
  if constexpr (requires {
                  { m.point(t, x) } -> std::convertible_to<Vector3<T>>;
                }) {
    return m.point(t, x);
  } else {
    return m.evaluate(t).transform_point(x);
  }
}

namespace motion_detail {
inline void check_samples(int samples, const char* who) {
  if (samples < 2)
    throw std::invalid_argument(std::string(who) + ": at least 2 samples are needed");
}
}  // namespace motion_detail

/// The length of the polyline through the positions of the body point x at `samples` equally
/// spaced parameters of [t0, t1] (a lower bound of the arc length, converging as samples grow).
template <EvaluableMotion M, class T = typename M::Scalar>
T path_length(const M& m, const std::type_identity_t<Vector3<T>>& x, const T& t0, const T& t1,
              int samples = kPathLengthSamples) {
  motion_detail::check_samples(samples, "path_length");
  T len(0);
  Vector3<T> prev = body_point_at(m, t0, x);
  for (int i = 1; i < samples; ++i) {
    const Vector3<T> q = body_point_at(m, T(t0 + (t1 - t0) * i / (samples - 1)), x);
    len += (q - prev).norm();
    prev = q;
  }
  return len;
}

/// max over `samples` equally spaced t of [t0, t1] of |a(t)x − b(t)x|: the greatest distance
/// between the positions of the body point x under two motions at the same parameter.
template <EvaluableMotion A, EvaluableMotion B, class T = typename A::Scalar>
T max_path_deviation(const A& a, const B& b, const std::type_identity_t<Vector3<T>>& x, const T& t0,
                     const T& t1,
                     int samples = kPathLengthSamples) {
  motion_detail::check_samples(samples, "max_path_deviation");
  T worst(0);
  for (int i = 0; i < samples; ++i) {
    const T t = t0 + (t1 - t0) * i / (samples - 1);
    worst = std::max<T>(worst, (body_point_at(a, t, x) - body_point_at(b, t, x)).norm());
  }
  return worst;
}

/// The angle in [0, π] of the rotation aᵀb between two rotation matrices: acos((tr(aᵀb) − 1)/2),
/// the argument clamped to [−1, 1].
template <class T>
T rotation_angle_between(const Matrix3<T>& a, const Matrix3<T>& b) {
  using std::acos;
  const T c = std::clamp<T>(((a.transpose() * b).trace() - T(1)) / T(2), T(-1), T(1));
  return acos(c);
}
/// The same for Eigen expressions of rotation matrices (r1 * r2, m.transpose(), ...).
template <class A, class B>
  requires(std::is_base_of_v<Eigen::MatrixBase<A>, A> && std::is_base_of_v<Eigen::MatrixBase<B>, B>)
typename A::Scalar rotation_angle_between(const Eigen::MatrixBase<A>& a,
                                          const Eigen::MatrixBase<B>& b) {
  using T = typename A::Scalar;
  return rotation_angle_between(Matrix3<T>(a), Matrix3<T>(b));
}

/// The path of the body point x and of the points x + e_k at unit distance along the body axes,
/// at `samples` equally spaced parameters of [t0, t1].
template <class T>
struct SampledPaths {
  std::vector<T> t;
  std::vector<Vector3<T>> reference;
  std::array<std::vector<Vector3<T>>, 3> axes;
};

template <EvaluableMotion M, class T = typename M::Scalar>
SampledPaths<T> sampled_paths(const M& m, const std::type_identity_t<Vector3<T>>& x, const T& t0,
                              const T& t1,
                              int samples = kPathPlotSamples) {
  motion_detail::check_samples(samples, "sampled_paths");
  SampledPaths<T> out;
  for (int i = 0; i < samples; ++i) {
    const T t = t0 + (t1 - t0) * i / (samples - 1);
    out.t.push_back(t);
    out.reference.push_back(body_point_at(m, t, x));
    for (int k = 0; k < 3; ++k)
      out.axes[static_cast<std::size_t>(k)].push_back(
          body_point_at(m, t, Vector3<T>(x + Vector3<T>::Unit(k))));
  }
  return out;
}

}  // namespace g4motion
