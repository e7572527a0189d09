// polar.hpp (the polar decomposition with exact rates, the frame-to-pose map) and
// projected_hermite.hpp (the Belta–Kumar segment). Against independent computations: the rotation
// factor maximizes tr(Rᵀ F) (no nearby rotation does better) and R P = F; the rates ω_b, ω_b′ and
// S′, S″ agree with central differences; the segment's unprojected matrix is the cubic Hermite
// interpolant of the end matrices built here from R, Ω, v; the projection minimizes the
// mass-weighted distance ∫|X x − Y x|² dm (rotation: tr(Rᵀ A J) largest; translation: the centre
// carried over); at the ends it is the identity and passes the Hermite derivative through; with
// J = s·1 it is the unweighted polar factor (Eigen's SVD here); frame changes act as the file
// comment of projected_hermite.hpp derives.
#include "g4motion/motion/polar.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/projected_hermite.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using test::max_abs;
using test::max_abs_diff;
using P = Pose<double>;
using V3 = Vector3<double>;
using M3 = Matrix3<double>;
using M4 = Matrix4<double>;

double max_abs3(const M3& m) { return m.cwiseAbs().maxCoeff(); }

M3 random_matrix(test::Rng& rng, double scale) {
  M3 m;
  for (int i = 0; i < 3; ++i) m.col(i) = test::random_vector(rng, scale);
  return m;
}

/// A symmetric positive definite J with eigenvalues in [0.2, 2] along random axes.
M3 random_weight(test::Rng& rng) {
  const M3 q = test::random_pose(rng).rotation_matrix();
  std::uniform_real_distribution<double> e(0.2, 2.0);
  const V3 d(e(rng), e(rng), e(rng));
  return q * d.asDiagonal() * q.transpose();
}

/// F(t) = F0 + t F1 + t² F2 near a matrix with positive determinant.
struct MatrixCurve {
  M3 f0, f1, f2;
  M3 at(double t) const { return f0 + t * f1 + t * t * f2; }
  M3 rate(double t) const { return f1 + 2 * t * f2; }
  M3 acceleration() const { return 2 * f2; }
};

TEST(PolarDecomposition, IsTheNearestRotationAndFactorsF) {
  test::Rng rng(501);
  int negative = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const M3 f = random_matrix(rng, 2.0);
    if (f.determinant() < 0) ++negative;
    const PolarDecomposition pd = polar_decomposition(f, M3::Zero(), M3::Zero(), 0);
    const M3& r = pd.rotation;
    EXPECT_LT(max_abs3(r.transpose() * r - M3::Identity()), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    EXPECT_LT(max_abs3(r * pd.stretch - f), 1e-13 * (1 + max_abs3(f)));
    EXPECT_LT(max_abs3(pd.stretch - pd.stretch.transpose()), 1e-15 * (1 + max_abs3(f)));
    // No rotation near R has a larger tr(Qᵀ F) (R maximizes it over SO(3)).
    const double best = (r.transpose() * f).trace();
    for (int k = 0; k < 10; ++k) {
      const M3 q = r * P::rotation(test::random_axis(rng), 0.02).rotation_matrix();
      EXPECT_LT((q.transpose() * f).trace(), best + 1e-14) << trial;
    }
  }
  EXPECT_GT(negative, 50);  // both signs of det F were exercised
}

