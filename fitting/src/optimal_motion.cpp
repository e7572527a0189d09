// zefran_kumar: the least covariant acceleration energy motion by Ceres over a B-spline motion
// (see optimal_motion.hpp).
#include "g4motion/fitting/optimal_motion.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <queue>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "g4motion/fitting/ceres_fit.hpp"
#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/fitting/lie_methods.hpp"
#include "g4motion/motion/metrics.hpp"

namespace g4motion::fitting {

namespace {

using Kind = ConstraintError::Kind;
using Coeffs = std::array<double, 8>;
constexpr int kMaxOptimalDegree = 10;
/// The bound on |c·a| and |c·b| of the end control poses Q = P (1 ± c (W + a + bω)): without it
/// the solver can make a weight so large that the motion rushes through a gap between quadrature
/// nodes (the optimum's a and b are finite, so c·a → 0 as the spans refine).
constexpr double kMaxWeightChange = 0.5;

/// The body's constants that the residual needs (optimal_motion.hpp).
struct BodyData {
  double sqrt_mass;
  Matrix3<double> factor_t, inertia, inverse;
  Vector3<double> centre;
};

BodyData body_data(const Body& b) {
  const Eigen::LLT<Matrix3<double>> llt(b.inertia);
  return {std::sqrt(b.mass), llt.matrixL().transpose(), b.inertia, b.inertia.inverse(), b.centre};
}

/// A control pose as an affine function of parameter blocks: Q = fixed + Σ map·x_block (an
/// identity map for a unit control pose, the block itself).
struct Term {
  int block;
  bool identity;
  Eigen::Matrix<double, 8, Eigen::Dynamic> map;
};
struct Recipe {
  Coeffs fixed{};
  std::vector<Term> terms;
};

Coeffs coefficients_of(const Recipe& r, const std::vector<std::vector<double>>& blocks) {
  Coeffs q = r.fixed;
  for (const Term& t : r.terms) {
    const std::vector<double>& x = blocks[static_cast<std::size_t>(t.block)];
    if (t.identity) {
      for (int c = 0; c < 8; ++c) q[static_cast<std::size_t>(c)] += x[static_cast<std::size_t>(c)];
    } else {
      const Eigen::Map<const Eigen::VectorXd> v(x.data(), static_cast<Eigen::Index>(x.size()));
      const Eigen::Matrix<double, 8, 1> add = t.map * v;
      for (int c = 0; c < 8; ++c) q[static_cast<std::size_t>(c)] += add[c];
    }
  }
  return q;
}

/// The knot vector of optimal_motion.hpp: d + 1 copies of t_0 and t_N, K − 1 uniform knots inside
/// every interval and d copies of every interior t_k.
struct Discretisation {
  int degree;
  int spans;              // per interval
  std::vector<double> t;  // the constrained parameters
  std::vector<double> knots;

  Discretisation(int d, int k, std::vector<double> params)
      : degree(d), spans(k), t(std::move(params)) {
    const std::size_t n = t.size() - 1;
    for (int i = 0; i <= d; ++i) knots.push_back(t.front());
    for (std::size_t j = 0; j < n; ++j) {
      for (int i = 1; i < k; ++i)
        knots.push_back(t[j] + (t[j + 1] - t[j]) * (static_cast<double>(i) / k));
      if (j + 1 < n)
        for (int i = 0; i < d; ++i) knots.push_back(t[j + 1]);
    }
    for (int i = 0; i <= d; ++i) knots.push_back(t.back());
  }
  int intervals() const { return static_cast<int>(t.size()) - 1; }
  int control_poses() const { return static_cast<int>(knots.size()) - degree - 1; }
  /// The control pose index of P_k.
  int base(int k) const { return k * (spans + degree - 1); }
  /// s_k/d: Q_{base±1} = P (1 ± step·(W + a + bω)).
  double step(int interval) const {
    const auto j = static_cast<std::size_t>(interval);
    return (t[j + 1] - t[j]) / spans / degree;
  }
  double greville(int j) const {
    double s = 0;
    for (int i = 1; i <= degree; ++i) s += knots[static_cast<std::size_t>(j + i)];
    return s / degree;
  }
};

/// The residuals of one span: per Gauss–Legendre node √w·(√m c̈, Lᵀ g), from S, S′, S″, which are
/// linear in the span's d + 1 control poses (basis values fixed per node). The Jacobian is taken
/// with 24-wide Jets in (S, S′, S″) and chained through the basis values and the recipes.
class SpanCost final : public ceres::CostFunction {
 public:
  struct Node {
    double sqrt_weight;
    std::array<double, 3 * (kMaxOptimalDegree + 1)> basis;  // N, N′, N″ of the d + 1 poses
  };
  struct PoseTerm {
    int parameter;  // index among this cost's parameter blocks
    const Term* term;
  };
  struct SpanPose {
    Coeffs fixed;
    std::vector<PoseTerm> terms;
  };

