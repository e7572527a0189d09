// Bézier interpolation with end constraints on speed (see interpolation.hpp).
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/sign_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/SVD>

namespace g4motion::fitting {

namespace {

using F = ConstraintError::Field;

bool finite3(const Vector3<double>& v) { return v.allFinite(); }

std::string at(std::size_t i) { return "constraint " + std::to_string(i); }

}  // namespace

TwistRate::TwistRate(const TwistRate& other) = default;
TwistRate& TwistRate::operator=(const TwistRate& other) = default;

void validate_constraints(std::span<const PoseConstraint> c) {
  using K = ConstraintError::Kind;
  if (c.size() < 2) throw ConstraintError(K::invalid, "at least two poses are required");
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i].t))
      throw ConstraintError(K::invalid, at(i) + ": t is not finite", i, F::t);
    if (i > 0 && !(c[i].t > c[i - 1].t))
      throw ConstraintError(K::invalid, at(i) + ": t must be strictly increasing", i, F::t);
    if (!c[i].pose.is_finite())
      throw ConstraintError(K::invalid, at(i) + ": pose is not finite", i, F::pose);
    if (!(c[i].pose.norm().scalar > 0))
      throw ConstraintError(K::invalid, at(i) + ": pose has zero weight", i, F::pose);
    if (c[i].twist && !(finite3(c[i].twist->velocity) && finite3(c[i].twist->angular_velocity)))
      throw ConstraintError(K::invalid, at(i) + ": velocity is not finite", i, F::velocity);
    if (c[i].rate && !c[i].twist)
      throw ConstraintError(K::invalid,
                            at(i) + ": an acceleration needs the velocities at the same pose", i,
                            F::acceleration);
    if (c[i].rate &&
        !(finite3(c[i].rate->acceleration) && finite3(c[i].rate->angular_acceleration)))
      throw ConstraintError(K::invalid, at(i) + ": acceleration is not finite", i, F::acceleration);
  }
}

std::vector<PoseConstraint> apply_sign_rule(std::span<const PoseConstraint> c, SignRule rule) {
  std::vector<PoseConstraint> out(c.begin(), c.end());
  if (rule == SignRule::continuous) {
    for (std::size_t i = 1; i < out.size(); ++i)
      out[i].pose = out[i].pose * aligned_sign(out[i - 1].pose, out[i].pose);
  }
  return out;
}

int counted_bezier_degree(std::span<const PoseConstraint> c) {
  int count = 0;
  for (const auto& k : c) count += 1 + (k.twist ? 1 : 0) + (k.rate ? 1 : 0);
  return std::max(1, count - 1);
}

int minimal_bezier_degree(std::span<const PoseConstraint> c, const BezierOptions& options) {
  int n = counted_bezier_degree(c);
  if (c.size() < 2) return n;
  const double length = c.back().t - c.front().t;
  auto feasible = [&](const PoseConstraint& k, bool free) {
    if (!k.twist || free) return 1;
    // |Ω| < 2n/(t1 − t0) (eq. (15) needs sin β0 < 1). Computed in double: a bound beyond the
    // range of int (a huge |Ω| or domain) is INT_MAX, not an out-of-range conversion.
    const double w = k.twist->angular_velocity.stableNorm();  // no underflow of 1e-300²
    if (w == 0.0) return 1;
    const double degree = std::floor(w * length / 2.0) + 1.0;
    constexpr int kLargest = std::numeric_limits<int>::max();
    return degree < static_cast<double>(kLargest) ? static_cast<int>(degree) : kLargest;
  };
  n = std::max(n, feasible(c.front(), options.start_free.has_value()));
  n = std::max(n, feasible(c.back(), options.end_free.has_value()));
  // With an end acceleration the unit S2 needs |B_r| < 1 (end_construction.hpp), which no closed
  // bound gives: the smallest degree from n on at which both ends' constructions exist (up to
  // kMaxDegree; beyond it n stays and interpolate_bezier says what fails).
  if (!c.front().rate && !c.back().rate) return n;
  for (int d = n; d <= kMaxDegree; ++d)
    if (end_accelerations_feasible(c, d, options)) return d;
  return n;
}

