// The comparison methods against implementations written here from the mathematics alone, on Eigen
// 4×4 and 3×3 matrices with unsupported/Eigen/MatrixFunctions (matrix exp and principal log), so
// that a mistake shared with the G4 code cannot pass:
//   • screw_bezier: the de Casteljau construction on SE(3) (Park & Ravani 1995), every leg
//     B = U expm(u logm(U⁻¹V)), control matrices M_k, expm(Ŵ_k h/3) M_k, expm(−Ŵ_{k+1} h/3) M_{k+1},
//     M_{k+1} (Ŵ the spatial twist, Ṁ = Ŵ M);
//   • product_bezier: the same on SO(3) for the rotation, a cubic Bézier of the reference point's
//     path (q_k, q_k + v_k h/3, q_{k+1} − v_{k+1} h/3, q_{k+1}) for the translation;
//   • belta_kumar: the cubic Hermite of the 12 entries, projected by Eigen::JacobiSVD of A·J
//     (R = U Vᵀ, J the second moment of the box about its centre c, m/12·diag(a², b², c²)) and the
//     translation that carries c over.
// Twists a pose does not give come from the matrix form of the shared rule: chords
// logm(M_{k+1} M_k⁻¹)/Δ_k (principal), Bessel-weighted inside, the one chord at the ends.
// Derivatives of the matrix de Casteljau are exact, from Fréchet derivatives of expm and logm by
// the block formula f([[X, E], [0, X]]) = [[f(X), L_f(X, E)], [0, f(X)]] (Higham, Functions of
// Matrices, Theorem 3.6). Checked: points (the reference point, the centre and the body axes'
// ends) to 1e-12 of their size, and for the Lie methods the body twist M⁻¹Ṁ (ω_b, v_b) to 1e-12
// of its size. Cases whose matrix tableau has a leg turning within 0.1 rad of a half turn (where
// the principal logarithm jumps and the matrix construction is not defined) are skipped and
// counted; the rest must be most of the suite.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/fitting/matrix_methods.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace g4motion::fitting {
namespace {

using M4 = Eigen::Matrix4d;
using M3 = Eigen::Matrix3d;
using V3 = Eigen::Vector3d;
using P = Pose<double>;

// ---- the problem as matrices ------------------------------------------------------------------

/// One pose as the test data gives it: x ↦ R x + d with R the right-handed rotation through
/// `angle` about `axis`, and optionally (v, Ω) — the reference point's velocity, the world angular
/// velocity.
struct Data {
  double t;
  V3 d, axis;
  double angle;
  std::optional<std::pair<V3, V3>> twist;
};

struct Case {
  std::vector<Data> poses;
  V3 r;  ///< the reference point, body coordinates
};

M3 rotation(const V3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

M4 matrix_of(const Data& p) {
  M4 m = M4::Identity();
  m.topLeftCorner<3, 3>() = rotation(p.axis, p.angle);
  m.topRightCorner<3, 1>() = p.d;
  return m;
}

M3 hat(const V3& w) {
  M3 h;
  h << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return h;
}

V3 vee(const M3& h) { return V3(h(2, 1), h(0, 2), h(1, 0)); }

/// The spatial twist Ŵ (Ṁ = Ŵ M) of the velocity v of the world point q and the angular velocity Ω:
/// the world velocity field x ↦ v + Ω × (x − q).
M4 spatial_twist(const V3& v, const V3& omega, const V3& q) {
  M4 w = M4::Zero();
  w.topLeftCorner<3, 3>() = hat(omega);
  w.topRightCorner<3, 1>() = v - omega.cross(q);
  return w;
}

/// The library's problem of the data (G4 poses from the same position, axis and angle).
MotionProblem problem_of(const Case& c) {
  MotionProblem p;
  p.reference_point = c.r;
  for (const Data& d : c.poses) {
    PoseConstraint k{d.t, P::from_position_axis_angle(d.d, d.axis.normalized(), d.angle), std::nullopt};
    if (d.twist) k.twist = Twist{d.twist->first, d.twist->second};
    p.poses.push_back(k);
  }
  return p;
}

/// Every pose's spatial twist: the given ones, the others by the matrix form of the shared rule.
std::vector<M4> twists_of(const Case& c) {
  const std::size_t n = c.poses.size() - 1;
  std::vector<M4> m(n + 1), w(n + 1), chord(n);
  for (std::size_t k = 0; k <= n; ++k) m[k] = matrix_of(c.poses[k]);
  for (std::size_t k = 0; k < n; ++k)
    chord[k] = (m[k + 1] * m[k].inverse()).log() / (c.poses[k + 1].t - c.poses[k].t);
  for (std::size_t k = 0; k <= n; ++k) {
    const Data& d = c.poses[k];
    if (d.twist) {
      const V3 q = m[k].topLeftCorner<3, 3>() * c.r + m[k].topRightCorner<3, 1>();
      w[k] = spatial_twist(d.twist->first, d.twist->second, q);
    } else if (k == 0) {
      w[k] = chord[0];
    } else if (k == n) {
      w[k] = chord[n - 1];
    } else {
      const double left = d.t - c.poses[k - 1].t, right = c.poses[k + 1].t - d.t;
      w[k] = (right * chord[k - 1] + left * chord[k]) / (left + right);
    }
  }
  return w;
}

// ---- Fréchet derivatives and the de Casteljau tableau with derivatives ------------------------

/// A matrix and its derivative with respect to the curve parameter u.
template <int N>
struct Jet {
  Eigen::Matrix<double, N, N> x, dx;
};

template <int N>
Eigen::Matrix<double, N, N> upper_right(const Eigen::Matrix<double, 2 * N, 2 * N>& b) {
  return b.template topRightCorner<N, N>();
}

template <int N>
Eigen::Matrix<double, 2 * N, 2 * N> block(const Eigen::Matrix<double, N, N>& x, const Eigen::Matrix<double, N, N>& e) {
  Eigen::Matrix<double, 2 * N, 2 * N> b = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  b.template topLeftCorner<N, N>() = x;
  b.template bottomRightCorner<N, N>() = x;
  b.template topRightCorner<N, N>() = e;
  return b;
}

/// The rotation angle of a rotation matrix (or of the rotation block of a rigid matrix).
double turn(const M3& r) { return std::acos(std::clamp((r.trace() - 1) / 2, -1.0, 1.0)); }

/// The leg U expm(u logm(U⁻¹V)) with its u-derivative; `worst_turn` keeps the largest rotation
/// angle of U⁻¹V seen.
template <int N>
Jet<N> leg(const Jet<N>& a, const Jet<N>& b, double u, double& worst_turn) {
  using MN = Eigen::Matrix<double, N, N>;
  const MN ai = a.x.inverse();
  const MN x = ai * b.x;
  const MN dx = -ai * a.dx * ai * b.x + ai * b.dx;
  worst_turn = std::max(worst_turn, turn(x.template topLeftCorner<3, 3>()));
  const MN l = x.log();
  const MN dl = upper_right<N>(block<N>(x, dx).log());
  const MN e = (u * l).exp();
  const MN de = upper_right<N>(block<N>(MN(u * l), MN(l + u * dl)).exp());
  return {a.x * e, a.dx * e + a.x * de};
}

/// The de Casteljau tableau of the control matrices (constant in u) at u, with its u-derivative.
template <int N>
Jet<N> de_casteljau(std::vector<Eigen::Matrix<double, N, N>> controls, double u, double& worst_turn) {
  std::vector<Jet<N>> level;
  for (const auto& c : controls) level.push_back({c, Eigen::Matrix<double, N, N>::Zero()});
  while (level.size() > 1) {
    std::vector<Jet<N>> next;
    for (std::size_t i = 0; i + 1 < level.size(); ++i) next.push_back(leg<N>(level[i], level[i + 1], u, worst_turn));
    level = next;
  }
  return level[0];
}

// ---- the three references ----------------------------------------------------------------------

/// M(t) and Ṁ(t) of a reference motion at t, and the largest turn of a leg of its tableau.
struct Sample {
  M4 m, dm;
  double worst_turn = 0;
};

Sample screw_reference(const Case& c, const std::vector<M4>& w, std::size_t k, double t) {
  const double t0 = c.poses[k].t, h = c.poses[k + 1].t - t0;
  const M4 m0 = matrix_of(c.poses[k]), m3 = matrix_of(c.poses[k + 1]);
  const std::vector<M4> controls{m0, (w[k] * (h / 3)).exp() * m0, (w[k + 1] * (-h / 3)).exp() * m3, m3};
  Sample s;
  const Jet<4> j = de_casteljau<4>(controls, (t - t0) / h, s.worst_turn);
  s.m = j.x;
  s.dm = j.dx / h;
  return s;
}

Sample product_reference(const Case& c, const std::vector<M4>& w, std::size_t k, double t) {
  const double t0 = c.poses[k].t, h = c.poses[k + 1].t - t0, u = (t - t0) / h;
  const M4 m0 = matrix_of(c.poses[k]), m3 = matrix_of(c.poses[k + 1]);
  const M3 r0 = m0.topLeftCorner<3, 3>(), r3 = m3.topLeftCorner<3, 3>();
  const M3 o0 = w[k].topLeftCorner<3, 3>(), o3 = w[k + 1].topLeftCorner<3, 3>();
  const std::vector<M3> rotations{r0, (o0 * (h / 3)).exp() * r0, (o3 * (-h / 3)).exp() * r3, r3};
  // The reference point's positions and velocities (Ŵ applied to the point).
  const V3 q0 = r0 * c.r + m0.topRightCorner<3, 1>(), q3 = r3 * c.r + m3.topRightCorner<3, 1>();
  const V3 v0 = o0 * q0 + w[k].topRightCorner<3, 1>(), v3 = o3 * q3 + w[k + 1].topRightCorner<3, 1>();
  const std::array<V3, 4> p{q0, q0 + v0 * (h / 3), q3 - v3 * (h / 3), q3};
  const double b[4] = {(1 - u) * (1 - u) * (1 - u), 3 * u * (1 - u) * (1 - u), 3 * u * u * (1 - u), u * u * u};
  const double db[4] = {-3 * (1 - u) * (1 - u), 3 * (1 - u) * (1 - 3 * u), 3 * u * (2 - 3 * u), 3 * u * u};
  V3 pos = V3::Zero(), vel = V3::Zero();
  for (int i = 0; i < 4; ++i) {
    pos += b[i] * p[static_cast<std::size_t>(i)];
    vel += db[i] / h * p[static_cast<std::size_t>(i)];
  }
  Sample s;
  const Jet<3> rot = de_casteljau<3>(rotations, u, s.worst_turn);
  const M3 dr = rot.dx / h;
  s.m = M4::Identity();
  s.m.topLeftCorner<3, 3>() = rot.x;
  s.m.topRightCorner<3, 1>() = pos - rot.x * c.r;
  s.dm = M4::Zero();
  s.dm.topLeftCorner<3, 3>() = dr;
  s.dm.topRightCorner<3, 1>() = vel - dr * c.r;
  return s;
}

/// The Belta–Kumar pose at t: Hermite of the entries, SVD projection of A·J, centre carried over.
M4 belta_kumar_reference(const Case& c, const std::vector<M4>& w, std::size_t k, double t, const M3& j,
                         const V3& centre, bool& proper) {
  const double t0 = c.poses[k].t, h = c.poses[k + 1].t - t0, u = (t - t0) / h;
  const M4 m0 = matrix_of(c.poses[k]), m1 = matrix_of(c.poses[k + 1]);
  const M4 a = (2 * u * u * u - 3 * u * u + 1) * m0 + (u * u * u - 2 * u * u + u) * h * (w[k] * m0) +
               (-2 * u * u * u + 3 * u * u) * m1 + (u * u * u - u * u) * h * (w[k + 1] * m1);
  const M3 lin = a.topLeftCorner<3, 3>();
  const V3 d = a.topRightCorner<3, 1>();
  const Eigen::JacobiSVD<M3> svd(lin * j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const M3 r = svd.matrixU() * svd.matrixV().transpose();
  proper = r.determinant() > 0 && lin.determinant() > 0;
  M4 out = M4::Identity();
  out.topLeftCorner<3, 3>() = r;
  out.topRightCorner<3, 1>() = lin * centre + d - r * centre;
  return out;
}

// ---- the library's motion as matrices --------------------------------------------------------

/// Where the pose takes the body point x.
V3 moved(const P& s, const V3& x) { return s.transform_point(x); }

/// The largest distance between where the library pose and the reference matrix take the test
/// points (the reference point, the centre, the origin and the ends of the body axes).
double point_defect(const P& s, const M4& m, const std::vector<V3>& points) {
  double worst = 0;
  for (const V3& x : points) {
    const V3 want = m.topLeftCorner<3, 3>() * x + m.topRightCorner<3, 1>();
    worst = std::max(worst, (moved(s, x) - want).norm() / (1 + want.norm()));
  }
  return worst;
}

/// The body twist (ω_b, v_b) of M⁻¹Ṁ, and the library's from S, S′ (world Ω and the velocity of the
/// body origin, turned into body axes by the rotation the library pose applies).
std::pair<V3, V3> body_twist(const M4& m, const M4& dm) {
  const M4 xi = m.inverse() * dm;
  return {vee(xi.topLeftCorner<3, 3>()), xi.topRightCorner<3, 1>()};
}

template <class Motion>
std::pair<V3, V3> library_body_twist(const Motion& mo, double t) {
  const P s = mo.evaluate(t), ds = mo.derivative(t, 1);
  const V3 origin = moved(s, V3::Zero());
  M3 r;
  for (int i = 0; i < 3; ++i) r.col(i) = moved(s, V3::Unit(i)) - origin;
  return {r.transpose() * angular_velocity_world(s, ds), r.transpose() * point_velocity(s, ds, V3(V3::Zero()))};
}

// ---- the suite ---------------------------------------------------------------------------------

/// Seeded cases: 2–5 poses with gaps in [0.4, 1.5], rotations about random axes by angles in
/// [−6, 6] rad (so the written signs are arbitrary; relative turns up to about 2.6 rad), positions
/// in [−3, 3]³, a reference point off the origin; each pose has a twist with probability ½ (ends
/// ¾), |v| ≤ 3, |Ω| up to 2.5 rad per unit t, some pointing against the chord (the long way).
Case random_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), gap(0.4, 1.5), turn_by(-2.6, 2.6), coin(0, 1);
  const auto vec = [&](double s) { return V3(s * u(rng), s * u(rng), s * u(rng)); };
  const auto axis = [&] {
    for (;;) {
      const V3 a = vec(1);
      if (a.norm() > 0.2) return V3(a.normalized());
    }
  };
  Case c;
  c.r = vec(0.8);
  const int n = 2 + static_cast<int>(seed % 4);
  double t = 0;
  M3 rot = rotation(axis(), 3 * u(rng));
  for (int k = 0; k < n; ++k) {
    const Eigen::AngleAxisd aa(rot);
    // The same rotation written with its angle increased by a whole number of turns (sign flips).
    const double extra = 2 * std::numbers::pi * std::floor(3 * coin(rng) - 1);
    Data d{t, vec(3), aa.axis(), aa.angle() + extra, std::nullopt};
    const bool end = k == 0 || k == n - 1;
    if (coin(rng) < (end ? 0.75 : 0.5)) {
      const V3 v = vec(3);
      const V3 omega = vec(1.4);
      d.twist = std::make_pair(v, omega);
    }
    c.poses.push_back(d);
    t += gap(rng);
    rot = rotation(axis(), turn_by(rng)) * rot;
  }
  return c;
}

constexpr double kTolerance = 1e-12;
constexpr double kHalfTurnMargin = 0.1;

/// The library's motion (`build` of the problem) against the matrix reference (`reference` at
/// each sample of each interval) on the seeded cases: points and body twists to kTolerance.
template <class Build, class Reference>
void expect_matches_reference(Build build, Reference reference) {
  int used = 0, skipped = 0;
  double worst_point = 0, worst_twist = 0;
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    const Case c = random_case(seed);
    const auto m = build(problem_of(c));
    const std::vector<M4> w = twists_of(c);
    std::vector<Sample> samples;
    std::vector<double> ts;
    double worst_turn = 0;
    for (std::size_t k = 0; k + 1 < c.poses.size(); ++k)
      for (int i = 0; i <= 8; ++i) {
        const double t = c.poses[k].t + (c.poses[k + 1].t - c.poses[k].t) * (0.02 + 0.96 * i / 8.0);
        samples.push_back(reference(c, w, k, t));
        ts.push_back(t);
        worst_turn = std::max(worst_turn, samples.back().worst_turn);
      }
    if (worst_turn > std::numbers::pi - kHalfTurnMargin) {
      ++skipped;
      continue;
    }
    ++used;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const double ep = point_defect(m.evaluate(ts[i]), samples[i].m, {c.r, V3::Zero(), V3::UnitX(), V3::UnitY(), V3::UnitZ()});
      const auto [wb, vb] = body_twist(samples[i].m, samples[i].dm);
      const auto [lw, lv] = library_body_twist(m, ts[i]);
      const double et = std::max((lw - wb).norm() / (1 + wb.norm()), (lv - vb).norm() / (1 + vb.norm()));
      worst_point = std::max(worst_point, ep);
      worst_twist = std::max(worst_twist, et);
      EXPECT_LT(ep, kTolerance) << "seed " << seed << " t " << ts[i];
      EXPECT_LT(et, kTolerance) << "seed " << seed << " t " << ts[i];
    }
  }
  std::cout << "[ reference ] " << used << " cases (" << skipped << " skipped near a half turn): worst point "
            << worst_point << ", body twist " << worst_twist << "\n";
  EXPECT_GE(used, 100) << skipped << " skipped";
}