TEST(PolarDecomposition, RatesAgreeWithCentralDifferences) {
  // ω_b from W = Rᵀ R′ against (R(t+h) − R(t−h))/2h, and ω_b′ against the difference of ω_b.
  test::Rng rng(502);
  double worst1 = 0, worst2 = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const MatrixCurve c{test::random_pose(rng).rotation_matrix() * random_weight(rng),
                        random_matrix(rng, 1.0), random_matrix(rng, 0.5)};
    const double t = 0.3, h = 1e-5;
    const PolarDecomposition pd = polar_decomposition(c.at(t), c.rate(t), c.acceleration(), 2);
    const auto rot = [&](double s) {
      return polar_decomposition(c.at(s), M3::Zero(), M3::Zero(), 0).rotation;
    };
    const M3 dr = (rot(t + h) - rot(t - h)) / (2 * h);
    const double e1 = max_abs3(dr - pd.rotation * pd.w) / (1 + max_abs3(dr));
    EXPECT_LT(e1, 1e-7) << trial;
    EXPECT_TRUE(pd.w == skew_matrix(pd.omega_body));
    const auto omega = [&](double s) {
      return polar_decomposition(c.at(s), c.rate(s), M3::Zero(), 1).omega_body;
    };
    const V3 dw = (omega(t + h) - omega(t - h)) / (2 * h);
    const double e2 = (dw - pd.omega_body_rate).norm() / (1 + dw.norm());
    EXPECT_LT(e2, 1e-6) << trial;
    worst1 = std::max(worst1, e1);
    worst2 = std::max(worst2, e2);
  }
  std::cout << "[ polar ] worst relative |R′ − FD| " << worst1 << ", |ω_b′ − FD| " << worst2
            << "\n";
}

TEST(PolarDecomposition, FramePoseDerivativesAreThoseOfThePose) {
  // A frame (R(t), p(t)) in closed form, its rates by central differences; frame_pose_derivatives
  // of them against the difference of S(t) = frame_pose(R(t), p(t)) and kinematics() of S, S′, S″.
  test::Rng rng(503);
  for (int trial = 0; trial < 50; ++trial) {
    const P s0 = test::random_pose(rng);
    const V3 a = test::random_vector(rng, 1.0), b = test::random_vector(rng, 0.5);
    const V3 p0 = test::random_vector(rng, 3.0), p1 = test::random_vector(rng, 2.0),
             p2 = test::random_vector(rng, 1.0);
    // R(t) = R0 · rot(t a + t² b), whose body angular velocity is not t a + t² b in general.
    const auto rotation = [&](double t) {
      const V3 w = t * a + t * t * b;
      return M3(s0.rotation_matrix() * P::rotation(normalized_axis(w), w.norm()).rotation_matrix());
    };
    const auto position = [&](double t) { return V3(p0 + t * p1 + t * t * p2); };
    const double t = 0.4, h = 1e-5;
    const M3 r = rotation(t);
    const M3 dr = (rotation(t + h) - rotation(t - h)) / (2 * h);
    const M3 ddr = (rotation(t + h) - 2 * r + rotation(t - h)) / (h * h);
    // ω_b = axial(Rᵀ R′), ω_b′ = axial(d/dt(Rᵀ R′)) = axial(R′ᵀR′ + RᵀR″) (skew part).
    const M3 w = r.transpose() * dr;
    const M3 dw = dr.transpose() * dr + r.transpose() * ddr;
    const V3 wb = 0.5 * axial_vector(w - w.transpose());
    const V3 dwb = 0.5 * axial_vector(dw - dw.transpose());
    const PoseDerivatives<double> d =
        frame_pose_derivatives(r, wb, dwb, position(t), p1 + 2 * t * p2, 2 * p2);
    EXPECT_EQ(d.pose, frame_pose(r, position(t)));
    P fd1 = (frame_pose(rotation(t + h), position(t + h)) -
             frame_pose(rotation(t - h), position(t - h))) /
            (2 * h);
    if (dot(fd1.real_quat(), d.first.real_quat()) < -1e-3) fd1 = -fd1;  // Eigen's sign on both
    EXPECT_LT(max_abs_diff(fd1, d.first) / (1 + max_abs(d.first)), 1e-6) << trial;
    const Kinematics<double> k = kinematics_from_derivatives(t, d, V3(0.3, -0.2, 0.1), 1.0);
    EXPECT_LT((k.angular_velocity_body - wb).norm(), 1e-12 * (1 + wb.norm())) << trial;
    EXPECT_LT((k.angular_acceleration_body - dwb).norm(), 1e-12 * (1 + dwb.norm())) << trial;
    const V3 x(0.3, -0.2, 0.1);
    EXPECT_LT((k.velocity - (dr * x + p1 + 2 * t * p2)).norm(), 1e-7 * (1 + k.velocity.norm()))
        << trial;
    EXPECT_LT((k.acceleration - (ddr * x + 2 * p2)).norm(), 1e-4 * (1 + k.acceleration.norm()))
        << trial;
  }
}