  SpanCost(const BodyData* body, int degree, std::vector<Node> nodes, std::vector<SpanPose> poses,
           const std::vector<int>& block_sizes)
      : body_(body), degree_(degree), nodes_(std::move(nodes)), poses_(std::move(poses)) {
    set_num_residuals(6 * static_cast<int>(nodes_.size()));
    for (int s : block_sizes) mutable_parameter_block_sizes()->push_back(s);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    using J = ceres::Jet<double, 24>;
    const int np = degree_ + 1;
    std::array<Coeffs, kMaxOptimalDegree + 1> q;
    for (int i = 0; i < np; ++i) {
      const SpanPose& p = poses_[static_cast<std::size_t>(i)];
      Coeffs& qi = q[static_cast<std::size_t>(i)];
      qi = p.fixed;
      for (const PoseTerm& pt : p.terms) {
        const double* xb = x[pt.parameter];
        if (pt.term->identity) {
          for (int c = 0; c < 8; ++c) qi[static_cast<std::size_t>(c)] += xb[c];
        } else {
          const auto cols = pt.term->map.cols();
          for (int c = 0; c < 8; ++c)
            for (Eigen::Index k = 0; k < cols; ++k)
              qi[static_cast<std::size_t>(c)] += pt.term->map(c, k) * xb[k];
        }
      }
    }
    const int rows = num_residuals();
    if (jacobians) {
      for (std::size_t b = 0; b < parameter_block_sizes().size(); ++b)
        if (jacobians[b])
          for (int k = 0; k < rows * parameter_block_sizes()[b]; ++k) jacobians[b][k] = 0;
    }
    bool finite = true;
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const Node& node = nodes_[n];
      std::array<double, 24> s{};
      for (int i = 0; i < np; ++i)
        for (int k = 0; k < 3; ++k) {
          const double bv = node.basis[static_cast<std::size_t>(k * np + i)];
          for (int c = 0; c < 8; ++c)
            s[static_cast<std::size_t>(8 * k + c)] +=
                bv * q[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
        }
      double* r = residuals + 6 * n;
      if (!jacobians) {
        const auto res = residual<double>(s, [](double v, int) { return v; });
        for (int k = 0; k < 6; ++k) r[k] = node.sqrt_weight * res[k];
        continue;
      }
      const auto res = residual<J>(s, [](double v, int k) { return J(v, k); });
      Eigen::Matrix<double, 6, 24> g;
      for (int k = 0; k < 6; ++k) {
        r[k] = node.sqrt_weight * res[k].a;
        g.row(k) = node.sqrt_weight * res[k].v.transpose();
      }
      for (int i = 0; i < np; ++i) {
        const SpanPose& p = poses_[static_cast<std::size_t>(i)];
        if (p.terms.empty()) continue;
        const Eigen::Matrix<double, 6, 8> jq =
            node.basis[static_cast<std::size_t>(i)] * g.middleCols<8>(0) +
            node.basis[static_cast<std::size_t>(np + i)] * g.middleCols<8>(8) +
            node.basis[static_cast<std::size_t>(2 * np + i)] * g.middleCols<8>(16);
        for (const PoseTerm& pt : p.terms) {
          double* jb = jacobians[pt.parameter];
          if (!jb) continue;
          const int size = parameter_block_sizes()[static_cast<std::size_t>(pt.parameter)];
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jm(
              jb, rows, size);
          if (pt.term->identity)
            jm.block(static_cast<Eigen::Index>(6 * n), 0, 6, 8) += jq;
          else
            jm.block(static_cast<Eigen::Index>(6 * n), 0, 6, size).noalias() += jq * pt.term->map;
        }
      }
      for (int k = 0; k < 6; ++k) finite = finite && std::isfinite(r[k]);
    }
    if (!jacobians)
      for (int k = 0; k < rows; ++k) finite = finite && std::isfinite(residuals[k]);
    return finite;
  }

 private:
  template <class T, class Seed>
  Eigen::Matrix<T, 6, 1> residual(const std::array<double, 24>& s, Seed seed) const {
    PoseDerivatives<T> d{Pose<T>::zero(), Pose<T>::zero(), Pose<T>::zero()};
    for (int c = 0; c < 8; ++c) {
      d.pose[c] = seed(s[static_cast<std::size_t>(c)], c);
      d.first[c] = seed(s[static_cast<std::size_t>(8 + c)], 8 + c);
      d.second[c] = seed(s[static_cast<std::size_t>(16 + c)], 16 + c);
    }
    return covariant_acceleration_residual(d, body_->sqrt_mass, body_->factor_t, body_->inertia,
                                           body_->inverse, body_->centre);
  }

