// Clamped B-spline interpolation of poses with end velocities, interior velocities and end
// accelerations (see interpolation.hpp, "clamped B-spline interpolation").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "g4motion/fitting/interpolation.hpp"

namespace {

std::string at(std::size_t i) { return "constraint " + std::to_string(i); }

/// max_i |x_i| over the 8 coefficients.
double max_abs(const g4motion::Pose<double>& x) {
  double m = 0;
  for (int i = 0; i < 8; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

}  // namespace

namespace g4motion::fitting {

using F = ConstraintError::Field;

std::vector<double> bspline_interpolation_knots(std::span<const double> t, std::span<const int> conditions,
                                                int d) {
  using K = ConstraintError::Kind;
  const std::size_t n_data = t.size();
  if (conditions.size() != n_data)
    throw ConstraintError(K::invalid, "bspline_interpolation_knots: parameter and condition counts differ", {},
                          F::knots);
  if (n_data < 2) throw ConstraintError(K::invalid, "at least two poses are required");
  std::size_t total = 0;  // M, the number of conditions = of control poses
  for (std::size_t k = 0; k < n_data; ++k) {
    if (conditions[k] < 1 || conditions[k] > 3)
      throw ConstraintError(K::invalid,
                            at(k) + ": the number of conditions at a pose must be 1 (pose), 2 (and "
                                    "velocity) or 3 (and acceleration)",
                            k, F::knots);
    total += static_cast<std::size_t>(conditions[k]);
  }
  if (d < 1 || total < static_cast<std::size_t>(d) + 1)
    throw ConstraintError(K::invalid, "a degree-" + std::to_string(d) + " B-spline needs at least " +
                                          std::to_string(std::max(d, 1) + 1) +
                                          " conditions (poses, velocities and accelerations); there are " +
                                          std::to_string(total),
                          {}, F::degree);
  // The inner list L_1..L_{M−2}: each t_k repeated conditions[k] times, without the first copy of
  // t_0 and the last copy of t_{N−1}.
  std::vector<double> inner;
  inner.reserve(total - 2);
  for (std::size_t k = 0; k < n_data; ++k) {
    int copies = conditions[k];
    if (k == 0) --copies;
    if (k + 1 == n_data) --copies;
    for (int c = 0; c < copies; ++c) inner.push_back(t[k]);
  }
  std::vector<double> knots;
  knots.reserve(total + static_cast<std::size_t>(d) + 1);
  for (int i = 0; i <= d; ++i) knots.push_back(t.front());
  // Piegl & Tiller (9.8) on L: u_{j+d} = (1/d) Σ_{i=j}^{j+d−1} L_i, j = 1..M−1−d (with one
  // condition per pose but two at each end this is (9.22)). A running sum keeps it O(N).
  const int n_inner = static_cast<int>(inner.size());
  double sum = 0;
  for (int i = 0; i < d - 1 && i < n_inner; ++i) sum += inner[static_cast<std::size_t>(i)];
  for (int j = 0; j <= n_inner - d; ++j) {
    sum += inner[static_cast<std::size_t>(j + d - 1)];
    knots.push_back(sum / d);
    sum -= inner[static_cast<std::size_t>(j)];
  }
  for (int i = 0; i <= d; ++i) knots.push_back(t.back());
  return knots;
}

std::vector<double> bspline_interpolation_knots(std::span<const double> t, int d) {
  const int n_data = static_cast<int>(t.size());
  if (d < 1 || n_data < 2 || n_data < d - 1)
    throw ConstraintError(ConstraintError::Kind::invalid,
                          "a degree-" + std::to_string(d) + " B-spline with end velocities needs at least " +
                              std::to_string(std::max(2, d - 1)) + " poses",
                          {}, F::degree);
  std::vector<int> conditions(t.size(), 1);
  conditions.front() = conditions.back() = 2;
  return bspline_interpolation_knots(t, conditions, d);
}

namespace {

using K = ConstraintError::Kind;

// A banded matrix with kl sub- and ku super-diagonals, row-major; for pivoting with room for the
// kl extra super-diagonals that row interchanges fill in (as LAPACK's dgbtrf): row i holds
// columns i − kl .. i + ku (+ kl). n (kl + ku + 1) doubles, or n (2kl + ku + 1).
struct Band {
  std::size_t n, kl, ku, w;
  bool pivoting;
  std::vector<double> a;
  Band(std::size_t n_, std::size_t kl_, std::size_t ku_, bool pivoting_)
      : n(n_),
        kl(kl_),
        ku(ku_),
        w((pivoting_ ? 2 * kl_ : kl_) + ku_ + 1),
        pivoting(pivoting_),
        a(n_ * w, 0.0) {}
  double& at(std::size_t i, std::size_t j) { return a[i * w + (j + kl - i)]; }
};

// Banded LU, solving in place for 8 right-hand sides stored as poses: O(n kl (kl + ku)) time.
// With m.pivoting, row interchanges within the kl rows below the diagonal (as LAPACK's dgbsv):
// with derivative rows the collocation matrix is no longer totally positive and elimination
// without pivoting can meet a zero or tiny pivot (a value row and a derivative row at the same
// parameter). Without it (value rows only: a submatrix of the collocation matrix N_j(t_k) at
// increasing t_k, which is totally positive — Karlin; de Boor, A Practical Guide to Splines,
// XIII — so elimination without pivoting is stable, de Boor & Pinkus 1977) the fill-in columns
// stay zero and are not visited. Throws ConstraintError(singular) on a zero pivot.
void band_solve(Band& m, std::vector<Pose<double>>& x, std::size_t offset) {
  const bool pivoting = m.pivoting;
  const std::size_t n = m.n;
  const std::size_t upper = pivoting ? m.ku + m.kl : m.ku;  // the upper bandwidth of U
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t rmax = std::min(n - 1, i + m.kl), cmax = std::min(n - 1, i + upper);
    std::size_t p = i;
    double best = std::abs(m.at(i, i));
    if (pivoting)
      for (std::size_t r = i + 1; r <= rmax; ++r)
        if (std::abs(m.at(r, i)) > best) best = std::abs(m.at(r, i)), p = r;
    if (!(best > 0) || !std::isfinite(best))
      throw ConstraintError(K::singular,
                            "the B-spline interpolation system is singular (zero pivot in row " +
                                std::to_string(i) + " of the interior conditions)");
    if (p != i) {
      for (std::size_t c = i; c <= cmax; ++c) std::swap(m.at(i, c), m.at(p, c));
      std::swap(x[offset + i], x[offset + p]);
    }
    const double piv = m.at(i, i);
    for (std::size_t r = i + 1; r <= rmax; ++r) {
      const double f = m.at(r, i) / piv;
      if (f == 0) continue;
      for (std::size_t c = i + 1; c <= cmax; ++c) m.at(r, c) -= f * m.at(i, c);
      x[offset + r] -= x[offset + i] * f;
    }
  }
  for (std::size_t ii = n; ii-- > 0;) {
    Pose<double> s = x[offset + ii];
    const std::size_t cmax = std::min(n - 1, ii + upper);
    for (std::size_t c = ii + 1; c <= cmax; ++c) s -= x[offset + c] * m.at(ii, c);
    x[offset + ii] = s / m.at(ii, ii);
  }
}

// What interpolate() needs besides the parameters and poses: the end twists, the optional end
// accelerations and, for the constraint form, the constraints (their interior twists).
struct Conditions {
  const Twist* start = nullptr;
  const Twist* end = nullptr;
  const TwistRate* start_rate = nullptr;
  const TwistRate* end_rate = nullptr;
  std::span<const PoseConstraint> constraints;  // empty: no interior twists
  const Twist* interior(std::size_t k) const {
    if (constraints.empty() || !constraints[k].twist) return nullptr;
    return &*constraints[k].twist;
  }
};

// pose_of(k): the k-th pose as given (before the sign rule), k < t.size().
template <class PoseOf>
BSplineMotion<double> interpolate(std::span<const double> t, PoseOf pose_of, const Conditions& cond,
                                  const BSplineOptions& options) {
  const std::size_t n_data = t.size();
  if (n_data < 2) throw ConstraintError(K::invalid, "at least two poses are required");
  for (std::size_t i = 0; i < n_data; ++i) {
    if (!std::isfinite(t[i])) throw ConstraintError(K::invalid, at(i) + ": t is not finite", i, F::t);
    if (i > 0 && !(t[i] > t[i - 1]))
      throw ConstraintError(K::invalid, at(i) + ": t must be strictly increasing", i, F::t);
  }
  const Twist& start = *cond.start;
  const Twist& end = *cond.end;
  // The conditions at each parameter: its pose, its velocity, its acceleration.
  std::vector<int> counts(n_data, 1);
  bool hermite = false;  // interior velocity rows (the matrix is then not totally positive)
  for (std::size_t k = 1; k + 1 < n_data; ++k)
    if (cond.interior(k)) counts[k] = 2, hermite = true;
  const int head = cond.start_rate ? 3 : 2;  // known control poses at the start: P0, P1 (, P2)
  const int tail = cond.end_rate ? 3 : 2;
  counts.front() = head;
  counts.back() = tail;
  const bool extended = hermite || cond.start_rate || cond.end_rate;
  std::size_t total = 0;
  for (int c : counts) total += static_cast<std::size_t>(c);
  const int largest = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(kMaxDegree), total - 1));

  const Vector3<double>& p = options.reference_point;
  // Signed poses (the sign rule), as the control poses P_0, P_last and the right-hand sides.
  std::vector<Pose<double>> signed_poses;  // empty for SignRule::as_given
  if (options.sign_rule == SignRule::continuous) {
    signed_poses.reserve(n_data);
    for (std::size_t i = 0; i < n_data; ++i) signed_poses.push_back(pose_of(i));
    for (std::size_t i = 1; i < n_data; ++i)
      if (g4motion::dot(signed_poses[i - 1].real_quat(), signed_poses[i].real_quat()) < 0)
        signed_poses[i] = -signed_poses[i];
  }
  auto q = [&](std::size_t k) -> const Pose<double>& {
    return signed_poses.empty() ? pose_of(k) : signed_poses[k];
  };
  // P1 (far: P_{M−2}) by Theorem 5.1 at the first-order rate m.
  auto first_end = [&](bool far, double rate) {
    const Twist& w = far ? end : start;
    const Pose<double>& s = q(far ? n_data - 1 : 0);
    return end_control_pose_of(far ? EndSide::end : EndSide::start, s, p, w.velocity, w.angular_velocity, rate,
                               far ? options.end_free : options.start_free,
                               far ? options.end_root : options.start_root);
  };
  // P2 (far: P_{M−3}) from the accelerations (end_construction.hpp, second_end_control_pose).
  auto second_end = [&](bool far, const Pose<double>& s1, double rate, const SecondEndRates& second) {
    const Twist& w = far ? end : start;
    const TwistRate& a = far ? *cond.end_rate : *cond.start_rate;
    const Pose<double>& s = q(far ? n_data - 1 : 0);
    // (The unit root with cos > 0 at both ends, as before; BSplineOptions' second-order family
    // and roots are not applied here.)
    return second_end_control_pose_of(far ? EndSide::end : EndSide::start, s, s1, p, w.velocity,
                                      w.angular_velocity, a.acceleration, a.angular_acceleration, rate, second,
                                      std::nullopt, EndRoot::positive_cos);
  };
  // Whether degree d meets both ends; `kn` receives its knots.
  auto feasible = [&](int d, std::vector<double>& kn) {
    kn = bspline_interpolation_knots(t, counts, d);
    const EndRates r = bspline_end_rates(d, kn);
    const bool a = options.start_free || start.angular_velocity.norm() < 2 * r.start;
    const bool b = options.end_free || end.angular_velocity.norm() < 2 * r.end;
    if (!(a && b)) return false;
    if (!cond.start_rate && !cond.end_rate) return true;
    try {
      const BSplineSecondEndRates r2 = bspline_second_end_rates(d, kn);
      if (cond.start_rate) second_end(false, first_end(false, r.start), r.start, r2.start);
      if (cond.end_rate) second_end(true, first_end(true, r.end), r.end, r2.end);
    } catch (const InfeasibleEndError&) {
      return false;
    } catch (const InfeasibleSecondEndError&) {
      return false;
    }
    return true;
  };
  int d = options.degree.value_or(3);
  if (d < 3) throw ConstraintError(K::invalid, "a B-spline motion needs degree at least 3", {}, F::degree);
  if (d > kMaxDegree)
    throw ConstraintError(K::unsupported, "degree " + std::to_string(d) + " exceeds the maximum " +
                                              std::to_string(kMaxDegree),
                          {}, F::degree);
  if (total < static_cast<std::size_t>(d) + 1) {
    if (!extended)
      throw ConstraintError(K::degree_too_small,
                            "a degree-" + std::to_string(d) + " B-spline with end velocities needs at least " +
                                std::to_string(d - 1) + " poses",
                            {}, F::degree);
    throw ConstraintError(K::degree_too_small,
                          "a degree-" + std::to_string(d) + " B-spline needs at least " + std::to_string(d + 1) +
                              " conditions (one per pose, velocity and acceleration); these constraints give " +
                              std::to_string(total) + ": lower the degree or add poses",
                          {}, F::degree);
  }
  std::vector<double> knots;  // of degree d
  if (!options.degree) {
    int dd = d;
    while (dd <= largest && !feasible(dd, knots)) ++dd;
    if (dd <= largest) d = dd;
    if (dd != d) knots.clear();  // none is feasible: degree 3, whose construction reports why
  }
  if (knots.empty()) knots = bspline_interpolation_knots(t, counts, d);
  const EndRates rates = bspline_end_rates(d, knots);
  const std::size_t m = total;  // control poses
  std::vector<Pose<double>> cp(m);
  cp.front() = q(0);
  cp.back() = q(n_data - 1);
  auto end_pose = [&](bool far) {
    const double rate = far ? rates.end : rates.start;
    try {
      return first_end(far, rate);
    } catch (const InfeasibleEndError& e) {
      throw ConstraintError(K::infeasible,
                            std::string(far ? "end" : "start") + " angular velocity |Omega| = " +
                                detail::short_number(e.omega_norm()) + " needs |Omega| < 2d/(knot interval) = " +
                                detail::short_number(2 * rate) +
                                " for this degree-" + std::to_string(d) +
                                " B-spline (Theorem 5.1); no degree 3.." + std::to_string(largest) +
                                " works with these parameters: space the first/last parameters "
                                "further apart, or use a Bezier motion",
                            far ? n_data - 1 : 0, F::angular_velocity);
    }
  };
  cp[1] = end_pose(false);
  cp[m - 2] = end_pose(true);
  if (cond.start_rate || cond.end_rate) {
    const BSplineSecondEndRates second = bspline_second_end_rates(d, knots);
    auto accelerated = [&](bool far) {
      try {
        return far ? second_end(true, cp[m - 2], rates.end, second.end)
                   : second_end(false, cp[1], rates.start, second.start);
      } catch (const InfeasibleSecondEndError& e) {
        throw ConstraintError(
            K::infeasible,
            std::string(far ? "end" : "start") + " acceleration: no unit third control pose meets it for this degree-" +
                std::to_string(d) + " B-spline (the rotational part of S0^-1 S2 has norm " +
                detail::short_number(e.rotation_norm()) + " >= 1); " +
                (options.degree ? "raise the degree, " : "no degree 3.." + std::to_string(largest) + " works; ") +
                "space the " + (far ? "last" : "first") + " parameters further apart, or lower the "
                "acceleration",
            far ? n_data - 1 : 0, F::angular_acceleration);
      }
    };
    if (cond.start_rate) cp[2] = accelerated(false);
    if (cond.end_rate) cp[m - 3] = accelerated(true);
  }
  const std::size_t first_unknown = static_cast<std::size_t>(head);
  const std::size_t nu = m - static_cast<std::size_t>(head + tail);  // = the interior conditions
  if (nu > 0) {
    // Interior rows, in the order of the conditions: for k = 1..N−2, S(t_k) = P_k and, with a
    // twist, S'(t_k) = P_k W_k. Row r is condition i = r + head of the knots' list L; the unknowns
    // are P_head..P_{M−1−tail} (local index j − head).
    const std::span<const double> kspan(knots);
    std::vector<int> spans(n_data);
    std::size_t kl = 0, ku = 0;
    // The parameters increase, so the spans do: advance one pointer (find_span's convention
    // knots[s] ≤ u < knots[s+1], d ≤ s ≤ m − 1) instead of a binary search per row.
    const int last_span = static_cast<int>(m) - 1;
    int s = d;
    std::size_t row = 0;
    for (std::size_t k = 1; k + 1 < n_data; ++k) {
      while (s < last_span && !(t[k] < knots[static_cast<std::size_t>(s + 1)])) ++s;
      spans[k] = s;
      for (int c = 0; c < counts[k]; ++c, ++row) {
        // Schoenberg–Whitney: condition i may only sit strictly inside the support
        // (u_i, u_{i+d+1}) of N_i. The averaged knots meet it in exact arithmetic; rounding of
        // nearly coincident parameters may not. (Checked only where the original case, with its
        // results unchanged, is extended.)
        const std::size_t i = row + first_unknown;
        if (extended && !(knots[i] < t[k] && t[k] < knots[i + static_cast<std::size_t>(d) + 1]))
          throw ConstraintError(K::singular,
                                at(k) + ": the B-spline interpolation conditions violate the "
                                        "Schoenberg-Whitney condition (parameters too close together "
                                        "for double precision)",
                                k);
        const long lo = static_cast<long>(s - d) - static_cast<long>(first_unknown) - static_cast<long>(row);
        const long hi = static_cast<long>(s) - static_cast<long>(first_unknown) - static_cast<long>(row);
        kl = std::max<std::size_t>(kl, static_cast<std::size_t>(std::max(0L, -lo)));
        ku = std::max<std::size_t>(ku, static_cast<std::size_t>(std::max(0L, hi)));
      }
    }
    double basis[2 * (kMaxDegree + 1)];
    const std::size_t width = static_cast<std::size_t>(d + 1);
    // Fills the band through set(row, column, value) and puts each row's right-hand side (its
    // condition less the known control poses' part) in cp[head + row], where the solve wants it.
    auto fill = [&](auto&& set) {
      std::size_t r = 0;
      for (std::size_t k = 1; k + 1 < n_data; ++k) {
        const int sk = spans[k];
        const Twist* w = cond.interior(k);
        bspline_basis(d, kspan, sk, t[k], w ? 1 : 0, std::span<double>(basis, (w ? 2 : 1) * width));
        for (int order = 0; order <= (w ? 1 : 0); ++order, ++r) {
          const double* b = basis + static_cast<std::size_t>(order) * width;
          Pose<double> rhs = order == 0 ? q(k) : q(k) * world_twist(q(k), p, w->velocity, w->angular_velocity);
          // A derivative row is scaled to entries of at most 1 (its entries are O(d/knot
          // spacing), those of a value row O(1)), so that the pivoting compares like with like.
          double scale = 1;
          if (order == 1) {
            double big = 0;
            for (std::size_t j = 0; j < width; ++j) big = std::max(big, std::abs(b[j]));
            if (big > 0) scale = 1 / big;
            rhs = rhs * scale;
          }
          for (std::size_t j = 0; j < width; ++j) {
            const std::size_t col = static_cast<std::size_t>(sk - d) + j;
            const double v = order == 1 ? b[j] * scale : b[j];
            if (col < first_unknown || col >= m - static_cast<std::size_t>(tail)) rhs -= cp[col] * v;
            else set(r, col - first_unknown, v);
          }
          cp[first_unknown + r] = rhs;
        }
      }
    };
    // Value rows only (also with end accelerations): totally positive, no pivoting needed.
    Band band(nu, kl, ku, hermite);
    fill([&](std::size_t r, std::size_t c, double v) { band.at(r, c) = v; });
    band_solve(band, cp, first_unknown);
    // With interior velocities or end accelerations (not in the original case, whose results
    // stay as they were): the solved control poses must meet every interior condition, to
    // kResidualTolerance of the data — 1 + |P_k| for S(t_k) = P_k, |P_k W_k| + |P_k|·max_j|N_j'(t_k)|
    // for S'(t_k) = P_k W_k. A backward-stable solve of a nearly singular system (parameters far
    // closer together than the data's own scale allows) meets them only up to its huge control
    // poses; that is refused, not returned.
    if (extended) {
      constexpr double kResidualTolerance = 1e-6;
      for (std::size_t k = 1; k + 1 < n_data; ++k) {
        const int sk = spans[k];
        const Twist* w = cond.interior(k);
        bspline_basis(d, kspan, sk, t[k], w ? 1 : 0, std::span<double>(basis, (w ? 2 : 1) * width));
        for (int order = 0; order <= (w ? 1 : 0); ++order) {
          const double* b = basis + static_cast<std::size_t>(order) * width;
          const Pose<double> want = order == 0 ? q(k) : q(k) * world_twist(q(k), p, w->velocity, w->angular_velocity);
          Pose<double> got = Pose<double>::zero();
          double rate = 0;
          for (std::size_t j = 0; j < width; ++j) {
            got += cp[static_cast<std::size_t>(sk - d) + j] * b[j];
            rate = std::max(rate, std::abs(b[j]));
          }
          const double scale = order == 0 ? 1 + max_abs(q(k)) : max_abs(want) + max_abs(q(k)) * rate;
          const double miss = max_abs(got - want);
          if (!got.is_finite() || !(miss <= kResidualTolerance * scale))
            throw ConstraintError(K::singular,
                                  at(k) + ": the B-spline interpolation system is too ill-conditioned for "
                                          "double precision (the solved motion misses its " +
                                      (order == 0 ? std::string("pose") : std::string("velocity")) + " by " +
                                      detail::short_number(miss) +
                                      "); the parameters are too close together for these poses and "
                                      "velocities",
                                  k);
        }
      }
    }
  }
  return BSplineMotion<double>(std::move(cp), std::move(knots), d);
}

}  // namespace

