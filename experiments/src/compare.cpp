// The comparison's metrics (compare.hpp): one row per method, the problems over threads.
#include "g4motion/experiments/compare.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/path_metrics.hpp"

namespace g4motion::experiments {

// ---- metrics ----------------------------------------------------------------------------------

Pose<double> world_frame_change() {
  return Pose<double>::from_position_axis_angle(Vector3<double>(0.5, -1.0, 2.0),
                                                Vector3<double>(1, 2, 3).normalized(), 0.9);
}

Pose<double> body_frame_change() {
  return Pose<double>::from_position_axis_angle(Vector3<double>(-0.3, 0.2, 0.7),
                                                Vector3<double>(-2, 1, 0.5).normalized(), 1.3);
}

bool ProblemResult::any_succeeded() const {
  return std::any_of(rows.begin(), rows.end(), [](const MethodRow& r) { return r.ok; });
}

namespace {

using Clock = std::chrono::steady_clock;

double microseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

}  // namespace

namespace {

// invariance_defect's formula for a motion rebuilt from the changed problem, up to the sign of the
// pose: S and −S are the same rigid transform, and a rebuilt motion (unlike one whose control poses
// are mapped) may choose either (a projected method orients S(t) by a reference it rebuilds too).
double rebuilt_defect(const AnyMotion& m, const AnyMotion& changed, const Pose<double>& g,
                      Frame frame, int samples) {
  double worst = 0;
  for (int i = 0; i <= samples; ++i) {
    const double t = m.t0() + (m.t1() - m.t0()) * (static_cast<double>(i) / samples);
    const Pose<double> s = m.evaluate(t);
    const Pose<double> expected = frame == Frame::kWorld ? s * g : g * s;
    const Pose<double> got = changed.evaluate(t);
    double same = 0, opposite = 0;
    for (int k = 0; k < 8; ++k) {
      same = std::max(same, std::abs(got[k] - expected[k]));
      opposite = std::max(opposite, std::abs(got[k] + expected[k]));
    }
    worst = std::max(worst, std::min(same, opposite));
  }
  return worst;
}

std::vector<PoseTarget> targets_of(const fitting::MotionProblem& p) {
  std::vector<PoseTarget> out;
  for (const fitting::PoseConstraint& c : p.poses) {
    PoseTarget t{c.t, c.pose, std::nullopt, std::nullopt};
    if (c.twist) {
      t.velocity = c.twist->velocity;
      t.angular_velocity = c.twist->angular_velocity;
    }
    out.push_back(t);
  }
  return out;
}

bool meets(const MethodRow& row, const fitting::MotionProblem& p) {
  double pos = 0, vel = 0, ang = 0;
  for (const fitting::PoseConstraint& c : p.poses) {
    pos = std::max(pos, c.pose.transform_point(p.reference_point).norm());
    if (c.twist) {
      vel = std::max(vel, c.twist->velocity.norm());
      ang = std::max(ang, c.twist->angular_velocity.norm());
    }
  }
  const double tol = kConstraintTolerance;
  return row.residual_position <= tol * (1 + pos) && row.residual_rotation <= tol &&
         row.residual_velocity <= tol * (1 + vel) && row.residual_angular_velocity <= tol * (1 + ang);
}

void fail(MethodRow& row, const std::string& reason) {
  const MethodRow blank;
  const std::string problem = row.problem, method = row.method;
  row = blank;
  row.problem = problem;
  row.method = method;
  row.ok = false;
  row.reason = reason;
}

MethodProfile profile_of(const std::string& method, const AnyMotion& m,
                         const Vector3<double>& ref, int samples) {
  MethodProfile p{method, sampled_paths(m, ref, m.t0(), m.t1(), samples), {}, {}};
  for (const double t : p.paths.t) {
    const PoseDerivatives<double> d = m.evaluate_with_derivatives(t);
    p.speed.push_back(point_velocity(d.pose, d.first, ref).norm());
    p.angular_speed.push_back(angular_velocity_world(d.pose, d.first).norm());
  }
  return p;
}

// What the rows of one problem say against the reference optimum's row (when it was run and
// succeeded): first its invariant (compare.hpp) — no other row that meets the constraints is
// below it beyond its discretisation error and the quadrature's allowance, else the optimum's row
// fails with the reason — then the energy ratios.
void relate_to_optimum(ProblemResult& result) {
  const Method* optimum = method_with(MethodRole::reference_optimum);
  if (!optimum) return;
  const auto z = std::find_if(result.rows.begin(), result.rows.end(), [&](const MethodRow& r) {
    return r.method == optimum->name && r.ok;
  });
  if (z == result.rows.end()) return;
  const double allowance = z->energy_error.value_or(0.0) + kOptimumEnergyTolerance * z->energy_acc;
  for (const MethodRow& r : result.rows)
    if (&r != &*z && r.ok && r.meets_constraints && r.energy_acc < z->energy_acc - allowance) {
      fail(*z, fmt::format(
                   "the optimum is above {} beyond its error: energy {:.10g} > {:.10g} + {:.3g} "
                   "(energy_error + {:g} relative for the quadrature)",
                   r.method, z->energy_acc, r.energy_acc, allowance, kOptimumEnergyTolerance));
      return;
    }
  if (z->energy_acc > 0)
    for (MethodRow& r : result.rows)
      if (r.ok) r.energy_ratio = r.energy_acc / z->energy_acc;
}

}  // namespace

double evaluation_ns(const AnyMotion& m, int samples) {
  std::vector<double> ts(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i)
    ts[static_cast<std::size_t>(i)] =
        m.t0() + (m.t1() - m.t0()) * (static_cast<double>(i) / (samples - 1));
  std::vector<Pose<double>> out(ts.size());
  const auto start = Clock::now();
  m.evaluate(ts, out);
  const auto stop = Clock::now();
  double sink = 0;
  for (const Pose<double>& s : out) sink += s.scalar();
  volatile double keep = sink;
  (void)keep;
  return std::chrono::duration<double, std::nano>(stop - start).count() / samples;
}

ProblemResult compare_problem(const CompareProblem& problem, const std::vector<std::string>& methods,
                              const CompareOptions& options) {
  std::vector<const Method*> entries;
  for (const std::string& name : methods) entries.push_back(&find_method(name));
  ProblemResult result;
  result.problem = problem.name;
  const Vector3<double>& ref = problem.problem.reference_point;
  const std::vector<PoseTarget> targets = targets_of(problem.problem);

  // The path that path_deviation measures against.
  std::optional<AnyMotion> reference;
  if (const Method* path_reference = method_with(MethodRole::path_reference)) try {
      reference = path_reference->construct(problem).motion;
    } catch (const std::exception&) {
    }

  const Pose<double> gw = world_frame_change(), gb = body_frame_change();
  for (const Method* entry : entries) {
    MethodRow row;
    row.problem = problem.name;
    row.method = entry->name;
    try {
      const Clock::time_point start = Clock::now();
      MethodOutput built = entry->construct(problem);
      row.construct_us = microseconds_since(start);
      const AnyMotion& m = built.motion;
      row.energy_error = built.energy_error;
      row.homotopy_classes = built.homotopy_classes;

      const ConstraintResiduals<double> res = constraint_residuals(m, targets, ref);
      row.residual_position = res.position;
      row.residual_rotation = res.rotation;
      row.residual_velocity = res.velocity;
      row.residual_angular_velocity = res.angular_velocity;
      const Energies<double> e = energies(m, problem.body, options.quadrature);
      row.energy_acc = e.covariant_acceleration;
      row.energy_swept = e.swept;
      row.max_speed = max_speed(m, ref, options.extremum_samples).value;
      row.max_angular_speed = max_angular_speed(m, options.extremum_samples).value;
      row.path_length = path_length(m, ref, m.t0(), m.t1(), options.path_samples);
      if (reference)
        row.path_deviation =
            max_path_deviation(m, *reference, ref, m.t0(), m.t1(), options.path_samples);
      const auto d = entry->has(MethodRole::rebuild_for_frame_changes)
                         ? std::nullopt
                         : m.control_pose_frame_defects(gw, gb, options.frame_samples);
      if (d) {
        row.world_frame_defect = d->world;
        row.body_frame_defect = d->body;
      } else {
        const MethodOutput w = entry->construct(changed_problem(problem, gw, Frame::kWorld));
        const MethodOutput b = entry->construct(changed_problem(problem, gb, Frame::kBody));
        row.world_frame_defect = rebuilt_defect(m, w.motion, gw, Frame::kWorld, options.frame_samples);
        row.body_frame_defect = rebuilt_defect(m, b.motion, gb, Frame::kBody, options.frame_samples);
      }
      row.eval_ns = evaluation_ns(m, options.timing_samples);
      row.ok = true;
      for (const double v : {row.residual_position, row.residual_rotation, row.residual_velocity,
                             row.residual_angular_velocity, row.energy_acc, row.energy_swept,
                             row.max_speed, row.max_angular_speed, row.path_length,
                             row.world_frame_defect, row.body_frame_defect,
                             row.path_deviation.value_or(0.0), row.energy_error.value_or(0.0)})
        if (!std::isfinite(v)) {
          fail(row, "a metric is not finite: the motion is degenerate (weight near 0) or overflows");
          break;
        }
      if (row.ok) {
        row.meets_constraints = meets(row, problem.problem);
        if (options.profiles)
          result.profiles.push_back(profile_of(entry->name, m, ref, options.profile_samples));
      }
    } catch (const std::exception& ex) {
      fail(row, ex.what());
    }
    result.rows.push_back(std::move(row));
  }
  relate_to_optimum(result);
  return result;
}

std::vector<ProblemResult> compare_problems(
    const std::vector<CompareProblem>& problems, const std::vector<std::string>& methods,
    const CompareOptions& options, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress,
    const std::function<void(const ProblemResult&)>& completed) {
  for (const std::string& name : methods) (void)find_method(name);
  std::vector<ProblemResult> results(problems.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= problems.size()) return;
      bool ok = true;
      try {
        results[i] = compare_problem(problems[i], methods, options);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        ok = false;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      try {
        if (ok && !error && completed) completed(results[i]);
      } catch (...) {
        if (!error) error = std::current_exception();
      }
      ++done;
      if (progress) progress(done, problems.size());
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(problems.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace g4motion::experiments
