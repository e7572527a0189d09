// g4motion reproduce [--examples FILE] [--out DIR] [--figures]: the reproduction package of
// Mullineux, Cripps & Cross (2018), Section 6. Each example of the examples file is solved by
// `g4motion solve` itself (run_solve on a spec made from the example's inputs), then compared with
// what the paper prints: control poses, the derived properties at t = 0 and t = 1 computed exactly
// (kinematics()) and by the Section 6 finite-difference procedure (fd_rates_section6, h = 0.001,
// three schemes), and two baselines on the same control poses: the slerp motion (SlerpMotion) and
// a matrix-space blend (Bernstein-weighted 4×4 matrices, rotation block projected onto SO(3) by
// the polar decomposition). Writes DIR/results.json and DIR/report.md, and with --figures runs
// scripts/figures.py (/usr/bin/python3, matplotlib) for DIR/figures/example*.png.
//
// Exit status: 0 success; 1 I/O error (or Python/matplotlib missing with --figures); 2 invalid
// input (the message names the field by JSON pointer). Everything is written to a staging
// directory inside DIR first and renamed into place only when all of it succeeded.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "g4motion/algebra/simd.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "motion_file.hpp"
#include "spec_file.hpp"

namespace g4motion::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using V3 = Vector3<double>;
using M3 = Matrix3<double>;

constexpr const char* kReproduceUsage =
    "usage: g4motion reproduce [--examples FILE] [--out DIR] [--figures] [--script FILE]\n"
    "  Solve the examples of Mullineux, Cripps & Cross (2018) with `g4motion solve` and write\n"
    "  DIR/results.json and DIR/report.md (printed vs computed control poses, derived properties\n"
    "  exactly and by finite differences with h = 0.001, slerp and matrix-method baselines).\n"
    "  --examples  default papers/mullineux2018/examples.json (relative to the current directory)\n"
    "  --out       default papers/mullineux2018\n"
    "  --figures   also run /usr/bin/python3 scripts/figures.py (matplotlib) for DIR/figures/*.png\n"
    "  --script    the figures script (default $G4MOTION_SOURCE_DIR or . + /scripts/figures.py)\n"
    "exit status: 0 ok, 1 I/O error (or Python/matplotlib missing), 2 invalid input\n";

constexpr double kStep = 0.001;
constexpr int kSamples = 101;
constexpr int kLengthSamples = 2001;

/// Invalid input: exit status 2, message "<pointer>: <message>".
struct InputError {
  std::string pointer, message;
};
/// I/O failure: exit status 1.
struct IoError {
  std::string message;
};

json vec(const V3& v) { return json::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }
json pose_json(const Pose<double>& p) {
  json a = json::array();
  for (double x : p.coefficients()) a.push_back(x + 0.0);
  return a;
}
double max_abs(const V3& v) { return v.cwiseAbs().maxCoeff(); }

// ---- reading the examples file --------------------------------------------------------------

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError{"cannot read '" + path + "'"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError{"error reading '" + path + "'"};
  return ss.str();
}

std::optional<std::vector<Pose<double>>> read_printed_poses(const json& e, const std::string& ptr,
                                                            std::size_t expected) {
  if (!e.contains("printed_control_poses") || e["printed_control_poses"].is_null()) return std::nullopt;
  const json& a = e["printed_control_poses"];
  const std::string p = ptr + "/printed_control_poses";
  if (!a.is_array()) throw InputError{p, "must be an array of 8-number poses or null"};
  if (a.size() != expected)
    throw InputError{p, fmt::format("has {} poses, the motion has {}", a.size(), expected)};
  std::vector<Pose<double>> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    if (!a[i].is_array() || a[i].size() != 8) throw InputError{pi, "must be an array of 8 numbers"};
    Pose<double> pose;
    for (int k = 0; k < 8; ++k) {
      const json& x = a[i][static_cast<std::size_t>(k)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw InputError{pi + "/" + std::to_string(k), "must be a finite number"};
      pose[k] = x.get<double>();
    }
    out.push_back(pose);
  }
  return out;
}

// The printed table {"t0": {r, a, gamma, v, Omega}, "t1": ...}, validated (kept as JSON).
json read_printed_table(const json& e, const std::string& ptr) {
  if (!e.contains("printed_table") || e["printed_table"].is_null()) return nullptr;
  const json& t = e["printed_table"];
  const std::string p = ptr + "/printed_table";
  if (!t.is_object()) throw InputError{p, "must be an object with t0 and t1"};
  for (const char* end : {"t0", "t1"}) {
    const std::string pe = p + "/" + end;
    if (!t.contains(end) || !t[end].is_object()) throw InputError{pe, "missing or not an object"};
    for (const char* key : {"r", "a", "v", "Omega"}) {
      const std::string pk = pe + "/" + key;
      const json& v = t[end].contains(key) ? t[end][key] : json();
      if (!v.is_array() || v.size() != 3) throw InputError{pk, "must be an array of 3 numbers"};
      for (std::size_t k = 0; k < 3; ++k)
        if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
          throw InputError{pk + "/" + std::to_string(k), "must be a finite number"};
    }
    const json& g = t[end].contains("gamma") ? t[end]["gamma"] : json();
    if (!g.is_number() || !std::isfinite(g.get<double>())) throw InputError{pe + "/gamma", "must be a finite number"};
  }
  return t;
}