// ---- ProjectedHermiteMotion ------------------------------------------------------------------

/// End data of a random segment: unit poses and S′ = S W for world twists W (bivectors).
struct Ends {
  P s0, ds0, s1, ds1;
};
P random_twist(test::Rng& rng) {
  const V3 v = test::random_vector(rng, 3.0), w = test::random_vector(rng, 1.5);
  // A bivector (Ω/2)·b + ½εe0 v at the identity: exp of it is a screw; S′ = S·W.
  return P(0, v.x() / 2, v.y() / 2, v.z() / 2, w.z() / 2, -w.y() / 2, w.x() / 2, 0);
}
Ends random_ends(test::Rng& rng) {
  const P s0 = test::random_pose(rng), s1 = s0 * test::random_pose(rng, 2.0, -1.5, 1.5);
  return {s0, s0 * random_twist(rng), s1, s1 * random_twist(rng)};
}

ProjectedHermiteMotion random_segment(test::Rng& rng, const M3& j, const V3& c) {
  const Ends e = random_ends(rng);
  return ProjectedHermiteMotion::from_hermite(e.s0, e.ds0, e.s1, e.ds1, -0.3, 0.9, j, c);
}

/// The cubic Hermite interpolant of the matrices of the end data, built from R, Ω and the velocity
/// of the body origin (not through the segment's code path).
M4 hermite_here(const Ends& e, double t0, double t1, double t) {
  const auto mat = [](const P& s, const P& ds) {
    const M3 r = s.rotation_matrix();
    const V3 omega = angular_velocity_world(s, ds);
    M4 m = M4::Zero(), dm = M4::Zero();
    m.topLeftCorner<3, 3>() = r;
    m.topRightCorner<3, 1>() = s.translation_part();
    m(3, 3) = 1;
    dm.topLeftCorner<3, 3>() = skew_matrix(omega) * r;
    dm.topRightCorner<3, 1>() = point_velocity(s, ds, V3(V3::Zero()));
    return std::pair<M4, M4>(m, dm);
  };
  const auto [m0, dm0] = mat(e.s0, e.ds0);
  const auto [m1, dm1] = mat(e.s1, e.ds1);
  const double h = t1 - t0, u = (t - t0) / h;
  // Bézier form of the Hermite cubic: control matrices M0, M0 + hM0′/3, M1 − hM1′/3, M1.
  const M4 c[4] = {m0, m0 + h / 3 * dm0, m1 - h / 3 * dm1, m1};
  M4 out = M4::Zero();
  for (int i = 0; i < 4; ++i) out += bernstein(3, i, u) * c[i];
  return out;
}

/// ∫ |X x − Y x|² dm over a body of mass m, second moment J about c: for X = (A, d), Y = (R, p).
double mass_distance(const M3& a, const V3& d, const M3& r, const V3& p, double mass, const M3& j,
                     const V3& c) {
  const V3 e = (a - r) * c + d - p;
  return mass * e.squaredNorm() + ((a - r) * j * (a - r).transpose()).trace();
}

