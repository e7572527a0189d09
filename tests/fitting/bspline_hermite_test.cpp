// Clamped B-spline interpolation with velocities at interior poses and accelerations at the ends
// (interpolation.hpp, "clamped B-spline interpolation"): the solved motion's exact kinematics
// (motion/kinematics.hpp, from S, S', S'' by the sandwich formulas — not the world twist the
// construction uses) meet every pose, velocity and end acceleration, over seeded random problems,
// degrees 3..7, a reference point off the origin and non-unit pose weights; the knots are the
// eq. (9.8) averages of the list with each parameter repeated once per condition (against a
// direct sum); a single-span B-spline (M = d + 1 control poses) is the Bézier motion of the same
// conditions (interpolate_bezier, an independent dense solve); a smooth motion sampled at a few
// thousand poses with its exact velocities (forward-mode dual numbers) is met and approximated
// between the samples; and the B-spline's own refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using V3 = Vector3<double>;
using test::max_abs;
using test::max_abs_diff;
using test::Rng;

/// x as "%.2e" (for the recorded worst errors).
std::string sci(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", x);
  return text;
}

double rel(const V3& got, const V3& want) { return (got - want).norm() / (1 + want.norm()); }

/// The largest relative misses of one motion.
struct Worst {
  double pose = 0, velocity = 0, acceleration = 0;
};

/// Every pose (S(t_k) = P_k coefficient-wise, relative to 1 + max|P_k|), every velocity (v and Ω of
/// the reference point, relative to 1 + |expected|) and every end acceleration (a and dΩ/dt) of c
/// is met by m to the given tolerances.
Worst expect_meets(const BSplineMotion<double>& m, const std::vector<PoseConstraint>& c,
                   const V3& r, double pose_tol, double velocity_tol, double acceleration_tol,
                   const std::string& what) {
  Worst w;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Kinematics<double> kin = kinematics(m, c[k].t, r);
    const double ep = max_abs_diff(kin.pose, c[k].pose) / (1 + max_abs(c[k].pose));
    EXPECT_LT(ep, pose_tol) << what << " pose " << k;
    w.pose = std::max(w.pose, ep);
    if (c[k].twist) {
      const double ev = std::max(rel(kin.velocity, c[k].twist->velocity),
                                 rel(kin.angular_velocity_world, c[k].twist->angular_velocity));
      EXPECT_LT(ev, velocity_tol) << what << " velocity " << k;
      w.velocity = std::max(w.velocity, ev);
    }
    if (c[k].rate) {
      const double ea =
          std::max(rel(kin.acceleration, c[k].rate->acceleration),
                   rel(kin.angular_acceleration_world, c[k].rate->angular_acceleration));
      EXPECT_LT(ea, acceleration_tol) << what << " acceleration " << k;
      w.acceleration = std::max(w.acceleration, ea);
    }
  }
  return w;
}

/// n poses that wander (test::random_poses, weights in [0.6, 1.6)) at parameters with gaps in
/// [0.3, 1.5); twists of |v| ≲ 3, |Ω| ≲ 1.5 at both ends and, with probability p_interior, inside.
std::vector<PoseConstraint> random_problem(Rng& rng, int n, double p_interior) {
  std::uniform_real_distribution<double> gap(0.3, 1.5), coin(0.0, 1.0);
  const std::vector<Pose<double>> poses = test::random_poses(rng, n, true);
  std::vector<PoseConstraint> c;
  double t = coin(rng) - 0.5;
  for (int k = 0; k < n; ++k) {
    PoseConstraint pc{t, poses[static_cast<std::size_t>(k)], std::nullopt, std::nullopt};
    const bool end = k == 0 || k == n - 1;
    if (end || coin(rng) < p_interior)
      pc.twist = Twist{test::random_vector(rng, 3.0), test::random_vector(rng, 1.5)};
    c.push_back(pc);
    t += gap(rng);
  }
  return c;
}

/// Number of conditions at each constraint (pose, velocity, acceleration) and their sum.
std::vector<int> condition_counts(const std::vector<PoseConstraint>& c) {
  std::vector<int> n;
  for (const auto& k : c) n.push_back(1 + (k.twist ? 1 : 0) + (k.rate ? 1 : 0));
  return n;
}
std::size_t condition_total(const std::vector<PoseConstraint>& c) {
  const std::vector<int> n = condition_counts(c);
  return static_cast<std::size_t>(std::accumulate(n.begin(), n.end(), 0));
}