bool end_accelerations_feasible(std::span<const PoseConstraint> c, int n,
                                const InterpolationOptions& options) {
  if (c.size() < 2 || n < counted_bezier_degree(c)) return false;
  const double rate = bezier_end_rate(n, c.front().t, c.back().t);
  const SecondEndRates second = bezier_second_end_rates(n, c.front().t, c.back().t);
  const Vector3<double>& p = options.reference_point;
  try {
    for (const bool far : {false, true}) {
      const PoseConstraint& k = far ? c.back() : c.front();
      if (!k.twist) continue;
      const auto& free = far ? options.end_free : options.start_free;
      const EndRoot root = far ? options.end_root : options.start_root;
      const Twist& w = *k.twist;
      const EndSide side = far ? EndSide::end : EndSide::start;
      const Pose<double> s1 =
          end_control_pose_of(side, k.pose, p, w.velocity, w.angular_velocity, rate, free, root);
      if (!k.rate) continue;
      const TwistRate& a = *k.rate;
      const auto& free2 = far ? options.end_second_free : options.start_second_free;
      if (free2) continue;
      const Pose<double> s2 = second_end_control_pose_of(
          side, k.pose, s1, p, w.velocity, w.angular_velocity, a.acceleration,
          a.angular_acceleration, rate, second, std::nullopt, root);
      if (!s2.is_finite()) return false;
    }
  } catch (const std::domain_error&) {
    return false;
  }
  return true;
}

Pose<double> quartic_mid_control_pose(const Pose<double>& s0, const Pose<double>& s1,
                                      const Pose<double>& pm, const Pose<double>& s3,
                                      const Pose<double>& s4) {
  return (16.0 * pm - (s0 + 4.0 * s1 + 4.0 * s3 + s4)) / 6.0;
}

// bernstein() out of line: inlined into bezier_layout's loops, GCC 12 with -fPIC reports a
// spurious "iteration 31 invokes undefined behavior" (-Waggressive-loop-optimizations) in it.
[[gnu::noinline]] double bernstein_value(int n, int i, double u) { return bernstein(n, i, u); }