TEST(LieReference, ScrewBezierIsTheMatrixDeCasteljauOnSE3) {
  expect_matches_reference([](const MotionProblem& p) { return screw_bezier(p); }, screw_reference);
}

TEST(LieReference, ProductBezierIsTheMatrixDeCasteljauOnSO3TimesR3) {
  expect_matches_reference([](const MotionProblem& p) { return product_bezier(p); }, product_reference);
}

TEST(LieReference, BeltaKumarIsTheSvdProjectionOfTheMatrixHermite) {
  int proper_samples = 0;
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    const Case c = random_case(seed);
    const V3 sides(0.6 + 0.1 * static_cast<double>(seed % 7), 1.1, 1.9 - 0.1 * static_cast<double>(seed % 5));
    const double mass = 1.7;
    const V3 centre(0.2, -0.1, 0.3);
    const Body body = Body::box(sides, mass, centre);
    // The second moment of the box about its centre, from the box itself.
    const M3 j = (mass / 12) * sides.cwiseProduct(sides).asDiagonal().toDenseMatrix();
    const auto m = belta_kumar(problem_of(c), body);
    const std::vector<M4> w = twists_of(c);
    for (std::size_t k = 0; k + 1 < c.poses.size(); ++k)
      for (int i = 0; i <= 8; ++i) {
        const double t = c.poses[k].t + (c.poses[k + 1].t - c.poses[k].t) * (0.02 + 0.96 * i / 8.0);
        bool proper = false;
        const M4 want = belta_kumar_reference(c, w, k, t, j, centre, proper);
        if (!proper) continue;  // det A ≤ 0: the det-corrected factor, not Belta & Kumar's
        ++proper_samples;
        const double ep = point_defect(m.evaluate(t), want, {c.r, centre, V3::Zero(), V3::UnitX(), V3::UnitY(), V3::UnitZ()});
        EXPECT_LT(ep, kTolerance) << "seed " << seed << " t " << t;
      }
  }
  EXPECT_GT(proper_samples, 2000);
}

}  // namespace
}  // namespace g4motion::fitting