TEST(BSplineHermite, VelocityAtEveryPoseIsMet) {
  Worst worst;
  int solved = 0, tried = 0;
  for (int d = 3; d <= 7; ++d) {
    for (int n : {2, 3, 4, 7, 25, 120}) {
      for (std::uint64_t seed = 0; seed < 6; ++seed) {
        Rng rng(1000 * static_cast<std::uint64_t>(d) + 10 * static_cast<std::uint64_t>(n) + seed);
        const std::vector<PoseConstraint> c = random_problem(rng, n, 1.0);
        if (condition_total(c) < static_cast<std::size_t>(d) + 1) continue;
        ++tried;
        BSplineOptions opt;
        opt.degree = d;
        opt.reference_point = test::random_vector(rng, 1.0) + V3(0.5, -0.5, 0.5);
        const std::string what =
            "d " + std::to_string(d) + " n " + std::to_string(n) + " seed " + std::to_string(seed);
        std::optional<BSplineMotion<double>> solved_motion;
        try {
          solved_motion = interpolate_bspline(c, opt);
        } catch (const ConstraintError& e) {
          // Only an end may be infeasible (|Ω| too large for the end knot interval), never the
          // interior system.
          EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible) << what << ": " << e.what();
          continue;
        }
        const BSplineMotion<double>& m = *solved_motion;
        EXPECT_EQ(m.degree(), d);
        EXPECT_TRUE(m.is_clamped());
        EXPECT_EQ(m.control_poses().size(), 2 * c.size()) << what;
        EXPECT_EQ(m.t0(), c.front().t);
        EXPECT_EQ(m.t1(), c.back().t);
        const Worst w = expect_meets(m, c, opt.reference_point, 1e-11, 1e-9, 1.0, what);
        worst.pose = std::max(worst.pose, w.pose);
        worst.velocity = std::max(worst.velocity, w.velocity);
        ++solved;
      }
    }
  }
  EXPECT_GE(solved, tried * 9 / 10) << "of " << tried;
  RecordProperty("solved", std::to_string(solved) + " of " + std::to_string(tried));
  RecordProperty("worst_pose", sci(worst.pose));
  RecordProperty("worst_velocity", sci(worst.velocity));
}

TEST(BSplineHermite, SingleInteriorVelocityIsMetAndChangesTheKnots) {
  int solved = 0;
  Worst worst;
  for (int d = 3; d <= 7; ++d) {
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      Rng rng(77 + seed + 100 * static_cast<std::uint64_t>(d));
      std::vector<PoseConstraint> c = random_problem(rng, 12, 0.0);
      const std::size_t k = 1 + seed % 10;  // any interior pose, the ones next to the ends too
      c[k].twist = Twist{test::random_vector(rng, 3.0), test::random_vector(rng, 1.5)};
      BSplineOptions opt;
      opt.degree = d;
      opt.reference_point = V3(0.4, -1.1, 0.7);
      const std::string what = "d " + std::to_string(d) + " seed " + std::to_string(seed);
      try {
        const BSplineMotion<double> m = interpolate_bspline(c, opt);
        EXPECT_EQ(m.control_poses().size(), c.size() + 3) << what;
        std::vector<double> t;
        for (const auto& x : c) t.push_back(x.t);
        EXPECT_EQ(m.knots(), bspline_interpolation_knots(t, condition_counts(c), d)) << what;
        const Worst w = expect_meets(m, c, opt.reference_point, 1e-11, 1e-9, 1.0, what);
        worst.pose = std::max(worst.pose, w.pose);
        worst.velocity = std::max(worst.velocity, w.velocity);
        ++solved;
      } catch (const ConstraintError& e) {
        EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible) << what << ": " << e.what();
      }
    }
  }
  EXPECT_GE(solved, 36);
  RecordProperty("solved", std::to_string(solved) + " of 40");
  RecordProperty("worst_pose", sci(worst.pose));
  RecordProperty("worst_velocity", sci(worst.velocity));
}

