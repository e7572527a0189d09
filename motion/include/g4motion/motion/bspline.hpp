// B-spline motions: S(t) = Σ_j N_{j,d}(t) S_j with the B-spline basis of degree d over a knot
// vector (Mullineux, Cripps & Cross 2018, Section 3, eq. (5) "in the more general case"; the
// additive combination of [1] with knot values). The knot vector may be clamped or not; the
// parameter domain is [u_d, u_m] for m control poses (m + d + 1 knots). Outside it the end spans
// are extrapolated.
//
// Algorithms: span search by bisection, basis functions and their derivatives (Piegl & Tiller,
// The NURBS Book, A2.1/A2.3), de Boor's algorithm, Boehm knot insertion, Bézier extraction by
// blossoming. All evaluation works in fixed-capacity stack buffers (kMaxDegree, common.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/dual.hpp"

namespace g4motion {

/// The span index k with knots[k] ≤ u < knots[k+1], d ≤ k ≤ m − 1 (m = knots.size() − d − 1),
/// and knots[k] < knots[k+1]. Parameters at or beyond the domain's right end give the last
/// non-empty span, those before its left end the first. Throws std::invalid_argument for a knot
/// vector too short for the degree.
template <class T>
int find_span(int degree, std::span<const T> knots, const T& u) {
  const int m = static_cast<int>(knots.size()) - degree - 1;
  if (degree < 0 || m < degree + 1)
    throw std::invalid_argument("find_span: the knot vector is too short for the degree");
  if (!(u < knots[m])) {
    int k = m - 1;
    while (k > degree && !(knots[k] < knots[k + 1])) --k;
    return k;
  }
  if (u < knots[degree]) {
    int k = degree;
    while (k < m - 1 && !(knots[k] < knots[k + 1])) ++k;
    return k;
  }
  const auto first = knots.begin() + degree;
  const auto last = knots.begin() + m + 1;
  return static_cast<int>(std::upper_bound(first, last, u) - knots.begin()) - 1;
}
template <class T>
int find_span(int degree, const std::vector<T>& knots, const T& u) {
  return find_span(degree, std::span<const T>(knots), u);
}

/// The non-zero basis functions N_{span−d+j, d}(u), j = 0..d, and their derivatives up to
/// max_derivative: out[k·(d+1) + j] = d^k N_{span−d+j}/du^k (zero for k > d). `out` must hold at
/// least (max_derivative + 1)(d + 1) values (std::invalid_argument otherwise). No heap.
template <class T>
void bspline_basis(int degree, std::span<const T> knots, int span, const T& u, int max_derivative,
                   std::span<T> out) {
  const int p = degree;
  motion_detail::check_degree(p, "bspline_basis");
  motion_detail::check_order(max_derivative, "bspline_basis");
  if (out.size() < static_cast<std::size_t>((max_derivative + 1) * (p + 1)))
    throw std::invalid_argument(
        "bspline_basis: the output holds fewer than (max_derivative+1)(degree+1) values");
  if (span < p || span + p >= static_cast<int>(knots.size()))
    throw std::invalid_argument("bspline_basis: span index out of range");
  constexpr int C = kMaxDegree + 1;
  T ndu[C][C];
  T left[C], right[C];
  T a[2][C];
  for (int k = 0; k <= p; ++k)
    a[0][k] = a[1][k] = T(0);  // (also quiets GCC 12's -Wmaybe-uninitialized)
  ndu[0][0] = T(1);
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    T saved(0);
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const T temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  const auto at = [&](int k, int j) -> T& {
    return out[static_cast<std::size_t>(k * (p + 1) + j)];
  };
  for (int j = 0; j <= p; ++j) at(0, j) = ndu[j][p];
  const int n = std::min(max_derivative, p);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = T(1);
    for (int k = 1; k <= n; ++k) {
      T d(0);
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d = d + a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d = d + a[s2][k] * ndu[r][pk];
      }
      at(k, r) = d;
      std::swap(s1, s2);
    }
  }
  T factor = T(p);
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j) at(k, j) = at(k, j) * factor;
    factor = factor * T(p - k);
  }
  for (int k = n + 1; k <= max_derivative; ++k)
    for (int j = 0; j <= p; ++j) at(k, j) = T(0);
}

/// A B-spline motion of degree d with m ≥ d + 1 control poses and m + d + 1 knots; a
/// ControlPoseMotion (concepts.hpp) with derivatives of every order.
template <class T>
class BSplineMotion {
 public:
  using Scalar = T;
  /// derivative(t, k) exists for every k ≥ 0 (zero for k > d; at a knot, of the right span).
  static constexpr int kMaxDerivativeOrder = kAnyDerivativeOrder;