  const BodyData* body_;
  int degree_;
  std::vector<Node> nodes_;
  std::vector<SpanPose> poses_;
};

/// The unknowns' values besides the unit control poses: per pose k, W_k (if free) and (a, b) on
/// each side.
struct FreeParts {
  std::vector<std::array<double, 6>> twist;        // per pose: W_k bivector coefficients
  std::vector<std::array<double, 2>> left, right;  // per pose: (a, b) of Q_{base−1}, Q_{base+1}
};

struct SolveOutput {
  std::vector<Pose<double>> control_poses;
  FreeParts free;
  OptimalSolveSummary summary;
};

Pose<double> basis_pose(int index) {
  Pose<double> e = Pose<double>::zero();
  e[index] = 1;
  return e;
}

/// One Ceres solve on `disc` from the free control poses of `start` (only those are read: the
/// others follow from the poses, the twists and the free parts `initial`); with `evaluate_only`
/// the energy of the start itself (no iteration).
SolveOutput solve(const Discretisation& disc, const std::vector<PoseConstraint>& poses,
                  const std::vector<bool>& given, const std::vector<Pose<double>>& given_twist,
                  const std::vector<Pose<double>>& start, const FreeParts& initial,
                  const BodyData& body, const OptimalMotionOptions& options,
                  bool evaluate_only = false) {
  const auto clock_start = std::chrono::steady_clock::now();
  const int d = disc.degree;
  const int m = disc.control_poses();
  const int n = disc.intervals();
  std::vector<std::vector<double>> blocks;
  std::vector<bool> interior_block;
  std::vector<Recipe> recipes(static_cast<std::size_t>(m));
  const auto new_block = [&](std::vector<double> v, bool interior) {
    blocks.push_back(std::move(v));
    interior_block.push_back(interior);
    return static_cast<int>(blocks.size()) - 1;
  };
  std::vector<std::pair<int, double>> weight_blocks;  // the (a, b) blocks and their c
  // The free twists, one block per pose without a given twist.
  std::vector<int> twist_block(poses.size(), -1);
  for (std::size_t k = 0; k < poses.size(); ++k)
    if (!given[k])
      twist_block[k] =
          new_block(std::vector<double>(initial.twist[k].begin(), initial.twist[k].end()), false);
  // Q = P (1 + σ c (W + a + bω)) next to pose k (σ = ±1 for the right / left side).
  const auto neighbour = [&](std::size_t k, double sigma, double c,
                             const std::array<double, 2>& ab) {
    const Pose<double>& p = poses[k].pose;
    Recipe r;
    Pose<double> fixed = p;
    if (given[k]) fixed += p * given_twist[k] * (sigma * c);
    r.fixed = fixed.coefficients();
    if (!given[k]) {
      Term w{twist_block[k], false, Eigen::Matrix<double, 8, Eigen::Dynamic>(8, 6)};
      for (int i = 0; i < 6; ++i) {
        const Pose<double> col = p * basis_pose(i + 1) * (sigma * c);
        for (int row = 0; row < 8; ++row) w.map(row, i) = col[row];
      }
      r.terms.push_back(std::move(w));
    }
    Term a{new_block({ab[0], ab[1]}, false), false, Eigen::Matrix<double, 8, Eigen::Dynamic>(8, 2)};
    weight_blocks.emplace_back(a.block, c);
    const Pose<double> c0 = p * (sigma * c),
                       c1 = p * basis_pose(Pose<double>::kOmega) * (sigma * c);
    for (int row = 0; row < 8; ++row) {
      a.map(row, 0) = c0[row];
      a.map(row, 1) = c1[row];
    }
    r.terms.push_back(std::move(a));
    return r;
  };
  std::vector<int> left_block(poses.size(), -1), right_block(poses.size(), -1);
  for (int k = 0; k <= n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const int b = disc.base(k);
    recipes[static_cast<std::size_t>(b)].fixed = poses[uk].pose.coefficients();
    if (k > 0) {
      recipes[static_cast<std::size_t>(b - 1)] =
          neighbour(uk, -1.0, disc.step(k - 1), initial.left[uk]);
      left_block[uk] = recipes[static_cast<std::size_t>(b - 1)].terms.back().block;
    }
    if (k < n) {
      recipes[static_cast<std::size_t>(b + 1)] =
          neighbour(uk, 1.0, disc.step(k), initial.right[uk]);
      right_block[uk] = recipes[static_cast<std::size_t>(b + 1)].terms.back().block;
    }
  }
  for (int k = 0; k < n; ++k)
    for (int j = disc.base(k) + 2; j <= disc.base(k + 1) - 2; ++j) {
      const Pose<double>& sj = start[static_cast<std::size_t>(j)];
      const Coeffs s = (options.unit_control_poses ? sj.normalized() : sj).coefficients();
      Recipe& r = recipes[static_cast<std::size_t>(j)];
      r.terms.push_back(Term{new_block(std::vector<double>(s.begin(), s.end()), true), true, {}});
    }

  // The residual blocks, one per span.
  const motion_detail::GaussLegendreRule rule = motion_detail::gauss_legendre(
      options.quadrature_nodes > 0 ? options.quadrature_nodes : d + 1);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  PoseManifold manifold;
  const std::span<const double> knots(disc.knots);
  int residual_count = 0;
  for (int span = d; span < m; ++span) {
    const auto us = static_cast<std::size_t>(span);
    const double u0 = disc.knots[us], u1 = disc.knots[us + 1];
    if (!(u0 < u1)) continue;
    std::vector<SpanCost::Node> nodes(static_cast<std::size_t>(rule.n));
    const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
    for (int i = 0; i < rule.n; ++i) {
      SpanCost::Node& node = nodes[static_cast<std::size_t>(i)];
      node.sqrt_weight = std::sqrt(half * rule.w[static_cast<std::size_t>(i)]);
      bspline_basis(d, knots, span, mid + half * rule.x[static_cast<std::size_t>(i)], 2,
                    std::span<double>(node.basis.data(), static_cast<std::size_t>(3 * (d + 1))));
    }
    std::vector<SpanCost::SpanPose> span_poses;
    std::vector<int> cost_blocks;  // global block indices, in parameter order
    for (int j = span - d; j <= span; ++j) {
      const Recipe& r = recipes[static_cast<std::size_t>(j)];
      SpanCost::SpanPose sp{r.fixed, {}};
      for (const Term& t : r.terms) {
        int local = -1;
        for (std::size_t b = 0; b < cost_blocks.size(); ++b)
          if (cost_blocks[b] == t.block) local = static_cast<int>(b);
        if (local < 0) {
          local = static_cast<int>(cost_blocks.size());
          cost_blocks.push_back(t.block);
        }
        sp.terms.push_back({local, &t});
      }
      span_poses.push_back(std::move(sp));
    }
    std::vector<int> sizes;
    std::vector<double*> pointers;
    for (int b : cost_blocks) {
      sizes.push_back(static_cast<int>(blocks[static_cast<std::size_t>(b)].size()));
      pointers.push_back(blocks[static_cast<std::size_t>(b)].data());
    }
    residual_count += 6 * rule.n;
    problem.AddResidualBlock(new SpanCost(&body, d, std::move(nodes), std::move(span_poses), sizes),
                             nullptr, pointers);
  }
  int tangent = 0;
  for (const auto& [block, c] : weight_blocks)
    for (int i = 0; i < 2; ++i) {
      problem.SetParameterLowerBound(blocks[static_cast<std::size_t>(block)].data(), i,
                                     -kMaxWeightChange / c);
      problem.SetParameterUpperBound(blocks[static_cast<std::size_t>(block)].data(), i,
                                     kMaxWeightChange / c);
    }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (interior_block[b]) {
      if (options.unit_control_poses) {
        problem.SetManifold(blocks[b].data(), &manifold);
        tangent += 6;
      } else {
        tangent += 8;
      }
    } else {
      tangent += static_cast<int>(blocks[b].size());
    }
  }

  ceres::Solver::Summary summary;
  if (evaluate_only) {
    double cost = 0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
    summary.initial_cost = summary.final_cost = cost;
    summary.termination_type = std::isfinite(cost) ? ceres::CONVERGENCE : ceres::FAILURE;
  } else {
    ceres::Solver::Options so;
    // The Jacobian is block-banded (a span's residuals see its d + 1 control poses): sparse
    // normal Cholesky beats dense QR from ~100 unknowns on, and matches it below.
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = options.max_iterations;
    so.function_tolerance = options.function_tolerance;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solve(so, &problem, &summary);
  }

  SolveOutput out;
  out.control_poses.reserve(static_cast<std::size_t>(m));
  for (const Recipe& r : recipes) out.control_poses.emplace_back(coefficients_of(r, blocks));
  out.free = initial;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (twist_block[k] >= 0)
      for (int i = 0; i < 6; ++i)
        out.free.twist[k][static_cast<std::size_t>(i)] =
            blocks[static_cast<std::size_t>(twist_block[k])][static_cast<std::size_t>(i)];
    if (left_block[k] >= 0)
      out.free.left[k] = {blocks[static_cast<std::size_t>(left_block[k])][0],
                          blocks[static_cast<std::size_t>(left_block[k])][1]};
    if (right_block[k] >= 0)
      out.free.right[k] = {blocks[static_cast<std::size_t>(right_block[k])][0],
                           blocks[static_cast<std::size_t>(right_block[k])][1]};
  }
  OptimalSolveSummary& s = out.summary;
  s.spans_per_interval = disc.spans;
  s.parameters = tangent;
  s.residuals = residual_count;
  s.iterations = static_cast<int>(summary.iterations.size());
  s.initial_energy = 2 * summary.initial_cost;
  s.final_energy = 2 * summary.final_cost;
  s.converged = summary.termination_type == ceres::CONVERGENCE;
  s.brief_report = summary.BriefReport();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (!std::isfinite(s.final_energy) || summary.termination_type == ceres::FAILURE)
    throw ConstraintError(Kind::singular,
                          "zefran_kumar: the solve broke down (" + s.brief_report + ")");
  return out;
}