TEST(BSplineHermite, EndAccelerationsAreMet) {
  // Accelerations at one or both ends (with or without interior velocities), at the default
  // degree (the smallest at which the ends are feasible) and at explicit degrees.
  int solved = 0;
  Worst worst;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Rng rng(5000 + seed);
    const int n = 2 + static_cast<int>(seed % 9);
    std::vector<PoseConstraint> c = random_problem(rng, n, seed % 2 ? 0.5 : 0.0);
    const int which = static_cast<int>(seed % 3);  // 0: start, 1: end, 2: both
    if (which != 1)
      c.front().rate = TwistRate{test::random_vector(rng, 2.0), test::random_vector(rng, 1.0)};
    if (which != 0)
      c.back().rate = TwistRate{test::random_vector(rng, 2.0), test::random_vector(rng, 1.0)};
    BSplineOptions opt;
    opt.reference_point = V3(-0.3, 0.8, 1.2);
    if (seed % 4 == 3) opt.degree = 3 + static_cast<int>(seed % 5);
    const std::string what = "seed " + std::to_string(seed);
    try {
      const BSplineMotion<double> m = interpolate_bspline(c, opt);
      EXPECT_EQ(m.control_poses().size(), condition_total(c)) << what;
      const Worst w = expect_meets(m, c, opt.reference_point, 1e-11, 1e-9, 1e-8, what);
      worst.acceleration = std::max(worst.acceleration, w.acceleration);
      ++solved;
    } catch (const ConstraintError& e) {
      EXPECT_TRUE(e.kind() == ConstraintError::Kind::infeasible ||
                  (opt.degree && e.kind() == ConstraintError::Kind::degree_too_small))
          << what << ": " << e.what();
    }
  }
  EXPECT_GE(solved, 45);
  RecordProperty("solved", std::to_string(solved) + " of 60");
  RecordProperty("worst_acceleration", sci(worst.acceleration));
}

TEST(BSplineHermite, OneSpanIsTheBezierMotionOfTheSameConditions) {
  // M = d + 1 conditions: no interior knot, so the clamped B-spline is a Bézier motion of degree
  // d on [t_0, t_{N−1}] with the same end rates (d/(t1 − t0) and d(d − 1)/(t1 − t0)²); the
  // Bézier construction solves its interior conditions densely (an SVD), independently.
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(900 + seed);
    const int n = 3 + static_cast<int>(seed % 3);
    std::vector<PoseConstraint> c = random_problem(rng, n, 0.7);
    if (seed % 2)
      c.front().rate = TwistRate{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
    if (seed % 3 == 0)
      c.back().rate = TwistRate{test::random_vector(rng, 1.0), test::random_vector(rng, 0.5)};
    const int d = static_cast<int>(condition_total(c)) - 1;
    if (d < 3 || d > 9) continue;
    BSplineOptions bo;
    bo.degree = d;
    bo.reference_point = V3(0.2, 0.3, -0.9);
    BezierOptions zo;
    zo.degree = d;
    zo.reference_point = bo.reference_point;
    try {
      const BSplineMotion<double> b = interpolate_bspline(c, bo);
      const BezierMotion<double> z = interpolate_bezier(c, zo);
      ASSERT_EQ(b.control_poses().size(), z.control_poses().size());
      double scale = 0;
      for (const auto& s : z.control_poses()) scale = std::max(scale, max_abs(s));
      for (std::size_t i = 0; i < z.control_poses().size(); ++i)
        EXPECT_LT(max_abs_diff(b.control_poses()[i], z.control_poses()[i]), 1e-10 * (1 + scale))
            << "seed " << seed << " control pose " << i;
      ++compared;
    } catch (const ConstraintError& e) {
      EXPECT_EQ(e.kind(), ConstraintError::Kind::infeasible) << "seed " << seed << ": " << e.what();
    }
  }
  EXPECT_GE(compared, 20);
  RecordProperty("compared", std::to_string(compared));
}

// A smooth motion: S(t) = R(a(t), γ(t)) T(r(t)) with a varying axis, over any scalar (for
// Dual<Dual<double>>: the value and its exact first and second derivatives).
template <class T>
Pose<T> smooth_motion(const T& t) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Vector3<T> a(sin(T(0.7) * t), cos(T(0.4) * t), T(1.5));
  const Vector3<T> axis = a / sqrt(a.dot(a));
  const Vector3<T> r(cos(T(3) * t), sin(T(2) * t), T(0.5) * t);
  return Pose<T>::from_position_axis_angle(r, axis, T(1.2) * t + T(0.3) * sin(T(5) * t));
}

