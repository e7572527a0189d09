// Bézier motions (Mullineux, Cripps & Cross 2018, Section 3): the additive combination of n + 1
// control poses with Bernstein weights, S(t) = Σ_j N_j(u) S_j, N_j(u) = C(n,j)(1−u)^{n−j} u^j
// (eqs. (5)–(6)), on a parameter domain [t0, t1] with u = (t − t0)/(t1 − t0).
//
// Evaluation (Bernstein sum, de Casteljau tableau of Fig. 1, derivatives) uses no heap memory:
// the work buffers are std::arrays of kMaxDegree + 1 poses (common.hpp). Outside [t0, t1] the
// polynomial is extrapolated (finite differences at the ends need that).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/dual.hpp"

namespace g4motion {

/// The Bernstein polynomial B_{n,i}(u) = C(n,i)(1−u)^{n−i}u^i of eq. (6); 0 for i outside [0,n].
template <class T>
T bernstein(int n, int i, const T& u) {
  if (n < 0 || i < 0 || i > n) return T(0);
  T r = T(binomial(n, i));
  const T v = T(1) - u;
  for (int k = 0; k < i; ++k) r = r * u;
  for (int k = 0; k < n - i; ++k) r = r * v;
  return r;
}

namespace motion_detail {

/// Σ_{i=0}^{m} C(m,i)(1−u)^{m−i}u^i b[i], by Horner's rule in the ratio u/(1−u) (or (1−u)/u for
/// u > ½, so the ratio stays at most 1 in [0, 1]); `scaled` says whether the b[i] already carry
/// the factors C(m,i).
template <class T>
Coeffs<T> bernstein_sum(const Coeffs<T>* b, int m, const T& u, bool scaled) {
  const T v = T(1) - u;
  Coeffs<T> acc;
  T power(1);
  const bool low = u <= T(0.5);
  const T s = low ? T(u / v) : T(v / u);
  acc = low ? b[m] : b[0];
  double c = 1.0;  // C(m, i), running down from i = m (low) or up from i = 0
  for (int step = 1; step <= m; ++step) {
    const int i = low ? m - step : step;
    c = low ? c * static_cast<double>(i + 1) / static_cast<double>(m - i)
            : c * static_cast<double>(m - i + 1) / static_cast<double>(i);
    const T ci = scaled ? T(1) : T(c);
    for (int k = 0; k < 8; ++k) acc[k] = acc[k] * s + ci * b[i][k];
    power = power * (low ? v : u);
  }
  for (int k = 0; k < 8; ++k) acc[k] = acc[k] * power;
  return acc;
}

}  // namespace motion_detail

/// A Bézier motion of degree n ≥ 1 (n + 1 control poses) on [t0, t1]; a ControlPoseMotion
/// (concepts.hpp) with derivatives of every order.
template <class T>
class BezierMotion {
 public:
  using Scalar = T;
  /// derivative(t, k) exists for every k ≥ 0 (zero for k > n).
  static constexpr int kMaxDerivativeOrder = kAnyDerivativeOrder;

  /// Throws std::invalid_argument for fewer than 2 poses, more than kMaxDegree + 1, or t1 ≤ t0.
  explicit BezierMotion(std::vector<Pose<T>> control_poses, T t0 = T(0), T t1 = T(1))
      : poses_(std::move(control_poses)), t0_(t0), t1_(t1) {
    motion_detail::check_control_polygon(poses_.size(), t0_, t1_, "BezierMotion");
    inv_length_ = T(1) / (t1_ - t0_);
    const int n = degree();
    scaled_.reserve(poses_.size());
    for (int i = 0; i <= n; ++i) scaled_.push_back((poses_[i] * T(binomial(n, i))).coefficients());
  }

  int degree() const { return static_cast<int>(poses_.size()) - 1; }
  const std::vector<Pose<T>>& control_poses() const { return poses_; }
  T t0() const { return t0_; }
  T t1() const { return t1_; }
  /// The local parameter u = (t − t0)/(t1 − t0).
  T local_parameter(const T& t) const { return (t - t0_) * inv_length_; }

  /// S(t) as the Bernstein sum of eqs. (5)–(6) (Horner's rule in u/(1−u)). No heap.
  Pose<T> evaluate(const T& t) const {
    return Pose<T>(
        motion_detail::bernstein_sum(scaled_.data(), degree(), local_parameter(t), true));
  }
  Pose<T> operator()(const T& t) const { return evaluate(t); }

  /// S(t) by the additive de Casteljau tableau of Fig. 1: each entry (1−u)U + uV. No heap.
  Pose<T> evaluate_de_casteljau(const T& t) const {
    const T u = local_parameter(t);
    const T v = T(1) - u;
    motion_detail::CoeffBuffer<T> b;
    const int n = degree();
    for (int i = 0; i <= n; ++i) b[i] = poses_[i].coefficients();
    for (int r = 1; r <= n; ++r)
      for (int i = 0; i <= n - r; ++i) b[i] = motion_detail::combine(v, b[i], u, b[i + 1]);
    return Pose<T>(b[0]);
  }

  /// d^k S/dt^k (k ≥ 0, with respect to t on [t0, t1]) through the hodograph:
  /// S^{(k)} = n!/(n−k)! (t1−t0)^{−k} Σ_i B_{n−k,i}(u) Δ^k S_i; zero for k > n. No heap.
  Pose<T> derivative(const T& t, int order = 1) const {
    motion_detail::check_order(order, "BezierMotion::derivative");
    if (order == 0) return evaluate(t);
    const int n = degree();
    if (order > n) return Pose<T>::zero();
    motion_detail::CoeffBuffer<T> b;
    for (int i = 0; i <= n; ++i) b[i] = poses_[i].coefficients();
    T factor(1);
    for (int r = 1; r <= order; ++r) {
      for (int i = 0; i <= n - r; ++i) b[i] = motion_detail::combine(T(1), b[i + 1], T(-1), b[i]);
      factor = factor * T(n - r + 1) * inv_length_;
    }
    return Pose<T>(motion_detail::bernstein_sum(b.data(), n - order, local_parameter(t), false)) *
           factor;
  }