TEST(ProjectedHermiteMotion, IsTheProjectionOfTheHermiteInterpolantOfTheMatrices) {
  test::Rng rng(511);
  for (int trial = 0; trial < 60; ++trial) {
    const M3 j = random_weight(rng);
    const V3 c = test::random_vector(rng, 1.0);
    const Ends e = random_ends(rng);
    const ProjectedHermiteMotion m =
        ProjectedHermiteMotion::from_hermite(e.s0, e.ds0, e.s1, e.ds1, -0.3, 0.9, j, c);
    for (double t : {-0.3, -0.1, 0.2, 0.55, 0.9}) {
      const M4 x = hermite_here(e, -0.3, 0.9, t);
      EXPECT_LT((m.hermite_matrix(t) - x).cwiseAbs().maxCoeff(),
                1e-12 * (1 + x.cwiseAbs().maxCoeff()));
      const M3 a = x.topLeftCorner<3, 3>();
      const V3 d = x.topRightCorner<3, 1>();
      const P s = m.evaluate(t);
      EXPECT_NEAR(s.norm().scalar, 1.0, 1e-14);
      EXPECT_NEAR(s.norm().omega, 0.0, 1e-13);
      const M3 r = s.rotation_matrix();
      const V3 p = s.translation_part();
      // The centre of mass is carried over, and (R, p) is the nearest rigid map: no perturbed
      // rotation or translation is nearer in the mass-weighted distance.
      EXPECT_LT((r * c + p - (a * c + d)).norm(), 1e-12 * (1 + d.norm()));
      const double best = mass_distance(a, d, r, p, 1.7, j, c);
      for (int k = 0; k < 8; ++k) {
        const M3 q = r * P::rotation(test::random_axis(rng), 0.01).rotation_matrix();
        EXPECT_GT(mass_distance(a, d, q, p, 1.7, j, c), best - 1e-13) << trial;
        EXPECT_GT(mass_distance(a, d, r, V3(p + test::random_vector(rng, 0.01)), 1.7, j, c),
                  best - 1e-13);
      }
    }
  }
}

TEST(ProjectedHermiteMotion, MeetsTheHermiteDataAtTheEndsExactly) {
  // At t0 and t1 the projection is the identity and passes the Hermite derivative through (file
  // comment): S = S_k (sign as given) and S′ = S′_k, for a non-spherical J and an off-centre c.
  test::Rng rng(512);
  double worst = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const M3 j = random_weight(rng);
    const V3 c = test::random_vector(rng, 1.0);
    const Ends e = random_ends(rng);
    const ProjectedHermiteMotion m =
        ProjectedHermiteMotion::from_hermite(e.s0, e.ds0, e.s1, e.ds1, 0.2, 1.1, j, c);
    const PoseDerivatives<double> a = m.evaluate_with_derivatives(0.2),
                                  b = m.evaluate_with_derivatives(1.1);
    const double ep = std::max(max_abs_diff(a.pose, e.s0) / (1 + max_abs(e.s0)),
                               max_abs_diff(b.pose, e.s1) / (1 + max_abs(e.s1)));
    const double ed = std::max(max_abs_diff(a.first, e.ds0) / (1 + max_abs(e.ds0)),
                               max_abs_diff(b.first, e.ds1) / (1 + max_abs(e.ds1)));
    EXPECT_LT(ep, 1e-13) << trial;
    EXPECT_LT(ed, 1e-12) << trial;
    worst = std::max({worst, ep, ed});
  }
  std::cout << "[ projected hermite ] worst relative end pose/derivative error " << worst << "\n";
}

