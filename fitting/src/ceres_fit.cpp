// Ceres cross-checks of Theorem 5.1 and the energy fit (see ceres_fit.hpp).
#include "g4motion/fitting/ceres_fit.hpp"

#include <cmath>
#include <numbers>

#include <ceres/ceres.h>

#include "g4motion/motion/kinematics.hpp"

namespace g4motion::fitting {

namespace {

template <class T>
Pose<T> bivector(const T* d) {
  return Pose<T>(T(0), d[0], d[1], d[2], d[3], d[4], d[5], T(0));
}
constexpr int kBivectorIndex[6] = {1, 2, 3, 4, 5, 6};

// Gauss–Legendre nodes and weights on [a, b] (Newton on P_n, Golub-free and exact enough).
void gauss_legendre(int n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1, p1 = z;
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[static_cast<std::size_t>(i)] = 0.5 * (a + b) - 0.5 * (b - a) * z;
    w[static_cast<std::size_t>(i)] = (b - a) / ((1 - z * z) * dp * dp);
  }
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-16;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  return o;
}

// Residuals of the start constraints: v and Ω of S(t) with S(t0) = S0, S'(t0) = m(S1 − S0).
struct EndResidual {
  Pose<double> s0;
  Vector3<double> p, v, omega;
  double rate;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const Pose<T> s1(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
    const Pose<T> a = s0.cast<T>();
    const Pose<T> ds = (s1 - a) * T(rate);
    const Vector3<T> vel = point_velocity(a, ds, Vector3<T>(p.cast<T>()));
    const Vector3<T> w = angular_velocity_world(a, ds);
    for (int i = 0; i < 3; ++i) {
      r[i] = vel[i] - T(v[i]);
      r[3 + i] = w[i] - T(omega[i]);
    }
    return true;
  }
};

// Residuals of the start accelerations: a and α of S(t) with S(t0) = S0, S'(t0) = m(S1 − S0) and
// S''(t0) = ahead (S2 − S1) − behind (S1 − S0).
struct SecondEndResidual {
  Pose<double> s0, s1;
  Vector3<double> p, a, alpha;
  double rate;
  SecondEndRates second;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const Pose<T> s2(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
    const Pose<T> a0 = s0.cast<T>(), a1 = s1.cast<T>();
    const Pose<T> ds = (a1 - a0) * T(rate);
    const Pose<T> dds = (s2 - a1) * T(second.ahead) - (a1 - a0) * T(second.behind);
    const Vector3<T> acc = point_acceleration(a0, ds, dds, Vector3<T>(p.cast<T>()));
    const Vector3<T> w = angular_acceleration_world(a0, ds, dds);
    for (int i = 0; i < 3; ++i) {
      r[i] = acc[i] - T(a[i]);
      r[3 + i] = w[i] - T(alpha[i]);
    }
    return true;
  }
};

}  // namespace