/// S, S', S'' of smooth_motion at t (forward mode, nested).
PoseDerivatives<double> smooth_derivatives(double t) {
  using D2 = Dual<Dual<double>>;
  const Pose<D2> s = smooth_motion(D2(Dual<double>(t, 1.0), Dual<double>(1.0, 0.0)));
  PoseDerivatives<double> out{Pose<double>::zero(), Pose<double>::zero(), Pose<double>::zero()};
  for (int i = 0; i < 8; ++i) {
    out.pose[i] = s[i].a.a;
    out.first[i] = s[i].a.b;
    out.second[i] = s[i].b.b;
  }
  return out;
}

TEST(BSplineHermite, SmoothMotionAtThousandsOfPoses) {
  // The poses and velocities of a known smooth motion at N parameters on [0, 2], with its
  // accelerations at the two ends: the O(N) banded solve meets them all, and the B-spline is close
  // to the motion between the samples (at the midpoints of the parameters). Away from the ends
  // the error of the reference point's position is that of a Hermite spline interpolant, O(h^4)
  // for d = 3 (h = 2/(N − 1)); near the ends it is O(h^3) whatever the degree, since Theorem 5.1's
  // unit S̄0S1 makes the weight S̄S vary at the ends (S̄0S'(t0) has the scalar part
  // m(cos β0 − 1) = O(h)), which the sampled unit motion does not.
  const V3 r(0.6, -0.4, 0.9);
  for (int d : {3, 4, 5}) {
    double middle_at_500 = 0, middle_at_3000 = 0;
    for (int n : {500, 3000}) {
      std::vector<PoseConstraint> c;
      for (int k = 0; k < n; ++k) {
        const double t = 2.0 * k / (n - 1);
        const PoseDerivatives<double> s = smooth_derivatives(t);
        PoseConstraint pc{
            t, s.pose,
            Twist{point_velocity(s.pose, s.first, r), angular_velocity_world(s.pose, s.first)},
            std::nullopt};
        if (k == 0 || k == n - 1) {
          const Kinematics<double> kin = kinematics_from_derivatives(t, s, r, 1.0);
          pc.rate = TwistRate{kin.acceleration, kin.angular_acceleration_world};
        }
        c.push_back(pc);
      }
      BSplineOptions opt;
      opt.degree = d;
      opt.reference_point = r;
      const BSplineMotion<double> m = interpolate_bspline(c, opt);
      const std::string what = "d " + std::to_string(d) + " n " + std::to_string(n);
      ASSERT_EQ(m.control_poses().size(), 2 * c.size() + 2) << what;
      // The acceleration's error grows like ε/h² (S'' from differences of control poses).
      const Worst w = expect_meets(m, c, r, 1e-12, 1e-9, 1e-7, what);
      RecordProperty("met d" + std::to_string(d) + " n" + std::to_string(n),
                     sci(w.pose) + " " + sci(w.velocity) + " " + sci(w.acceleration));
      double middle = 0, ends = 0;
      for (int k = 0; k + 1 < n; ++k) {
        const double t =
            0.5 * (c[static_cast<std::size_t>(k)].t + c[static_cast<std::size_t>(k) + 1].t);
        const double e =
            (m.evaluate(t).transform_point(r) - smooth_motion(t).transform_point(r)).norm();
        double& worst = t > 0.5 && t < 1.5 ? middle : ends;
        worst = std::max(worst, e);
      }
      EXPECT_LT(middle, 1e-9) << what;
      EXPECT_LT(ends, 1e-8) << what;
      (n == 500 ? middle_at_500 : middle_at_3000) = middle;
      RecordProperty("midpoints d" + std::to_string(d) + " n" + std::to_string(n),
                     sci(middle) + " " + sci(ends));
    }
    // h shrinks 5.99 times: O(h^4) gives 1290, O(h^3) would give 215.
    if (d == 3) {
      EXPECT_GT(middle_at_500 / middle_at_3000, 500.0);
    }
  }
}

