// Clamped B-spline interpolation of poses with end velocities (see interpolation.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "g4motion/fitting/interpolation.hpp"

namespace {

std::string at(std::size_t i) { return "constraint " + std::to_string(i); }

}  // namespace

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
