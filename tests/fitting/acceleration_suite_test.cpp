// A seeded stress suite for interpolate_bezier with end accelerations (PoseConstraint::rate, the
// construction past Theorem 5.1 in end_construction.hpp; papers/mullineux2018/acceleration.md):
// many random constraint sets over any domain and degree 5…10, |Ω| near the Theorem 5.1 bound,
// checked against the exact kinematics of the solved motion (motion/kinematics.hpp); the limits
// α, a, Ω → 0; a C² join of two motions; and the closed form's derivatives by ceres::Jet against
// central differences. (end_acceleration_test.cpp has the basic checks of the construction.)
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "support/random.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

constexpr double kEps = std::numeric_limits<double>::epsilon();

double log_uniform(test::Rng& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

// The distance of two rotations given by the real quaternions of two poses (any weight), up to
// the sign of the pose: min(|q̂1 − q̂2|, |q̂1 + q̂2|) of the normalised quaternions.
double rotation_distance(const Pose<double>& x, const Pose<double>& y) {
  const Quaternion<double> a = x.real_quat(), b = y.real_quat();
  const double na = std::sqrt(dot(a, a)), nb = std::sqrt(dot(b, b));
  double minus = 0, plus = 0;
  const double av[4] = {a.w / na, a.x / na, a.y / na, a.z / na};
  const double bv[4] = {b.w / nb, b.x / nb, b.y / nb, b.z / nb};
  for (int i = 0; i < 4; ++i) {
    minus += (av[i] - bv[i]) * (av[i] - bv[i]);
    plus += (av[i] + bv[i]) * (av[i] + bv[i]);
  }
  return std::sqrt(std::min(minus, plus));
}

double max_coefficient(const std::vector<Pose<double>>& poses) {
  double w = 0;
  for (const Pose<double>& s : poses) w = std::max(w, test::max_abs(s));
  return w;
}

double polygon_distance(const std::vector<Pose<double>>& x, const std::vector<Pose<double>>& y) {
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) d = std::max(d, test::max_abs_diff(x[i], y[i]));
  return d;
}

// ---- the relative scale of an end ---------------------------------------------------------------
//
// At an end with pose S0 (its body origin at r), reference point p (body coordinates), velocity v,
// angular velocity Ω, acceleration a and angular acceleration α, and the end rate m = n/(t1 − t0),
// the control poses S0, S1, S2 are O(1) in their rotational and O(ℓ) in their translational part
// with the length ℓ = 1 + |r| + |p|, and S'(t0) = m(S1 − S0), S''(t0) = m²(n−1)/n·(S2 − 2S1 + S0)
// (Bézier). A rounding error of ε in the control poses is therefore an error of about
//   position         ε·ℓ
//   rotation         ε                                  (normalised quaternion, absolute)
//   velocity         ε·V,  V = |v| + m·ℓ
//   angular velocity ε·Ω̃,  Ω̃ = |Ω| + m
//   acceleration     ε·A,  A = |a| + |α|·ℓ + m|v| + m²ℓ
//   angular acc.     ε·Ã,  Ã = |α| + m|Ω| + m²
// in the kinematics. Each is in the units of its quantity and scales with the domain as it does
// (V ∝ 1/L, A ∝ 1/L², ...), so "error / scale" is a relative error that does not depend on t0,
// t1 − t0 or the size of the poses. The suite requires every relative error below kEndTolerance.
struct EndScale {
  double length, velocity, angular_velocity, acceleration, angular_acceleration;
};

EndScale end_scale(const PoseConstraint& k, const V3& p, double rate) {
  const double ell = 1 + k.pose.translation_part().norm() + p.norm();
  const double v = k.twist->velocity.norm(), w = k.twist->angular_velocity.norm();
  const double a = k.rate ? k.rate->acceleration.norm() : 0.0;
  const double al = k.rate ? k.rate->angular_acceleration.norm() : 0.0;
  return {ell, v + rate * ell, w + rate, a + al * ell + rate * v + rate * rate * ell,
          al + rate * w + rate * rate};
}

// Relative errors of the exact kinematics of m at the constraint k (an end with twist and rate).
struct EndErrors {
  double position = 0, rotation = 0, velocity = 0, angular_velocity = 0, acceleration = 0,
         angular_acceleration = 0;
  double worst() const {
    return std::max(
        {position, rotation, velocity, angular_velocity, acceleration, angular_acceleration});
  }
  void take_max(const EndErrors& e) {
    position = std::max(position, e.position);
    rotation = std::max(rotation, e.rotation);
    velocity = std::max(velocity, e.velocity);
    angular_velocity = std::max(angular_velocity, e.angular_velocity);
    acceleration = std::max(acceleration, e.acceleration);
    angular_acceleration = std::max(angular_acceleration, e.angular_acceleration);
  }
};