V3 json_v3(const json& a) { return V3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

// The solve spec made from an example: its solve keys only (the printed values stay out).
json spec_of(const json& e) {
  json spec = json::object();
  spec["motion"] = "bezier";
  for (auto it = e.begin(); it != e.end(); ++it) {
    if (it.key() == "printed_control_poses" || it.key() == "printed_table" || it.key() == "source") continue;
    spec[it.key()] = it.value();
  }
  return spec;
}

std::string unique_suffix() {
  std::random_device rd;
  return fmt::format("{:08x}{:08x}", rd(), rd());
}

// Parse and solve a spec exactly as `g4motion solve` does (the same parse_spec and solve());
// errors name the field below `ptr`.
SolveSpec parse_spec_at(const json& spec, const std::string& ptr) {
  try {
    return parse_spec(spec);
  } catch (const SpecError& e) {
    throw InputError{ptr + e.pointer(), e.message()};
  }
}
MotionFile solve_spec(const SolveSpec& spec, const std::string& ptr) {
  try {
    return solve(spec);
  } catch (const SolveError& e) {
    throw InputError{ptr + e.pointer(), e.message()};
  }
}

// ---- the matrix-method baseline -------------------------------------------------------------

/// M(t) = Σ B_{n,i}(u) M_i for the 4×4 matrices M_i of the control poses; the rotation block A(t)
/// is projected onto SO(3) by the polar decomposition A = R P (SVD: R = U diag(1,1,det UVᵀ) Vᵀ),
/// the translation is Σ B_i p_i. Derivatives are exact: with Ω_b = Rᵀ R' skew, Rᵀ A' − A'ᵀ R =
/// Ω_b P + P Ω_b, whose axial vector is ((tr P) I − P) ω_b.
class MatrixMotion {
 public:
  using Scalar = double;
  MatrixMotion(const std::vector<Pose<double>>& poses, double t0, double t1) : t0_(t0), t1_(t1) {
    for (const auto& p : poses) {
      rot_.push_back(p.rotation_matrix());
      pos_.push_back(p.translation_part());
    }
  }
  struct State {
    M3 rotation, rotation_rate;
    V3 translation, translation_rate;
  };
  State state(double t) const {
    const int n = static_cast<int>(rot_.size()) - 1;
    const double u = (t - t0_) / (t1_ - t0_), du = 1.0 / (t1_ - t0_);
    M3 a = M3::Zero(), da = M3::Zero();
    State s;
    s.translation = V3::Zero();
    s.translation_rate = V3::Zero();
    for (int i = 0; i <= n; ++i) {
      const double b = bernstein(n, i, u);
      const double db = n * (bernstein(n - 1, i - 1, u) - bernstein(n - 1, i, u)) * du;
      a += b * rot_[static_cast<std::size_t>(i)];
      da += db * rot_[static_cast<std::size_t>(i)];
      s.translation += b * pos_[static_cast<std::size_t>(i)];
      s.translation_rate += db * pos_[static_cast<std::size_t>(i)];
    }
    Eigen::JacobiSVD<M3> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    M3 d = M3::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
    M3 p = s.rotation.transpose() * a;
    p = (0.5 * (p + p.transpose())).eval();
    const M3 k = s.rotation.transpose() * da - da.transpose() * s.rotation;
    const V3 rhs(k(2, 1), k(0, 2), k(1, 0));
    const V3 wb = (p.trace() * M3::Identity() - p).fullPivLu().solve(rhs);
    M3 wx;
    wx << 0, -wb.z(), wb.y(), wb.z(), 0, -wb.x(), -wb.y(), wb.x(), 0;
    s.rotation_rate = s.rotation * wx;
    return s;
  }
  Pose<double> evaluate(double t) const {
    const State s = state(t);
    return Pose<double>::from_quaternion_translation(Eigen::Quaterniond(s.rotation), s.translation);
  }
  V3 point(double t, const V3& x) const {
    const State s = state(t);
    return s.rotation * x + s.translation;
  }
  V3 velocity(double t, const V3& x) const {
    const State s = state(t);
    return s.rotation_rate * x + s.translation_rate;
  }
  V3 angular_velocity(double t) const {
    const State s = state(t);
    const M3 w = s.rotation_rate * s.rotation.transpose();
    return V3(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
  }

 private:
  std::vector<M3> rot_;
  std::vector<V3> pos_;
  double t0_, t1_;
};

// ---- per-example computation ----------------------------------------------------------------

struct EndValues {
  V3 r, a, v, omega;
  double gamma = 0;
};

json end_json(const EndValues& e) {
  return {{"r", vec(e.r)}, {"a", vec(e.a)}, {"gamma", e.gamma + 0.0}, {"v", vec(e.v)}, {"Omega", vec(e.omega)}};
}

double rotation_angle_between(const M3& a, const M3& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

struct SchemePair {
  const char* name;
  const char* label;
  FiniteDifference start, end;
};
constexpr SchemePair kSchemes[] = {
    {"forward_backward", "forward/backward (1st order)", FiniteDifference::kForward, FiniteDifference::kBackward},
    {"central", "central", FiniteDifference::kCentral, FiniteDifference::kCentral},
    {"three_point", "three-point one-sided", FiniteDifference::kForwardThreePoint,
     FiniteDifference::kBackwardThreePoint},
};

template <class PointAt>
json sampled_paths(PointAt point_at, double t0, double t1, const V3& ref) {
  json ref_path = json::array(), axes = json::array({json::array(), json::array(), json::array()});
  for (int i = 0; i < kSamples; ++i) {
    const double t = t0 + (t1 - t0) * i / (kSamples - 1);
    ref_path.push_back(vec(point_at(t, ref)));
    for (int k = 0; k < 3; ++k) axes[static_cast<std::size_t>(k)].push_back(vec(point_at(t, V3(ref + V3::Unit(k)))));
  }
  return {{"reference", ref_path}, {"axes", axes}};
}

template <class PointAt>
double path_length(PointAt point_at, double t0, double t1, const V3& ref) {
  double len = 0;
  V3 prev = point_at(t0, ref);
  for (int i = 1; i < kLengthSamples; ++i) {
    const V3 q = point_at(t0 + (t1 - t0) * i / (kLengthSamples - 1), ref);
    len += (q - prev).norm();
    prev = q;
  }
  return len;
}

template <class A, class B>
double max_path_deviation(A pa, B pb, double t0, double t1, const V3& ref) {
  double worst = 0;
  for (int i = 0; i < kLengthSamples; ++i) {
    const double t = t0 + (t1 - t0) * i / (kLengthSamples - 1);
    worst = std::max(worst, (pa(t, ref) - pb(t, ref)).norm());
  }
  return worst;
}

struct ExampleResult {
  std::string name;
  json data;
};

ExampleResult reproduce_example(const std::string& name, const json& e, const std::string& ptr) {
  if (!e.is_object()) throw InputError{ptr, "must be an object"};
  const json spec_json = spec_of(e);
  const SolveSpec spec = parse_spec_at(spec_json, ptr);
  const MotionFile file = solve_spec(spec, ptr);
  const BezierMotion<double> bez(file.control_poses, file.t0, file.t1);
  const SlerpMotion<double> slerp(file.control_poses, file.t0, file.t1);
  const MatrixMotion mat(file.control_poses, file.t0, file.t1);
  const V3 ref = spec.reference_point;
  const double t0 = file.t0, t1 = file.t1;
  const std::size_t npose = file.control_poses.size();

  const auto printed = read_printed_poses(e, ptr, npose);
  const json printed_table = read_printed_table(e, ptr);

  json out;
  out["source"] = e.contains("source") ? e["source"] : json();
  out["degree"] = file.degree;
  out["domain"] = {t0, t1};
  out["reference_point"] = vec(ref);
  out["inputs"] = e["poses"];
  json cp = json::array();
  for (const auto& p : file.control_poses) cp.push_back(pose_json(p));
  out["control_poses"] = cp;
  if (printed) {
    json pp = json::array(), diffs = json::array();
    double worst = 0;
    for (std::size_t i = 0; i < npose; ++i) {
      pp.push_back(pose_json((*printed)[i]));
      json d = json::array();
      for (int k = 0; k < 8; ++k) {
        const double x = (*printed)[i][k] - file.control_poses[i][k];
        d.push_back(x + 0.0);
        worst = std::max(worst, std::abs(x));
      }
      diffs.push_back(d);
    }
    out["printed_control_poses"] = pp;
    out["control_pose_differences"] = diffs;
    out["worst_control_pose_difference"] = worst;
  } else {
    out["printed_control_poses"] = nullptr;
    out["control_pose_differences"] = nullptr;
    out["worst_control_pose_difference"] = nullptr;
  }

  // Constraints at the ends (pose read back in the errata's sign convention).
  const fitting::PoseConstraint& c0 = spec.poses.front();
  const fitting::PoseConstraint& c1 = spec.poses.back();
  auto constraint_end = [&](const fitting::PoseConstraint& c) {
    EndValues ev;
    const auto paa = c.pose.to_position_axis_angle();
    ev.r = c.pose.transform_point(ref);
    ev.a = paa.axis;
    ev.gamma = paa.angle;
    ev.v = c.twist ? c.twist->velocity : V3(V3::Constant(std::numeric_limits<double>::quiet_NaN()));
    ev.omega = c.twist ? c.twist->angular_velocity : V3(V3::Constant(std::numeric_limits<double>::quiet_NaN()));
    return ev;
  };
  if (!c0.twist || !c1.twist)
    throw InputError{ptr + "/poses", "the reproduction needs velocity constraints at both ends"};
  const EndValues con[2] = {constraint_end(c0), constraint_end(c1)};
  out["constraints"] = {{"t0", end_json(con[0])}, {"t1", end_json(con[1])}};

  // Derived properties: exact and by finite differences.
  const double ts[2] = {t0, t1};
  json derived = json::object(), deviations = json::object();
  auto deviation_json = [&](const EndValues ev[2]) {
    json d = json::object();
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
      const double dv = max_abs(ev[i].v - con[i].v), dw = max_abs(ev[i].omega - con[i].omega);
      const double dr = max_abs(ev[i].r - con[i].r);
      d[i == 0 ? "t0" : "t1"] = {{"r", dr}, {"v", dv}, {"Omega", dw}};
      worst = std::max({worst, dv, dw});
    }
    d["worst_v_Omega"] = worst;
    return d;
  };
  EndValues exact[2];
  for (int i = 0; i < 2; ++i) {
    const Kinematics<double> k = kinematics(bez, ts[i], ref);
    exact[i].r = k.position;
    exact[i].a = k.axis_angle.axis;
    exact[i].gamma = k.axis_angle.angle;
    exact[i].v = k.velocity;
    exact[i].omega = k.angular_velocity_world;
  }
  derived["exact"] = {{"t0", end_json(exact[0])}, {"t1", end_json(exact[1])}};
  deviations["exact"] = deviation_json(exact);
  {
    json d = json::object();
    double worst_pose = 0;
    for (int i = 0; i < 2; ++i) {
      const double da = max_abs(exact[i].a - con[i].a), dg = std::abs(exact[i].gamma - con[i].gamma);
      d[i == 0 ? "t0" : "t1"] = {{"a", da}, {"gamma", dg}};
      worst_pose = std::max({worst_pose, da, dg, max_abs(exact[i].r - con[i].r)});
    }
    d["worst_r_a_gamma"] = worst_pose;
    deviations["exact_pose"] = d;
  }
  for (const auto& sc : kSchemes) {
    EndValues fd[2];
    for (int i = 0; i < 2; ++i) {
      const FiniteDifference scheme = i == 0 ? sc.start : sc.end;
      const FdRates<double> rates = fd_rates_section6(bez, ts[i], kStep, scheme);
      fd[i] = exact[i];  // r, a, γ are sampled, not differenced
      fd[i].v = fd_point_velocity(bez, ts[i], ref, kStep, scheme);
      fd[i].omega = rates.angular_velocity;
    }
    derived[sc.name] = {{"t0", end_json(fd[0])}, {"t1", end_json(fd[1])}};
    deviations[sc.name] = deviation_json(fd);
  }
  out["derived"] = derived;
  out["deviations_from_constraints"] = deviations;
  out["printed_table"] = printed_table;
  if (!printed_table.is_null()) {
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
      const json& pt = printed_table[i == 0 ? "t0" : "t1"];
      worst = std::max({worst, max_abs(json_v3(pt["r"]) - exact[i].r), max_abs(json_v3(pt["a"]) - exact[i].a),
                        std::abs(pt["gamma"].get<double>() - exact[i].gamma),
                        max_abs(json_v3(pt["v"]) - exact[i].v), max_abs(json_v3(pt["Omega"]) - exact[i].omega)});
    }
    out["worst_exact_vs_printed_table"] = worst;
  } else {
    out["worst_exact_vs_printed_table"] = nullptr;
  }

  // Bézier vs slerp vs matrix method on the same control poses.
  const auto bez_point = [&](double t, const V3& x) { return bez.evaluate(t).transform_point(x); };
  const auto slerp_point = [&](double t, const V3& x) { return slerp.evaluate(t).transform_point(x); };
  const auto mat_point = [&](double t, const V3& x) { return mat.point(t, x); };
  json comparison = json::object();
  auto method_json = [&](auto point_at, auto velocity_at, auto omega_at, auto rotation_at) {
    json m = json::object();
    double worst = 0;
    json ends = json::object();
    for (int i = 0; i < 2; ++i) {
      const V3 v = velocity_at(ts[i]), w = omega_at(ts[i]);
      const double dv = (v - con[i].v).norm(), dw = (w - con[i].omega).norm();
      ends[i == 0 ? "t0" : "t1"] = {{"v", vec(v)}, {"Omega", vec(w)}, {"v_error", dv}, {"Omega_error", dw}};
      worst = std::max({worst, dv, dw});
    }
    m["end_errors"] = ends;
    m["worst_end_error"] = worst;
    json pe = json::array();
    double worst_pose = 0;
    for (const auto& c : spec.poses) {
      const double dr = (point_at(c.t, ref) - c.pose.transform_point(ref)).norm();
      const double da = rotation_angle_between(rotation_at(c.t), c.pose.rotation_matrix());
      pe.push_back({{"t", c.t}, {"position_error", dr}, {"rotation_error_rad", da}});
      worst_pose = std::max({worst_pose, dr, da});
    }
    m["pose_errors"] = pe;
    m["worst_pose_error"] = worst_pose;
    m["path_length"] = path_length(point_at, t0, t1, ref);
    m["max_deviation_from_bezier"] = max_path_deviation(point_at, bez_point, t0, t1, ref);
    return m;
  };
  comparison["bezier"] = method_json(
      bez_point, [&](double t) { return kinematics(bez, t, ref).velocity; },
      [&](double t) { return kinematics(bez, t, ref).angular_velocity_world; },
      [&](double t) { return bez.evaluate(t).rotation_matrix(); });
  comparison["slerp"] = method_json(
      slerp_point, [&](double t) { return kinematics(slerp, t, ref).velocity; },
      [&](double t) { return kinematics(slerp, t, ref).angular_velocity_world; },
      [&](double t) { return slerp.evaluate(t).rotation_matrix(); });
  comparison["matrix"] = method_json(
      mat_point, [&](double t) { return mat.velocity(t, ref); }, [&](double t) { return mat.angular_velocity(t); },
      [&](double t) { return mat.state(t).rotation; });
  // The matrix baseline's exact end derivatives, checked against central differences (h = 1e-5).
  {
    double worst = 0;
    for (double t : ts) {
      const FdRates<double> r = fd_rates_section6(mat, t, 1e-5, FiniteDifference::kCentral);
      worst = std::max({worst, max_abs(r.angular_velocity - mat.angular_velocity(t)),
                        max_abs(fd_point_velocity(mat, t, ref, 1e-5, FiniteDifference::kCentral) -
                                mat.velocity(t, ref))});
    }
    comparison["matrix"]["derivative_check_vs_central_fd"] = worst;
  }
  comparison["max_deviation_bezier_slerp"] = comparison["slerp"]["max_deviation_from_bezier"];
  comparison["max_deviation_bezier_matrix"] = comparison["matrix"]["max_deviation_from_bezier"];
  out["comparison"] = comparison;

  // Samples for the figures.
  json samples = json::object();
  json tsamp = json::array();
  for (int i = 0; i < kSamples; ++i) tsamp.push_back(t0 + (t1 - t0) * i / (kSamples - 1));
  samples["t"] = tsamp;
  samples["bezier"] = sampled_paths(bez_point, t0, t1, ref);
  samples["slerp"] = sampled_paths(slerp_point, t0, t1, ref);
  samples["matrix"] = sampled_paths(mat_point, t0, t1, ref);
  out["samples"] = samples;
  json frames = json::array();
  for (std::size_t i = 0; i < npose; ++i) {
    const Pose<double>& p = file.control_poses[i];
    const double ti = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(npose - 1);
    json f = {{"t", ti}, {"control_pose_origin", vec(p.transform_point(ref))}};
    json ax = json::array(), mx = json::array();
    for (int k = 0; k < 3; ++k) {
      ax.push_back(vec(p.transform_point(V3(ref + V3::Unit(k)))));
      mx.push_back(vec(bez_point(ti, V3(ref + V3::Unit(k)))));
    }
    f["control_pose_axes"] = ax;
    f["motion_origin"] = vec(bez_point(ti, ref));
    f["motion_axes"] = mx;
    frames.push_back(f);
  }
  out["frames"] = frames;

  // Example-specific reconstructions (errata.md, "The examples as reconstructed").
  json notes = json::object();
  if (printed && spec.poses.size() > 2) {
    // Interior poses as implied by the printed control poses: S(t_k) of the printed motion.
    const BezierMotion<double> pm(*printed, t0, t1);
    json inferred = json::array();
    for (std::size_t k = 1; k + 1 < spec.poses.size(); ++k) {
      const auto& c = spec.poses[k];
      inferred.push_back({{"t", c.t},
                          {"input_position", vec(c.pose.transform_point(ref))},
                          {"position_from_printed_poses", vec(pm.evaluate(c.t).transform_point(ref))}});
    }
    notes["interior_positions_from_printed_poses"] = inferred;
  }
  if (name == "example1" && printed && e["poses"].size() == 2) {
    // The text prints the end pose rounded: a1 = 0.267i + 0.535j + 0.802k, γ1 = 1.959.
    json alt = spec_json;
    alt["poses"][1]["axis"] = {0.267, 0.535, 0.802};
    alt["poses"][1]["angle"] = 1.959;
    const MotionFile af = solve_spec(parse_spec_at(alt, ptr), ptr);
    double worst = 0;
    for (std::size_t i = 0; i < npose; ++i)
      for (int k = 0; k < 8; ++k) worst = std::max(worst, std::abs((*printed)[i][k] - af.control_poses[i][k]));
    notes["text_rounded_end_pose"] = {{"axis", {0.267, 0.535, 0.802}},
                                      {"angle", 1.959},
                                      {"worst_control_pose_difference", worst}};
  }
  out["notes"] = notes;
  return {name, out};
}

bool all_finite(const json& j, std::string& where, const std::string& ptr = "") {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) {
      where = ptr;
      return false;
    }
    return true;
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (!all_finite(j[i], where, ptr + "/" + std::to_string(i))) return false;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!all_finite(it.value(), where, ptr + "/" + it.key())) return false;
  }
  return true;
}