void check_options(const OptimalMotionOptions& o) {
  const auto bad = [](const std::string& what) {
    throw ConstraintError(Kind::invalid, "zefran_kumar: " + what);
  };
  if (o.degree < 3 || o.degree > kMaxOptimalDegree)
    bad("the degree must be in [3, " + std::to_string(kMaxOptimalDegree) + "], got " +
        std::to_string(o.degree));
  if (o.spans_per_interval < 1 || o.spans_per_interval > 4096)
    bad("spans_per_interval must be in [1, 4096], got " + std::to_string(o.spans_per_interval));
  if (o.quadrature_nodes < 0 || o.quadrature_nodes > kMaxQuadratureNodes)
    bad("quadrature_nodes must be 0 (degree + 1) or in [1, " + std::to_string(kMaxQuadratureNodes) +
        "]");
  if (o.max_iterations < 1) bad("max_iterations must be at least 1");
  if (o.max_class_solves < 1) bad("max_class_solves must be at least 1");
  if (o.exhaustive_intervals < 1) bad("exhaustive_intervals must be at least 1");
  if (!(o.function_tolerance > 0)) bad("function_tolerance must be positive");
  try {
    o.body.validate();
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
}

/// The rotor parts' dot product (scalar, e12, e13, e23): cos of half the relative rotation angle
/// for unit poses, its sign says whether −b is the nearer lift of b's rotation.
double rotor_dot(const Pose<double>& a, const Pose<double>& b) {
  return a[Pose<double>::kScalar] * b[Pose<double>::kScalar] +
         a[Pose<double>::kE12] * b[Pose<double>::kE12] +
         a[Pose<double>::kE13] * b[Pose<double>::kE13] +
         a[Pose<double>::kE23] * b[Pose<double>::kE23];
}

Pose<double> bivector_part(Pose<double> w) {
  w[Pose<double>::kScalar] = 0;
  w[Pose<double>::kOmega] = 0;
  return w;
}

/// The problem as the solves need it: unit poses (signs as given), parameters, given twists.
struct Prepared {
  std::vector<PoseConstraint> poses;  // normalized, signs as given
  std::vector<double> t;
  std::vector<bool> given;
  std::vector<Pose<double>> given_twist;  // W_k where given, else 0
  /// The all-short lift: Ŝ_0 = S_0, Ŝ_{k+1} = ±S_{k+1} with rotor_dot(Ŝ_k, Ŝ_{k+1}) ≥ 0.
  std::vector<Pose<double>> short_lift;
  int intervals() const { return static_cast<int>(poses.size()) - 1; }
};

Prepared prepare(const MotionProblem& problem) {
  Prepared p;
  p.poses = problem.poses;
  for (std::size_t k = 0; k < p.poses.size(); ++k) {
    PoseConstraint& c = p.poses[k];
    c.pose = c.pose.normalized();
    p.t.push_back(c.t);
    p.given.push_back(c.twist.has_value());
    p.given_twist.push_back(c.twist ? world_twist_of(c, problem.reference_point)
                                    : Pose<double>::zero());
    p.short_lift.push_back(k == 0 || rotor_dot(p.short_lift.back(), c.pose) >= 0 ? c.pose
                                                                                 : -c.pose);
  }
  return p;
}

/// The class of each interval of a lift (one unit pose per constrained pose, signs chosen).
std::vector<TurnClass> classes_of(const Prepared& p, const std::vector<Pose<double>>& anchors) {
  std::vector<TurnClass> out;
  const auto side = [&](std::size_t k) { return rotor_dot(anchors[k], p.short_lift[k]) >= 0; };
  for (std::size_t k = 0; k + 1 < anchors.size(); ++k)
    out.push_back(side(k) == side(k + 1) ? TurnClass::short_way : TurnClass::long_way);
  return out;
}

/// A start of the search (optimal_motion.hpp): its lift through the poses (anchors P_k and the
/// class pattern), a sign-carried grid of its values, and the free twists from its derivative.
struct Start {
  std::string name;
  std::function<Pose<double>(double)> pose;
  std::vector<double> grid_t;
  std::vector<Pose<double>> grid;  // normalized, signs carried
  std::vector<Pose<double>> anchors;
  std::vector<TurnClass> classes;
  FreeParts free;

  /// The start at t with the sign of the lift (that of the nearest grid value).
  Pose<double> lifted(double t) const {
    Pose<double> s = pose(t).normalized();
    auto it = std::lower_bound(grid_t.begin(), grid_t.end(), t);
    std::size_t i = static_cast<std::size_t>(it - grid_t.begin());
    if (i == grid_t.size() || (i > 0 && t - grid_t[i - 1] < grid_t[i] - t)) --i;
    return rotor_dot(s, grid[i]) >= 0 ? s : -s;
  }
};

bool finite_pose(const Pose<double>& s) {
  for (int c = 0; c < 8; ++c)
    if (!std::isfinite(s[c])) return false;
  return s.norm().scalar > 1e-200;
}

/// Carries the sign of a start along its grid (optimal_motion.hpp: samples 60° of rotation apart
/// at most) from P_0 = S_0, and reads off its anchors, classes and free twists. Returns nullopt
/// when the start is not a usable motion through the poses (non-finite, zero norm, missing a pose
/// rotation by more than 60°, or turning too fast for the grid).
std::optional<Start> track(const Prepared& p, std::string name,
                           std::function<Pose<double>(double)> f) {
  Start st;
  st.name = std::move(name);
  st.pose = std::move(f);
  constexpr int kSamples = 32;
  constexpr int kMaxDepth = 12;
  const double cos_half_step = std::cos(std::numbers::pi / 6);  // a 60° rotation between samples
  const auto value = [&](double t) -> std::optional<Pose<double>> {
    const Pose<double> s = st.pose(t);
    if (!finite_pose(s)) return std::nullopt;
    return s.normalized();
  };
  bool ok = true;
  // Appends the lifted samples of (a, b], refining where consecutive samples turn too far.
  std::function<void(double, double, int)> refine = [&](double a, double b, int depth) {
    if (!ok) return;
    const std::optional<Pose<double>> vb = value(b);
    if (!vb) {
      ok = false;
      return;
    }
    const Pose<double>& last = st.grid.back();
    const double dot = rotor_dot(last, *vb);
    if (std::abs(dot) < cos_half_step) {
      if (depth >= kMaxDepth) {
        ok = false;
        return;
      }
      refine(a, 0.5 * (a + b), depth + 1);
      refine(0.5 * (a + b), b, depth + 1);
      return;
    }
    st.grid_t.push_back(b);
    st.grid.push_back(dot >= 0 ? *vb : -*vb);
  };
  const std::size_t n = p.poses.size();
  for (std::size_t k = 0; k < n && ok; ++k) {
    const Pose<double>& sk = p.poses[k].pose;
    if (k == 0) {
      const std::optional<Pose<double>> v0 = value(p.t[0]);
      if (!v0) return std::nullopt;
      st.grid_t.push_back(p.t[0]);
      st.grid.push_back(rotor_dot(*v0, sk) >= 0 ? *v0 : -*v0);
    } else {
      for (int i = 1; i <= kSamples && ok; ++i) {
        const double a =
            p.t[k - 1] + (p.t[k] - p.t[k - 1]) * (static_cast<double>(i - 1) / kSamples);
        const double b = i == kSamples ? p.t[k]
                                       : p.t[k - 1] + (p.t[k] - p.t[k - 1]) *
                                                          (static_cast<double>(i) / kSamples);
        refine(a, b, 0);
      }
    }
    if (!ok) break;
    const double dot = rotor_dot(st.grid.back(), sk);
    if (std::abs(dot) < cos_half_step) return std::nullopt;  // the start misses the pose
    st.anchors.push_back(dot >= 0 ? sk : -sk);
  }
  if (!ok) return std::nullopt;
  st.classes = classes_of(p, st.anchors);
  // The free twists: W_k = P̄_k S′(t_k) by a central difference (one-sided at t_0 and t_N).
  st.free.twist.resize(n);
  st.free.left.assign(n, {0, 0});
  st.free.right.assign(n, {0, 0});
  for (std::size_t k = 0; k < n; ++k) {
    Pose<double> w = p.given_twist[k];
    if (!p.given[k]) {
      const double h = 1e-6 * (p.t.back() - p.t.front());
      const double a = k == 0 ? p.t[k] : p.t[k] - h, b = k + 1 == n ? p.t[k] : p.t[k] + h;
      w = bivector_part(st.anchors[k].reverse() * (st.lifted(b) - st.lifted(a)) / (b - a));
    }
    for (int i = 0; i < 6; ++i) st.free.twist[k][static_cast<std::size_t>(i)] = w[i + 1];
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(w[i + 1])) return std::nullopt;
  }
  return st;
}