TEST(BSplineHermite, KnotsAreTheAveragesOfTheRepeatedParameters) {
  Rng rng(4242);
  std::uniform_real_distribution<double> gap(0.05, 2.0);
  std::uniform_int_distribution<int> count(1, 2);
  for (int d = 3; d <= 7; ++d) {
    for (int n = 2; n <= 14; ++n) {
      std::vector<double> t = {-0.7};
      for (int k = 1; k < n; ++k) t.push_back(t.back() + gap(rng));
      std::vector<int> cond(static_cast<std::size_t>(n));
      for (int& x : cond) x = count(rng);
      cond.front() = 2 + (n % 2);
      cond.back() = 2 + ((n / 2) % 2);
      std::vector<double> list;  // L: t_k repeated cond[k] times
      for (int k = 0; k < n; ++k)
        list.insert(list.end(), static_cast<std::size_t>(cond[static_cast<std::size_t>(k)]),
                    t[static_cast<std::size_t>(k)]);
      const int total = static_cast<int>(list.size());
      if (total < d + 1) {
        EXPECT_THROW(bspline_interpolation_knots(t, cond, d), ConstraintError);
        continue;
      }
      const std::vector<double> u = bspline_interpolation_knots(t, cond, d);
      ASSERT_EQ(u.size(), static_cast<std::size_t>(total + d + 1));
      for (int i = 0; i <= d; ++i) {
        EXPECT_EQ(u[static_cast<std::size_t>(i)], t.front());
        EXPECT_EQ(u[static_cast<std::size_t>(total + i)], t.back());
      }
      // (9.8): u_{j+d} = (1/d) Σ_{i=j}^{j+d−1} L_i, j = 1..M−1−d, summed directly.
      for (int j = 1; j <= total - 1 - d; ++j) {
        double s = 0;
        for (int i = j; i < j + d; ++i) s += list[static_cast<std::size_t>(i)];
        EXPECT_NEAR(u[static_cast<std::size_t>(j + d)], s / d, 1e-13 * (1 + std::abs(t.back())))
            << d << " " << n;
      }
      // Strictly increasing inside the domain, and Schoenberg–Whitney: u_i < L_i < u_{i+d+1}
      // for every condition but the clamped ends (L_0 = u_0, L_{M−1} = u_{M+d}).
      for (int j = d; j < total; ++j)
        EXPECT_LT(u[static_cast<std::size_t>(j)], u[static_cast<std::size_t>(j + 1)]);
      for (int i = cond.front(); i < total - cond.back(); ++i) {
        EXPECT_LT(u[static_cast<std::size_t>(i)], list[static_cast<std::size_t>(i)]);
        EXPECT_LT(list[static_cast<std::size_t>(i)], u[static_cast<std::size_t>(i + d + 1)]);
      }
      // The valid knot vector of a degree-d B-spline with M control poses.
      EXPECT_NO_THROW(
          BSplineMotion<double>(std::vector<Pose<double>>(static_cast<std::size_t>(total)), u, d));
    }
  }
  // With two conditions at the ends and one inside: eq. (9.22), bit for bit.
  const std::vector<double> t = {0.0, 5.0 / 17, 9.0 / 17, 14.0 / 17, 1.0};
  EXPECT_EQ(bspline_interpolation_knots(t, std::vector<int>{2, 1, 1, 1, 2}, 3),
            bspline_interpolation_knots(t, 3));
  // Counts outside 1..3 and mismatched sizes are refused.
  EXPECT_THROW(bspline_interpolation_knots(t, std::vector<int>{2, 0, 1, 1, 2}, 3), ConstraintError);
  EXPECT_THROW(bspline_interpolation_knots(t, std::vector<int>{2, 4, 1, 1, 2}, 3), ConstraintError);
  EXPECT_THROW(bspline_interpolation_knots(t, std::vector<int>{2, 1, 2}, 3), ConstraintError);
}