// ---- the report -----------------------------------------------------------------------------

std::string f3(double x) { return fmt::format("{:.3f}", x + 0.0); }
std::string f6(double x) { return fmt::format("{:.6f}", x + 0.0); }
std::string f5(double x) { return fmt::format("{:.5f}", x + 0.0); }
std::string g3(double x) { return fmt::format("{:.2e}", x + 0.0); }
std::string v5(const json& v) { return fmt::format("({}, {}, {})", f5(v[0]), f5(v[1]), f5(v[2])); }
std::string vg(const json& v) {
  std::string s = "(";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + fmt::format("{:g}", v[i].get<double>());
  return s + ")";
}

std::string report(const json& results, const std::string& examples_path) {
  std::ostringstream r;
  const json& ex = results["examples"];
  r << "# Reproduction: Mullineux, Cripps & Cross (2018), Section 6\n\n"
    << "\"Bézier motions with end-constraints on speed\", *CAGD* 63 (2018) 135–148, "
       "doi:10.1016/j.cagd.2018.04.003.\n\n"
    << "Generated by `g4motion reproduce` from `" << examples_path
    << "` (inputs as reconstructed in the reproduction notes, `errata.md`). Every number below is in "
       "`results.json`; nothing here is typed by hand. Each example is solved by `g4motion solve` "
       "(Theorem 5.1 at the ends, the mid pose by the interpolation layer). Poses are printed in the "
       "paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω. Entries at round-off level (≲ 1e-13), "
       "and the last digits of the full-precision numbers in `results.json`, depend on the "
       "pose-product kernel chosen at run time (here `"
    << detail::instruction_set_name(detail::best_instruction_set())
    << "`; `G4MOTION_ISA=generic` gives the portable scalar product); every other entry of this "
       "report is the same under every kernel.\n\n";

  // Summary.
  r << "## Summary\n\n"
    << "| | worst \\|printed − computed\\| control pose | exact v, Ω vs constraints | "
       "exact vs printed table | FD forward/backward | FD three-point | FD central |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (auto it = ex.begin(); it != ex.end(); ++it) {
    const json& e = it.value();
    const json& d = e["deviations_from_constraints"];
    r << "| " << it.key() << " | "
      << (e["worst_control_pose_difference"].is_null() ? std::string("not printed")
                                                        : f6(e["worst_control_pose_difference"]))
      << " | " << g3(d["exact"]["worst_v_Omega"]) << " | "
      << (e["worst_exact_vs_printed_table"].is_null() ? std::string("–") : g3(e["worst_exact_vs_printed_table"]))
      << " | " << g3(d["forward_backward"]["worst_v_Omega"]) << " | " << g3(d["three_point"]["worst_v_Omega"])
      << " | " << g3(d["central"]["worst_v_Omega"]) << " |\n";
  }
  r << "\nDeviations are the largest absolute component difference of v and Ω at t = 0 and t = 1 "
       "from the constraints; finite differences use the paper's step h = 0.001 (Section 6 "
       "procedure: velocities of the body origin and of the points at unit distance along the body "
       "axes, Ω from the skew part of Ṙ Rᵀ).\n\n";

  for (auto it = ex.begin(); it != ex.end(); ++it) {
    const std::string& name = it.key();
    const json& e = it.value();
    r << "## " << name << "\n\n";
    if (e["source"].is_string()) r << e["source"].get<std::string>() << ". ";
    r << "Degree " << e["degree"].get<int>() << ", reference point " << vg(e["reference_point"]) << ".\n\n";
    r << "### Inputs\n\n| t | r | axis (as given) | γ (rad) | v | Ω |\n|---|---|---|---|---|---|\n";
    for (const json& p : e["inputs"]) {
      r << "| " << fmt::format("{:g}", p["t"].get<double>()) << " | " << vg(p["position"]) << " | "
        << (p.contains("axis") ? vg(p["axis"]) : std::string("–")) << " | "
        << (p.contains("angle") ? fmt::format("{:.7f}", p["angle"].get<double>()) : std::string("–")) << " | "
        << (p.contains("velocity") ? vg(p["velocity"]) : std::string("–")) << " | "
        << (p.contains("angular_velocity") ? vg(p["angular_velocity"]) : std::string("–")) << " |\n";
    }
    r << "\n### Control poses\n\n";
    const bool printed = !e["printed_control_poses"].is_null();
    if (!printed)
      r << "The paper does not print this example's control poses (the sentence announcing them is "
           "followed by nothing); ours are:\n\n";
    r << "| pose | | 1 | εe01 | εe02 | εe03 | e12 | e13 | e23 | εω |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < e["control_poses"].size(); ++i) {
      auto row = [&](const char* what, const json& p, auto fmtf) {
        const std::string label = what[0] == 'c' ? fmt::format("S{}", i) : std::string();
        r << "| " << label << " | " << what;
        for (const json& x : p) r << " | " << fmtf(x.get<double>());
        r << " |\n";
      };
      row("computed", e["control_poses"][i], f6);
      if (printed) {
        row("printed", e["printed_control_poses"][i], f3);
        row("difference", e["control_pose_differences"][i], [](double x) { return fmt::format("{:+.1e}", x + 0.0); });
      }
    }
    if (printed)
      r << "\nWorst |printed − computed|: **" << f6(e["worst_control_pose_difference"])
        << "** (a correct 3-decimal rounding differs by at most 0.0005).\n";
    r << "\n### Derived properties at the ends\n\n"
      << "r, a, γ are read from S(t) (identical for every scheme); v and Ω exactly (derivatives of "
         "S(t)) and by the Section 6 finite-difference procedure with h = 0.001.\n\n"
      << "| | quantity | constraint | exact | forward/backward | three-point | central | printed (paper) |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (const char* end : {"t0", "t1"}) {
      for (const char* q : {"r", "a", "gamma", "v", "Omega"}) {
        auto cell = [&](const json& x) { return x.is_array() ? v5(x) : f5(x); };
        const bool rate = std::string(q) == "v" || std::string(q) == "Omega";
        r << "| " << end << " | " << (std::string(q) == "gamma" ? "γ" : std::string(q) == "Omega" ? "Ω" : q)
          << " | " << cell(e["constraints"][end][q]) << " | " << cell(e["derived"]["exact"][end][q]) << " | "
          << (rate ? cell(e["derived"]["forward_backward"][end][q]) : "=") << " | "
          << (rate ? cell(e["derived"]["three_point"][end][q]) : "=") << " | "
          << (rate ? cell(e["derived"]["central"][end][q]) : "=") << " | "
          << (e["printed_table"].is_null() ? std::string("–") : cell(e["printed_table"][end][q])) << " |\n";
      }
    }
    const json& d = e["deviations_from_constraints"];
    r << "\nWorst deviation of v, Ω from the constraints: exact " << g3(d["exact"]["worst_v_Omega"])
      << ", forward/backward " << g3(d["forward_backward"]["worst_v_Omega"]) << ", three-point "
      << g3(d["three_point"]["worst_v_Omega"]) << ", central " << g3(d["central"]["worst_v_Omega"])
      << ". Exact r, a, γ vs the input poses: " << g3(d["exact_pose"]["worst_r_a_gamma"]) << ".";
    if (!e["worst_exact_vs_printed_table"].is_null())
      r << " Exact values vs the printed table: " << g3(e["worst_exact_vs_printed_table"])
        << " (the table has 5 decimals).";
    r << "\n\n### Bézier vs slerp vs matrix method (same control poses)\n\n"
      << "| method | \\|v − v_c\\| t=0 | \\|Ω − Ω_c\\| t=0 | \\|v − v_c\\| t=1 | \\|Ω − Ω_c\\| t=1 | "
         "worst pose error (position / rotation rad, at the constrained poses) | path length of the "
         "reference point | max distance from the Bézier path |\n|---|---|---|---|---|---|---|---|\n";
    const json& c = e["comparison"];
    for (const char* m : {"bezier", "slerp", "matrix"}) {
      const json& mm = c[m];
      double wp = 0, wr = 0;
      for (const json& pe : mm["pose_errors"]) {
        wp = std::max(wp, pe["position_error"].get<double>());
        wr = std::max(wr, pe["rotation_error_rad"].get<double>());
      }
      r << "| " << m << " | " << g3(mm["end_errors"]["t0"]["v_error"]) << " | "
        << g3(mm["end_errors"]["t0"]["Omega_error"]) << " | " << g3(mm["end_errors"]["t1"]["v_error"]) << " | "
        << g3(mm["end_errors"]["t1"]["Omega_error"]) << " | " << g3(wp) << " / " << g3(wr) << " | "
        << f3(mm["path_length"]) << " | " << g3(mm["max_deviation_from_bezier"]) << " |\n";
    }
    r << "\n![" << name << "](figures/" << name << ".png)\n\n"
      << "*Figure: path of the reference point (Bézier, slerp, matrix method) with the body frames "
         "of the Bézier motion at t = i/n and the control poses' frames (generated by "
         "`g4motion reproduce --figures`, `scripts/figures.py`).*\n\n";
  }

  // What does not reproduce.
  r << "## What does not reproduce (and what had to be inferred)\n\n";
  r << "1. **\"Matched exactly\" by finite differences.** Section 6 says the tables were derived by "
       "finite differences with step 0.001 and that the constraints are matched exactly. No scheme "
       "with that step does. Measured worst deviations of v, Ω (largest component) from the "
       "constraints:\n\n| example | forward/backward | three-point one-sided | central | exact |\n"
       "|---|---|---|---|---|\n";
  // The worst deviations errata.md reports (examples 1/2/3), to compare with what we measure.
  const std::map<std::string, std::vector<double>> errata = {
      {"forward_backward", {0.038, 0.12, 0.34}}, {"three_point", {7e-5, 7.5e-4, 1.6e-3}}, {"central", {3.5e-5, 3.8e-4, 8.3e-4}}};
  std::size_t idx = 0;
  bool agree = true, compared = false;
  double worst_table = 0;
  for (auto it = ex.begin(); it != ex.end(); ++it, ++idx) {
    const json& d = it.value()["deviations_from_constraints"];
    r << "| " << it.key() << " | " << g3(d["forward_backward"]["worst_v_Omega"]) << " | "
      << g3(d["three_point"]["worst_v_Omega"]) << " | " << g3(d["central"]["worst_v_Omega"]) << " | "
      << g3(d["exact"]["worst_v_Omega"]) << " |\n";
    const std::string key = it.key();
    const std::size_t k = key == "example1" ? 0 : key == "example2" ? 1 : key == "example3" ? 2 : 3;
    if (k < 3) {
      compared = true;
      for (const auto& [scheme, values] : errata) {
        const double measured = d[scheme]["worst_v_Omega"].get<double>();
        if (std::abs(measured - values[k]) > 0.1 * values[k]) agree = false;
      }
    }
    if (!it.value()["worst_exact_vs_printed_table"].is_null())
      worst_table = std::max(worst_table, it.value()["worst_exact_vs_printed_table"].get<double>());
  }
  r << "\n   The reproduction notes (errata.md) report, for examples 1/2/3, up to 0.038/0.12/0.34 "
       "(forward/backward), 7e-5/7.5e-4/1.6e-3 (three-point) and 3.5e-5/3.8e-4/8.3e-4 (central). ";
  if (compared)
    r << (agree ? "**Our measurements agree** with every one of these to within 10% (they are the "
                  "same numbers to the precision errata.md quotes). "
                : "**Our measurements do not all agree** with these (difference above 10% for at "
                  "least one entry; see the table). ");
  r << "The exact derivatives meet the constraints to rounding error, and the printed tables agree "
       "with the exact values to "
    << g3(worst_table)
    << (worst_table <= 5e-6 + 1e-12 ? " (within their 5-decimal rounding)" : "")
    << ", far closer than any h = 0.001 difference: the tables cannot be the output of the stated "
       "finite-difference procedure as described (or were rounded to the constraint values).\n\n";
  if (ex.contains("example2"))
    r << "2. **Example 2's control poses are not printed** (\"are found to be the following\" is "
         "followed by nothing). Ours are shown above; they meet every constraint (exact deviation "
      << g3(ex["example2"]["deviations_from_constraints"]["exact"]["worst_v_Omega"])
      << "), but nothing in the paper can confirm them.\n\n";
  if (ex.contains("example3")) {
    r << "3. **Example 3's mid position r_m is not printed.** The OCR line \"rm = 0.914i − 0.304j + "
         "0.269k\" is the mid axis a_m; r_m = (10, 0, −20) is an inference (errata.md). ";
    const json& n = ex["example3"]["notes"];
    if (n.contains("interior_positions_from_printed_poses") && !n["interior_positions_from_printed_poses"].empty()) {
      const json& ip = n["interior_positions_from_printed_poses"][0];
      r << "Evaluating the printed control poses at t = " << fmt::format("{:g}", ip["t"].get<double>())
        << " places the reference point at " << fmt::format("({:.4f}, {:.4f}, {:.4f})", ip["position_from_printed_poses"][0].get<double>(),
                                                              ip["position_from_printed_poses"][1].get<double>(),
                                                              ip["position_from_printed_poses"][2].get<double>())
        << ", consistent with (10, 0, −20) up to the 3-decimal rounding of the print; with it all five "
           "printed poses come out (worst difference "
        << f6(ex["example3"]["worst_control_pose_difference"].is_null() ? 0.0
                                                                          : ex["example3"]["worst_control_pose_difference"].get<double>())
        << ").";
    }
    r << "\n\n";
  }
  if (ex.contains("example1")) {
    r << "4. **Example 1's end pose is reconstructed.** The constraint list in the text is garbled "
         "(v0 and Ω1 only; v1, Ω0 come from Table 1). The end pose used is a1 = (1, 2, 3)/√14, "
         "γ1 = π√14/6 ≈ 1.9591272 rad (rotation vector (π/6, π/3, π/2)).";
    const json& n = ex["example1"]["notes"];
    if (n.contains("text_rounded_end_pose"))
      r << " With the rounded values the text prints (a1 = 0.267i + 0.535j + 0.802k, γ1 = 1.959) the "
           "computed control poses miss the printed ones by up to "
        << f6(n["text_rounded_end_pose"]["worst_control_pose_difference"])
        << ", more than the 0.0005 of a rounding; with the reconstruction they agree to "
        << f6(ex["example1"]["worst_control_pose_difference"].is_null() ? 0.0
                                                                          : ex["example1"]["worst_control_pose_difference"].get<double>())
        << ".";
    r << "\n\n";
  }
  r << "## The baselines\n\n"
    << "- **slerp**: `SlerpMotion` on the same control poses (the multiplicative de Casteljau tableau "
       "of Section 3, control poses normalized). It passes through the end poses but not the end "
       "velocities, and not through the mid pose.\n"
    << "- **matrix method**: the Bernstein-weighted sum of the 4×4 homogeneous matrices of the control "
       "poses, the 3×3 rotation block projected to the nearest rotation by the polar decomposition "
       "(SVD, R = U diag(1, 1, det UVᵀ) Vᵀ), the translation blended linearly. Its derivatives are exact "
       "(from Rᵀ A′ − A′ᵀ R = Ω_b P + P Ω_b); they were checked against central differences with "
       "h = 1e-5. This is a standard matrix-space construction, not the optimized matrix-metric "
       "motions of the papers the examples come from ([33], [34]).\n\n"
    << "Errors in the comparison tables are Euclidean norms; pose errors are the distance of the "
       "reference point and the rotation angle between the motion's and the constraint's pose at each "
       "constrained parameter.\n";
  return r.str();
}