  /// Throws std::invalid_argument when: degree < 1 or > kMaxDegree; fewer than degree + 1 poses;
  /// knots.size() ≠ poses + degree + 1; knots decreasing or not finite; a knot value repeated
  /// more than degree + 1 times, or more than degree times inside the domain; an empty domain.
  BSplineMotion(std::vector<Pose<T>> control_poses, std::vector<T> knots, int degree)
      : poses_(std::move(control_poses)), knots_(std::move(knots)), degree_(degree) {
    motion_detail::check_degree(degree_, "BSplineMotion");
    const int m = static_cast<int>(poses_.size());
    if (m < degree_ + 1)
      throw std::invalid_argument("BSplineMotion: a degree-" + std::to_string(degree_) +
                                  " B-spline needs at least " + std::to_string(degree_ + 1) +
                                  " control poses");
    if (static_cast<int>(knots_.size()) != m + degree_ + 1)
      throw std::invalid_argument("BSplineMotion: expected " + std::to_string(m + degree_ + 1) +
                                  " knots (control poses + degree + 1), got " +
                                  std::to_string(knots_.size()));
    using std::isfinite;
    for (std::size_t i = 0; i < knots_.size(); ++i) {
      if (!isfinite(knots_[i])) throw std::invalid_argument("BSplineMotion: knots must be finite");
      if (i > 0 && knots_[i] < knots_[i - 1])
        throw std::invalid_argument("BSplineMotion: knots must be non-decreasing (knot " +
                                    std::to_string(i) + ")");
    }
    if (!(knots_[degree_] < knots_[m]))
      throw std::invalid_argument(
          "BSplineMotion: the domain [knots[degree], knots[poses]] is empty");
    for (std::size_t i = 0; i < knots_.size();) {
      std::size_t j = i;
      while (j < knots_.size() && knots_[j] == knots_[i]) ++j;
      const int mult = static_cast<int>(j - i);
      const bool interior = knots_[i] > knots_[degree_] && knots_[i] < knots_[m];
      if (mult > degree_ + 1 || (interior && mult > degree_))
        throw std::invalid_argument("BSplineMotion: knot " + std::to_string(i) +
                                    " has multiplicity " + std::to_string(mult) +
                                    ", more than the degree allows");
      i = j;
    }
  }

  /// Clamped knot vector (degree + 1 end knots at t0 and t1) with uniform interior knots.
  static BSplineMotion clamped_uniform(std::vector<Pose<T>> control_poses, int degree,
                                       T t0 = T(0), T t1 = T(1)) {
    const int m = static_cast<int>(control_poses.size());
    if (m < degree + 1 || degree < 1)
      throw std::invalid_argument(
          "BSplineMotion::clamped_uniform: need degree ≥ 1 and ≥ degree + 1 poses");
    std::vector<T> knots;
    for (int i = 0; i <= degree; ++i) knots.push_back(t0);
    const int interior = m - degree - 1;
    for (int i = 1; i <= interior; ++i)
      knots.push_back(t0 +
                      (t1 - t0) * T(static_cast<double>(i) / static_cast<double>(interior + 1)));
    for (int i = 0; i <= degree; ++i) knots.push_back(t1);
    return BSplineMotion(std::move(control_poses), std::move(knots), degree);
  }

  int degree() const { return degree_; }
  const std::vector<Pose<T>>& control_poses() const { return poses_; }
  const std::vector<T>& knots() const { return knots_; }
  /// The domain [knots[d], knots[m]].
  T t0() const { return knots_[degree_]; }
  T t1() const { return knots_[poses_.size()]; }
  /// True when the first and last degree + 1 knots coincide (the motion interpolates the end
  /// poses).
  bool is_clamped() const {
    const std::size_t m = poses_.size();
    for (int i = 0; i < degree_; ++i)
      if (knots_[i] != knots_[degree_] || knots_[m + 1 + i] != knots_[m]) return false;
    return true;
  }
  int span(const T& t) const { return find_span(degree_, std::span<const T>(knots_), t); }

  /// S(t) by de Boor's algorithm. No heap.
  Pose<T> evaluate(const T& t) const {
    const int k = span(t);
    const int d = degree_;
    motion_detail::CoeffBuffer<T> b;
    for (int j = 0; j <= d; ++j) b[j] = poses_[j + k - d].coefficients();
    for (int r = 1; r <= d; ++r)
      for (int j = d; j >= r; --j) {
        const T& lo = knots_[j + k - d];
        const T alpha = (t - lo) / (knots_[j + 1 + k - r] - lo);
        b[j] = motion_detail::combine(T(1) - alpha, b[j - 1], alpha, b[j]);
      }
    return Pose<T>(b[d]);
  }
  Pose<T> operator()(const T& t) const { return evaluate(t); }

  /// d^k S/dt^k from the basis-function derivatives (zero for k > d; at a knot, the derivative of
  /// the span to its right). No heap.
  Pose<T> derivative(const T& t, int order = 1) const {
    motion_detail::check_order(order, "BSplineMotion::derivative");
    if (order == 0) return evaluate(t);
    if (order > degree_) return Pose<T>::zero();
    const int k = span(t);
    const int d = degree_;
    T basis[(kMaxDegree + 1) * (kMaxDegree + 1)];
    bspline_basis(d, std::span<const T>(knots_), k, t, order,
                  std::span<T>(basis, (order + 1) * (d + 1)));
    Pose<T> s = Pose<T>::zero();
    for (int j = 0; j <= d; ++j) s += poses_[j + k - d] * basis[order * (d + 1) + j];
    return s;
  }