std::ostream& operator<<(std::ostream& out, const EndErrors& e) {
  return out << "position " << e.position << ", rotation " << e.rotation << ", velocity "
             << e.velocity << ", angular velocity " << e.angular_velocity << ", acceleration "
             << e.acceleration << ", angular acceleration " << e.angular_acceleration;
}

EndErrors end_errors(const BezierMotion<double>& m, const PoseConstraint& k, const V3& p) {
  const double rate = m.degree() / (m.t1() - m.t0());
  const EndScale s = end_scale(k, p, rate);
  const Kinematics<double> kin = kinematics(m, k.t, p);
  EndErrors e;
  e.position = (kin.position - k.pose.transform_point(p)).norm() / s.length;
  e.rotation = rotation_distance(kin.pose, k.pose);
  e.velocity = (kin.velocity - k.twist->velocity).norm() / s.velocity;
  e.angular_velocity =
      (kin.angular_velocity_world - k.twist->angular_velocity).norm() / s.angular_velocity;
  e.acceleration = (kin.acceleration - k.rate->acceleration).norm() / s.acceleration;
  e.angular_acceleration = (kin.angular_acceleration_world - k.rate->angular_acceleration).norm() /
                           s.angular_acceleration;
  return e;
}

// The bound on every relative error at the ends: 1e-12 = about 4500 ε. The construction divides
// by cos β0 ≥ 0.14 (|Ω| ≤ 0.99 of the bound) and by the scalar √(1 − |B_r|²) of S0⁻¹S2, and the
// kinematics divide by S̄S; the worst of the 10 000 sets is printed by the test (about 2e-14).
constexpr double kEndTolerance = 1e-12;

// ---- the random constraint sets -----------------------------------------------------------------

struct SuiteSet {
  std::vector<PoseConstraint> constraints;
  BezierOptions options;
  /// The explicit degree, or the one |Ω| and α were drawn against (default degree).
  int degree = 0;
  bool default_degree = false;
  int near_bound_ends = 0;  ///< ends with |Ω| in [0.9, 0.99)·2n/(t1 − t0)
};

// One set from its own seed (a failure names the seed, which reproduces it alone):
//   t0 uniform in [−50, 50], t1 − t0 log-uniform in [1e-2, 1e2];
//   one interior pose in a quarter of the sets (with its velocities in 30% of those);
//   the degree n uniform in max(5, counted)..10, left to minimal_bezier_degree in 20% of the sets;
//   the reference point uniform in [−2, 2]³ with |p| ≥ 0.2;
//   at each end a random unit pose, |Ω| = f·2n/(t1 − t0) with f uniform in [0.9, 0.99) at 40% of
//   the ends, in [1, 1.3) (beyond the Theorem 5.1 bound: infeasible at an explicit degree n) at 1%
//   and in [0, 0.9) otherwise, v = (components in [−3, 3])·c/L with c log-uniform in
//   [0.1, 10], a = (components in [−1, 1])·c·m² with c log-uniform in [0.1, 10], and
//   |α| uniform in [0, 0.4)·m² (m = n/L); with |Ω| about 0.6–0.8 of the bound, where the
//   rotational part of S0⁻¹S2 from Ω alone is largest (about 0.9–0.95, see
//   RotationalPartOfS0InverseS2IsTheClosedForm), the larger α make |B_r| ≥ 1 for some sets.
SuiteSet draw_set(std::uint64_t seed) {
  test::Rng rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SuiteSet set;
  const double t0 = -50 + 100 * u(rng);
  const double t1 = t0 + log_uniform(rng, 1e-2, 1e2);
  const double length = t1 - t0;  // as the library computes it
  const bool interior = u(rng) < 0.25;
  const bool interior_twist = interior && u(rng) < 0.3;
  const int counted = 5 + (interior ? 1 : 0) + (interior_twist ? 1 : 0);
  set.degree = counted + static_cast<int>(u(rng) * (11 - counted));
  set.default_degree = u(rng) < 0.2;
  if (!set.default_degree) set.options.degree = set.degree;
  do {
    set.options.reference_point = test::random_vector(rng, 2.0);
  } while (set.options.reference_point.norm() < 0.2);
  const double m = set.degree / length;
  auto end = [&](double t) {
    PoseConstraint k;
    k.t = t;
    k.pose = test::random_pose(rng);
    const double which = u(rng);
    const bool near = which < 0.4, over = which > 0.99;
    if (near) ++set.near_bound_ends;
    const double f = near ? 0.9 + 0.09 * u(rng) : (over ? 1.0 + 0.3 * u(rng) : 0.9 * u(rng));
    const V3 v = test::random_vector(rng, 3.0) * (log_uniform(rng, 0.1, 10.0) / length);
    const V3 omega = test::random_axis(rng) * (f * 2 * m);
    k.twist = Twist{v, omega};
    const V3 a = test::random_vector(rng, 1.0) * (log_uniform(rng, 0.1, 10.0) * m * m);
    const V3 alpha = test::random_axis(rng) * (0.4 * u(rng) * m * m);
    k.rate = TwistRate{a, alpha};
    return k;
  };
  set.constraints.push_back(end(t0));
  if (interior) {
    PoseConstraint k;
    k.t = t0 + (0.25 + 0.5 * u(rng)) * length;
    k.pose = test::random_pose(rng);
    if (interior_twist)
      k.twist =
          Twist{test::random_vector(rng, 3.0) / length, test::random_vector(rng, 1.0) / length};
    set.constraints.push_back(k);
  }
  set.constraints.push_back(end(t1));
  return set;
}