TEST(BSplineHermite, ClusteredParametersWithVelocitiesAreMet) {
  // Degree 7 through parameters in clusters (0.894/0.912, 1.633/1.643, 2.174/2.175/2.183) with a
  // velocity at every pose: a value row and a derivative row of nearly the same parameter make
  // the pivots of elimination in order tiny, so the solve must interchange rows (partial
  // pivoting). (1) The poses and velocities of a smooth motion, shifted in time by several
  // offsets (consistent data: a well-posed system with a moderate solution): always met, to
  // rounding. (2) Poses on a slow random walk with unrelated velocities (|v| ≲ 3, |Ω| ≲ 1.5):
  // some are refused as too ill-conditioned for double precision (they need huge control poses),
  // but at least three quarters are solved (39 of 40), and every solved one meets its poses to
  // 1e-6 and velocities to 1e-5 (relative, the solver's own check being 1e-6 of its scale) by
  // its exact kinematics. (Without row interchanges 8 of these 40 are solved.)
  const std::vector<double> t{0, 0.894, 0.912, 1.633, 1.643, 2.174, 2.175, 2.183, 2.571};
  const V3 r(0.6, -0.4, 0.9);
  BSplineOptions opt;
  opt.degree = 7;
  opt.reference_point = r;
  Worst smooth;
  for (const double shift : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    std::vector<PoseConstraint> c;
    for (const double tk : t) {
      const PoseDerivatives<double> s = smooth_derivatives(tk + shift);
      c.push_back(
          {tk, s.pose,
           Twist{point_velocity(s.pose, s.first, r), angular_velocity_world(s.pose, s.first)},
           std::nullopt});
    }
    const std::string what = "shift " + std::to_string(shift);
    try {
      const Worst w = expect_meets(interpolate_bspline(c, opt), c, r, 1e-13, 1e-12, 1.0, what);
      smooth.pose = std::max(smooth.pose, w.pose);
      smooth.velocity = std::max(smooth.velocity, w.velocity);
    } catch (const ConstraintError& e) {
      ADD_FAILURE() << what << ": " << e.what();
    }
  }
  Worst walk;
  int solved = 0;
  constexpr int kWalks = 40;
  for (int seed = 0; seed < kWalks; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    std::vector<Pose<double>> poses = test::random_poses(rng, static_cast<int>(t.size()), true);
    for (std::size_t k = 1; k < poses.size(); ++k)
      poses[k] = poses[k - 1] * test::random_pose<double>(rng, 0.3, -0.3, 0.3);
    std::vector<PoseConstraint> c;
    for (std::size_t k = 0; k < t.size(); ++k)
      c.push_back({t[k], poses[k],
                   Twist{test::random_vector(rng, 3.0), test::random_vector(rng, 1.5)},
                   std::nullopt});
    std::optional<BSplineMotion<double>> m;
    try {
      m = interpolate_bspline(c, opt);
    } catch (const ConstraintError& e) {
      EXPECT_EQ(e.kind(), ConstraintError::Kind::singular) << "walk " << seed << ": " << e.what();
      continue;
    }
    ++solved;
    const Worst w = expect_meets(*m, c, r, 1e-6, 1e-5, 1.0, "walk " + std::to_string(seed));
    walk.pose = std::max(walk.pose, w.pose);
    walk.velocity = std::max(walk.velocity, w.velocity);
  }
  EXPECT_GE(solved, kWalks * 3 / 4);
  RecordProperty("smooth_worst", sci(smooth.pose) + " " + sci(smooth.velocity));
  RecordProperty("walks_solved", std::to_string(solved) + " of " + std::to_string(kWalks));
  RecordProperty("walk_worst", sci(walk.pose) + " " + sci(walk.velocity));
  std::printf("smooth worst %s %s; walks solved %d, worst %s %s\n", sci(smooth.pose).c_str(),
              sci(smooth.velocity).c_str(), solved, sci(walk.pose).c_str(),
              sci(walk.velocity).c_str());
}

TEST(BSplineHermite, TheDefaultDegreeSkipsADegreeWhoseEndBoundIsMetWithEquality) {
  // Theorem 5.1 needs |Ω| < 2m at an end (m the end rate of the degree's knots): at |Ω| = 2m
  // exactly no unit P1 exists. Parameters 0, 0.9, 0.95, 1 give the start rates 4.86 at degree 3
  // and 5.61 at degree 4 (bspline_end_rates of bspline_interpolation_knots); a start |Ω| of
  // exactly twice the degree-3 rate is then met at degree 4 by the default degree search.
  const std::vector<double> t{0, 0.9, 0.95, 1};
  const EndRates r3 = bspline_end_rates(3, bspline_interpolation_knots(t, 3));
  const EndRates r4 = bspline_end_rates(4, bspline_interpolation_knots(t, 4));
  ASSERT_LT(r3.start, r4.start);
  Rng rng(41);
  const std::vector<Pose<double>> poses = test::random_poses(rng, 4, true);
  const Twist start{V3(0.5, -0.2, 0.1), V3(0.0, 2 * r3.start, 0.0)};
  const Twist end{V3(0.1, 0.3, -0.2), V3(0.2, 0.1, 0.0)};
  const BSplineMotion<double> m = interpolate_bspline(t, poses, start, end, BSplineOptions{});
  EXPECT_EQ(m.degree(), 4);
  const Kinematics<double> k = kinematics(m, 0.0, V3(0, 0, 0));
  EXPECT_LT(rel(k.angular_velocity_world, start.angular_velocity), 1e-12);
  EXPECT_LT(rel(k.velocity, start.velocity), 1e-12);
  // Asked for degree 3, the same velocities are refused: the bound is strict.
  BSplineOptions three;
  three.degree = 3;
  EXPECT_THROW(interpolate_bspline(t, poses, start, end, three), ConstraintError);
}

