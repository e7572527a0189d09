// The motions given by a de Casteljau tableau of unit poses that is generic in its scalar (the
// slerp motion, slerp.hpp, and the product Bézier motion, product_bezier.hpp; Mullineux, Cripps &
// Cross 2018, Section 3): TableauMotion holds what they share — the n + 1 control poses as given
// and normalized (S_i/√(S̄_i S_i)), the domain, evaluation and exact derivatives. The derivatives
// come from the tableau evaluated on nested forward-mode dual numbers (dual.hpp), Dual<T> for d/dt,
// Dual<Dual<T>> for d²/dt², Dual<Dual<Dual<T>>> for d³/dt³, with every infinitesimal seeded with
// the rate du/dt. No heap in evaluation.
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
#include "g4motion/motion/dual.hpp"

namespace g4motion {

namespace motion_detail {

template <class T, int K>
struct NestedDualT {
  using type = Dual<typename NestedDualT<T, K - 1>::type>;
};
template <class T>
struct NestedDualT<T, 0> {
  using type = T;
};
/// T wrapped in K dual layers.
template <class T, int K>
using NestedDual = typename NestedDualT<T, K>::type;

/// The variable u + h·η₁ + h·η₂ + ... (every infinitesimal seeded with the same rate h).
template <class T, int K>
NestedDual<T, K> seed(const T& u, const T& h) {
  if constexpr (K == 0) {
    (void)h;
    return u;
  } else {
    return NestedDual<T, K>(seed<T, K - 1>(u, h), NestedDual<T, K - 1>(h));
  }
}
/// The coefficient of η₁η₂…η_K (for the seed above: f^{(K)}·h^K).
template <class T, int K>
T top_coefficient(const NestedDual<T, K>& x) {
  if constexpr (K == 0) {
    return x;
  } else {
    return top_coefficient<T, K - 1>(x.b);
  }
}
/// The coefficient of η₁…η_j in the η_{j+1}…η_K-free part (j ≤ K): f^{(j)} h^j.
template <class T, int K>
T coefficient(const NestedDual<T, K>& x, int j) {
  if constexpr (K == 0) {
    (void)j;
    return x;
  } else {
    // Outer layer η_K: x = x.a + x.b η_K. Coefficients not involving η_K live in x.a.
    if (j == K) return top_coefficient<T, K - 1>(x.b);
    return coefficient<T, K - 1>(x.a, j);
  }
}


// Exact derivatives of a tableau u ↦ Pose<S> that is generic in its scalar S (the slerp and
// product-Bézier tableaux), u the local parameter with du/dt = rate.

/// d^K/dt^K: the η₁…η_K coefficient of the tableau on NestedDual<T, K>.
template <class T, int K, class Tableau>
Pose<T> nested_dual_derivative(const Tableau& tableau, const T& u, const T& rate) {
  const auto s = tableau(seed<T, K>(u, rate));
  Pose<T> out;
  for (int i = 0; i < 8; ++i) out[i] = top_coefficient<T, K>(s[i]);
  return out;
}

/// d^k/dt^k for 0 ≤ k ≤ 3; std::invalid_argument ("<who>: ...") for other orders.
template <class T, class Tableau>
Pose<T> nested_dual_derivative(const Tableau& tableau, const T& u, const T& rate, int order,
                               const char* who) {
  check_order(order, who);
  switch (order) {
    case 0: return tableau(u);
    case 1: return nested_dual_derivative<T, 1>(tableau, u, rate);
    case 2: return nested_dual_derivative<T, 2>(tableau, u, rate);
    case 3: return nested_dual_derivative<T, 3>(tableau, u, rate);
    default:
      throw std::invalid_argument(std::string(who) + ": orders above 3 are not supported");
  }
}

/// S, S′, S″ from one pass of the tableau on Dual<Dual<T>>.
template <class T, class Tableau>
PoseDerivatives<T> nested_dual_derivatives(const Tableau& tableau, const T& u, const T& rate) {
  const auto s = tableau(seed<T, 2>(u, rate));
  PoseDerivatives<T> out;
  for (int i = 0; i < 8; ++i) {
    out.pose[i] = coefficient<T, 2>(s[i], 0);
    out.first[i] = coefficient<T, 2>(s[i], 1);
    out.second[i] = coefficient<T, 2>(s[i], 2);
  }
  return out;
}

/// The names a motion's error messages start with: the motion's and its derivative()'s.
struct MotionNames {
  const char* motion;
  const char* derivative;
};

/// The common part of a tableau motion of degree n ≥ 1 on [t0, t1] (file comment), for Derived =
/// the motion, which defines `template <class S> Pose<S> tableau(const S& u) const`, the tableau
/// at the local parameter u ∈ [0, 1] on any scalar S (T and the dual numbers of the derivatives),
/// from unit_control_poses(), and names itself in kNames.
template <class Derived, class T>
class TableauMotion {
 public:
  using Scalar = T;
  /// The highest derivative order derivative() supports (concepts.hpp).
  static constexpr int kMaxDerivativeOrder = 3;

