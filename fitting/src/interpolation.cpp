// Bézier interpolation with end constraints on speed (see interpolation.hpp).
#include "g4motion/fitting/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/SVD>

namespace g4motion::fitting {

namespace {

bool finite3(const Vector3<double>& v) { return v.allFinite(); }

std::string at(std::size_t i) { return "constraint " + std::to_string(i); }

}  // namespace

void validate_constraints(std::span<const PoseConstraint> c) {
  using K = ConstraintError::Kind;
  if (c.size() < 2) throw ConstraintError(K::invalid, "at least two poses are required");
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i].t)) throw ConstraintError(K::invalid, at(i) + ": t is not finite", i);
    if (i > 0 && !(c[i].t > c[i - 1].t))
      throw ConstraintError(K::invalid, at(i) + ": t must be strictly increasing", i);
    if (!c[i].pose.is_finite()) throw ConstraintError(K::invalid, at(i) + ": pose is not finite", i);
    if (!(c[i].pose.norm().scalar > 0))
      throw ConstraintError(K::invalid, at(i) + ": pose has zero weight", i);
    if (c[i].twist && !(finite3(c[i].twist->velocity) && finite3(c[i].twist->angular_velocity)))
      throw ConstraintError(K::invalid, at(i) + ": velocity is not finite", i);
  }
}

std::vector<PoseConstraint> apply_sign_rule(std::span<const PoseConstraint> c, SignRule rule) {
  std::vector<PoseConstraint> out(c.begin(), c.end());
  if (rule == SignRule::continuous) {
    for (std::size_t i = 1; i < out.size(); ++i) {
      const auto a = out[i - 1].pose.real_quat();
      const auto b = out[i].pose.real_quat();
      if (g4motion::dot(a, b) < 0) out[i].pose = -out[i].pose;
    }
  }
  return out;
}

int counted_bezier_degree(std::span<const PoseConstraint> c) {
  int count = 0;
  for (const auto& k : c) count += 1 + (k.twist ? 1 : 0);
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
  return n;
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
  if (n < counted)
    throw ConstraintError(K::degree_too_small,
                          "degree " + std::to_string(n) + " is too small for the constraints: " +
                              std::to_string(counted + 1) + " control poses (degree " +
                              std::to_string(counted) + ") are needed",
                          {}, counted);
  if (n > kMaxDegree)
    throw std::invalid_argument("degree " + std::to_string(n) + " exceeds the largest degree " +
                                std::to_string(kMaxDegree));
  BezierLayout L;
  L.degree = n;
  L.t0 = c.front().t;
  L.t1 = c.back().t;
  L.start_twist = c.front().twist.has_value();
  L.end_twist = c.back().twist.has_value();
  std::vector<bool> is_known(static_cast<std::size_t>(n + 1), false);
  is_known[0] = is_known[static_cast<std::size_t>(n)] = true;
  if (L.start_twist) is_known[1] = true;
  if (L.end_twist) is_known[static_cast<std::size_t>(n - 1)] = true;
  for (int i = 0; i <= n; ++i) (is_known[static_cast<std::size_t>(i)] ? L.known : L.unknown).push_back(i);

  // Interior rows: S(t_k) = P_k (eq. (5)); S'(t_k) = P_k W_k.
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
      L.rhs.push_back(c[k].pose * world_twist(c[k].pose, reference_point, c[k].twist->velocity,
                                             c[k].twist->angular_velocity));
    }
  }
  const Eigen::Index r = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index nu = static_cast<Eigen::Index>(L.unknown.size());
  const Eigen::Index nk = static_cast<Eigen::Index>(L.known.size());
  Eigen::MatrixXd au(r, nu), ak(r, nk);
  for (Eigen::Index a = 0; a < r; ++a) {
    for (Eigen::Index j = 0; j < nu; ++j) au(a, j) = rows[a][static_cast<std::size_t>(L.unknown[j])];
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
  const Eigen::MatrixXd pinv = svd.matrixV().leftCols(r) *
                               sv.head(r).cwiseInverse().asDiagonal() *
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
  for (std::size_t j = 0; j < L.known.size(); ++j) all[static_cast<std::size_t>(L.known[j])] = known[j];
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
                              std::to_string(kMaxDegree));
  const BezierLayout L = bezier_layout(c, n, options.reference_point);
  const double rate = bezier_end_rate(n, L.t0, L.t1);
  const Vector3<double>& p = options.reference_point;
  std::vector<Pose<double>> known;
  auto end_pose = [&](const PoseConstraint& k, bool far, const std::optional<EndFreeParts<double>>& free,
                      EndRoot root, std::size_t index) {
    const Twist& w = *k.twist;
    try {
      if (free)
        return far ? far_end_control_pose_family(k.pose, p, w.velocity, w.angular_velocity, rate, *free)
                   : end_control_pose_family(k.pose, p, w.velocity, w.angular_velocity, rate, *free);
      return far ? far_end_control_pose(k.pose, p, w.velocity, w.angular_velocity, rate, root)
                 : end_control_pose(k.pose, p, w.velocity, w.angular_velocity, rate, root);
    } catch (const InfeasibleEndError& e) {
      const int need = e.smallest_bezier_degree(L.t0, L.t1);
      const std::string remedy =
          need <= kMaxDegree ? "use degree " + std::to_string(need) + " or higher, or the non-unit solution family"
                             : "no degree up to " + std::to_string(kMaxDegree) +
                                   " meets it: shorten the parameter domain, lower |Omega|, or use the "
                                   "non-unit solution family";
      throw ConstraintError(K::infeasible,
                            std::string(far ? "end" : "start") + " angular velocity |Omega| = " +
                                detail::short_number(e.omega_norm()) + " needs |Omega| < 2n/(t1 - t0) = " +
                                detail::short_number(2 * rate) + " (Theorem 5.1, sin beta0 = |Omega|/2n < 1)" +
                                ": " + remedy,
                            index, std::max(need, minimal));
    }
  };
  for (int i : L.known) {
    if (i == 0) known.push_back(c.front().pose);
    else if (i == n) known.push_back(c.back().pose);
    else if (i == 1 && L.start_twist)
      known.push_back(end_pose(c.front(), false, options.start_free, options.start_root, 0));
    else
      known.push_back(end_pose(c.back(), true, options.end_free, options.end_root, c.size() - 1));
  }
  const std::vector<Pose<double>> z = smoothest_null_coefficients(L, known);
  return BezierMotion<double>(assemble_control_poses(L, known, z), L.t0, L.t1);
}

}  // namespace g4motion::fitting