TEST(BSplineHermite, TheBSplinesOwnRefusals) {
  using Kind = ConstraintError::Kind;
  Rng rng(31);
  const auto kind_of = [](const std::vector<PoseConstraint>& c, const BSplineOptions& o) {
    try {
      interpolate_bspline(c, o);
    } catch (const ConstraintError& e) {
      return std::make_pair(
          e.kind(), std::string(e.what()) + " @" + (e.index() ? std::to_string(*e.index()) : "-"));
    }
    return std::make_pair(Kind::invalid, std::string("accepted"));
  };
  // Too few conditions for the degree: 3 poses, one interior velocity = 6 conditions: degree 5
  // is the largest.
  std::vector<PoseConstraint> c = random_problem(rng, 3, 1.0);
  BSplineOptions opt;
  opt.degree = 5;
  EXPECT_NO_THROW(interpolate_bspline(c, opt));
  opt.degree = 6;
  auto [k6, m6] = kind_of(c, opt);
  EXPECT_EQ(k6, Kind::degree_too_small) << m6;
  EXPECT_NE(m6.find("at least 7 conditions"), std::string::npos) << m6;
  // An acceleration at an interior pose: only the ends take them.
  c = random_problem(rng, 5, 0.0);
  c[2].twist = Twist{V3(1, 0, 0), V3(0, 0, 1)};
  c[2].rate = TwistRate{V3(0, 1, 0), V3(0, 0, 0)};
  auto [ki, mi] = kind_of(c, BSplineOptions{});
  EXPECT_EQ(ki, Kind::unsupported) << mi;
  EXPECT_NE(mi.find("interior"), std::string::npos) << mi;
  EXPECT_NE(mi.find("@2"), std::string::npos) << mi;
  // An end acceleration no unit third control pose meets at degree 3 (|B_r| ≥ 1), named by its
  // end and index; the default degree search finds a degree that meets it, or reports the same.
  c = random_problem(rng, 6, 0.0);
  c.back().rate = TwistRate{V3(0, 0, 0), V3(400, -300, 200)};
  opt.degree = 3;
  auto [ka, ma] = kind_of(c, opt);
  EXPECT_EQ(ka, Kind::infeasible) << ma;
  EXPECT_NE(ma.find("end acceleration"), std::string::npos) << ma;
  EXPECT_NE(ma.find("@5"), std::string::npos) << ma;
  // Two poses 1e-9 apart with unrelated poses and velocities: the solve is backward stable, but
  // its control poses of ~1e17 miss the conditions by O(1) in double precision: refused.
  c = random_problem(rng, 6, 1.0);
  c[3].t = c[2].t + 1e-9;
  opt.degree = 3;
  auto [kc, mc] = kind_of(c, opt);
  EXPECT_EQ(kc, Kind::singular) << mc;
  // A B-spline end still needs its velocity: invalid input at that end's velocity.
  c = random_problem(rng, 4, 0.0);
  c.front().twist.reset();
  try {
    interpolate_bspline(c, BSplineOptions{});
    ADD_FAILURE() << "a B-spline without its start velocity was accepted";
  } catch (const ConstraintError& e) {
    EXPECT_EQ(e.kind(), Kind::invalid) << e.what();
    EXPECT_EQ(e.index(), std::optional<std::size_t>(0)) << e.what();
    EXPECT_EQ(e.field(), ConstraintError::Field::velocity) << e.what();
  }
}

}  // namespace
}  // namespace g4motion::fitting