  /// S, S', S'' at t from one basis evaluation.
  PoseDerivatives<T> evaluate_with_derivatives(const T& t) const {
    const int k = span(t);
    const int d = degree_;
    T basis[3 * (kMaxDegree + 1)];
    bspline_basis(d, std::span<const T>(knots_), k, t, 2, std::span<T>(basis, 3 * (d + 1)));
    PoseDerivatives<T> out{Pose<T>::zero(), Pose<T>::zero(), Pose<T>::zero()};
    for (int j = 0; j <= d; ++j) {
      const Pose<T>& p = poses_[j + k - d];
      out.pose += p * basis[j];
      out.first += p * basis[(d + 1) + j];
      out.second += p * basis[2 * (d + 1) + j];
    }
    return out;
  }

  /// Batched evaluation: out[i] = S(ts[i]). Throws std::invalid_argument if the sizes differ.
  void evaluate(std::span<const T> ts, std::span<Pose<T>> out) const {
    motion_detail::evaluate_each(*this, ts, out, "BSplineMotion");
  }

  /// The same motion with u inserted `times` times (Boehm). Throws std::invalid_argument when u is
  /// outside the domain or the multiplicity would exceed what the constructor allows.
  BSplineMotion insert_knot(const T& u, int times = 1) const {
    if (!(u >= t0() && u <= t1()))
      throw std::invalid_argument("BSplineMotion::insert_knot: the knot must lie in the domain");
    if (times < 0) throw std::invalid_argument("BSplineMotion::insert_knot: negative count");
    std::vector<Pose<T>> p = poses_;
    std::vector<T> U = knots_;
    const int d = degree_;
    for (int time = 0; time < times; ++time) {
      const int k = find_span(d, std::span<const T>(U), u);
      std::vector<Pose<T>> q(p.size() + 1);
      for (int i = 0; i <= k - d; ++i) q[i] = p[i];
      for (int i = k - d + 1; i <= k; ++i) {
        const T alpha = (u - U[i]) / (U[i + d] - U[i]);
        q[i] = p[i] * alpha + p[i - 1] * (T(1) - alpha);
      }
      for (std::size_t i = static_cast<std::size_t>(k) + 1; i < q.size(); ++i) q[i] = p[i - 1];
      U.insert(U.begin() + k + 1, u);
      p = std::move(q);
    }
    return BSplineMotion(std::move(p), std::move(U), d);  // re-validates the multiplicities
  }

  /// The Bézier pieces, one per non-empty span [u_k, u_{k+1}] of the domain, each on that
  /// domain: control pose i is the blossom b(u_k^{d−i}, u_{k+1}^{i}), computed by de Boor's
  /// algorithm with one parameter per level.
  std::vector<BezierMotion<T>> to_bezier_segments() const {
    std::vector<BezierMotion<T>> out;
    const int d = degree_;
    const int m = static_cast<int>(poses_.size());
    for (int k = d; k < m; ++k) {
      if (!(knots_[k] < knots_[k + 1])) continue;
      std::vector<Pose<T>> bez;
      bez.reserve(static_cast<std::size_t>(d + 1));
      for (int i = 0; i <= d; ++i) bez.push_back(blossom(k, d - i, i));
      out.emplace_back(std::move(bez), knots_[k], knots_[k + 1]);
    }
    return out;
  }

  /// A motion with f applied to every control pose (same knots).
  template <class F>
  BSplineMotion map_control_poses(F f) const {
    return BSplineMotion(motion_detail::mapped_poses(poses_, f), knots_, degree_);
  }

  /// max_i S̄_i S_i (see BezierMotion::reference_norm).
  T reference_norm() const { return motion_detail::max_norm(poses_); }

 private:
  // Blossom of span k at (u_k repeated a times, u_{k+1} repeated b times), a + b = d.
  Pose<T> blossom(int k, int a, int b) const {
    const int d = degree_;
    (void)b;
    motion_detail::PoseBuffer<T> buf;
    for (int j = 0; j <= d; ++j) buf[j] = poses_[j + k - d];
    for (int r = 1; r <= d; ++r) {
      const T& t = r <= a ? knots_[k] : knots_[k + 1];
      for (int j = d; j >= r; --j) {
        const T& lo = knots_[j + k - d];
        const T alpha = (t - lo) / (knots_[j + 1 + k - r] - lo);
        buf[j] = buf[j - 1] * (T(1) - alpha) + buf[j] * alpha;
      }
    }
    return buf[d];
  }

  std::vector<Pose<T>> poses_;
  std::vector<T> knots_;
  int degree_;
};

static_assert(ControlPoseMotion<BSplineMotion<double>>);
static_assert(ControlPoseMotion<BSplineMotion<Dual<double>>>);

}  // namespace g4motion
