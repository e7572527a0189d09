// belta_kumar (matrix_methods.hpp) meets its constraints: on the paper's three examples and on 240
// seeded random problems of 2–5 poses (with and without interior and end velocities;
// support/problems.hpp), for the unit cube and for an off-centre box, it passes through every
// pose, gives every reference-point velocity and world angular velocity — the given ones, and where
// none is given the shared rule's (problem.hpp, with_twists) — and is C¹ at the breakpoints.
// Tolerances: pose coefficients 1e-12·(1 + max|S|), velocities and S′ 1e-11·(1 + |expected|)
// (relative; the measured worst is printed). Also: S′ and S″ against central differences; the
// unprojected curve is the cubic Hermite interpolant of the matrices built here from the problem
// (R, [Ω]×R, v − Ω × Rr); the inertia weighting matters (a box gives another motion than the unit
// cube) while any spherical inertia gives the unweighted polar projection (Eigen's SVD here); a
// problem of pure translations gives the cubic Hermite of the positions; the sign of S(t) is
// continuous; invalid problems and bodies are refused with ConstraintError.
#include "g4motion/fitting/matrix_methods.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "support/problems.hpp"
#include "support/random.hpp"

namespace g4motion::fitting {
namespace {

using P = Pose<double>;
using V3 = Vector3<double>;
using M3 = Matrix3<double>;
using M4 = Matrix4<double>;
using test::max_abs;
using test::max_abs_diff;
using BK = PiecewiseMotion<ProjectedHermiteMotion>;

/// A box that is neither cubic nor centred on the reference point (J = diag(a², b², c²)·m/12).
Body off_centre_box() { return Body::box(V3(0.5, 1.5, 3.0), 2.0, V3(0.2, -0.3, 0.4)); }

struct Worst : test::ConstraintWorst {
  double derivatives = 0;
};

void expect_meets(const BK& m, const MotionProblem& pr, Worst& worst, const std::string& what) {
  test::expect_meets_constraints(m, pr, worst, what);
}

/// S′ and S″ against central differences of S and S′ at 0.13, 0.37, 0.61, 0.87 of every segment
/// (h = 1e-5 of the segment: truncation and rounding near 1e-9 relative, tolerance 1e-6).
void expect_derivatives(const BK& m, Worst& worst, const std::string& what) {
  for (const ProjectedHermiteMotion& s : m.segments()) {
    const double h = 1e-5 * (s.t1() - s.t0());
    for (double u : {0.13, 0.37, 0.61, 0.87}) {
      const double t = s.t0() + u * (s.t1() - s.t0());
      const PoseDerivatives<double> d = m.evaluate_with_derivatives(t);
      const P fd1 = finite_difference([&](double x) { return m.evaluate(x); }, t, h,
                                      FiniteDifference::kCentral);
      const P fd2 = finite_difference([&](double x) { return m.derivative(x, 1); }, t, h,
                                      FiniteDifference::kCentral);
      const double e1 = max_abs_diff(fd1, d.first) / std::max(1.0, max_abs(d.first));
      const double e2 = max_abs_diff(fd2, d.second) / std::max(1.0, max_abs(d.second));
      EXPECT_LT(e1, 1e-6) << what << " S′ at " << t;
      EXPECT_LT(e2, 1e-6) << what << " S″ at " << t;
      worst.derivatives = std::max({worst.derivatives, e1, e2});
    }
  }
}

void report(const char* name, const Worst& w) {
  std::cout << "[ belta_kumar ] " << name << ": worst relative pose " << w.pose << ", velocity "
            << w.velocity << ", breakpoint jump " << w.continuity << ", |S′, S″ − FD| "
            << w.derivatives << "\n";
}

TEST(BeltaKumar, PaperExamplesMeetEveryConstraint) {
  Worst w;
  int index = 1;
  for (const MotionProblem& pr : test::paper_example_problems()) {
    const std::string name = "example" + std::to_string(index++);
    for (const Body& body : {Body{}, Body::unit_cube_at(), off_centre_box()}) {
      const BK m = belta_kumar(pr, body);
      expect_meets(m, pr, w, name);
      expect_derivatives(m, w, name);
    }
  }
  report("paper examples", w);
}

TEST(BeltaKumar, RandomProblemsMeetEveryConstraintAndAreC1) {
  Worst w;
  int interior_filled = 0, interior_given = 0;
  for (std::uint64_t seed = 1; seed <= 240; ++seed) {
    const MotionProblem pr = test::random_motion_problem(seed);
    for (std::size_t k = 1; k + 1 < pr.poses.size(); ++k)
      (pr.poses[k].twist ? interior_given : interior_filled)++;
    for (const Body& body : {Body::unit_cube_at(), off_centre_box()}) {
      const BK m = belta_kumar(pr, body);
      expect_meets(m, pr, w, "seed " + std::to_string(seed));
      if (seed % 4 == 0) expect_derivatives(m, w, "seed " + std::to_string(seed));
    }
  }
  EXPECT_GT(interior_filled, 50);
  EXPECT_GT(interior_given, 50);
  report("240 random", w);
}

/// The end matrices of the problem's constraint k: M_k and M′_k = [[Ω]× R, v − Ω × (R r); 0 0].
struct EndMatrices {
  M4 m, dm;
};
EndMatrices end_matrices(const PoseConstraint& c, const V3& r) {
  const P s = c.pose.normalized();
  const M3 rot = s.rotation_matrix();
  const V3 omega = c.twist->angular_velocity;
  M3 wx;
  wx << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
  EndMatrices e{M4::Identity(), M4::Zero()};
  e.m.topLeftCorner<3, 3>() = rot;
  e.m.topRightCorner<3, 1>() = s.translation_part();
  e.dm.topLeftCorner<3, 3>() = wx * rot;
  e.dm.topRightCorner<3, 1>() = c.twist->velocity - omega.cross(rot * r);
  return e;
}

TEST(BeltaKumar, ASphericalInertiaGivesTheUnweightedPolarProjectionOfTheMatrixHermite) {
  // The Hermite cubic of the problem's matrices (Bézier form M_k, M_k + hM′_k/3, M_{k+1} −
  // hM′_{k+1}/3, M_{k+1}), and for a spherical inertia centred on the body origin the rotation
  // nearest to its 3×3 block (Eigen's SVD) with its translation as it is.
  const Body sphere = Body::from_inertia(3.0, 0.7 * M3::Identity(), V3::Zero());
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const MotionProblem pr = test::random_motion_problem(seed);
    const std::vector<PoseConstraint> c = with_twists(pr);
    const BK m = belta_kumar(pr, sphere);
    const BK cube = belta_kumar(pr, Body::unit_cube_at());
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
      const EndMatrices a = end_matrices(c[k], pr.reference_point),
                        b = end_matrices(c[k + 1], pr.reference_point);
      const double h = c[k + 1].t - c[k].t;
      const M4 ctrl[4] = {a.m, a.m + h / 3 * a.dm, b.m - h / 3 * b.dm, b.m};
      for (double u : {0.2, 0.5, 0.8}) {
        const double t = c[k].t + u * h;
        M4 x = M4::Zero();
        for (int i = 0; i < 4; ++i) x += bernstein(3, i, u) * ctrl[i];
        EXPECT_LT((m.segment(k).hermite_matrix(t) - x).cwiseAbs().maxCoeff(),
                  1e-11 * (1 + x.cwiseAbs().maxCoeff()));
        const Eigen::JacobiSVD<M3> svd(x.topLeftCorner<3, 3>(),
                                       Eigen::ComputeFullU | Eigen::ComputeFullV);
        M3 rot = svd.matrixU() * svd.matrixV().transpose();
        if (rot.determinant() < 0)
          rot = svd.matrixU() * V3(1, 1, -1).asDiagonal() * svd.matrixV().transpose();
        const P s = m.evaluate(t);
        EXPECT_LT((s.rotation_matrix() - rot).cwiseAbs().maxCoeff(), 1e-12) << seed;
        EXPECT_LT((s.translation_part() - x.topRightCorner<3, 1>()).norm(), 1e-11 * (1 + x.norm()))
            << seed;
        // The unit cube's inertia is spherical too (J = 1/12): the same motion.
        EXPECT_LT(max_abs_diff(cube.evaluate(t), s), 1e-12 * (1 + max_abs(s))) << seed;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(BeltaKumar, TheInertiaWeightingMatters) {
  // A box (J = diag(0.25, 2.25, 9)·2/12 about an off-origin centre) and a box of the same shape
  // centred on the reference point both meet the constraints, and each moves differently from the
  // unit cube between the poses — the rotation itself changes, not only the translation.
  const Body centred = Body::box(V3(0.5, 1.5, 3.0), 2.0);
  int rotation_differs = 0, centre_differs = 0, problems = 0;
  Worst w;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const MotionProblem pr = test::random_motion_problem(seed);
    const BK cube = belta_kumar(pr, Body::unit_cube_at());
    const BK box = belta_kumar(pr, centred);
    const BK off = belta_kumar(pr, off_centre_box());
    expect_meets(box, pr, w, "box seed " + std::to_string(seed));
    double gap = 0, off_gap = 0;
    for (std::size_t k = 0; k < cube.segment_count(); ++k) {
      const double t = 0.5 * (cube.segment(k).t0() + cube.segment(k).t1());
      gap = std::max(gap, (box.evaluate(t).rotation_matrix() - cube.evaluate(t).rotation_matrix())
                              .cwiseAbs()
                              .maxCoeff());
      off_gap = std::max(off_gap, max_abs_diff(off.evaluate(t), box.evaluate(t)));
    }
    ++problems;
    if (gap > 1e-3) ++rotation_differs;
    if (off_gap > 1e-4) ++centre_differs;  // the centre matters too
  }
  EXPECT_GE(rotation_differs, problems * 9 / 10);
  EXPECT_GE(centre_differs, problems * 8 / 10);
  // Examples 1 and 3 turn about changing axes: the box moves otherwise. Example 2 is planar, every
  // rotation about z, a principal axis of the box: there the Hermite block is s·Rot_z(θ) ⊕ 1, and
  // s·Rot_z(θ)·diag(j1, j2) has the polar factor Rot_z(θ) whatever J — the weighting cannot matter.
  const std::vector<MotionProblem> paper = test::paper_example_problems();
  for (std::size_t i = 0; i < paper.size(); ++i) {
    const MotionProblem& pr = paper[i];
    const double t = 0.5 * (pr.poses.front().t + pr.poses[1].t);
    const double d =
        max_abs_diff(belta_kumar(pr, centred).evaluate(t), belta_kumar(pr, Body{}).evaluate(t));
    if (i == 1) {
      EXPECT_LT(d, 1e-13);
    } else {
      EXPECT_GT(d, 1e-3) << "example " << i + 1;
    }
  }
}

TEST(BeltaKumar, PureTranslationsGiveTheCubicHermiteOfThePositions) {
  // No rotation anywhere: A ≡ 1, the projection is the identity and the reference point follows
  // the cubic Hermite interpolant of its positions and velocities (Bézier points p, p + vh/3, ...).
  test::Rng rng(91);
  for (int trial = 0; trial < 20; ++trial) {
    MotionProblem pr;
    pr.reference_point = test::random_vector(rng, 1.0);
    for (double t : {0.0, 0.7, 1.5, 2.1}) {
      PoseConstraint c{t, P::translation(test::random_vector(rng, 4.0)), std::nullopt};
      if (t != 0.7) c.twist = Twist{test::random_vector(rng, 3.0), V3::Zero()};
      pr.poses.push_back(c);
    }
    const std::vector<PoseConstraint> c = with_twists(pr);
    const BK m = belta_kumar(pr, off_centre_box());
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
      const double h = c[k + 1].t - c[k].t;
      const V3 p0 = c[k].pose.transform_point(pr.reference_point),
               p3 = c[k + 1].pose.transform_point(pr.reference_point);
      const V3 ctrl[4] = {p0, p0 + c[k].twist->velocity * (h / 3),
                          p3 - c[k + 1].twist->velocity * (h / 3), p3};
      for (double u : {0.1, 0.45, 0.9}) {
        V3 want = V3::Zero();
        for (int i = 0; i < 4; ++i) want += bernstein(3, i, u) * ctrl[i];
        const P s = m.evaluate(c[k].t + u * h);
        EXPECT_LT((s.transform_point(pr.reference_point) - want).norm(), 1e-12 * (1 + want.norm()));
        EXPECT_LT((s.rotation_matrix() - M3::Identity()).cwiseAbs().maxCoeff(), 1e-14);
      }
    }
  }
}

TEST(BeltaKumar, TheSignOfTheMotionIsContinuous) {
  // S and −S are one rigid motion; the motion's S(t) keeps one sign between the given poses:
  // consecutive samples (1/300 of a segment apart) have quaternions with a positive dot product.
  std::vector<MotionProblem> problems = test::paper_example_problems();
  for (std::uint64_t seed = 1; seed <= 100; ++seed)
    problems.push_back(test::random_motion_problem(seed));
  for (const MotionProblem& pr : problems) {
    const BK m = belta_kumar(pr, off_centre_box());
    for (const ProjectedHermiteMotion& s : m.segments()) {
      P prev = s.evaluate(s.t0());
      for (int i = 1; i <= 300; ++i) {
        const P x = s.evaluate(s.t0() + (s.t1() - s.t0()) * i / 300.0);
        EXPECT_GT(dot(x.real_quat(), prev.real_quat()), 0.5);
        prev = x;
      }
    }
  }
}

TEST(BeltaKumar, InvalidProblemsAndBodiesAreRefused) {
  MotionProblem pr;
  pr.poses = {{0.0, P(), std::nullopt}, {1.0, P::translation(V3(1, 0, 0)), std::nullopt}};
  EXPECT_NO_THROW(belta_kumar(pr, Body{}));
  for (const Body& bad :
       {Body{-1.0, M3::Identity(), V3::Zero()}, Body{1.0, V3(1, 1, 5).asDiagonal(), V3::Zero()}}) {
    try {
      (void)belta_kumar(pr, bad);
      ADD_FAILURE() << "accepted an invalid body";
    } catch (const ConstraintError& e) {
      EXPECT_EQ(e.kind(), ConstraintError::Kind::invalid);
    }
  }
  pr.poses[1].t = 0.0;
  EXPECT_THROW(belta_kumar(pr, Body{}), ConstraintError);
  pr.poses.pop_back();
  EXPECT_THROW(belta_kumar(pr, Body{}), ConstraintError);
}

}  // namespace
}  // namespace g4motion::fitting