namespace {

// One unit pose fitted to a residual of 6 components (taken over by Ceres) by Levenberg–Marquardt
// on PoseManifold from `initial` (normalized first).
template <class Residual>
EndFitResult fit_unit_pose(Residual* residual, const Pose<double>& initial) {
  std::array<double, 8> x = initial.normalized().coefficients();
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, 6, 8>(residual), nullptr,
                           x.data());
  problem.SetManifold(x.data(), new PoseManifold);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(100), &problem, &summary);
  EndFitResult r;
  r.s1 = Pose<double>(x);
  r.final_cost = summary.final_cost;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.brief_report = summary.BriefReport();
  return r;
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* out) const {
  const Pose<double> s(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
  const Pose<double> r = s * g4motion::exp(bivector(delta));
  for (int i = 0; i < 8; ++i) out[i] = r[i];
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jac) const {
  // d/dδ S·exp(δ) at δ = 0 is S·E_k for the basis bivectors E_k (exp(δ) = 1 + δ + O(δ²)).
  const Pose<double> s(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
  for (int k = 0; k < 6; ++k) {
    Pose<double> e = Pose<double>::zero();
    e[kBivectorIndex[k]] = 1;
    const Pose<double> c = s * e;
    for (int i = 0; i < 8; ++i) jac[i * 6 + k] = c[i];
  }
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* out) const {
  const Pose<double> sx(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
  const Pose<double> sy(y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]);
  const Pose<double> l = g4motion::log(sx.reverse() * sy);
  for (int k = 0; k < 6; ++k) out[k] = l[kBivectorIndex[k]];
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jac) const {
  // d/dY log(S̄Y) at Y = S (S unit): the bivector part of S̄·dY.
  const Pose<double> s(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
  const Pose<double> sr = s.reverse();
  for (int j = 0; j < 8; ++j) {
    Pose<double> e = Pose<double>::zero();
    e[j] = 1;
    const Pose<double> c = sr * e;
    for (int k = 0; k < 6; ++k) jac[k * 8 + j] = c[kBivectorIndex[k]];
  }
  return true;
}

EndFitResult fit_end_control_pose(const Pose<double>& s0, const Vector3<double>& p,
                                  const Vector3<double>& v, const Vector3<double>& omega,
                                  double rate, const Pose<double>& initial) {
  return fit_unit_pose(new EndResidual{s0, p, v, omega, rate}, initial);
}

EndFitResult fit_second_end_control_pose(const Pose<double>& s0, const Pose<double>& s1,
                                         const Vector3<double>& p, const Vector3<double>& a,
                                         const Vector3<double>& alpha, double rate,
                                         const SecondEndRates& second,
                                         const Pose<double>& initial) {
  return fit_unit_pose(new SecondEndResidual{s0, s1, p, a, alpha, rate, second}, initial);
}

// ---- the energy fit ---------------------------------------------------------------------------

namespace {

struct EnergySetup {
  BezierLayout layout;
  std::vector<PoseConstraint> c;
  Vector3<double> p;
  double rate;
  std::vector<Vector3<double>> body;
  std::vector<double> tq, wq;
};

std::vector<Vector3<double>> default_body(const EnergyOptions& e, const Vector3<double>& p) {
  if (!e.body_points.empty()) return e.body_points;
  return {p, p + Vector3<double>::UnitX(), p + Vector3<double>::UnitY(),
          p + Vector3<double>::UnitZ()};
}

template <class T>
std::vector<Pose<T>> control_poses(const EnergySetup& s, const T* start, const T* end,
                                   const std::vector<const T*>& z) {
  const BezierLayout& L = s.layout;
  const int n = L.degree;
  const Vector3<T> p = s.p.cast<T>();
  std::vector<Pose<T>> known;
  for (int i : L.known) {
    if (i == 0) {
      known.push_back(s.c.front().pose.cast<T>());
    } else if (i == n) {
      known.push_back(s.c.back().pose.cast<T>());
    } else if (i == 1 && L.start_twist) {
      const Twist& w = *s.c.front().twist;
      known.push_back(end_control_pose_family(s.c.front().pose.cast<T>(), p,
                                              Vector3<T>(w.velocity.cast<T>()),
                                              Vector3<T>(w.angular_velocity.cast<T>()), T(s.rate),
                                              EndFreeParts<T>{start[0], start[1]}));
    } else {
      const Twist& w = *s.c.back().twist;
      known.push_back(far_end_control_pose_family(
          s.c.back().pose.cast<T>(), p, Vector3<T>(w.velocity.cast<T>()),
          Vector3<T>(w.angular_velocity.cast<T>()), T(s.rate), EndFreeParts<T>{end[0], end[1]}));
    }
  }
  std::vector<Pose<T>> all(static_cast<std::size_t>(n + 1), Pose<T>::zero());
  for (std::size_t j = 0; j < L.known.size(); ++j)
    all[static_cast<std::size_t>(L.known[j])] = known[j];
  for (std::size_t a = 0; a < L.unknown.size(); ++a) {
    const Eigen::Index ia = static_cast<Eigen::Index>(a);
    Pose<T> q = Pose<T>::zero();
    for (std::size_t j = 0; j < known.size(); ++j)
      q += known[j] * T(L.from_known(ia, static_cast<Eigen::Index>(j)));
    for (std::size_t j = 0; j < L.rhs.size(); ++j)
      q += L.rhs[j].cast<T>() * T(L.from_rhs(ia, static_cast<Eigen::Index>(j)));
    for (std::size_t j = 0; j < z.size(); ++j) {
      const Pose<T> zj(z[j][0], z[j][1], z[j][2], z[j][3], z[j][4], z[j][5], z[j][6], z[j][7]);
      q += zj * T(L.null_basis(ia, static_cast<Eigen::Index>(j)));
    }
    all[static_cast<std::size_t>(L.unknown[a])] = q;
  }
  return all;
}

template <class T>
void energy_residuals(const EnergySetup& s, const BezierMotion<T>& m, T* r) {
  std::size_t k = 0;
  for (std::size_t q = 0; q < s.tq.size(); ++q) {
    const T t(s.tq[q]);
    const Pose<T> a = m.evaluate(t), da = m.derivative(t, 1), dda = m.derivative(t, 2);
    const T sw(std::sqrt(s.wq[q]));
    for (const auto& b : s.body) {
      const Vector3<T> acc = point_acceleration(a, da, dda, Vector3<T>(b.cast<T>()));
      for (int i = 0; i < 3; ++i) r[k++] = sw * acc[i];
    }
  }
}

struct EnergyFunctor {
  const EnergySetup* s;
  template <class T>
  bool operator()(T const* const* params, T* r) const {
    std::size_t idx = 0;
    const T* start = s->layout.start_twist ? params[idx++] : nullptr;
    const T* end = s->layout.end_twist ? params[idx++] : nullptr;
    std::vector<const T*> z;
    for (Eigen::Index j = 0; j < s->layout.null_basis.cols(); ++j) z.push_back(params[idx++]);
    const BezierMotion<T> m(control_poses<T>(*s, start, end, z), T(s->layout.t0), T(s->layout.t1));
    energy_residuals(*s, m, r);
    return true;
  }
};

double sum_squares(const std::vector<double>& r) {
  double e = 0;
  for (double x : r) e += x * x;
  return e;
}

}  // namespace

double motion_energy(const BezierMotion<double>& m, const EnergyOptions& options,
                     const Vector3<double>& reference_point) {
  EnergySetup s;
  s.body = default_body(options, reference_point);
  gauss_legendre(options.quadrature_nodes, m.t0(), m.t1(), s.tq, s.wq);
  std::vector<double> r(s.tq.size() * s.body.size() * 3);
  energy_residuals(s, m, r.data());
  return sum_squares(r);
}

EnergyFitResult fit_bezier_energy(std::span<const PoseConstraint> constraints,
                                  const BezierOptions& options, const EnergyOptions& energy) {
  for (std::size_t i = 0; i < constraints.size(); ++i)
    if (constraints[i].rate)
      throw ConstraintError(
          ConstraintError::Kind::unsupported,
          "constraint " + std::to_string(i) +
              ": the energy fit varies the Theorem 5.1 family only; accelerations are not "
              "among its constraints",
          i, ConstraintError::Field::acceleration);
  const BezierMotion<double> closed = interpolate_bezier(constraints, options);
  EnergySetup s;
  validate_constraints(constraints);
  s.c = apply_sign_rule(constraints, options.sign_rule);
  s.layout = bezier_layout(s.c, closed.degree(), options.reference_point);
  s.p = options.reference_point;
  s.rate = bezier_end_rate(closed.degree(), s.layout.t0, s.layout.t1);
  s.body = default_body(energy, s.p);
  gauss_legendre(energy.quadrature_nodes, s.layout.t0, s.layout.t1, s.tq, s.wq);

  EnergyFitResult out{closed, closed, 0, 0, 0, 0, {1, 0}, {1, 0}, {1, 0}, {1, 0}, false, ""};
  // Start from the closed form: the unit roots (or the requested family members) and the
  // smoothest null-space coefficients.
  const std::size_t c0 = 0, c1 = s.c.size() - 1;
  auto unit = [&](std::size_t i, bool far, const std::optional<EndFreeParts<double>>& free,
                  EndRoot root) {
    if (free) return *free;
    const Twist& w = *s.c[i].twist;
    return far ? unit_free_parts(Vector3<double>(-w.velocity), Vector3<double>(-w.angular_velocity),
                                 s.rate, root)
               : unit_free_parts(w.velocity, w.angular_velocity, s.rate, root);
  };
  std::array<double, 2> start{1, 0}, end{1, 0};
  if (s.layout.start_twist) {
    out.start_unit = unit(c0, false, options.start_free, options.start_root);
    start = {out.start_unit.scalar, out.start_unit.omega};
  }
  if (s.layout.end_twist) {
    out.end_unit = unit(c1, true, options.end_free, options.end_root);
    end = {out.end_unit.scalar, out.end_unit.omega};
  }
  std::vector<Pose<double>> known;
  for (std::size_t j = 0; j < s.layout.known.size(); ++j)
    known.push_back(closed.control_poses()[static_cast<std::size_t>(s.layout.known[j])]);
  std::vector<Pose<double>> z0 = smoothest_null_coefficients(s.layout, known);
  std::vector<std::array<double, 8>> z;
  for (const auto& q : z0) z.push_back(q.coefficients());

  auto* cost = new ceres::DynamicAutoDiffCostFunction<EnergyFunctor, 4>(new EnergyFunctor{&s});
  std::vector<double*> blocks;
  if (s.layout.start_twist) {
    cost->AddParameterBlock(2);
    blocks.push_back(start.data());
  }
  if (s.layout.end_twist) {
    cost->AddParameterBlock(2);
    blocks.push_back(end.data());
  }
  for (auto& zj : z) {
    cost->AddParameterBlock(8);
    blocks.push_back(zj.data());
  }
  cost->SetNumResiduals(static_cast<int>(s.tq.size() * s.body.size() * 3));
  out.energy_closed_form = motion_energy(closed, energy, s.p);
  if (blocks.empty()) {
    delete cost;
    out.energy_optimum = out.energy_closed_form;
    out.converged = true;
    out.brief_report = "no free parameters";
    return out;
  }
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, blocks);
  ceres::Solver::Options o = solver_options(energy.max_iterations);
  o.function_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.brief_report = summary.BriefReport();

  std::vector<const double*> zp;
  for (auto& zj : z) zp.push_back(zj.data());
  out.optimum = BezierMotion<double>(control_poses<double>(s, start.data(), end.data(), zp),
                                     s.layout.t0, s.layout.t1);
  out.energy_optimum = motion_energy(out.optimum, energy, s.p);
  out.relative_excess = (out.energy_closed_form - out.energy_optimum) / out.energy_optimum;
  out.start_free = {start[0], start[1]};
  out.end_free = {end[0], end[1]};
  for (std::size_t i = 0; i < closed.control_poses().size(); ++i)
    for (int q = 0; q < 8; ++q)
      out.control_pose_distance =
          std::max(out.control_pose_distance,
                   std::abs(closed.control_poses()[i][q] - out.optimum.control_poses()[i][q]));
  return out;
}

}  // namespace g4motion::fitting