  int degree() const { return static_cast<int>(poses_.size()) - 1; }
  /// The control poses as given.
  const std::vector<Pose<T>>& control_poses() const { return poses_; }
  /// The normalized control poses.
  const std::vector<Pose<T>>& unit_control_poses() const { return unit_; }
  T t0() const { return t0_; }
  T t1() const { return t1_; }
  T local_parameter(const T& t) const { return (t - t0_) * inv_length_; }

  /// S(t), the tableau at the local parameter of t.
  Pose<T> evaluate(const T& t) const { return self().template tableau<T>(local_parameter(t)); }
  Pose<T> operator()(const T& t) const { return evaluate(t); }

  /// d^k S/dt^k for 0 ≤ k ≤ kMaxDerivativeOrder, exact (dual numbers); std::invalid_argument
  /// for other orders.
  Pose<T> derivative(const T& t, int order = 1) const {
    return nested_dual_derivative(tableau_of(), local_parameter(t), inv_length_, order,
                                  Derived::kNames.derivative);
  }

  /// S, S', S'' from one pass of the tableau on Dual<Dual<T>>.
  PoseDerivatives<T> evaluate_with_derivatives(const T& t) const {
    return nested_dual_derivatives(tableau_of(), local_parameter(t), inv_length_);
  }

  /// Batched evaluation: out[i] = S(ts[i]). Throws std::invalid_argument if the sizes differ.
  void evaluate(std::span<const T> ts, std::span<Pose<T>> out) const {
    evaluate_each(*this, ts, out, Derived::kNames.motion);
  }

  /// 1: the motion is made of unit poses.
  T reference_norm() const { return T(1); }

 protected:
  /// Throws std::invalid_argument for fewer than 2 poses, degree > kMaxDegree, t1 ≤ t0, or a
  /// control pose of zero norm S̄S (no logarithm, no normalization).
  TableauMotion(std::vector<Pose<T>> control_poses, T t0, T t1)
      : poses_(std::move(control_poses)), t0_(t0), t1_(t1) {
    check_control_polygon(poses_.size(), t0_, t1_, Derived::kNames.motion);
    unit_.reserve(poses_.size());
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      if (!(poses_[i].norm().scalar > T(0)))
        throw std::invalid_argument(std::string(Derived::kNames.motion) + ": control pose " +
                                    std::to_string(i) + " has zero weight");
      unit_.push_back(poses_[i].normalized());
    }
    inv_length_ = T(1) / (t1_ - t0_);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
  // The tableau as a callable generic in its scalar.
  auto tableau_of() const {
    return [this](const auto& u) {
      return self().template tableau<std::remove_cvref_t<decltype(u)>>(u);
    };
  }

  std::vector<Pose<T>> poses_;
  std::vector<Pose<T>> unit_;
  T t0_, t1_, inv_length_;
};

}  // namespace motion_detail
}  // namespace g4motion
