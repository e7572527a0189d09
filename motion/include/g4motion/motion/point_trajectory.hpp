// Point trajectories of Bézier motions (Mullineux, Cripps & Cross 2018, Lemma 3.1, Corollary 3.2,
// Section 4). A body point P moves along Q(t) = S̄(t) P S(t), a rational Bézier curve of degree 2n
// with homogeneous control points
//   Q_i = Σ_{j=max(0,i−n)}^{min(i,n)} a_ij S̄_j P S_{i−j},   a_ij = C(n,j) C(n,i−j) / C(2n,i),
// (eq. (7)); since a_ij = a_{i,i−j} the sum is the symmetric one, Σ a_ij sandwich(S_j, P, S_{i−j}),
// whose terms are points (Lemma 2.1). Points are homogeneous (X, Y, Z, W), q = (X, Y, Z)/W.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/common.hpp"

namespace g4motion {

/// A rational Bézier curve of degree m ≥ 1 in homogeneous coordinates on [t0, t1].
template <class T>
class RationalBezierCurve {
 public:
  RationalBezierCurve(std::vector<Vector4<T>> control_points, T t0 = T(0), T t1 = T(1))
      : q_(std::move(control_points)), t0_(t0), t1_(t1) {
    if (q_.size() < 2)
      throw std::invalid_argument("RationalBezierCurve: at least 2 control points");
    if (static_cast<int>(q_.size()) - 1 > 2 * kMaxDegree)
      throw std::invalid_argument("RationalBezierCurve: degree above 2·kMaxDegree");
    if (!(t1_ > t0_)) throw std::invalid_argument("RationalBezierCurve: the domain needs t1 > t0");
  }
  int degree() const { return static_cast<int>(q_.size()) - 1; }
  const std::vector<Vector4<T>>& control_points() const { return q_; }
  T t0() const { return t0_; }
  T t1() const { return t1_; }
  /// w(Q_i), the weight of control point i.
  T weight(int i) const { return q_[static_cast<std::size_t>(i)].w(); }
  /// The Cartesian control point q_i = (X_i, Y_i, Z_i)/W_i.
  Vector3<T> cartesian_control_point(int i) const {
    const Vector4<T>& p = q_[static_cast<std::size_t>(i)];
    return p.template head<3>() / p.w();
  }

  /// Q(t) (homogeneous) by de Casteljau. No heap.
  Vector4<T> evaluate_homogeneous(const T& t) const { return hodograph_value(t, 0); }
  /// d^k Q/dt^k (homogeneous), through the hodograph.
  Vector4<T> derivative_homogeneous(const T& t, int order) const {
    return hodograph_value(t, order);
  }
  /// q(t) = Q(t)/W(t).
  Vector3<T> evaluate(const T& t) const {
    const Vector4<T> h = evaluate_homogeneous(t);
    return h.template head<3>() / h.w();
  }
  /// q'(t) = (Q'W − QW')/W² (Section 4).
  Vector3<T> velocity(const T& t) const {
    const Vector4<T> h = evaluate_homogeneous(t);
    const Vector4<T> d = derivative_homogeneous(t, 1);
    return (d.template head<3>() * h.w() - h.template head<3>() * d.w()) / (h.w() * h.w());
  }
  /// Eq. (8): q'(t0) = (w(Q1)/w(Q0)) m (q1 − q0), divided by (t1 − t0) for the domain.
  Vector3<T> start_velocity() const {
    const int m = degree();
    return (weight(1) / weight(0)) * T(m) *
           (cartesian_control_point(1) - cartesian_control_point(0)) / (t1_ - t0_);
  }
  /// Eq. (9): q'(t1) = (w(Q_{m−1})/w(Q_m)) m (q_m − q_{m−1}), divided by (t1 − t0).
  Vector3<T> end_velocity() const {
    const int m = degree();
    return (weight(m - 1) / weight(m)) * T(m) *
           (cartesian_control_point(m) - cartesian_control_point(m - 1)) / (t1_ - t0_);
  }

 private:
  Vector4<T> hodograph_value(const T& t, int order) const {
    if (order < 0) throw std::invalid_argument("RationalBezierCurve: negative derivative order");
    const int m = degree();
    if (order > m) return Vector4<T>::Zero();
    std::array<Vector4<T>, 2 * kMaxDegree + 1> b;
    for (int i = 0; i <= m; ++i) b[static_cast<std::size_t>(i)] = q_[static_cast<std::size_t>(i)];
    const T inv = T(1) / (t1_ - t0_);
    T factor(1);
    for (int r = 1; r <= order; ++r) {
      for (int i = 0; i <= m - r; ++i) b[i] = b[i + 1] - b[i];
      factor = factor * T(m - r + 1) * inv;
    }
    const T u = (t - t0_) * inv;
    const T v = T(1) - u;
    for (int r = 1; r <= m - order; ++r)
      for (int i = 0; i <= m - order - r; ++i) b[i] = b[i] * v + b[i + 1] * u;
    return b[0] * factor;
  }

  std::vector<Vector4<T>> q_;
  T t0_, t1_;
};

/// a_ij of Lemma 3.1.
inline double lemma31_coefficient(int n, int i, int j) {
  return binomial(n, j) * binomial(n, i - j) / binomial(2 * n, i);
}

/// The degree-2n trajectory of the body point x (body coordinates) under the Bézier motion m,
/// with the control points of Lemma 3.1, on m's domain.
template <class T>
RationalBezierCurve<T> point_trajectory(const BezierMotion<T>& m,
                                        const std::type_identity_t<Vector3<T>>& x) {
  const int n = m.degree();
  const auto& s = m.control_poses();
  Vector4<T> p;
  p << x, T(1);
  std::vector<Vector4<T>> q;
  q.reserve(static_cast<std::size_t>(2 * n + 1));
  for (int i = 0; i <= 2 * n; ++i) {
    Vector4<T> qi = Vector4<T>::Zero();
    for (int j = std::max(i - n, 0); j <= std::min(i, n); ++j)
      qi += T(lemma31_coefficient(n, i, j)) * sandwich(s[static_cast<std::size_t>(j)], p,
                                                        s[static_cast<std::size_t>(i - j)]);
    q.push_back(qi);
  }
  return RationalBezierCurve<T>(std::move(q), m.t0(), m.t1());
}

}  // namespace g4motion