// S(t_k) = P_k and, with a twist, S'(t_k) = P_k W_k (the rows interpolate_bezier imposes at an
// interior pose), relative to the largest control pose coefficient c (S' relative to m·c).
double interior_error(const BezierMotion<double>& m, const PoseConstraint& k, const V3& p) {
  const double c = max_coefficient(m.control_poses());
  const double rate = m.degree() / (m.t1() - m.t0());
  const PoseDerivatives<double> d = m.evaluate_with_derivatives(k.t);
  double e = test::max_abs_diff(d.pose, k.pose) / c;
  if (k.twist) {
    const Pose<double> w = world_twist(k.pose, p, k.twist->velocity, k.twist->angular_velocity);
    e = std::max(e, test::max_abs_diff(d.first, k.pose * w) / (rate * c));
  }
  return e;
}

struct SuiteTally {
  int sets = 0, solved = 0, skipped = 0, solved_after_suggestion = 0, default_degree = 0,
      with_interior = 0, near_bound_ends_solved = 0, failures = 0;
  EndErrors worst;
  std::uint64_t worst_seed = 0;
  double worst_interior = 0;
};

// Checks a solved motion; returns false (and reports the first failures) when a bound is broken.
bool check_solved(const SuiteSet& set, const BezierMotion<double>& m, std::uint64_t seed,
                  SuiteTally& tally) {
  const V3& p = set.options.reference_point;
  bool ok = true;
  for (const PoseConstraint* k : {&set.constraints.front(), &set.constraints.back()}) {
    const EndErrors e = end_errors(m, *k, p);
    if (e.worst() > tally.worst.worst()) tally.worst_seed = seed;
    tally.worst.take_max(e);
    if (!(e.worst() < kEndTolerance)) {
      ok = false;
      if (++tally.failures <= 20)
        ADD_FAILURE() << "seed " << seed << ", end at t = " << k->t << ", degree " << m.degree()
                      << ": " << e;
    }
  }
  for (std::size_t i = 1; i + 1 < set.constraints.size(); ++i) {
    const double e = interior_error(m, set.constraints[i], p);
    tally.worst_interior = std::max(tally.worst_interior, e);
    // The interior rows are solved by an SVD of at most 9 Bernstein rows; 1e-10 relative.
    if (!(e < 1e-10)) {
      ok = false;
      if (++tally.failures <= 20)
        ADD_FAILURE() << "seed " << seed << ", interior pose: relative error " << e;
    }
  }
  return ok;
}

constexpr std::uint64_t kSuiteSeed = 0x5eed'acce'1000;
constexpr int kSuiteSets = 10000;

