// AnyMotion: a motion of any type behind one value type that models Motion (concepts.hpp) for
// double. The concrete motion is held shared and immutable with a table of its operations, so
// the generic code (kinematics, metrics, invariance) takes it as it takes the concrete type; a
// batch of parameters is evaluated in the concrete type (no indirection per pose). It is what a
// motion file describes, what a comparison method builds and what Python holds.
#pragma once

#include <algorithm>
#include <concepts>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/motion/concepts.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion {

class AnyMotion {
 public:
  using Scalar = double;
  /// The order every held motion offers (Motion needs S″; the metrics and kinematics no more).
  static constexpr int kMaxDerivativeOrder = 2;

  template <class M>
  requires(!std::same_as<std::remove_cvref_t<M>, AnyMotion> && Motion<std::remove_cvref_t<M>> &&
           std::same_as<typename std::remove_cvref_t<M>::Scalar, double>)
      AnyMotion(M&& motion);  // NOLINT(google-explicit-constructor): a motion is an AnyMotion

  double t0() const { return t0_; }
  double t1() const { return t1_; }
  Pose<double> evaluate(const double& t) const { return ops_->evaluate(held_.get(), t); }
  Pose<double> operator()(const double& t) const { return evaluate(t); }
  /// d^k S/dt^k for 0 ≤ k ≤ 2; std::invalid_argument otherwise.
  Pose<double> derivative(const double& t, int k) const {
    if (k < 0 || k > kMaxDerivativeOrder)
      throw std::invalid_argument("AnyMotion::derivative: order must be in [0, 2]");
    return ops_->derivative(held_.get(), t, k);
  }
  PoseDerivatives<double> evaluate_with_derivatives(const double& t) const {
    return ops_->with_derivatives(held_.get(), t);
  }
  double reference_norm() const { return reference_norm_; }
  /// t0, the interior breakpoints (or knots), t1 (metrics.hpp's smooth_pieces of the held motion).
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// out[i] = S(ts[i]), in the held type (its batched evaluate where it has one).
  void evaluate(std::span<const double> ts, std::span<Pose<double>> out) const {
    ops_->evaluate_batch(held_.get(), ts, out);
  }
  /// metrics.hpp's frame defects (world change, body change) when the held motion is a
  /// ControlPoseMotion (its control poses mapped), else nullopt.
  std::optional<FrameDefects<double>> control_pose_frame_defects(const Pose<double>& world,
                                                                 const Pose<double>& body,
                                                                 int samples = 64) const {
    return ops_->frame_defects(held_.get(), world, body, samples);
  }
  /// The held motion if it is an M, else nullptr (as std::any_cast of a pointer).
  template <class M>
  const M* target() const {
    return ops_ == ops_for<M>() ? static_cast<const M*>(held_.get()) : nullptr;
  }

 private:
  struct Ops {
    Pose<double> (*evaluate)(const void*, double);
    Pose<double> (*derivative)(const void*, double, int);
    PoseDerivatives<double> (*with_derivatives)(const void*, double);
    void (*evaluate_batch)(const void*, std::span<const double>, std::span<Pose<double>>);
    std::optional<FrameDefects<double>> (*frame_defects)(const void*, const Pose<double>&,
                                                         const Pose<double>&, int);
  };
  template <class M>
  static const Ops* ops_for();

  std::shared_ptr<const void> held_;
  const Ops* ops_ = nullptr;
  double t0_ = 0, t1_ = 1, reference_norm_ = 1;
  std::vector<double> breakpoints_;
};

static_assert(Motion<AnyMotion>);

template <class M>
const AnyMotion::Ops* AnyMotion::ops_for() {
  static const Ops ops{
      [](const void* p, double t) { return static_cast<const M*>(p)->evaluate(t); },
      [](const void* p, double t, int k) { return static_cast<const M*>(p)->derivative(t, k); },
      [](const void* p, double t) {
        return static_cast<const M*>(p)->evaluate_with_derivatives(t);
      },
      [](const void* p, std::span<const double> ts, std::span<Pose<double>> out) {
        const M& m = *static_cast<const M*>(p);
        if constexpr (requires { m.evaluate(ts, out); })
          m.evaluate(ts, out);
        else
          motion_detail::evaluate_each(m, ts, out, "AnyMotion");
      },
      [](const void* p, const Pose<double>& world, const Pose<double>& body,
         int samples) -> std::optional<FrameDefects<double>> {
        if constexpr (ControlPoseMotion<M>) {
          const M& m = *static_cast<const M*>(p);
          return FrameDefects<double>{invariance_defect(m, world, Frame::kWorld, samples),
                                      invariance_defect(m, body, Frame::kBody, samples)};
        } else {
          (void)p, (void)world, (void)body, (void)samples;
          return std::nullopt;
        }
      }};
  return &ops;
}

template <class M>
requires(
    !std::same_as<std::remove_cvref_t<M>, AnyMotion> && Motion<std::remove_cvref_t<M>> &&
    std::same_as<typename std::remove_cvref_t<M>::Scalar, double>) AnyMotion::AnyMotion(M&& motion)
    : t0_(motion.t0()), t1_(motion.t1()), reference_norm_(motion.reference_norm()) {
  using H = std::remove_cvref_t<M>;
  breakpoints_ = motion_detail::smooth_pieces(motion);
  held_ = std::make_shared<const H>(std::forward<M>(motion));
  ops_ = ops_for<H>();
}

}  // namespace g4motion