TEST(ProjectedHermiteMotion, ExactDerivativesAgreeWithCentralDifferences) {
  test::Rng rng(513);
  double worst = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const ProjectedHermiteMotion m =
        random_segment(rng, random_weight(rng), test::random_vector(rng, 1.0));
    const double h = 1e-5 * (m.t1() - m.t0());
    for (double u : {0.0, 0.13, 0.37, 0.61, 0.87, 1.0}) {
      const double t = m.t0() + u * (m.t1() - m.t0());
      const PoseDerivatives<double> d = m.evaluate_with_derivatives(t);
      EXPECT_EQ(d.pose, m.evaluate(t));
      EXPECT_EQ(d.first, m.derivative(t, 1));
      EXPECT_EQ(d.second, m.derivative(t, 2));
      const P fd1 = finite_difference([&](double s) { return m.evaluate(s); }, t, h,
                                      FiniteDifference::kCentral);
      const P fd2 = finite_difference([&](double s) { return m.derivative(s, 1); }, t, h,
                                      FiniteDifference::kCentral);
      const double e1 = max_abs_diff(fd1, d.first) / std::max(1.0, max_abs(d.first));
      const double e2 = max_abs_diff(fd2, d.second) / std::max(1.0, max_abs(d.second));
      EXPECT_LT(e1, 1e-6) << trial << " u " << u;
      EXPECT_LT(e2, 1e-6) << trial << " u " << u;
      worst = std::max({worst, e1, e2});
    }
  }
  EXPECT_THROW((void)random_segment(rng, M3::Identity(), V3::Zero()).derivative(0.0, 3),
               std::invalid_argument);
  EXPECT_THROW((void)random_segment(rng, M3::Identity(), V3::Zero()).derivative(0.0, -1),
               std::invalid_argument);
  std::cout << "[ projected hermite ] worst relative |S′, S″ − central FD| " << worst << "\n";
}

TEST(ProjectedHermiteMotion, ASphericalWeightGivesTheUnweightedPolarFactor) {
  // J = s·1 for any s > 0: the rotation is the polar factor of A itself (Eigen's SVD here), and
  // with c = 0 the translation is d; a non-spherical J gives another motion.
  test::Rng rng(514);
  int differs = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Ends e = random_ends(rng);
    const auto make = [&](const M3& j, const V3& c) {
      return ProjectedHermiteMotion::from_hermite(e.s0, e.ds0, e.s1, e.ds1, 0.0, 1.0, j, c);
    };
    const ProjectedHermiteMotion unit = make(M3::Identity(), V3::Zero());
    const ProjectedHermiteMotion sphere = make(0.37 * M3::Identity(), V3::Zero());
    const ProjectedHermiteMotion box =
        make(V3(1.0 / 12, 4.0 / 12, 16.0 / 12).asDiagonal(), V3::Zero());
    double gap = 0;
    for (double t : {0.25, 0.5, 0.75}) {
      const M4 x = unit.hermite_matrix(t);
      const Eigen::JacobiSVD<M3> svd(x.topLeftCorner<3, 3>(),
                                     Eigen::ComputeFullU | Eigen::ComputeFullV);
      M3 r = svd.matrixU() * svd.matrixV().transpose();
      if (r.determinant() < 0)
        r = svd.matrixU() * V3(1, 1, -1).asDiagonal() * svd.matrixV().transpose();
      const P s = unit.evaluate(t);
      EXPECT_LT(max_abs3(s.rotation_matrix() - r), 1e-13) << trial;
      EXPECT_LT((s.translation_part() - x.topRightCorner<3, 1>()).norm(), 1e-12 * (1 + x.norm()));
      EXPECT_LT(max_abs_diff(sphere.evaluate(t), s), 1e-13 * (1 + max_abs(s)));
      EXPECT_LT(max_abs_diff(sphere.derivative(t, 2), unit.derivative(t, 2)),
                1e-11 * (1 + max_abs(unit.derivative(t, 2))));
      gap = std::max(gap, max_abs3(box.evaluate(t).rotation_matrix() - r));
    }
    if (gap > 1e-3) ++differs;
  }
  EXPECT_GE(differs, 45);
}