  /// S, S' and S'' at t.
  PoseDerivatives<T> evaluate_with_derivatives(const T& t) const {
    return {evaluate(t), derivative(t, 1), derivative(t, 2)};
  }

  /// Batched evaluation: out[i] = S(ts[i]). Throws std::invalid_argument if the sizes differ.
  void evaluate(std::span<const T> ts, std::span<Pose<T>> out) const {
    motion_detail::evaluate_each(*this, ts, out, "BezierMotion");
  }
  /// out.size() samples equally spaced over [t0, t1], both ends included (one sample: t0).
  /// For degree ≤ kTaylorSamplingMaxDegree the motion is first rewritten as its Taylor polynomial
  /// about the mid-parameter, S = Σ_k c_k (u − ½)^k with c_k = S^{(k)}(½)/k! (exact, |u − ½| ≤ ½,
  /// so the rounding stays within a few ulps of the Bernstein sum's), and each sample costs one
  /// Horner pass; above it, the Bernstein sum is used per sample. No heap.
  static constexpr int kTaylorSamplingMaxDegree = 12;
  void sample_uniform(std::span<Pose<T>> out) const {
    const std::size_t m = out.size();
    if (m == 0) return;
    if (m == 1) {
      out[0] = evaluate(t0_);
      return;
    }
    const int n = degree();
    const T step = T(1) / T(static_cast<double>(m - 1));
    if (n > kTaylorSamplingMaxDegree) {
      for (std::size_t i = 0; i < m; ++i) {
        const T u = (i + 1 == m) ? T(1) : T(static_cast<double>(i)) * step;
        out[i] = Pose<T>(motion_detail::bernstein_sum(scaled_.data(), n, u, true));
      }
      return;
    }
    // c_k = (t1 − t0)^k S^{(k)}(t_mid)/k!  (derivatives with respect to u).
    motion_detail::CoeffBuffer<T> c;
    const T mid = t0_ + (t1_ - t0_) * T(0.5);
    T scale(1);
    for (int k = 0; k <= n; ++k) {
      c[k] = (derivative(mid, k) * scale).coefficients();
      scale = scale * (t1_ - t0_) / T(k + 1);
    }
    for (std::size_t i = 0; i < m; ++i) {
      const T w = ((i + 1 == m) ? T(1) : T(static_cast<double>(i)) * step) - T(0.5);
      motion_detail::Coeffs<T> acc = c[n];
      for (int k = n - 1; k >= 0; --k)
        for (int j = 0; j < 8; ++j) acc[j] = acc[j] * w + c[k][j];
      out[i] = Pose<T>(acc);
    }
  }

  /// The same motion as a Bézier motion of degree n + 1:
  /// Q_i = (i/(n+1)) S_{i−1} + (1 − i/(n+1)) S_i.
  BezierMotion elevate_degree() const {
    const int n = degree();
    std::vector<Pose<T>> q;
    q.reserve(poses_.size() + 1);
    q.push_back(poses_[0]);
    for (int i = 1; i <= n; ++i) {
      const T a = T(static_cast<double>(i) / static_cast<double>(n + 1));
      q.push_back(poses_[i - 1] * a + poses_[i] * (T(1) - a));
    }
    q.push_back(poses_[n]);
    return BezierMotion(std::move(q), t0_, t1_);
  }

  /// Split at t0 < t < t1 (de Casteljau): the two halves on [t0, t] and [t, t1], each equal to
  /// this motion there. Throws std::invalid_argument if t is not strictly inside the domain.
  std::pair<BezierMotion, BezierMotion> subdivide(const T& t) const {
    if (!(t > t0_ && t < t1_))
      throw std::invalid_argument(
          "BezierMotion::subdivide: the parameter must lie inside (t0, t1)");
    const T u = local_parameter(t);
    const T v = T(1) - u;
    const int n = degree();
    std::vector<Pose<T>> b(poses_), left(poses_.size()), right(poses_.size());
    left[0] = b[0];
    right[n] = b[n];
    for (int r = 1; r <= n; ++r) {
      for (int i = 0; i <= n - r; ++i) b[i] = b[i] * v + b[i + 1] * u;
      left[r] = b[0];
      right[n - r] = b[n - r];
    }
    return {BezierMotion(std::move(left), t0_, t), BezierMotion(std::move(right), t, t1_)};
  }

  /// The same parametrized motion on a new domain [t0, t1] (control poses unchanged).
  BezierMotion with_domain(const T& t0, const T& t1) const { return BezierMotion(poses_, t0, t1); }

  /// A motion with f applied to every control pose (e.g. a change of frame, invariance.hpp).
  template <class F>
  BezierMotion map_control_poses(F f) const {
    return BezierMotion(motion_detail::mapped_poses(poses_, f), t0_, t1_);
  }

  /// max_i S̄_i S_i: the scale against which a small norm S̄(t)S(t) counts as degenerate.
  T reference_norm() const { return motion_detail::max_norm(poses_); }

 private:
  std::vector<Pose<T>> poses_;
  std::vector<motion_detail::Coeffs<T>> scaled_;  // C(n,i) S_i, for the Horner evaluation
  T t0_, t1_, inv_length_;
};

static_assert(ControlPoseMotion<BezierMotion<double>>);
static_assert(ControlPoseMotion<BezierMotion<Dual<double>>>);

}  // namespace g4motion