/// The Hermite start of a class pattern (optimal_motion.hpp): the rotor Q_k exp(y(t)), y the cubic
/// Hermite in the rotation bivectors from 0 to log(Q̄_k Q_{k+1}) (the rotors of the pattern's
/// signs) with slopes the rotation parts of W_k, W_{k+1}, and the reference point on the cubic
/// Hermite of its positions and velocities. Throws std::domain_error where the pattern turns
/// through 2π (no unique logarithm).
std::function<Pose<double>(double)> hermite_start(const Prepared& p,
                                                  const std::vector<TurnClass>& classes,
                                                  const Vector3<double>& ref) {
  const std::size_t n = p.poses.size();
  std::vector<Pose<double>> anchors{p.poses[0].pose};
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Pose<double>& next = p.poses[k + 1].pose;
    const bool flip = (rotor_dot(anchors[k], next) < 0) != (classes[k] == TurnClass::long_way);
    anchors.push_back(flip ? -next : next);
  }
  const Quaternion<double> zero{0, 0, 0, 0};
  std::vector<Pose<double>> rotor, chord, slope(n);
  std::vector<Vector3<double>> x, v(n);
  for (const Pose<double>& a : anchors) {
    rotor.push_back(Pose<double>::from_quats(a.real_quat(), zero));
    x.push_back(a.transform_point(ref));
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
    chord.push_back(bivector_part(log(rotor[k].reverse() * rotor[k + 1])));
  const auto rotation_part = [&](Pose<double> w) {
    for (const int i : {Pose<double>::kScalar, Pose<double>::kE01, Pose<double>::kE02,
                        Pose<double>::kE03, Pose<double>::kOmega})
      w[i] = 0;
    return w;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (p.given[k]) {
      slope[k] = rotation_part(p.given_twist[k]);
      v[k] = p.poses[k].twist->velocity;
      continue;
    }
    // The Bessel tangent of problem.hpp (the one chord at an end) on the pattern's chords.
    const double left = k > 0 ? p.t[k] - p.t[k - 1] : 0,
                 right = k + 1 < n ? p.t[k + 1] - p.t[k] : 0;
    const Pose<double> cl = k > 0 ? chord[k - 1] / left : Pose<double>::zero();
    const Pose<double> cr = k + 1 < n ? chord[k] / right : Pose<double>::zero();
    const Vector3<double> xl =
        k > 0 ? Vector3<double>((x[k] - x[k - 1]) / left) : Vector3<double>::Zero();
    const Vector3<double> xr =
        k + 1 < n ? Vector3<double>((x[k + 1] - x[k]) / right) : Vector3<double>::Zero();
    if (k == 0) {
      slope[k] = cr;
      v[k] = xr;
    } else if (k + 1 == n) {
      slope[k] = cl;
      v[k] = xl;
    } else {
      slope[k] = (cl * right + cr * left) / (left + right);
      v[k] = (xl * right + xr * left) / (left + right);
    }
  }
  const std::vector<double> t = p.t;
  return [rotor, chord, slope, x, v, t, ref](double u) {
    std::size_t k = 0;
    while (k + 2 < t.size() && u >= t[k + 1]) ++k;
    const double h = t[k + 1] - t[k], s = (u - t[k]) / h;
    const double h00 = 1 + s * s * (2 * s - 3), h10 = s * (s * (s - 2) + 1),
                 h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    const Pose<double> q =
        rotor[k] * exp(slope[k] * (h10 * h) + chord[k] * h01 + slope[k + 1] * (h11 * h));
    const Vector3<double> position =
        h00 * x[k] + (h10 * h) * v[k] + h01 * x[k + 1] + (h11 * h) * v[k + 1];
    return q * Pose<double>::translation(position - q.transform_point(ref));
  };
}