TEST(ProjectedHermiteMotion, TheSignIsThatOfTheDataAndContinuous) {
  // Dense samples: consecutive poses have rotational quaternions with a positive dot product
  // (no sign flip), the ends have the given signs, and the cosine between the projected
  // quaternion and the G4 cubic Bézier's (the sign reference) stays well away from 0 (printed).
  test::Rng rng(515);
  double least = 1;
  for (int trial = 0; trial < 60; ++trial) {
    const ProjectedHermiteMotion m =
        random_segment(rng, random_weight(rng), test::random_vector(rng, 1.0));
    const BezierMotion<double> g4(m.control_poses(), m.t0(), m.t1());
    P prev = m.evaluate(m.t0());
    EXPECT_LT(max_abs_diff(prev, m.control_poses().front()), 1e-13 * (1 + max_abs(prev)));
    for (int i = 1; i <= 400; ++i) {
      const double t = m.t0() + (m.t1() - m.t0()) * i / 400.0;
      const P s = m.evaluate(t);
      EXPECT_GT(dot(s.real_quat(), prev.real_quat()), 0.9) << trial << " " << i;
      const Quaternion<double> q = g4.evaluate(t).real_quat();
      least = std::min(least, dot(s.real_quat(), q) / std::sqrt(dot(q, q)));
      prev = s;
    }
    EXPECT_LT(max_abs_diff(prev, m.control_poses().back()), 1e-13 * (1 + max_abs(prev)));
  }
  EXPECT_GT(least, 0.3);
  std::cout << "[ projected hermite ] least cosine to the sign reference " << least << "\n";
}

TEST(ProjectedHermiteMotion, FrameChanges) {
  // World frame: invariant for every rigid G. Body frame: invariant when the body is carried along
  // (J ↦ R_Gᵀ J R_G, c ↦ G⁻¹(c)), not when J and c are kept (map_control_poses).
  test::Rng rng(516);
  for (int trial = 0; trial < 20; ++trial) {
    const M3 j = random_weight(rng);
    const V3 c = test::random_vector(rng, 1.0);
    const ProjectedHermiteMotion m = random_segment(rng, j, c);
    const P g = test::random_pose(rng, 5.0);
    EXPECT_LT(invariance_defect(m, g, Frame::kWorld), 1e-12) << trial;
    EXPECT_GT(invariance_defect(m, g, Frame::kBody), 1e-4) << trial;
    const M3 rg = g.rotation_matrix();
    std::vector<P> moved;
    for (const P& s : m.control_poses()) moved.push_back(g * s);
    const ProjectedHermiteMotion carried(moved, m.t0(), m.t1(), rg.transpose() * j * rg,
                                         g.reverse().transform_point(c));
    for (double t : {-0.3, 0.1, 0.4, 0.9}) {
      EXPECT_LT(max_abs_diff(carried.evaluate(t), g * m.evaluate(t)),
                1e-12 * (1 + max_abs(m.evaluate(t))))
          << trial;
      EXPECT_LT(max_abs_diff(carried.derivative(t, 1), g * m.derivative(t, 1)),
                1e-11 * (1 + max_abs(m.derivative(t, 1))));
    }
  }
}

TEST(ProjectedHermiteMotion, RefusesBadInput) {
  const std::vector<P> four(4, P::identity());
  EXPECT_NO_THROW(ProjectedHermiteMotion(four, 0.0, 1.0));
  EXPECT_THROW(ProjectedHermiteMotion(std::vector<P>(3, P::identity()), 0.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(ProjectedHermiteMotion(four, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(ProjectedHermiteMotion(four, 0.0, 1.0, -M3::Identity()), std::invalid_argument);
  EXPECT_THROW(ProjectedHermiteMotion(four, 0.0, 1.0, V3(1, 0, 0).asDiagonal()),
               std::invalid_argument);
  M3 asym = M3::Identity();
  asym(0, 1) = 0.5;
  EXPECT_THROW(ProjectedHermiteMotion(four, 0.0, 1.0, asym), std::invalid_argument);
  EXPECT_NO_THROW(
      ProjectedHermiteMotion(four, 0.0, 1.0, V3(1, 1, 0).asDiagonal()));  // a thin plate
  std::vector<P> zero = four;
  zero.front() = P::zero();
  EXPECT_THROW(ProjectedHermiteMotion(zero, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace g4motion