BSplineMotion<double> interpolate_bspline(std::span<const double> t, std::span<const Pose<double>> poses,
                                          const Twist& start, const Twist& end,
                                          const BSplineOptions& options) {
  if (t.size() != poses.size())
    throw ConstraintError(K::invalid, "interpolate_bspline: parameter and pose counts differ", {}, F::constraints);
  Conditions cond;
  cond.start = &start;
  cond.end = &end;
  return interpolate(t, [poses](std::size_t k) -> const Pose<double>& { return poses[k]; }, cond, options);
}

BSplineMotion<double> interpolate_bspline(std::span<const PoseConstraint> c,
                                          const BSplineOptions& options) {
  validate_constraints(c);
  if (!c.front().twist || !c.back().twist)
    throw ConstraintError(K::invalid,
                          "a B-spline motion needs velocity and angular_velocity at the first and "
                          "last poses",
                          c.front().twist ? c.size() - 1 : 0, F::velocity);
  // (validate_constraints refuses an acceleration without a twist, or not finite.)
  for (std::size_t i = 1; i + 1 < c.size(); ++i)
    if (c[i].rate)
      throw ConstraintError(K::unsupported,
                            at(i) + ": accelerations at interior poses are not supported for B-spline "
                                    "motions (only the first and last poses take accelerations)",
                            i, F::acceleration);
  std::vector<double> t;
  t.reserve(c.size());
  for (const auto& k : c) t.push_back(k.t);
  Conditions cond;
  cond.start = &*c.front().twist;
  cond.end = &*c.back().twist;
  if (c.front().rate) cond.start_rate = &*c.front().rate;
  if (c.back().rate) cond.end_rate = &*c.back().rate;
  cond.constraints = c;
  return interpolate(t, [c](std::size_t k) -> const Pose<double>& { return c[k].pose; }, cond, options);
}

}  // namespace g4motion::fitting