/// The per-interval terms of the bound (optimal_motion.hpp): [short, long] for each interval.
std::vector<std::array<double, 2>> interval_bounds(const Prepared& p, const Body& body) {
  const Eigen::SelfAdjointEigenSolver<Matrix3<double>> eig(body.inertia);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  const double scale = lmin / (lmax * lmax);
  const std::size_t n = p.poses.size();
  std::vector<double> momentum(n);           // |I ω_k| where given
  std::vector<Vector3<double>> c(n), vc(n);  // the centre and its velocity
  for (std::size_t k = 0; k < n; ++k) {
    const Pose<double>& s = p.poses[k].pose;
    c[k] = s.transform_point(body.centre);
    if (p.given[k]) {
      const Pose<double> ds = s * p.given_twist[k];
      momentum[k] = (body.inertia * angular_velocity_body(s, ds)).norm();
      vc[k] = point_velocity(s, ds, body.centre);
    }
  }
  std::vector<std::array<double, 2>> out;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = p.t[k + 1] - p.t[k];
    const Vector3<double> dc = c[k + 1] - c[k];
    double centre = 0;
    if (p.given[k] && p.given[k + 1]) {
      centre = 4 / h * (vc[k].squaredNorm() + vc[k].dot(vc[k + 1]) + vc[k + 1].squaredNorm()) -
               12 / (h * h) * (vc[k] + vc[k + 1]).dot(dc) + 12 / (h * h * h) * dc.squaredNorm();
    } else if (p.given[k] || p.given[k + 1]) {
      const Vector3<double> v = p.given[k] ? vc[k] : vc[k + 1];
      centre = 3 * (dc - v * h).squaredNorm() / (h * h * h);
    }
    centre = body.mass * std::max(0.0, centre);
    const double cos_half =
        std::min(1.0, std::abs(rotor_dot(p.poses[k].pose, p.poses[k + 1].pose)));
    const double theta = 2 * std::acos(cos_half);
    std::array<double, 2> b{};
    for (int cls = 0; cls < 2; ++cls) {
      const double big_lambda = lmin * (cls == 0 ? theta : 2 * std::numbers::pi - theta);
      double rot = 0;
      if (p.given[k] && p.given[k + 1]) {
        const double a = momentum[k], e = momentum[k + 1];
        const double gap = std::max(0.0, big_lambda - 0.5 * (a + e) * h);
        rot = (e - a) * (e - a) / h + 12 * gap * gap / (h * h * h);
      } else if (p.given[k] || p.given[k + 1]) {
        const double a = p.given[k] ? momentum[k] : momentum[k + 1];
        const double gap = std::max(0.0, big_lambda - a * h);
        rot = 3 * gap * gap / (h * h * h);
      }
      b[static_cast<std::size_t>(cls)] = centre + scale * rot;
    }
    out.push_back(b);
  }
  return out;
}

/// The class patterns in increasing order of bound: the subsets of long intervals by increasing
/// sum of their increments δ_k = B_k(long) − B_k(short) ≥ 0 (the k smallest subset sums: a heap
/// whose successors of a subset with largest sorted index i add i + 1 or move i to i + 1, so
/// every subset is generated once).
class PatternQueue {
 public:
  explicit PatternQueue(const std::vector<std::array<double, 2>>& bounds) {
    double base = 0;
    for (const auto& b : bounds) base += b[0];
    for (std::size_t k = 0; k < bounds.size(); ++k) order_.push_back(k);
    std::sort(order_.begin(), order_.end(), [&](std::size_t x, std::size_t y) {
      return bounds[x][1] - bounds[x][0] < bounds[y][1] - bounds[y][0];
    });
    for (std::size_t k : order_) delta_.push_back(std::max(0.0, bounds[k][1] - bounds[k][0]));
    heap_.push({base, -1, {}});
  }
  bool empty() const { return heap_.empty(); }
  double next_bound() const { return heap_.top().sum; }
  /// The next pattern (one class per interval) and its bound.
  std::pair<std::vector<TurnClass>, double> pop() {
    const Entry e = heap_.top();
    heap_.pop();
    const int m = static_cast<int>(delta_.size());
    if (e.last + 1 < m) {
      const auto next = static_cast<std::size_t>(e.last + 1);
      Entry add{e.sum + delta_[next], e.last + 1, e.members};
      add.members.push_back(next);
      heap_.push(add);
      if (e.last >= 0) {
        Entry move{e.sum - delta_[static_cast<std::size_t>(e.last)] + delta_[next], e.last + 1,
                   e.members};
        move.members.back() = next;
        heap_.push(move);
      }
    }
    std::vector<TurnClass> classes(delta_.size(), TurnClass::short_way);
    for (std::size_t i : e.members) classes[order_[i]] = TurnClass::long_way;
    return {classes, e.sum};
  }

 private:
  struct Entry {
    double sum;
    int last;  // the largest sorted index in members, −1 for none
    std::vector<std::size_t> members;
    bool operator<(const Entry& o) const { return sum > o.sum; }  // a min-heap
  };
  std::vector<std::size_t> order_;
  std::vector<double> delta_;
  std::priority_queue<Entry> heap_;
};

/// A start projected on the spline space: its free control poses at the Greville abscissae.
std::vector<Pose<double>> sampled_start(const Discretisation& disc, const Start& s) {
  std::vector<Pose<double>> out;
  for (int j = 0; j < disc.control_poses(); ++j) out.push_back(s.lifted(disc.greville(j)));
  return out;
}

/// The poses of the problem with the signs of a lift.
std::vector<PoseConstraint> with_anchors(const Prepared& p,
                                         const std::vector<Pose<double>>& anchors) {
  std::vector<PoseConstraint> out = p.poses;
  for (std::size_t k = 0; k < out.size(); ++k) out[k].pose = anchors[k];
  return out;
}

}  // namespace

std::string turn_classes_text(const std::vector<TurnClass>& classes) {
  std::string out;
  for (const TurnClass c : classes) {
    if (!out.empty()) out += ';';
    out += c == TurnClass::short_way ? "short" : "long";
  }
  return out;
}

double class_energy_bound(const MotionProblem& problem, const Body& body,
                          const std::vector<TurnClass>& classes) {
  validate_constraints(problem.poses);
  if (classes.size() + 1 != problem.poses.size())
    throw ConstraintError(Kind::invalid, "class_energy_bound: one class per interval is needed");
  const Prepared p = prepare(problem);
  const auto bounds = interval_bounds(p, body);
  double sum = 0;
  for (std::size_t k = 0; k < classes.size(); ++k)
    sum += bounds[k][classes[k] == TurnClass::long_way ? 1 : 0];
  return sum;
}