TEST(AccelerationSuite, TenThousandRandomSetsMeetEveryEndConstraintInTheExactKinematics) {
  const auto start = std::chrono::steady_clock::now();
  SuiteTally tally;
  for (int i = 0; i < kSuiteSets; ++i) {
    const std::uint64_t seed = kSuiteSeed + static_cast<std::uint64_t>(i);
    const SuiteSet set = draw_set(seed);
    ++tally.sets;
    if (set.default_degree) ++tally.default_degree;
    if (set.constraints.size() > 2) ++tally.with_interior;
    try {
      const BezierMotion<double> m = interpolate_bezier(set.constraints, set.options);
      if (set.default_degree) {
        // The default is the smallest feasible degree: counted and feasible, the one below not.
        EXPECT_EQ(m.degree(), minimal_bezier_degree(set.constraints, set.options))
            << "seed " << seed;
        if (m.degree() > counted_bezier_degree(set.constraints)) {
          EXPECT_FALSE(end_accelerations_feasible(set.constraints, m.degree() - 1, set.options))
              << "seed " << seed;
        }
      } else {
        EXPECT_EQ(m.degree(), set.degree) << "seed " << seed;
      }
      if (check_solved(set, m, seed, tally)) {
        ++tally.solved;
        tally.near_bound_ends_solved += set.near_bound_ends;
      }
    } catch (const ConstraintError& e) {
      if (e.kind() != ConstraintError::Kind::infeasible || set.default_degree) {
        // The draws keep |Ω| below the Theorem 5.1 bound and the default degree searches a
        // feasible one: only |B_r| ≥ 1 at an explicit degree is a legitimate refusal.
        if (++tally.failures <= 20)
          ADD_FAILURE() << "seed " << seed << ": unexpected error: " << e.what();
        continue;
      }
      ++tally.skipped;
      // The suggested degree is higher, works, and is the smallest that does.
      const int suggested = e.suggested_degree();
      if (!(suggested > set.degree && suggested <= kMaxDegree)) {
        if (++tally.failures <= 20)
          ADD_FAILURE() << "seed " << seed << ": suggested degree " << suggested << " at degree "
                        << set.degree << ": " << e.what();
        continue;
      }
      for (int d = set.degree + 1; d < suggested; ++d)
        EXPECT_FALSE(end_accelerations_feasible(set.constraints, d, set.options))
            << "seed " << seed << ": degree " << d << " below the suggested " << suggested
            << " is feasible";
      SuiteSet retry = set;
      retry.options.degree = suggested;
      try {
        const BezierMotion<double> m = interpolate_bezier(retry.constraints, retry.options);
        EXPECT_EQ(m.degree(), suggested);
        if (check_solved(retry, m, seed, tally)) ++tally.solved_after_suggestion;
      } catch (const ConstraintError& again) {
        if (++tally.failures <= 20)
          ADD_FAILURE() << "seed " << seed << ": the suggested degree " << suggested
                        << " fails: " << again.what();
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ suite    ] " << tally.sets << " sets: " << tally.solved << " solved and checked ("
            << tally.default_degree << " at the default degree, " << tally.with_interior
            << " with an interior pose, " << tally.near_bound_ends_solved
            << " ends with |Omega| >= 0.9 of the bound), " << tally.skipped
            << " infeasible at the drawn degree (" << tally.solved_after_suggestion
            << " of them solved and checked at the suggested degree); " << seconds << " s\n"
            << "[ suite    ] worst relative end errors: " << tally.worst << " (seed "
            << tally.worst_seed << "); worst interior " << tally.worst_interior << "\n";
  EXPECT_EQ(tally.failures, 0);
  EXPECT_EQ(tally.solved + tally.skipped, kSuiteSets);
  EXPECT_EQ(tally.solved_after_suggestion, tally.skipped);
  // The skipped share is small: at most 8% of the sets (observed 6.05%: about 1.6% from the ends
  // drawn beyond the Theorem 5.1 bound, the rest |B_r| ≥ 1 where |Ω| ≈ 0.6–0.8 of the bound and α
  // add up).
  EXPECT_LE(tally.skipped, 8 * kSuiteSets / 100);
  EXPECT_GT(tally.skipped, 0);  // the suite does reach the infeasible region
  EXPECT_GT(tally.near_bound_ends_solved, kSuiteSets / 2);
}


// ---- limits: α → 0, a → 0, Ω → 0 ----------------------------------------------------------------
//
// The end accelerations, the end angular accelerations and the end angular velocities of a set are
// multiplied by h (each alone and all three together) and the control polygon of the solved motion
// is compared with that of the limit problem (the same factor 0). The closed forms
// (end_construction.hpp) have no division by |Ω|, |α| or |a|, and the interior poses are a fixed
// linear map of the end ones (the layout depends on the t's and the degree only), so the polygon is
// smooth in h: d(h) = max |S_i(h) − S_i(0)| = D·h + O(h²) with D the directional derivative.
// Checked: D estimated at h = 1e-6 satisfies D ≤ 4·ℓ·I (the stated constant; I = the sum over both
// ends of |α̂|/m², |â|/(ℓm²) and |Ω̂|/m for the scaled quantities, ℓ = 1 + the largest end
// position + |p|; the construction moves S1 by Ω/(2m) and S2 by α/(2·ahead), ahead ≈ m²), and for
// every h = 1e-3, 1e-4, ..., 1e-12, |d(h) − D·h| ≤ (1e-4 + 20h)·D·h + F with F = 1e4·ε·c, c the
// largest control pose coefficient (20h: the O(h²) term; 1e-4: the estimate of D): linear in h
// down to the rounding floor, no jump at h = 0.

struct Scaling {
  double alpha, a, omega;
};

BezierMotion<double> solve_scaled(const SuiteSet& set, const Scaling& f) {
  std::vector<PoseConstraint> c = set.constraints;
  for (PoseConstraint* k : {&c.front(), &c.back()}) {
    k->twist->angular_velocity *= f.omega;
    k->rate->acceleration *= f.a;
    k->rate->angular_acceleration *= f.alpha;
  }
  return interpolate_bezier(c, set.options);
}

TEST(AccelerationSuite, LimitsAlphaAccelerationAndOmegaToZeroAreContinuousAndLinearInH) {
  int used = 0;
  double worst_constant = 0, worst_linearity = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::uint64_t seed = kSuiteSeed + 1'000'000 + static_cast<std::uint64_t>(trial);
    SuiteSet set = draw_set(seed);
    set.options.degree = set.degree;  // the degree must not change with h
    const V3& p = set.options.reference_point;
    const double m = set.degree / (set.constraints.back().t - set.constraints.front().t);
    double ell = 0;
    for (const PoseConstraint* k : {&set.constraints.front(), &set.constraints.back()})
      ell = std::max(ell, 1 + k->pose.translation_part().norm() + p.norm());
    // Which quantities scale, and I for them.
    const Scaling cases[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    const char* names[] = {"alpha", "a", "Omega", "all three"};
    bool feasible = true;
    for (const Scaling& which : cases) {
      const Scaling limit{which.alpha > 0 ? 0.0 : 1.0, which.a > 0 ? 0.0 : 1.0,
                          which.omega > 0 ? 0.0 : 1.0};
      try {
        (void)solve_scaled(set, {1, 1, 1});
        (void)solve_scaled(set, limit);
      } catch (const ConstraintError&) {
        feasible = false;
      }
    }
    if (!feasible) continue;  // |B_r| ≥ 1 for the base or a limit problem (counted below)
    ++used;
    for (int ci = 0; ci < 4; ++ci) {
      const Scaling& which = cases[ci];
      auto scaled = [&](double h) {
        return Scaling{which.alpha > 0 ? h : 1.0, which.a > 0 ? h : 1.0, which.omega > 0 ? h : 1.0};
      };
      double input = 0;
      for (const PoseConstraint* k : {&set.constraints.front(), &set.constraints.back()}) {
        if (which.alpha > 0) input += k->rate->angular_acceleration.norm() / (m * m);
        if (which.a > 0) input += k->rate->acceleration.norm() / (ell * m * m);
        if (which.omega > 0) input += k->twist->angular_velocity.norm() / m;
      }
      const std::vector<Pose<double>> at_limit = solve_scaled(set, scaled(0.0)).control_poses();
      const double c = max_coefficient(at_limit);
      const double floor = 1e4 * kEps * c;
      const double d_small =
          polygon_distance(solve_scaled(set, scaled(1e-6)).control_poses(), at_limit);
      const double slope = d_small / 1e-6;
      worst_constant = std::max(worst_constant, slope / (ell * input));
      EXPECT_LE(slope, 4 * ell * input) << "seed " << seed << ", " << names[ci];
      EXPECT_GT(slope, 0.0) << "seed " << seed << ", " << names[ci];
      for (double h = 1e-3; h > 0.5e-12; h /= 10) {
        const double d = polygon_distance(solve_scaled(set, scaled(h)).control_poses(), at_limit);
        worst_linearity = std::max(
            worst_linearity, (std::abs(d - slope * h) - floor) / ((1e-4 + 20 * h) * slope * h));
        EXPECT_LE(std::abs(d - slope * h), (1e-4 + 20 * h) * slope * h + floor)
            << "seed " << seed << ", " << names[ci] << ", h = " << h << ": d = " << d
            << ", D·h = " << slope * h;
      }
    }
  }
  std::cout << "[ limits   ] " << used
            << " of 60 sets (the others infeasible at their degree); largest D/(l I) "
            << worst_constant << ", largest (|d - D h| - F)/((1e-4 + 20 h) D h) " << worst_linearity
            << "\n";
  EXPECT_GE(used, 50);
}

// ---- a C² join ----------------------------------------------------------------------------------
//
// A on [t0, t1] and B on [t1, t2] (lengths in [0.1, 10], ratio in [0.3, 3]) both take the
// constraint at t1 (pose, velocities, accelerations): A as its end, B as its start. At t1 they then
// agree in pose (up to sign), velocity, angular velocity, acceleration and angular acceleration to
// 1e-9 relative (end_scale at the larger of the two rates). With the velocities only at t1 the
// accelerations there differ (by more than 1e-3 relative): the same comparison fails. As one
// PiecewiseMotion the jump of the acceleration across t1, |a(t1 + δ) − a(t1 − δ)|, is O(δ) for the
// C² join (it drops tenfold from δ = 1e-4 L to δ = 1e-5 L, L the shorter domain) and stays at the
// difference of the two accelerations without.

struct JoinErrors {
  double pose, velocity, acceleration;  // relative: pose and position; v and Ω; a and α
};

JoinErrors join_errors(const BezierMotion<double>& a, const BezierMotion<double>& b,
                       const PoseConstraint& k, const V3& p) {
  const double rate = std::max(a.degree() / (a.t1() - a.t0()), b.degree() / (b.t1() - b.t0()));
  const EndScale s = end_scale(k, p, rate);
  const Kinematics<double> ka = kinematics(a, k.t, p), kb = kinematics(b, k.t, p);
  return {
      std::max(rotation_distance(ka.pose, kb.pose), (ka.position - kb.position).norm() / s.length),
      std::max((ka.velocity - kb.velocity).norm() / s.velocity,
               (ka.angular_velocity_world - kb.angular_velocity_world).norm() / s.angular_velocity),
      std::max((ka.acceleration - kb.acceleration).norm() / s.acceleration,
               (ka.angular_acceleration_world - kb.angular_acceleration_world).norm() /
                   s.angular_acceleration)};
}

// |a(t + δ) − a(t − δ)| / A and the same for α, of a piecewise motion (the larger).
double acceleration_jump(const PiecewiseMotion<BezierMotion<double>>& pw, const PoseConstraint& k,
                         const V3& p, double rate, double delta) {
  const EndScale s = end_scale(k, p, rate);
  const Kinematics<double> left = kinematics(pw, k.t - delta, p),
                           right = kinematics(pw, k.t + delta, p);
  return std::max((right.acceleration - left.acceleration).norm() / s.acceleration,
                  (right.angular_acceleration_world - left.angular_acceleration_world).norm() /
                      s.angular_acceleration);
}

TEST(AccelerationSuite, TwoMotionsSharingTheJoinAccelerationsAreC2ThereAndNotWithoutThem) {
  double worst_c2 = 0, smallest_c1_gap = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint64_t seed = kSuiteSeed + 2'000'000 + static_cast<std::uint64_t>(trial);
    test::Rng rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double t0 = -20 + 40 * u(rng);
    const double t1 = t0 + log_uniform(rng, 0.1, 10.0);
    const double t2 = t1 + (t1 - t0) * log_uniform(rng, 0.3, 3.0);
    const double shorter = std::min(t1 - t0, t2 - t1);
    // The velocities per the longer domain (|Ω| < 2n/L must hold on both), accelerations likewise.
    const double longer = std::max(t1 - t0, t2 - t1);
    BezierOptions o;  // default degrees: each motion takes the smallest feasible one
    o.reference_point = test::random_vector(rng, 2.0);
    std::vector<PoseConstraint> k(3);
    const double times[3] = {t0, t1, t2};
    for (int i = 0; i < 3; ++i) {
      k[static_cast<std::size_t>(i)].t = times[i];
      k[static_cast<std::size_t>(i)].pose = test::random_pose(rng);
      k[static_cast<std::size_t>(i)].twist =
          Twist{test::random_vector(rng, 3.0) / longer, test::random_vector(rng, 2.0) / longer};
      k[static_cast<std::size_t>(i)].rate =
          TwistRate{test::random_vector(rng, 5.0) / (longer * longer),
                    test::random_vector(rng, 3.0) / (longer * longer)};
    }
    const V3& p = o.reference_point;
    const std::vector<PoseConstraint> ca{k[0], k[1]}, cb{k[1], k[2]};
    const BezierMotion<double> a = interpolate_bezier(ca, o), b = interpolate_bezier(cb, o);
    const JoinErrors e = join_errors(a, b, k[1], p);
    worst_c2 = std::max({worst_c2, e.pose, e.velocity, e.acceleration});
    EXPECT_LT(e.pose, 1e-9) << "seed " << seed;
    EXPECT_LT(e.velocity, 1e-9) << "seed " << seed;
    EXPECT_LT(e.acceleration, 1e-9) << "seed " << seed;

    // Velocities only at the join.
    PoseConstraint joint = k[1];
    joint.rate.reset();
    const std::vector<PoseConstraint> va{k[0], joint}, vb{joint, k[2]};
    const BezierMotion<double> a1 = interpolate_bezier(va, o), b1 = interpolate_bezier(vb, o);
    const JoinErrors e1 = join_errors(a1, b1, k[1], p);
    EXPECT_LT(e1.pose, 1e-9) << "seed " << seed;
    EXPECT_LT(e1.velocity, 1e-9) << "seed " << seed;
    EXPECT_GT(e1.acceleration, 1e-3) << "seed " << seed << ": the C¹ join is C² by chance";
    smallest_c1_gap = std::min(smallest_c1_gap, e1.acceleration);

    // The joined motions as one PiecewiseMotion (segment A ends exactly where B starts).
    const double rate = std::max(a.degree() / (t1 - t0), b.degree() / (t2 - t1));
    const PiecewiseMotion<BezierMotion<double>> c2({a, b}), c1({a1, b1});
    EXPECT_EQ(c2.segment_index(t1), 1u);
    const double j4 = acceleration_jump(c2, k[1], p, rate, 1e-4 * shorter);
    const double j5 = acceleration_jump(c2, k[1], p, rate, 1e-5 * shorter);
    EXPECT_LT(j5, 0.15 * j4 + 1e-9)
        << "seed " << seed << ": jump " << j4 << " at 1e-4 L, " << j5 << " at 1e-5 L";
    const double rate1 = std::max(a1.degree() / (t1 - t0), b1.degree() / (t2 - t1));
    const double jump1 = acceleration_jump(c1, k[1], p, rate1, 1e-5 * shorter);
    EXPECT_GT(jump1, 0.5 * e1.acceleration) << "seed " << seed;
    EXPECT_GT(jump1, 1e-4) << "seed " << seed;
  }
  std::cout << "[ join     ] worst C2 mismatch " << worst_c2
            << "; smallest acceleration gap without the join "
            << "accelerations " << smallest_c1_gap << "\n";
}

// ---- Jets: the closed form differentiated -------------------------------------------------------
//
// S1 (Theorem 5.1) and S2 (past it) at the start, and S_{n−1}, S_{n−2} at the far end, as functions
// of (Ω, a, α) ∈ R⁹ at fixed S0, p, v and rates: the ceres::Jet derivatives agree with central
// differences (step 3e-6 of each parameter's scale: m for Ω, ℓm² for a, m² for α) to 1e-6 of the
// largest derivative of that parameter's column (the central difference is exact to O(step²) ≈
// 1e-11 relative, times 1/cos⁵β0 ≤ 2e4 near the Theorem 5.1 bound, plus rounding ε/step ≈ 1e-10).
// Ends where the scalar √(1 − |B_r|²) of S0⁻¹S2 is below 0.2 are left out: there the third
// derivative grows like its inverse fifth power and a difference of that step is no reference.

template <class T>
std::pair<Pose<T>, Pose<T>> second_pair(const Pose<T>& s0, const Vector3<T>& p, const Vector3<T>& v,
                                        const Vector3<T>& omega, const Vector3<T>& a,
                                        const Vector3<T>& alpha, const T& rate,
                                        const SecondEndRates& second, bool far) {
  if (far) {
    const Pose<T> s1 = far_end_control_pose(s0, p, v, omega, rate);
    // The far end by time reversal, (v, Ω) → (−v, −Ω) with (a, α) unchanged (what
    // second_end_control_pose_of does for EndSide::end).
    return {s1, second_end_control_pose(s0, s1, p, Vector3<T>(-v), Vector3<T>(-omega), a, alpha,
                                        rate, second)};
  }
  const Pose<T> s1 = end_control_pose(s0, p, v, omega, rate);
  return {s1, second_end_control_pose(s0, s1, p, v, omega, a, alpha, rate, second)};
}

TEST(AccelerationSuite, JetDerivativesOfTheClosedFormAgreeWithCentralDifferences) {
  using J = ceres::Jet<double, 9>;
  int checked = 0;
  double worst = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const std::uint64_t seed = kSuiteSeed + 3'000'000 + static_cast<std::uint64_t>(trial);
    const SuiteSet set = draw_set(seed);
    const double rate =
        bezier_end_rate(set.degree, set.constraints.front().t, set.constraints.back().t);
    const SecondEndRates second =
        bezier_second_end_rates(set.degree, set.constraints.front().t, set.constraints.back().t);
    const V3& p = set.options.reference_point;
    for (const bool far : {false, true}) {
      const PoseConstraint& k = far ? set.constraints.back() : set.constraints.front();
      const V3 v = k.twist->velocity;
      double x[9];
      for (int i = 0; i < 3; ++i) {
        x[i] = k.twist->angular_velocity(i);
        x[3 + i] = k.rate->acceleration(i);
        x[6 + i] = k.rate->angular_acceleration(i);
      }
      auto eval = [&](const double* y) {
        return second_pair<double>(k.pose, p, v, V3(y[0], y[1], y[2]), V3(y[3], y[4], y[5]),
                                   V3(y[6], y[7], y[8]), rate, second, far);
      };
      std::pair<Pose<double>, Pose<double>> value;
      try {
        value = eval(x);
      } catch (const std::domain_error&) {  // InfeasibleEndError or InfeasibleSecondEndError
        continue;
      }
      if (std::abs((k.pose.reverse() * value.second)[0]) < 0.2) continue;  // |B_r| > 0.98
      Vector3<J> om, ac, al;
      for (int i = 0; i < 3; ++i) {
        om(i) = J(x[i], i);
        ac(i) = J(x[3 + i], 3 + i);
        al(i) = J(x[6 + i], 6 + i);
      }
      const auto jets = second_pair<J>(k.pose.cast<J>(), p.cast<J>(), v.cast<J>(), om, ac, al,
                                       J(rate), second, far);
      for (int i = 0; i < 8; ++i) {
        // The double product uses the SIMD kernels, the Jet one the generic: rounding only.
        EXPECT_NEAR(jets.first[i].a, value.first[i], 1e-13 * (1 + test::max_abs(value.first)));
        EXPECT_NEAR(jets.second[i].a, value.second[i], 1e-13 * (1 + test::max_abs(value.second)));
      }
      const double ell = 1 + k.pose.translation_part().norm() + p.norm();
      bool all_feasible = true;
      for (int j = 0; j < 9 && all_feasible; ++j) {
        const double scale = j < 3 ? rate : (j < 6 ? ell * rate * rate : rate * rate);
        const double h = 3e-6 * scale;
        double xp[9], xm[9];
        std::copy(x, x + 9, xp);
        std::copy(x, x + 9, xm);
        xp[j] += h;
        xm[j] -= h;
        std::pair<Pose<double>, Pose<double>> fp, fm;
        try {
          fp = eval(xp);
          fm = eval(xm);
        } catch (const std::domain_error&) {  // InfeasibleEndError or InfeasibleSecondEndError
          all_feasible = false;  // |B_r| within 1e-5 of 1: too near the edge for a difference
          break;
        }
        double column = 0;
        for (int i = 0; i < 8; ++i)
          column = std::max({column, std::abs(jets.first[i].v[j]), std::abs(jets.second[i].v[j])});
        for (int i = 0; i < 8; ++i) {
          const double d1 = (fp.first[i] - fm.first[i]) / (2 * h),
                       d2 = (fp.second[i] - fm.second[i]) / (2 * h);
          const double e =
              std::max(std::abs(d1 - jets.first[i].v[j]), std::abs(d2 - jets.second[i].v[j]));
          worst = std::max(worst, e / column);
          EXPECT_LE(e, 1e-6 * column) << "seed " << seed << (far ? ", far end" : ", start")
                                      << ", parameter " << j << ", coefficient " << i;
        }
      }
      if (all_feasible) ++checked;
    }
  }
  std::cout << "[ jets     ] " << checked << " ends; worst |jet - central difference| / column "
            << worst << "\n";
  EXPECT_GE(checked, 140);
}

// ---- the rotational part of S0⁻¹S2 in closed form -----------------------------------------------
//
// For a Bézier end (ahead = behind = m²(n−1)/n) the rotational part of K (end_construction.hpp)
// only collects rotational terms: Y = S0⁻¹S1 contributes Ω/(2m) (conjugation by Tq keeps it),
// behind·(Y − 1)/ahead the same, 2σ1W0/ahead with σ1 = m(cos β0 − 1) gives
// (cos β0 − 1)·Ω·n/((n−1)m), W0² has none, W0'/ahead gives α·n/(2m²(n−1)). So
//   B_r = (Ω/m)·(1 − (1 − cos β0)·n/(n − 1)) + α·n/(2m²(n − 1)),
// an independent prediction of which draws are infeasible (|B_r| ≥ 1), checked against the
// rotational part (e23, −e13, e12) of S0⁻¹S2 and against InfeasibleSecondEndError::rotation_norm().
// With α = 0, |B_r| = 2 sin β0 (1 − (1 − cos β0) n/(n − 1)) < 2 sin β0 cos β0 ≤ 1: every |Ω| within
// the Theorem 5.1 bound has a unit S2 (the suite's refusals all need α).
TEST(AccelerationSuite, RotationalPartOfS0InverseS2IsTheClosedForm) {
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::uint64_t seed = kSuiteSeed + 4'000'000 + static_cast<std::uint64_t>(trial);
    const SuiteSet set = draw_set(seed);
    const PoseConstraint& k = set.constraints.front();
    const int n = set.degree;
    const double rate = bezier_end_rate(n, k.t, set.constraints.back().t);
    const SecondEndRates second = bezier_second_end_rates(n, k.t, set.constraints.back().t);
    const V3& omega = k.twist->angular_velocity;
    if (!(omega.norm() < 2 * rate)) continue;  // beyond Theorem 5.1
    const double sb = omega.norm() / (2 * rate), cb = std::sqrt(1 - sb * sb);
    const double r = static_cast<double>(n) / (n - 1);
    for (const double alpha_factor : {1.0, 0.0}) {
      const V3 alpha = k.rate->angular_acceleration * alpha_factor;
      // second.ahead = m²(n−1)/n up to rounding: use it as the library does.
      const V3 predicted = (omega / rate) * (1 - (1 - cb) * r) + alpha / (2 * second.ahead);
      const V3& p = set.options.reference_point;
      const Pose<double> s1 = end_control_pose(k.pose, p, k.twist->velocity, omega, rate);
      try {
        const Pose<double> s2 = second_end_control_pose(k.pose, s1, p, k.twist->velocity, omega,
                                                        k.rate->acceleration, alpha, rate, second);
        const Pose<double> y2 = k.pose.reverse() * s2;
        const V3 b_r(y2[6], -y2[5], y2[4]);
        EXPECT_LT((b_r - predicted).norm(), 1e-13 * (1 + predicted.norm())) << "seed " << seed;
        EXPECT_LT(predicted.norm(), 1.0) << "seed " << seed;
        ++feasible;
      } catch (const InfeasibleSecondEndError& e) {
        EXPECT_NE(alpha_factor, 0.0) << "seed " << seed << ": infeasible without α";
        EXPECT_NEAR(e.rotation_norm(), predicted.norm(), 1e-12 * predicted.norm())
            << "seed " << seed;
        ++infeasible;
      }
      if (alpha_factor == 0.0) {
        EXPECT_LT(predicted.norm(), 2 * sb * cb + 1e-15) << "seed " << seed;
      }
    }
  }
  EXPECT_GT(feasible, 3000);
  EXPECT_GT(infeasible, 20);
}

}  // namespace