BezierLayout bezier_layout(std::span<const PoseConstraint> c, int n,
                           const Vector3<double>& reference_point) {
  using K = ConstraintError::Kind;
  const int counted = counted_bezier_degree(c);
  if (n < counted) {
    // With accelerations, say how they count (counted_bezier_degree).
    const bool rates =
        std::any_of(c.begin(), c.end(), [](const PoseConstraint& k) { return k.rate.has_value(); });
    throw ConstraintError(
        K::degree_too_small,
        "degree " + std::to_string(n) +
            " is too small for the constraints: " + std::to_string(counted + 1) +
            " control poses (degree " + std::to_string(counted) + ") are needed" +
            (rates ? " (each pose counts one control pose, its velocities one more and its "
                     "accelerations one more)"
                   : ""),
        {}, F::degree, counted);
  }
  if (n > kMaxDegree)
    throw std::invalid_argument("degree " + std::to_string(n) + " exceeds the largest degree " +
                                std::to_string(kMaxDegree));
  BezierLayout L;
  L.degree = n;
  L.t0 = c.front().t;
  L.t1 = c.back().t;
  L.start_twist = c.front().twist.has_value();
  L.end_twist = c.back().twist.has_value();
  L.start_rate = c.front().rate.has_value();
  L.end_rate = c.back().rate.has_value();
  std::vector<bool> is_known(static_cast<std::size_t>(n + 1), false);
  is_known[0] = is_known[static_cast<std::size_t>(n)] = true;
  if (L.start_twist) is_known[1] = true;
  if (L.end_twist) is_known[static_cast<std::size_t>(n - 1)] = true;
  if (L.start_rate) is_known[2] = true;
  if (L.end_rate) is_known[static_cast<std::size_t>(n - 2)] = true;
  for (int i = 0; i <= n; ++i)
    (is_known[static_cast<std::size_t>(i)] ? L.known : L.unknown).push_back(i);

  // Interior rows: S(t_k) = P_k (eq. (5)); S'(t_k) = P_k W_k; S''(t_k) = P_k (W_k² + W_k')
  // (end_construction.hpp: with S = P_k and S' = P_k W_k, the dual-number parts of the derivatives
  // are set to zero).
  const double length = L.t1 - L.t0;
  std::vector<std::vector<double>> rows;  // coefficients of S_0..S_n
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const double u = (c[k].t - L.t0) / length;
    std::vector<double> row(static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i) row[static_cast<std::size_t>(i)] = bernstein_value(n, i, u);
    rows.push_back(row);
    L.rhs.push_back(c[k].pose);
    if (c[k].twist) {
      for (int i = 0; i <= n; ++i)
        row[static_cast<std::size_t>(i)] =
            n * (bernstein_value(n - 1, i - 1, u) - bernstein_value(n - 1, i, u)) / length;
      rows.push_back(row);
      const Twist& w = *c[k].twist;
      const Pose<double> twist =
          world_twist(c[k].pose, reference_point, w.velocity, w.angular_velocity);
      L.rhs.push_back(c[k].pose * twist);
      if (c[k].rate) {
        const double scale = (n / length) * ((n - 1) / length);
        for (int i = 0; i <= n; ++i)
          row[static_cast<std::size_t>(i)] =
              scale * (bernstein_value(n - 2, i - 2, u) - 2 * bernstein_value(n - 2, i - 1, u) +
                       bernstein_value(n - 2, i, u));
        rows.push_back(row);
        const Pose<double> twist_rate =
            world_twist_rate(c[k].pose, reference_point, w.velocity, w.angular_velocity,
                             c[k].rate->acceleration, c[k].rate->angular_acceleration);
        L.rhs.push_back(c[k].pose * (twist * twist + twist_rate));
      }
    }
  }
  const Eigen::Index r = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index nu = static_cast<Eigen::Index>(L.unknown.size());
  const Eigen::Index nk = static_cast<Eigen::Index>(L.known.size());
  Eigen::MatrixXd au(r, nu), ak(r, nk);
  for (Eigen::Index a = 0; a < r; ++a) {
    for (Eigen::Index j = 0; j < nu; ++j)
      au(a, j) = rows[a][static_cast<std::size_t>(L.unknown[j])];
    for (Eigen::Index j = 0; j < nk; ++j) ak(a, j) = rows[a][static_cast<std::size_t>(L.known[j])];
  }
  if (nu == 0) {
    L.from_known.resize(0, nk);
    L.from_rhs.resize(0, r);
    L.null_basis.resize(0, 0);
    return L;
  }
  if (r == 0) {
    L.from_known = Eigen::MatrixXd::Zero(nu, nk);
    L.from_rhs.resize(nu, 0);
    L.null_basis = Eigen::MatrixXd::Identity(nu, nu);
    return L;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(au, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (!(sv(r - 1) > 1e-12 * sv(0)))
    throw ConstraintError(K::singular,
                          "the interior constraints are not independent at this degree (the "
                          "linear system for the interior control poses is singular)");
  const Eigen::MatrixXd pinv = svd.matrixV().leftCols(r) * sv.head(r).cwiseInverse().asDiagonal() *
                               svd.matrixU().transpose();
  L.from_rhs = pinv;
  L.from_known = -pinv * ak;
  L.null_basis = svd.matrixV().rightCols(nu - r);
  return L;
}

std::vector<Pose<double>> assemble_control_poses(const BezierLayout& L,
                                                 std::span<const Pose<double>> known,
                                                 std::span<const Pose<double>> z) {
  std::vector<Pose<double>> all(static_cast<std::size_t>(L.degree + 1), Pose<double>::zero());
  for (std::size_t j = 0; j < L.known.size(); ++j)
    all[static_cast<std::size_t>(L.known[j])] = known[j];
  for (std::size_t a = 0; a < L.unknown.size(); ++a) {
    Pose<double> s = Pose<double>::zero();
    const Eigen::Index ia = static_cast<Eigen::Index>(a);
    for (std::size_t j = 0; j < known.size(); ++j)
      s += known[j] * L.from_known(ia, static_cast<Eigen::Index>(j));
    for (std::size_t j = 0; j < L.rhs.size(); ++j)
      s += L.rhs[j] * L.from_rhs(ia, static_cast<Eigen::Index>(j));
    for (std::size_t j = 0; j < z.size(); ++j)
      s += z[j] * L.null_basis(ia, static_cast<Eigen::Index>(j));
    all[static_cast<std::size_t>(L.unknown[a])] = s;
  }
  return all;
}

std::vector<Pose<double>> smoothest_null_coefficients(const BezierLayout& L,
                                                      std::span<const Pose<double>> known) {
  const Eigen::Index nz = L.null_basis.cols();
  if (nz == 0) return {};
  // Σ_i |S_{i+1} − 2S_i + S_{i−1}|² with S = S_p + N z is a least-squares problem in z
  // (coefficient-wise, the same matrix for each of the 8 coefficients).
  const std::vector<Pose<double>> base = assemble_control_poses(L, known, {});
  const int n = L.degree;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(std::max(n - 1, 0), n + 1);
  for (int i = 1; i < n; ++i) {
    d(i - 1, i - 1) = 1;
    d(i - 1, i) = -2;
    d(i - 1, i + 1) = 1;
  }
  Eigen::MatrixXd embed = Eigen::MatrixXd::Zero(n + 1, nz);  // S_i = Σ_j embed(i,j) z_j + base
  for (std::size_t a = 0; a < L.unknown.size(); ++a)
    embed.row(L.unknown[a]) = L.null_basis.row(static_cast<Eigen::Index>(a));
  const Eigen::MatrixXd m = d * embed;
  Eigen::MatrixXd b(n + 1, 8);
  for (int i = 0; i <= n; ++i)
    for (int q = 0; q < 8; ++q) b(i, q) = base[static_cast<std::size_t>(i)][q];
  const Eigen::MatrixXd rhs = -(d * b);
  const Eigen::MatrixXd zc = m.completeOrthogonalDecomposition().solve(rhs);
  std::vector<Pose<double>> z(static_cast<std::size_t>(nz));
  for (Eigen::Index j = 0; j < nz; ++j)
    for (int q = 0; q < 8; ++q) z[static_cast<std::size_t>(j)][q] = zc(j, q);
  return z;
}

BezierMotion<double> interpolate_bezier(std::span<const PoseConstraint> input,
                                        const BezierOptions& options) {
  using K = ConstraintError::Kind;
  validate_constraints(input);
  const std::vector<PoseConstraint> c = apply_sign_rule(input, options.sign_rule);
  const int minimal = minimal_bezier_degree(c, options);
  const int n = options.degree.value_or(minimal);
  if (n > kMaxDegree)
    throw ConstraintError(K::unsupported,
                          "degree " + std::to_string(n) + " exceeds the maximum supported degree " +
                              std::to_string(kMaxDegree),
                          {}, options.degree ? F::degree : F::constraints);
  const BezierLayout L = bezier_layout(c, n, options.reference_point);
  const double rate = bezier_end_rate(n, L.t0, L.t1);
  const Vector3<double>& p = options.reference_point;
  auto end_pose = [&](const PoseConstraint& k, bool far,
                      const std::optional<EndFreeParts<double>>& free, EndRoot root,
                      std::size_t index) {
    const Twist& w = *k.twist;
    try {
      return end_control_pose_of(far ? EndSide::end : EndSide::start, k.pose, p, w.velocity,
                                 w.angular_velocity, rate, free, root);
    } catch (const InfeasibleEndError& e) {
      const int need = e.smallest_bezier_degree(L.t0, L.t1);
      const std::string remedy =
          need <= kMaxDegree
              ? "use degree " + std::to_string(need) + " or higher, or the non-unit solution family"
              : "no degree up to " + std::to_string(kMaxDegree) +
                    " meets it: shorten the parameter domain, lower |Omega|, or use the "
                    "non-unit solution family";
      throw ConstraintError(
          K::infeasible,
          std::string(far ? "end" : "start") +
              " angular velocity |Omega| = " + detail::short_number(e.omega_norm()) +
              " needs |Omega| < 2n/(t1 - t0) = " + detail::short_number(2 * rate) +
              " (Theorem 5.1, sin beta0 = |Omega|/2n < 1)" + ": " + remedy,
          index, F::angular_velocity, std::max(need, minimal));
    }
  };
  // The end control poses outwards in: S0, S1 (Theorem 5.1), S2 (end_construction.hpp, past
  // Theorem 5.1); likewise Sn, Sn−1, Sn−2.
  std::vector<Pose<double>> poses(static_cast<std::size_t>(n + 1), Pose<double>::zero());
  poses[0] = c.front().pose;
  poses[static_cast<std::size_t>(n)] = c.back().pose;
  if (L.start_twist)
    poses[1] = end_pose(c.front(), false, options.start_free, options.start_root, 0);
  if (L.end_twist)
    poses[static_cast<std::size_t>(n - 1)] =
        end_pose(c.back(), true, options.end_free, options.end_root, c.size() - 1);
  const SecondEndRates second = bezier_second_end_rates(n, L.t0, L.t1);
  auto second_pose = [&](bool far) {
    const PoseConstraint& k = far ? c.back() : c.front();
    const Pose<double>& s0 = far ? poses[static_cast<std::size_t>(n)] : poses[0];
    const Pose<double>& s1 = far ? poses[static_cast<std::size_t>(n - 1)] : poses[1];
    const Twist& w = *k.twist;
    const TwistRate& a = *k.rate;
    const auto& free = far ? options.end_second_free : options.start_second_free;
    const EndRoot root = far ? options.end_root : options.start_root;
    try {
      const Pose<double> s2 = second_end_control_pose_of(
          far ? EndSide::end : EndSide::start, s0, s1, p, w.velocity, w.angular_velocity,
          a.acceleration, a.angular_acceleration, rate, second, free, root);
      if (!s2.is_finite())
        throw ConstraintError(
            K::infeasible,
            std::string(far ? "end" : "start") +
                " acceleration: the control pose it needs overflows (the accelerations are "
                "too large for the numbers)",
            far ? c.size() - 1 : 0, F::angular_acceleration, minimal);
      return s2;
    } catch (const InfeasibleSecondEndError& e) {
      int need = 0;
      for (int d = n + 1; d <= kMaxDegree && need == 0; ++d)
        if (end_accelerations_feasible(c, d, options)) need = d;
      const std::string remedy = need > 0 ? "use degree " + std::to_string(need) + " or higher"
                                          : "no degree up to " + std::to_string(kMaxDegree) +
                                                " meets it: lower the acceleration or angular "
                                                "acceleration, or lengthen the parameter domain";
      throw ConstraintError(
          K::infeasible,
          std::string(far ? "end" : "start") + " acceleration and angular acceleration need " +
              "|B_r| < 1 (the rotational part of S0^-1 S2) but it is " +
              detail::short_number(e.rotation_norm()) + " at degree " + std::to_string(n) + ": " +
              remedy,
          far ? c.size() - 1 : 0, F::angular_acceleration, need > 0 ? std::max(need, minimal) : 0);
    }
  };
  if (L.start_rate) poses[2] = second_pose(false);
  if (L.end_rate) poses[static_cast<std::size_t>(n - 2)] = second_pose(true);
  std::vector<Pose<double>> known;
  for (int i : L.known) known.push_back(poses[static_cast<std::size_t>(i)]);
  const std::vector<Pose<double>> z = smoothest_null_coefficients(L, known);
  return BezierMotion<double>(assemble_control_poses(L, known, z), L.t0, L.t1);
}

}  // namespace g4motion::fitting