namespace {

/// The screening solves of the search (optimal_motion.hpp): at most this many iterations, to this
/// relative cost decrease; the patterns within kScreenMargin of the least screened energy are
/// then solved to options.function_tolerance.
constexpr int kScreenIterations = 10;
constexpr double kScreenTolerance = 1e-6;
constexpr double kScreenMargin = 0.1;

/// The search over one segment of the problem (poses k0 … k1, no given twist strictly inside).
struct SegmentResult {
  SolveOutput out;
  double energy = 0;  // checked_energy of out
  Start start;
  double bound = 0;
  int solves = 0;
  double excluded = 0;
  bool complete = true;
};

/// The energy of a solve's spline by metrics.hpp on a finer rule than the solver's (2 panels of
/// 2(d + 1) nodes per span): the key by which starts and patterns are compared, so that a curve
/// that rushes between the solver's nodes is not taken for a better one.
double checked_energy(const Discretisation& disc, const SolveOutput& out, const Body& body) {
  const BSplineMotion<double> m(out.control_poses, disc.knots, disc.degree);
  const double e = covariant_acceleration_energy(
      m, body, Quadrature{2, std::min(2 * (disc.degree + 1), kMaxQuadratureNodes)});
  return std::isfinite(e) ? std::max(e, out.summary.final_energy)
                          : std::numeric_limits<double>::infinity();
}

/// The search of optimal_motion.hpp over the class patterns of `sub` (a segment), or over the one
/// pattern `only`.
SegmentResult search_segment(const MotionProblem& sub, const std::vector<InitialMotion>& starts,
                             const BodyData& body, const OptimalMotionOptions& options,
                             const std::vector<TurnClass>* only = nullptr) {
  const Prepared p = prepare(sub);
  const Discretisation coarse(options.degree, options.spans_per_interval, p.t);
  OptimalMotionOptions screen = options;
  screen.function_tolerance = std::max(options.function_tolerance, kScreenTolerance);
  screen.max_iterations = std::min(options.max_iterations, kScreenIterations);
  const double inf = std::numeric_limits<double>::infinity();

  // The starts given, tracked on this segment; the energy of each in the spline space.
  struct Candidate {
    Start start;
    double energy;
  };
  std::deque<Candidate> candidates;  // a deque: references stay valid as starts are added
  double best_energy = inf;
  const auto add = [&](const std::string& name,
                       const std::function<Pose<double>(double)>& f) -> const Candidate* {
    std::optional<Start> s;
    try {
      s = track(p, name, f);
    } catch (const std::exception&) {  // a start that cannot be evaluated is no start
    }
    if (!s) return nullptr;
    double e = inf;
    try {
      e = checked_energy(coarse,
                         solve(coarse, with_anchors(p, s->anchors), p.given, p.given_twist,
                               sampled_start(coarse, *s), s->free, body, options, true),
                         options.body);
    } catch (const ConstraintError&) {
    }
    if (!std::isfinite(e)) return nullptr;
    best_energy = std::min(best_energy, e);
    candidates.push_back({std::move(*s), e});
    return &candidates.back();
  };
  for (const InitialMotion& m : starts)
    if (m.pose) add(m.name, m.pose);
  const std::size_t given_candidates = candidates.size();

  // The patterns by increasing bound; per pattern, a screening solve from its start of least
  // energy.
  struct Screened {
    SolveOutput out;
    const Candidate* from;
    double energy, bound;
  };
  std::vector<Screened> screened;
  const std::vector<std::array<double, 2>> bounds = interval_bounds(p, options.body);
  PatternQueue queue(bounds);
  SegmentResult r;
  double popped = 0;
  while (only ? popped == 0 : !queue.empty()) {
    if (!only && queue.next_bound() > best_energy * (1 + 1e-8)) break;
    if (r.solves >= options.max_class_solves) {
      r.complete = false;
      break;
    }
    std::vector<TurnClass> classes;
    double bound = 0;
    if (only) {
      classes = *only;
      for (std::size_t k = 0; k < classes.size(); ++k)
        bound += bounds[k][classes[k] == TurnClass::long_way ? 1 : 0];
    } else {
      std::tie(classes, bound) = queue.pop();
    }
    popped += 1;
    const Candidate* pick = nullptr;
    for (std::size_t i = 0; i < given_candidates; ++i)
      if (candidates[i].start.classes == classes && (!pick || candidates[i].energy < pick->energy))
        pick = &candidates[i];
    try {
      const Candidate* h = add("hermite", hermite_start(p, classes, sub.reference_point));
      if (h && h->start.classes == classes && (!pick || h->energy < pick->energy)) pick = h;
    } catch (const std::domain_error&) {  // a turn through 2π: only the given starts
    }
    if (!pick) continue;
    const Start& s = pick->start;
    SolveOutput out = solve(coarse, with_anchors(p, s.anchors), p.given, p.given_twist,
                            sampled_start(coarse, s), s.free, body, screen);
    ++r.solves;
    const double e = checked_energy(coarse, out, options.body);
    best_energy = std::min(best_energy, e);
    screened.push_back({std::move(out), pick, e, bound});
  }
  if (screened.empty())
    throw ConstraintError(Kind::singular,
                          "zefran_kumar: no start motion in any homotopy class (every start turns "
                          "through 2π or cannot be evaluated)");
  r.excluded = r.complete && !only ? std::ldexp(1.0, p.intervals()) - popped : 0;
  r.complete = r.complete && !only;
  // The patterns within the margin of the least screened energy, solved to the tolerance asked.
  double least = inf;
  for (const Screened& c : screened) least = std::min(least, c.energy);
  double best = inf;
  for (const Screened& c : screened) {
    if (!(c.energy <= least * (1 + kScreenMargin))) continue;
    SolveOutput out = solve(coarse, with_anchors(p, c.from->start.anchors), p.given, p.given_twist,
                            c.out.control_poses, c.out.free, body, options);
    const double e = checked_energy(coarse, out, options.body);
    if (e < best) {
      best = e;
      r.energy = e;
      r.out = std::move(out);
      r.start = c.from->start;
      r.bound = c.bound;
    }
  }
  if (!std::isfinite(best))
    throw ConstraintError(Kind::singular,
                          "zefran_kumar: the solve broke down (a non-finite energy)");
  return r;
}

/// A segment of more than options.exhaustive_intervals intervals (file comment of
/// optimal_motion.hpp): the all-short pattern solved; each interval searched on its own, with the
/// twists of that solution at its ends and relaxed; the patterns of these choices solved where
/// they differ; the least kept.
SegmentResult search_chain(const MotionProblem& sub, const std::vector<InitialMotion>& starts,
                           const BodyData& body, const OptimalMotionOptions& options) {
  const std::size_t m = sub.poses.size() - 1;
  if (m <= static_cast<std::size_t>(options.exhaustive_intervals))
    return search_segment(sub, starts, body, options);
  std::vector<TurnClass> pattern(m, TurnClass::short_way);
  SegmentResult first = search_segment(sub, starts, body, options, &pattern);
  // Each interval's choice, twice: with the first solution's twists at its ends as if given, and
  // relaxed (its ends' twists as the problem gives them: an interior end free).
  std::vector<TurnClass> fixed = first.start.classes, relaxed = first.start.classes;
  int solves = first.solves;
  double excluded = 0;
  for (std::size_t k = 0; k < m; ++k) {
    MotionProblem one, loose;
    one.reference_point = loose.reference_point = sub.reference_point;
    for (std::size_t j = k; j <= k + 1; ++j) {
      PoseConstraint c = sub.poses[j];
      loose.poses.push_back(c);
      if (!c.twist) {
        Pose<double> w = Pose<double>::zero();
        for (int i = 0; i < 6; ++i) w[i + 1] = first.out.free.twist[j][static_cast<std::size_t>(i)];
        c.twist = twist_of(first.start.anchors[j], w, sub.reference_point);
      }
      one.poses.push_back(c);
    }
    const SegmentResult r = search_segment(one, {}, body, options);
    solves += r.solves;
    excluded += r.excluded;
    fixed[k] = r.start.classes[0];
    if (sub.poses[k].twist && sub.poses[k + 1].twist) {
      relaxed[k] = fixed[k];
      continue;
    }
    const SegmentResult q = search_segment(loose, {}, body, options);
    solves += q.solves;
    excluded += q.excluded;
    relaxed[k] = q.start.classes[0];
  }
  SegmentResult best = std::move(first);
  for (const std::vector<TurnClass>* chosen : {&fixed, &relaxed}) {
    if (*chosen == pattern || (chosen == &relaxed && relaxed == fixed)) continue;
    SegmentResult other = search_segment(sub, starts, body, options, chosen);
    solves += other.solves;
    if (other.energy < best.energy) best = std::move(other);
  }
  best.solves = solves;
  best.excluded = excluded;
  best.complete = false;
  return best;
}

}  // namespace

