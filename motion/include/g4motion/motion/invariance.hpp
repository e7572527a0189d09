// Frame changes. In this algebra S_A S_B applies S_A first (conventions.md), so a change of the
// world frame — a fixed pose G applied after every pose — maps each control pose S_i to S_i G, and
// a change of the body frame (G applied first) maps S_i to G S_i. The additive motions (Bézier,
// B-spline) are linear in the control poses, so S(t) ↦ S(t) G (resp. G S(t)) exactly for any G.
// The slerp motion: with a unit G (ḠG = 1), (S_i G)‾(S_j G) = Ḡ(S̄_i S_j)G and
// (ḠXG)^u = Ḡ X^u G, so each slerp, hence the whole tableau, transforms the same way.
#pragma once

#include <algorithm>
#include <cmath>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/concepts.hpp"

namespace g4motion {

enum class Frame { kWorld, kBody };

/// The motion with every control pose S_i replaced by S_i G (world) or G S_i (body), through
/// ControlPoseMotion's map_control_poses (concepts.hpp).
template <ControlPoseMotion M, class T = typename M::Scalar>
M change_frame(const M& m, const Pose<T>& g, Frame frame) {
  if (frame == Frame::kWorld) return m.map_control_poses([&](const Pose<T>& s) { return s * g; });
  return m.map_control_poses([&](const Pose<T>& s) { return g * s; });
}

/// max over `samples` + 1 equally spaced t of max_k |(S'(t))_k − (S(t)G or GS(t))_k| where S' is
/// the motion of the changed control poses: 0 up to rounding when the motion is invariant.
template <ControlPoseMotion M, class T = typename M::Scalar>
T invariance_defect(const M& m, const Pose<T>& g, Frame frame, int samples = 64) {
  using std::abs;
  const M changed = change_frame(m, g, frame);
  T worst(0);
  for (int i = 0; i <= samples; ++i) {
    const T t = m.t0() + (m.t1() - m.t0()) * T(static_cast<double>(i) / samples);
    const Pose<T> s = m.evaluate(t);
    const Pose<T> expected = frame == Frame::kWorld ? s * g : g * s;
    const Pose<T> got = changed.evaluate(t);
    for (int k = 0; k < 8; ++k) worst = std::max<T>(worst, abs(got[k] - expected[k]));
  }
  return worst;
}

}  // namespace g4motion
