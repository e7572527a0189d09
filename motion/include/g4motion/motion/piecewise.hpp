// A motion made of segments on consecutive parameter domains [t_0, t_1], [t_1, t_2], ...,
// [t_{K−1}, t_K]: the shape of every piecewise comparison method (screw_bezier and product_bezier
// of fitting/lie_methods.hpp: one cubic per pair of consecutive constrained poses).
//
// PiecewiseMotion<Segment> models the Motion concept (concepts.hpp) whenever Segment does, and
// ControlPoseMotion when Segment does (map_control_poses maps every segment). At a breakpoint t_k
// (0 < k < K) evaluation and derivatives are those of the segment to the right, [t_k, t_{k+1}]
// (concepts.hpp: "the derivative of the piece to the right"); at t_K, and beyond it, the last
// segment; below t_0 the first (each segment extrapolates as its type does). The segment is found
// by binary search over the interior breakpoints; evaluation allocates nothing.
//
// Nothing here makes the segments meet: continuity (S, S′, ...) at the breakpoints is the business
// of whoever builds the segments (lie_methods.hpp makes its motions C¹ and tests it).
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
#include "g4motion/motion/slerp.hpp"

namespace g4motion {

template <class Segment>
class PiecewiseMotion {
 public:
  using Scalar = typename Segment::Scalar;
  using T = Scalar;
  /// That of the segments (concepts.hpp).
  static constexpr int kMaxDerivativeOrder = Segment::kMaxDerivativeOrder;

  /// Throws std::invalid_argument when there is no segment or when segment k + 1 does not start
  /// exactly where segment k ends (t1() of one == t0() of the next).
  explicit PiecewiseMotion(std::vector<Segment> segments) : segments_(std::move(segments)) {
    if (segments_.empty())
      throw std::invalid_argument("PiecewiseMotion: at least one segment is required");
    breakpoints_.reserve(segments_.size() + 1);
    breakpoints_.push_back(segments_.front().t0());
    for (std::size_t k = 0; k < segments_.size(); ++k) {
      if (k > 0 && !(segments_[k].t0() == segments_[k - 1].t1()))
        throw std::invalid_argument("PiecewiseMotion: segment " + std::to_string(k) +
                                    " does not start where segment " + std::to_string(k - 1) +
                                    " ends");
      breakpoints_.push_back(segments_[k].t1());
    }
  }

  std::size_t segment_count() const { return segments_.size(); }
  const std::vector<Segment>& segments() const { return segments_; }
  const Segment& segment(std::size_t k) const { return segments_.at(k); }
  /// t_0 < t_1 < ... < t_K (K = segment_count()).
  const std::vector<T>& breakpoints() const { return breakpoints_; }
  T t0() const { return breakpoints_.front(); }
  T t1() const { return breakpoints_.back(); }

  /// The index of the segment that evaluates t: the number of interior breakpoints t_1..t_{K−1}
  /// at or below t (so a breakpoint belongs to the segment on its right, t_K to the last).
  std::size_t segment_index(const T& t) const {
    const auto first = breakpoints_.begin() + 1;
    const auto last = breakpoints_.end() - 1;
    return static_cast<std::size_t>(std::upper_bound(first, last, t) - first);
  }
  const Segment& segment_at(const T& t) const { return segments_[segment_index(t)]; }

  Pose<T> evaluate(const T& t) const { return segment_at(t).evaluate(t); }
  Pose<T> operator()(const T& t) const { return evaluate(t); }
  /// d^k S/dt^k of the segment that evaluates t (concepts.hpp).
  Pose<T> derivative(const T& t, int order = 1) const {
    motion_detail::check_order(order, "PiecewiseMotion::derivative");
    return segment_at(t).derivative(t, order);
  }
  PoseDerivatives<T> evaluate_with_derivatives(const T& t) const {
    return segment_at(t).evaluate_with_derivatives(t);
  }
  /// Batched evaluation: out[i] = S(ts[i]). Throws std::invalid_argument if the sizes differ.
  void evaluate(std::span<const T> ts, std::span<Pose<T>> out) const {
    motion_detail::evaluate_each(*this, ts, out, "PiecewiseMotion");
  }

  /// The largest reference_norm() of the segments (1 for segments of unit poses).
  T reference_norm() const {
    T w = segments_.front().reference_norm();
    for (const Segment& s : segments_)
      if (s.reference_norm() > w) w = s.reference_norm();
    return w;
  }

  /// Every segment's control poses, segment after segment (a pose shared by two segments at a
  /// breakpoint appears twice). Front and back are those of the first and last segment.
  std::vector<Pose<T>> control_poses() const
    requires requires(const Segment& s) { s.control_poses(); }
  {
    std::vector<Pose<T>> out;
    for (const Segment& s : segments_)
      for (const Pose<T>& p : s.control_poses()) out.push_back(p);
    return out;
  }

  /// The motion with f applied to every control pose of every segment (same breakpoints).
  template <class F>
  PiecewiseMotion map_control_poses(F f) const
    requires ControlPoseMotion<Segment>
  {
    std::vector<Segment> mapped;
    mapped.reserve(segments_.size());
    for (const Segment& s : segments_) mapped.push_back(s.map_control_poses(f));
    return PiecewiseMotion(std::move(mapped));
  }

 private:
  std::vector<Segment> segments_;
  std::vector<T> breakpoints_;
};

/// Segments of one degree d on the breakpoints t_0 < ... < t_K from one list of K·d + 1 control
/// poses, consecutive segments sharing their end pose: segment k is make(poses k·d .. (k+1)·d,
/// t_k, t_{k+1}), where make(std::vector<Pose<T>>, T, T) builds one segment (e.g. a SlerpMotion).
/// Throws std::invalid_argument when K < 1 or the count of poses is not K·d + 1 with d ≥ 1.
template <class T, class Make>
auto piecewise_from_control_poses(const std::vector<Pose<T>>& poses,
                                  const std::vector<T>& breakpoints, Make make) {
  using Segment = decltype(make(std::vector<Pose<T>>{}, T(0), T(1)));
  const std::size_t k = breakpoints.size() < 2 ? 0 : breakpoints.size() - 1;
  if (k == 0 || poses.size() < k + 1 || (poses.size() - 1) % k != 0)
    throw std::invalid_argument(
        "piecewise_from_control_poses: need K >= 1 segments and K*d + 1 control poses");
  const std::size_t d = (poses.size() - 1) / k;
  std::vector<Segment> segments;
  segments.reserve(k);
  for (std::size_t s = 0; s < k; ++s) {
    std::vector<Pose<T>> part(poses.begin() + static_cast<std::ptrdiff_t>(s * d),
                              poses.begin() + static_cast<std::ptrdiff_t>((s + 1) * d + 1));
    segments.push_back(make(std::move(part), breakpoints[s], breakpoints[s + 1]));
  }
  return PiecewiseMotion<Segment>(std::move(segments));
}

static_assert(ControlPoseMotion<PiecewiseMotion<SlerpMotion<double>>>);
static_assert(ControlPoseMotion<PiecewiseMotion<SlerpMotion<Dual<double>>>>);
static_assert(ControlPoseMotion<PiecewiseMotion<BezierMotion<double>>>);

}  // namespace g4motion