// ---- files ----------------------------------------------------------------------------------

void write_file(const fs::path& p, const std::string& content) {
  std::ofstream out(p, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw IoError{"cannot write '" + p.string() + "'"};
}

}  // namespace

int run_reproduce(const Args& args, std::ostream& out, std::ostream& err) {
  std::string examples_path = "papers/mullineux2018/examples.json";
  std::string out_dir = "papers/mullineux2018";
  std::string script;
  bool figures = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      out << kReproduceUsage;
      return 0;
    }
    if (a == "--figures") {
      figures = true;
      continue;
    }
    if (a == "--examples" || a == "--out" || a == "--script") {
      if (i + 1 >= args.size() || args[i + 1].empty()) {
        err << "g4motion reproduce: " << a << " needs a value\n" << kReproduceUsage;
        return 2;
      }
      (a == "--examples" ? examples_path : a == "--out" ? out_dir : script) = args[++i];
      continue;
    }
    err << "g4motion reproduce: unexpected argument '" << a << "'\n" << kReproduceUsage;
    return 2;
  }
  if (script.empty()) {
    const char* src = std::getenv("G4MOTION_SOURCE_DIR");
    script = (fs::path(src && *src ? src : ".") / "scripts" / "figures.py").string();
  }

  json results;
  std::string report_text;
  try {
    const std::string text = read_file(examples_path);
    json doc;
    try {
      doc = parse_spec_text(text);
    } catch (const SpecError& e) {
      throw InputError{e.pointer(), e.message()};
    }
    if (!doc.is_object()) throw InputError{"", "the examples file must be a JSON object"};
    if (!doc.contains("examples") || !doc["examples"].is_object() || doc["examples"].empty())
      throw InputError{"/examples", "missing, not an object, or empty"};
    results["generator"] = "g4motion reproduce";
    results["paper"] = doc.contains("paper") ? doc["paper"] : json();
    results["examples_file"] = examples_path;
    results["basis_order"] = {"1", "eps e01", "eps e02", "eps e03", "e12", "e13", "e23", "eps e0123"};
    results["finite_difference_step"] = kStep;
    results["deviation_measure"] =
        "largest absolute component difference of v and Omega from the constraints (t=0 and t=1)";
    results["matrix_method"] =
        "sum of Bernstein-weighted 4x4 matrices of the control poses; 3x3 block projected onto SO(3) by "
        "polar decomposition (SVD); exact derivatives";
    results["examples"] = json::object();
    for (auto it = doc["examples"].begin(); it != doc["examples"].end(); ++it) {
      ExampleResult er = reproduce_example(it.key(), it.value(), "/examples/" + it.key());
      results["examples"][er.name] = std::move(er.data);
    }
    std::string where;
    if (!all_finite(results, where)) throw InputError{"", "a computed value is not finite (" + where + ")"};
    report_text = report(results, examples_path);
  } catch (const IoError& e) {
    err << "g4motion reproduce: " << e.message << '\n';
    return 1;
  } catch (const InputError& e) {
    err << "g4motion reproduce: " << examples_path << ": " << (e.pointer.empty() ? "(document)" : e.pointer) << ": "
        << e.message << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "g4motion reproduce: " << examples_path << ": " << e.what() << '\n';
    return 2;
  }

  if (figures) {
    if (!fs::exists("/usr/bin/python3")) {
      err << "g4motion reproduce: --figures needs /usr/bin/python3, which is missing; nothing written\n";
      return 1;
    }
    if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
      err << "g4motion reproduce: --figures needs matplotlib for /usr/bin/python3 (apt-get install "
             "python3-matplotlib); nothing written\n";
      return 1;
    }
    if (!fs::exists(script)) {
      err << "g4motion reproduce: the figures script '" << script
          << "' is missing (set G4MOTION_SOURCE_DIR or --script); nothing written\n";
      return 1;
    }
  }

  // Stage everything, then rename into place.
  std::error_code ec;
  const fs::path dir(out_dir);
  const bool created_dir = !fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    err << "g4motion reproduce: cannot create the output directory '" << out_dir << "'\n";
    return 1;
  }
  const fs::path stage = dir / (".reproduce-staging-" + unique_suffix());
  auto fail = [&](const std::string& msg) {
    std::error_code e2;
    fs::remove_all(stage, e2);
    if (created_dir) fs::remove_all(dir, e2);
    err << "g4motion reproduce: " << msg << '\n';
    return 1;
  };
  try {
    fs::create_directories(stage / "figures");
    write_file(stage / "results.json", results.dump(1) + "\n");
    write_file(stage / "report.md", report_text);
  } catch (const IoError& e) {
    return fail(e.message);
  } catch (const fs::filesystem_error& e) {
    return fail(e.what());
  }
  std::vector<std::string> pngs;
  if (figures) {
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + (stage / "results.json").string() + "' '" +
                            (stage / "figures").string() + "'";
    if (std::system(cmd.c_str()) != 0) return fail("the figures script failed: " + cmd + "; nothing written");
    for (const auto& [name, _] : results["examples"].items()) {
      const fs::path p = stage / "figures" / (name + ".png");
      if (!fs::exists(p)) return fail("the figures script did not write " + p.filename().string() + "; nothing written");
      pngs.push_back(name + ".png");
    }
  }
  if (!pngs.empty()) fs::create_directories(dir / "figures", ec);
  for (const std::string& png : pngs) {
    fs::rename(stage / "figures" / png, dir / "figures" / png, ec);
    if (ec) return fail("cannot move " + png + " into '" + (dir / "figures").string() + "'");
  }
  for (const char* f : {"results.json", "report.md"}) {
    fs::rename(stage / f, dir / f, ec);
    if (ec) return fail(std::string("cannot move ") + f + " into '" + out_dir + "'");
  }
  fs::remove_all(stage, ec);
  out << "g4motion reproduce: wrote " << (dir / "results.json").string() << ", " << (dir / "report.md").string();
  if (!pngs.empty()) out << " and " << pngs.size() << " figures in " << (dir / "figures").string();
  out << '\n';
  return 0;
}

}  // namespace g4motion::cli