namespace g4motion::fitting {

std::vector<double> bspline_interpolation_knots(std::span<const double> t, int d) {
  const int n_data = static_cast<int>(t.size());
  if (d < 1 || n_data < 2 || n_data < d - 1)
    throw ConstraintError(ConstraintError::Kind::invalid,
                          "a degree-" + std::to_string(d) + " B-spline with end velocities needs at least " +
                              std::to_string(std::max(2, d - 1)) + " poses");
  std::vector<double> knots;
  knots.reserve(static_cast<std::size_t>(n_data + d + 3));
  for (int i = 0; i <= d; ++i) knots.push_back(t.front());
  // Piegl & Tiller (9.22): u_{j+d+1} = (1/d) Σ_{i=j}^{j+d−1} t_i, j = 0..N−d (the data index
  // n = N − 1 there). A running sum keeps it O(N).
  double sum = 0;
  for (int i = 0; i < d - 1 && i < n_data; ++i) sum += t[static_cast<std::size_t>(i)];
  for (int j = 0; j <= n_data - d; ++j) {
    sum += t[static_cast<std::size_t>(j + d - 1)];
    knots.push_back(sum / d);
    sum -= t[static_cast<std::size_t>(j)];
  }
  for (int i = 0; i <= d; ++i) knots.push_back(t.back());
  return knots;
}

namespace {

// A banded matrix with kl sub- and ku super-diagonals, row-major band storage.
struct Band {
  std::size_t n, kl, ku, w;
  std::vector<double> a;
  Band(std::size_t n_, std::size_t kl_, std::size_t ku_)
      : n(n_), kl(kl_), ku(ku_), w(kl_ + ku_ + 1), a(n_ * (kl_ + ku_ + 1), 0.0) {}
  double& at(std::size_t i, std::size_t j) { return a[i * w + (j + kl - i)]; }
};

// LU without pivoting, solving in place for 8 right-hand sides stored as poses.
void band_solve(Band& m, std::vector<Pose<double>>& x, std::size_t offset) {
  const std::size_t n = m.n;
  for (std::size_t i = 0; i < n; ++i) {
    const double piv = m.at(i, i);
    if (!(std::abs(piv) > 0))
      throw ConstraintError(ConstraintError::Kind::singular,
                            "the B-spline interpolation system is singular");
    const std::size_t rmax = std::min(n - 1, i + m.kl), cmax = std::min(n - 1, i + m.ku);
    for (std::size_t r = i + 1; r <= rmax; ++r) {
      const double f = m.at(r, i) / piv;
      if (f == 0) continue;
      for (std::size_t c = i + 1; c <= cmax; ++c) m.at(r, c) -= f * m.at(i, c);
      x[offset + r] -= x[offset + i] * f;
    }
  }
  for (std::size_t ii = n; ii-- > 0;) {
    Pose<double> s = x[offset + ii];
    const std::size_t cmax = std::min(n - 1, ii + m.ku);
    for (std::size_t c = ii + 1; c <= cmax; ++c) s -= x[offset + c] * m.at(ii, c);
    x[offset + ii] = s / m.at(ii, ii);
  }
}

}  // namespace

BSplineMotion<double> interpolate_bspline(std::span<const double> t, std::span<const Pose<double>> poses,
                                          const Twist& start, const Twist& end,
                                          const BSplineOptions& options) {
  using K = ConstraintError::Kind;
  if (t.size() != poses.size())
    throw ConstraintError(K::invalid, "interpolate_bspline: parameter and pose counts differ");
  const std::size_t n_data = t.size();
  if (n_data < 2) throw ConstraintError(K::invalid, "at least two poses are required");
  for (std::size_t i = 0; i < n_data; ++i) {
    if (!std::isfinite(t[i])) throw ConstraintError(K::invalid, at(i) + ": t is not finite", i);
    if (i > 0 && !(t[i] > t[i - 1]))
      throw ConstraintError(K::invalid, at(i) + ": t must be strictly increasing", i);
  }
  const Vector3<double>& p = options.reference_point;
  auto feasible = [&](int d) {
    const std::vector<double> kn = bspline_interpolation_knots(t, d);
    const EndRates r = bspline_end_rates(d, kn);
    const bool a = options.start_free || start.angular_velocity.norm() < 2 * r.start;
    const bool b = options.end_free || end.angular_velocity.norm() < 2 * r.end;
    return a && b;
  };
  int d = options.degree.value_or(3);
  if (d < 3) throw ConstraintError(K::invalid, "a B-spline motion needs degree at least 3");
  if (d > kMaxDegree)
    throw ConstraintError(K::unsupported, "degree " + std::to_string(d) + " exceeds the maximum " +
                                              std::to_string(kMaxDegree));
  if (static_cast<int>(n_data) < d - 1)
    throw ConstraintError(K::degree_too_small,
                          "a degree-" + std::to_string(d) + " B-spline with end velocities needs at least " +
                              std::to_string(d - 1) + " poses");
  if (!options.degree) {
    int dd = d;
    while (dd <= std::min<int>(kMaxDegree, static_cast<int>(n_data) + 1) && !feasible(dd)) ++dd;
    if (dd <= std::min<int>(kMaxDegree, static_cast<int>(n_data) + 1)) d = dd;
  }
  std::vector<double> knots = bspline_interpolation_knots(t, d);
  const EndRates rates = bspline_end_rates(d, knots);
  const std::size_t m = n_data + 2;  // control poses
  std::vector<Pose<double>> cp(m);
  cp.front() = poses.front();
  cp.back() = poses.back();
  std::vector<Pose<double>> signed_poses;
  std::span<const Pose<double>> q = poses;
  if (options.sign_rule == SignRule::continuous) {
    signed_poses.assign(poses.begin(), poses.end());
    for (std::size_t i = 1; i < n_data; ++i)
      if (g4motion::dot(signed_poses[i - 1].real_quat(), signed_poses[i].real_quat()) < 0)
        signed_poses[i] = -signed_poses[i];
    q = signed_poses;
    cp.front() = q.front();
    cp.back() = q.back();
  }
  auto end_pose = [&](bool far) {
    const Twist& w = far ? end : start;
    const Pose<double>& s = far ? q.back() : q.front();
    const double rate = far ? rates.end : rates.start;
    const auto& free = far ? options.end_free : options.start_free;
    try {
      if (free)
        return far ? far_end_control_pose_family(s, p, w.velocity, w.angular_velocity, rate, *free)
                   : end_control_pose_family(s, p, w.velocity, w.angular_velocity, rate, *free);
      return far ? far_end_control_pose(s, p, w.velocity, w.angular_velocity, rate, options.end_root)
                 : end_control_pose(s, p, w.velocity, w.angular_velocity, rate, options.start_root);
    } catch (const InfeasibleEndError& e) {
      throw ConstraintError(K::infeasible,
                            std::string(far ? "end" : "start") + " angular velocity |Omega| = " +
                                detail::short_number(e.omega_norm()) + " needs |Omega| < 2d/(knot interval) = " +
                                detail::short_number(2 * rate) +
                                " for this degree-" + std::to_string(d) +
                                " B-spline (Theorem 5.1); no degree 3.." +
                                std::to_string(std::min<int>(kMaxDegree, static_cast<int>(n_data) + 1)) +
                                " works with these parameters: space the first/last parameters "
                                "further apart, or use a Bezier motion",
                            far ? n_data - 1 : 0);
    }
  };
  cp[1] = end_pose(false);
  cp[m - 2] = end_pose(true);
  if (n_data > 2) {
    // Rows k = 1..N−2: Σ_j N_j(t_k) P_j = Q_k, unknowns P_2..P_{N−1} (local index j − 2).
    const std::size_t nu = n_data - 2;
    const std::span<const double> kspan(knots);
    std::vector<double> basis(static_cast<std::size_t>(d + 1));
    std::vector<int> spans(nu);
    std::size_t kl = 0, ku = 0;
    // The parameters increase, so the spans do: advance one pointer (find_span's convention
    // knots[s] ≤ u < knots[s+1], d ≤ s ≤ m − 1) instead of a binary search per row.
    const int last_span = static_cast<int>(m) - 1;
    int s = d;
    for (std::size_t k = 1; k + 1 < n_data; ++k) {
      while (s < last_span && !(t[k] < knots[static_cast<std::size_t>(s + 1)])) ++s;
      spans[k - 1] = s;
      const long lo = static_cast<long>(s - d) - 2 - static_cast<long>(k - 1);
      const long hi = static_cast<long>(s) - 2 - static_cast<long>(k - 1);
      kl = std::max<std::size_t>(kl, static_cast<std::size_t>(std::max(0L, -lo)));
      ku = std::max<std::size_t>(ku, static_cast<std::size_t>(std::max(0L, hi)));
    }
    Band band(nu, kl, ku);
    for (std::size_t k = 1; k + 1 < n_data; ++k) {
      const int s = spans[k - 1];
      bspline_basis(d, kspan, s, t[k], 0, std::span<double>(basis));
      Pose<double> rhs = q[k];
      for (int j = 0; j <= d; ++j) {
        const std::size_t col = static_cast<std::size_t>(s - d + j);
        const double b = basis[static_cast<std::size_t>(j)];
        if (col < 2 || col >= m - 2) rhs -= cp[col] * b;
        else band.at(k - 1, col - 2) = b;
      }
      cp[k + 1] = rhs;
    }
    band_solve(band, cp, 2);
  }
  return BSplineMotion<double>(std::move(cp), std::move(knots), d);
}

BSplineMotion<double> interpolate_bspline(std::span<const PoseConstraint> c,
                                          const BSplineOptions& options) {
  using K = ConstraintError::Kind;
  validate_constraints(c);
  if (!c.front().twist || !c.back().twist)
    throw ConstraintError(K::unsupported,
                          "a B-spline motion needs velocity and angular_velocity at the first and "
                          "last poses",
                          c.front().twist ? c.size() - 1 : 0);
  for (std::size_t i = 1; i + 1 < c.size(); ++i)
    if (c[i].twist)
      throw ConstraintError(K::unsupported,
                            at(i) + ": velocities at interior poses are not supported for B-spline "
                                    "motions (use a Bezier motion, which meets them exactly)",
                            i);
  std::vector<double> t;
  std::vector<Pose<double>> poses;
  for (const auto& k : c) {
    t.push_back(k.t);
    poses.push_back(k.pose);
  }
  return interpolate_bspline(t, poses, *c.front().twist, *c.back().twist, options);
}

}  // namespace g4motion::fitting
