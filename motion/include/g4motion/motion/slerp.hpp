// Slerp motions (Mullineux, Cripps & Cross 2018, Section 3): the de Casteljau tableau of Fig. 1
// with the multiplicative combination U(ŪV)^u of two poses instead of (1−u)U + uV, on the same
// n + 1 control poses. pose.hpp's slerp/pow/log/exp do the work. The control poses are first
// normalized (S_i/√(S̄_i S_i), the same transforms), as the paper suggests ("it is possible to
// multiply U by a scalar and so normalize it"): every tableau entry is then a unit pose and
// S(0), S(1) are the normalized end poses. Without it the weights compound through the tableau
// (S(1) = (ŪU)V at each level) and grow like w^(3^n).
//
// Derivatives are exact: the tableau is evaluated on nested forward-mode dual numbers
// (tableau_motion.hpp, which holds what this motion shares with product_bezier.hpp). No heap in
// evaluation (stack buffers of kMaxDegree + 1 poses).
#pragma once

#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/tableau_motion.hpp"

namespace g4motion {

/// A slerp motion of degree n ≥ 1 (n + 1 control poses) on [t0, t1]; a ControlPoseMotion
/// (concepts.hpp) with derivatives up to order 3, frame invariant for unit G (invariance.hpp).
/// evaluate(t) throws std::domain_error where some ŪV of the tableau is a rotation through 2π
/// (log undefined).
template <class T>
class SlerpMotion : public motion_detail::TableauMotion<SlerpMotion<T>, T> {
 public:
  static constexpr motion_detail::MotionNames kNames{"SlerpMotion", "SlerpMotion::derivative"};

  /// The checks of TableauMotion (tableau_motion.hpp).
  explicit SlerpMotion(std::vector<Pose<T>> control_poses, T t0 = T(0), T t1 = T(1))
      : SlerpMotion::TableauMotion(std::move(control_poses), t0, t1) {}

  /// A motion with f applied to every control pose (same domain; normalized again).
  template <class F>
  SlerpMotion map_control_poses(F f) const {
    return SlerpMotion(motion_detail::mapped_poses(this->control_poses(), f), this->t0(),
                       this->t1());
  }

  /// The multiplicative de Casteljau tableau at u, each entry U(ŪV)^u.
  template <class S>
  Pose<S> tableau(const S& u) const {
    const int n = this->degree();
    const std::vector<Pose<T>>& unit = this->unit_control_poses();
    motion_detail::PoseBuffer<S> b;
    for (int i = 0; i <= n; ++i) b[i] = unit[i].template cast<S>();
    for (int r = 1; r <= n; ++r)
      for (int i = 0; i <= n - r; ++i) b[i] = slerp(b[i], b[i + 1], u);
    return b[0];
  }
};

static_assert(ControlPoseMotion<SlerpMotion<double>>);
static_assert(ControlPoseMotion<SlerpMotion<Dual<double>>>);

}  // namespace g4motion