OptimalMotionResult zefran_kumar(const MotionProblem& problem,
                                 const OptimalMotionOptions& options) {
  validate_constraints(problem.poses);
  check_options(options);
  const Prepared p = prepare(problem);
  const BodyData body = body_data(options.body);
  const Discretisation coarse(options.degree, options.spans_per_interval, p.t);

  std::vector<InitialMotion> starts = options.initial_motions;
  try {
    auto screw = std::make_shared<PiecewiseMotion<SlerpMotion<double>>>(screw_bezier(problem));
    starts.push_back({"screw_bezier", [screw](double t) { return screw->evaluate(t); }});
  } catch (const std::exception&) {  // |Ω| beyond the cubic's reach: the Lie–Hermite starts remain
  }

  // The segments between the poses with a given twist: the energy is a sum over them and no
  // unknown is shared between two of them, so each is searched on its own (file comment).
  const std::size_t n = p.poses.size();
  std::vector<Pose<double>> controls, anchors;
  FreeParts free;
  free.twist.resize(n);
  free.left.assign(n, {0, 0});
  free.right.assign(n, {0, 0});
  OptimalSolveSummary total;
  total.converged = true;
  std::vector<TurnClass> classes;
  std::string start;
  int solves = 0;
  double excluded = 0, bound = 0;
  bool complete = true;
  for (std::size_t k0 = 0; k0 + 1 < n;) {
    std::size_t k1 = k0 + 1;
    while (k1 + 1 < n && !p.given[k1]) ++k1;
    MotionProblem sub;
    sub.reference_point = problem.reference_point;
    sub.poses.assign(problem.poses.begin() + static_cast<std::ptrdiff_t>(k0),
                     problem.poses.begin() + static_cast<std::ptrdiff_t>(k1 + 1));
    const SegmentResult r = search_chain(sub, starts, body, options);
    // The segment's lift joined to the last one's (a whole segment negated is the same motion).
    const double sign =
        anchors.empty() || rotor_dot(anchors.back(), r.start.anchors.front()) >= 0 ? 1.0 : -1.0;
    for (std::size_t j = anchors.empty() ? 0 : 1; j < r.start.anchors.size(); ++j)
      anchors.push_back(r.start.anchors[j] * sign);
    for (std::size_t j = controls.empty() ? 0 : 1; j < r.out.control_poses.size(); ++j)
      controls.push_back(r.out.control_poses[j] * sign);
    for (std::size_t j = 0; j <= k1 - k0; ++j) {
      if (!p.given[k0 + j]) free.twist[k0 + j] = r.out.free.twist[j];
      if (j > 0) free.left[k0 + j] = r.out.free.left[j];
      if (j < k1 - k0) free.right[k0 + j] = r.out.free.right[j];
    }
    classes.insert(classes.end(), r.start.classes.begin(), r.start.classes.end());
    if (start.empty() || start == r.start.name) {
      start = r.start.name;
    } else if (start.find(r.start.name) == std::string::npos) {
      start += "+" + r.start.name;
    }
    const OptimalSolveSummary& s = r.out.summary;
    total.parameters += s.parameters;
    total.residuals += s.residuals;
    total.iterations += s.iterations;
    total.initial_energy += s.initial_energy;
    total.final_energy += s.final_energy;
    total.converged = total.converged && s.converged;
    total.seconds += s.seconds;
    if (!total.brief_report.empty()) total.brief_report += " | ";
    total.brief_report += s.brief_report;
    solves += r.solves;
    excluded += r.excluded;
    bound += r.bound;
    complete = complete && r.complete;
    k0 = k1;
  }
  total.spans_per_interval = options.spans_per_interval;
  const SolveOutput first{controls, free, total};
  const std::vector<PoseConstraint> poses = with_anchors(p, anchors);
  OptimalMotionResult out(BSplineMotion<double>(first.control_poses, coarse.knots, options.degree));
  out.energy = first.summary.final_energy;
  out.solve = first.summary;
  out.classes = classes;
  out.start = start;
  out.class_solves = solves;
  out.search_complete = complete;
  out.classes_excluded = excluded;
  out.class_bound = bound;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.energy_half_step = nan;
  out.discretisation_error = nan;
  if (options.half_step) {
    const Discretisation fine(options.degree, 2 * options.spans_per_interval, p.t);
    // The K solution with a knot in the middle of every span is the same motion in the 2K space,
    // with the same W, a and b (inserting u = ½(u_j + u_{j+1}) next to a clamped end puts the new
    // neighbour halfway to the old one: P (1 + (c/2)(W + a + bω))), so the refined solve starts at
    // E_K.
    BSplineMotion<double> refined = out.motion;
    const std::vector<double>& knots = coarse.knots;
    for (std::size_t j = 0; j + 1 < knots.size(); ++j)
      if (knots[j] < knots[j + 1]) refined = refined.insert_knot(0.5 * (knots[j] + knots[j + 1]));
    const SolveOutput second = solve(fine, poses, p.given, p.given_twist, refined.control_poses(),
                                     first.free, body, options);
    out.energy_half_step = second.summary.final_energy;
    out.discretisation_error = std::abs(out.energy - out.energy_half_step);
    out.solve_half_step = second.summary;
  }

  std::vector<PoseTarget> targets;
  for (const PoseConstraint& c : problem.poses) {
    PoseTarget target{c.t, c.pose, std::nullopt, std::nullopt};
    if (c.twist) {
      target.velocity = c.twist->velocity;
      target.angular_velocity = c.twist->angular_velocity;
    }
    targets.push_back(target);
  }
  const ConstraintResiduals<double> r = constraint_residuals(
      out.motion, std::span<const PoseTarget>(targets), problem.reference_point);
  out.residual_position = r.position;
  out.residual_rotation = r.rotation;
  out.residual_velocity = r.velocity;
  out.residual_angular_velocity = r.angular_velocity;
  return out;
}

}  // namespace g4motion::fitting
