// Exact derivatives of de Casteljau tableaux that are generic in their scalar (slerp.hpp,
// product_bezier.hpp): the tableau is evaluated on nested forward-mode dual numbers (dual.hpp),
// Dual<T> for d/dt, Dual<Dual<T>> for d²/dt², Dual<Dual<Dual<T>>> for d³/dt³, with every
// infinitesimal seeded with the rate du/dt. No heap.
#pragma once

#include <stdexcept>
#include <string>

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

}  // namespace motion_detail
}  // namespace g4motion
