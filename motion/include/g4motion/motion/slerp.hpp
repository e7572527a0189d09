// Slerp motions (Mullineux, Cripps & Cross 2018, Section 3): the de Casteljau tableau of Fig. 1
// with the multiplicative combination U(ŪV)^u of two poses instead of (1−u)U + uV, on the same
// n + 1 control poses. pose.hpp's slerp/pow/log/exp do the work. The control poses are first
// normalized (S_i/√(S̄_i S_i), the same transforms), as the paper suggests ("it is possible to
// multiply U by a scalar and so normalize it"): every tableau entry is then a unit pose and
// S(0), S(1) are the normalized end poses. Without it the weights compound through the tableau
// (S(1) = (ŪU)V at each level) and grow like w^(3^n).
//
// Derivatives are exact: the tableau is evaluated on nested forward-mode dual numbers (dual.hpp),
// Dual<T> for d/dt, Dual<Dual<T>> for d²/dt², Dual<Dual<Dual<T>>> for d³/dt³. No heap in
// evaluation (stack buffers of kMaxDegree + 1 poses).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/tableau_derivatives.hpp"

namespace g4motion {


/// A slerp motion of degree n ≥ 1 (n + 1 control poses) on [t0, t1]; a ControlPoseMotion
/// (concepts.hpp) with derivatives up to order 3, frame invariant for unit G (invariance.hpp).
template <class T>
class SlerpMotion {
 public:
  using Scalar = T;
  /// The highest derivative order derivative() supports (concepts.hpp).
  static constexpr int kMaxDerivativeOrder = 3;

  /// Throws std::invalid_argument for fewer than 2 poses, degree > kMaxDegree, t1 ≤ t0, or a
  /// control pose of zero norm S̄S (no logarithm).
  explicit SlerpMotion(std::vector<Pose<T>> control_poses, T t0 = T(0), T t1 = T(1))
      : poses_(std::move(control_poses)), t0_(t0), t1_(t1) {
    motion_detail::check_control_polygon(poses_.size(), t0_, t1_, "SlerpMotion");
    unit_.reserve(poses_.size());
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      if (!(poses_[i].norm().scalar > T(0)))
        throw std::invalid_argument("SlerpMotion: control pose " + std::to_string(i) +
                                    " has zero weight");
      unit_.push_back(poses_[i].normalized());
    }
    inv_length_ = T(1) / (t1_ - t0_);
  }

  int degree() const { return static_cast<int>(poses_.size()) - 1; }
  /// The control poses as given.
  const std::vector<Pose<T>>& control_poses() const { return poses_; }
  /// The normalized control poses the tableau uses.
  const std::vector<Pose<T>>& unit_control_poses() const { return unit_; }
  T t0() const { return t0_; }
  T t1() const { return t1_; }
  T local_parameter(const T& t) const { return (t - t0_) * inv_length_; }

  /// S(t): the multiplicative de Casteljau tableau, each entry U(ŪV)^u. Throws std::domain_error
  /// where some ŪV is a rotation through 2π (log undefined).
  Pose<T> evaluate(const T& t) const { return tableau<T>(local_parameter(t)); }
  Pose<T> operator()(const T& t) const { return evaluate(t); }

  /// d^k S/dt^k for 0 ≤ k ≤ kMaxDerivativeOrder, exact (dual numbers); std::invalid_argument
  /// for other orders.
  Pose<T> derivative(const T& t, int order = 1) const {
    return motion_detail::nested_dual_derivative(tableau_of(), local_parameter(t), inv_length_, order,
                                                 "SlerpMotion::derivative");
  }

  /// S, S', S'' from one pass of the tableau on Dual<Dual<T>>.
  PoseDerivatives<T> evaluate_with_derivatives(const T& t) const {
    return motion_detail::nested_dual_derivatives(tableau_of(), local_parameter(t), inv_length_);
  }

  /// Batched evaluation: out[i] = S(ts[i]). Throws std::invalid_argument if the sizes differ.
  void evaluate(std::span<const T> ts, std::span<Pose<T>> out) const {
    motion_detail::evaluate_each(*this, ts, out, "SlerpMotion");
  }

  /// A motion with f applied to every control pose (same domain; normalized again).
  template <class F>
  SlerpMotion map_control_poses(F f) const {
    return SlerpMotion(motion_detail::mapped_poses(poses_, f), t0_, t1_);
  }

  /// 1: the motion is made of unit poses.
  T reference_norm() const { return T(1); }

 private:
  template <class S>
  Pose<S> tableau(const S& u) const {
    const int n = degree();
    motion_detail::PoseBuffer<S> b;
    for (int i = 0; i <= n; ++i) b[i] = unit_[i].template cast<S>();
    for (int r = 1; r <= n; ++r)
      for (int i = 0; i <= n - r; ++i) b[i] = slerp(b[i], b[i + 1], u);
    return b[0];
  }

  // The tableau as a callable generic in its scalar (tableau_derivatives.hpp).
  auto tableau_of() const {
    return [this](const auto& u) { return this->template tableau<std::remove_cvref_t<decltype(u)>>(u); };
  }

  std::vector<Pose<T>> poses_;
  std::vector<Pose<T>> unit_;
  T t0_, t1_, inv_length_;
};

static_assert(ControlPoseMotion<SlerpMotion<double>>);
static_assert(ControlPoseMotion<SlerpMotion<Dual<double>>>);

}  // namespace g4motion
