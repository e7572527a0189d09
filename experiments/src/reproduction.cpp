// The per-example computation of the reproduction (reproduction.hpp): solve, compare with the
// printed values, derived properties exactly and by the Section 6 finite differences, the slerp
// and matrix-method baselines, samples for the figures, and the reconstructions (variants).
#include "g4motion/experiments/reproduction.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/report.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/matrix_blend.hpp"
#include "g4motion/motion/metrics.hpp"
#include "g4motion/motion/path_metrics.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::experiments {

namespace {

using io::InputError;
using io::Json;
using V3 = Vector3<double>;

Json vec(const V3& v) { return Json::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }
Json pose_json(const Pose<double>& p) {
  Json a = Json::array();
  for (double x : p.coefficients()) a.push_back(x + 0.0);
  return a;
}
double max_abs(const V3& v) { return v.cwiseAbs().maxCoeff(); }

// The keys of an example that are not part of its solve spec.
constexpr const char* kNonSolveKeys[] = {"printed_control_poses", "printed_table", "source",
                                         "variants", "errata_fd_deviations"};
// The pose fields a variant may replace.
constexpr const char* kVariantFields[] = {"position", "axis", "angle", "velocity",
                                          "angular_velocity"};

// ---- reading the example's printed values ---------------------------------------------------

std::optional<std::vector<Pose<double>>> read_printed_poses(const Json& e, const std::string& ptr,
                                                            std::size_t expected) {
  if (!e.contains("printed_control_poses") || e["printed_control_poses"].is_null())
    return std::nullopt;
  const Json& a = e["printed_control_poses"];
  const std::string p = ptr + "/printed_control_poses";
  if (!a.is_array()) throw InputError(p, "must be an array of 8-number poses or null");
  if (a.size() != expected)
    throw InputError(p, fmt::format("has {} poses, the motion has {}", a.size(), expected));
  std::vector<Pose<double>> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    if (!a[i].is_array() || a[i].size() != 8) throw InputError(pi, "must be an array of 8 numbers");
    Pose<double> pose;
    for (int k = 0; k < 8; ++k) {
      const Json& x = a[i][static_cast<std::size_t>(k)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw InputError(pi + "/" + std::to_string(k), "must be a finite number");
      pose[k] = x.get<double>();
    }
    out.push_back(pose);
  }
  return out;
}

// The printed table {"t0": {r, a, gamma, v, Omega}, "t1": ...}, validated (kept as JSON).
Json read_printed_table(const Json& e, const std::string& ptr) {
  if (!e.contains("printed_table") || e["printed_table"].is_null()) return nullptr;
  const Json& t = e["printed_table"];
  const std::string p = ptr + "/printed_table";
  if (!t.is_object()) throw InputError(p, "must be an object with t0 and t1");
  for (const char* end : {"t0", "t1"}) {
    const std::string pe = p + "/" + end;
    if (!t.contains(end) || !t[end].is_object()) throw InputError(pe, "missing or not an object");
    for (const char* key : {"r", "a", "v", "Omega"}) {
      const std::string pk = pe + "/" + key;
      const Json& v = t[end].contains(key) ? t[end][key] : Json();
      if (!v.is_array() || v.size() != 3) throw InputError(pk, "must be an array of 3 numbers");
      for (std::size_t k = 0; k < 3; ++k)
        if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
          throw InputError(pk + "/" + std::to_string(k), "must be a finite number");
    }
    const Json& g = t[end].contains("gamma") ? t[end]["gamma"] : Json();
    if (!g.is_number() || !std::isfinite(g.get<double>()))
      throw InputError(pe + "/gamma", "must be a finite number");
  }
  return t;
}

V3 json_v3(const Json& a) { return V3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

// A variant of the example: the solve spec with some fields of one pose replaced.
struct Variant {
  std::string name;
  std::size_t pose = 0;
  Json fields;  ///< the replaced fields, as given
  std::string pointer;
};

std::vector<Variant> read_variants(const Json& e, const std::string& ptr, std::size_t pose_count,
                                   bool printed) {
  std::vector<Variant> out;
  if (!e.contains("variants")) return out;
  const Json& a = e["variants"];
  const std::string p = ptr + "/variants";
  if (!a.is_array()) throw InputError(p, "must be an array of variants");
  if (!a.empty() && !printed)
    throw InputError(p,
                     "variants are compared with printed_control_poses, which this example lacks");
  std::set<std::string> names;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    const Json& v = a[i];
    if (!v.is_object()) throw InputError(pi, "must be an object");
    io::reject_unknown_fields(
        v, pi, {"name", "pose", "position", "axis", "angle", "velocity", "angular_velocity"},
        " (a variant has name, pose and pose fields to replace)");
    Variant var;
    var.pointer = pi;
    const Json& name = io::require_field(v, "name", pi);
    if (!name.is_string() || name.get<std::string>().empty())
      throw InputError(pi + "/name", "must be a non-empty string");
    var.name = name.get<std::string>();
    if (var.name == "interior_positions_from_printed_poses" || !names.insert(var.name).second)
      throw InputError(pi + "/name", "'" + var.name + "' is already a note of this example");
    const Json& k = io::require_field(v, "pose", pi);
    if (!k.is_number_integer() || k.get<long long>() < 0 ||
        k.get<long long>() >= static_cast<long long>(pose_count))
      throw InputError(pi + "/pose",
                       fmt::format("must be the index of a pose (0 to {})", pose_count - 1));
    var.pose = static_cast<std::size_t>(k.get<long long>());
    var.fields = Json::object();
    for (const char* f : kVariantFields)
      if (v.contains(f)) var.fields[f] = v[f];
    if (var.fields.empty()) throw InputError(pi, "replaces no pose field");
    out.push_back(std::move(var));
  }
  return out;
}

// Parse and solve a spec exactly as `g4motion solve` does (the same parse_spec and solve());
// errors name the field below `ptr` (as invalid input: exit status 2).
io::SolveSpec parse_spec_at(const Json& spec, const std::string& ptr) {
  try {
    return io::parse_spec(spec);
  } catch (const io::InputError& e) {
    throw e.under(ptr);
  }
}
io::MotionFile solve_spec(const io::SolveSpec& spec, const std::string& ptr) {
  try {
    return app::solve(spec);
  } catch (const io::InputError& e) {
    throw e.under(ptr);
  }
}

// The control poses of a variant's solve; an error in a replaced field is named at the variant.
std::vector<Pose<double>> solve_variant(const Json& spec_json, const Variant& v,
                                        const std::string& ptr) {
  Json alt = spec_json;
  for (auto it = v.fields.begin(); it != v.fields.end(); ++it)
    alt["poses"][v.pose][it.key()] = it.value();
  try {
    return app::solve(io::parse_spec(alt)).control_poses;
  } catch (const io::InputError& e) {
    const std::string pose = "/poses/" + std::to_string(v.pose) + "/";
    for (auto it = v.fields.begin(); it != v.fields.end(); ++it)
      if (const auto rest = e.below(pose + it.key()))
        throw InputError(v.pointer + "/" + it.key() + *rest, e.message());
    throw e.under(ptr);
  }
}

// ---- the derived properties -----------------------------------------------------------------

struct EndValues {
  V3 r, a, v, omega;
  double gamma = 0;
};

Json end_json(const EndValues& e) {
  return {{"r", vec(e.r)},
          {"a", vec(e.a)},
          {"gamma", e.gamma + 0.0},
          {"v", vec(e.v)},
          {"Omega", vec(e.omega)}};
}

struct SchemePair {
  const char* name;
  FiniteDifference start, end;
};
constexpr SchemePair kSchemes[] = {
    {"forward_backward", FiniteDifference::kForward, FiniteDifference::kBackward},
    {"central", FiniteDifference::kCentral, FiniteDifference::kCentral},
    {"three_point", FiniteDifference::kForwardThreePoint, FiniteDifference::kBackwardThreePoint},
};

Json paths_json(const SampledPaths<double>& s) {
  Json ref_path = Json::array(), axes = Json::array({Json::array(), Json::array(), Json::array()});
  for (std::size_t i = 0; i < s.reference.size(); ++i) {
    ref_path.push_back(vec(s.reference[i]));
    for (std::size_t k = 0; k < 3; ++k) axes[k].push_back(vec(s.axes[k][i]));
  }
  return {{"reference", ref_path}, {"axes", axes}};
}

template <class M>
Json sampled_paths_json(const M& m, double t0, double t1, const V3& ref) {
  return paths_json(sampled_paths(m, ref, t0, t1, kPathPlotSamples));
}

Json body_json(const Body& b) {
  Json inertia = Json::array();
  for (int i = 0; i < 3; ++i)
    inertia.push_back(
        Json::array({b.inertia(i, 0) + 0.0, b.inertia(i, 1) + 0.0, b.inertia(i, 2) + 0.0}));
  return {{"mass", b.mass}, {"centre", vec(b.centre)}, {"inertia", inertia}};
}

// ---- the extension: zero end accelerations --------------------------------------------------

// One motion of the extension, measured exactly (motion/kinematics.hpp, motion/metrics.hpp): its
// degree and control poses, its end accelerations, |v| and |Ω| at the parameters `ts`, their
// maxima, its misses of the spec's constraints, its energy for the spec's body and path length.
Json extension_motion_json(const io::SolveSpec& spec, const io::MotionFile& file,
                           const std::vector<double>& ts) {
  const BezierMotion<double> bez(file.control_poses, file.t0, file.t1);
  const V3 ref = spec.reference_point;
  Json m = Json::object();
  m["degree"] = file.degree;
  Json cp = Json::array();
  for (const auto& p : file.control_poses) cp.push_back(pose_json(p));
  m["control_poses"] = cp;
  Json ends = Json::object();
  for (int i = 0; i < 2; ++i) {
    const Kinematics<double> k = kinematics(bez, i == 0 ? file.t0 : file.t1, ref);
    ends[i == 0 ? "t0" : "t1"] = {{"acceleration", vec(k.acceleration)},
                                  {"angular_acceleration", vec(k.angular_acceleration_world)}};
  }
  m["end_accelerations"] = ends;
  // The slopes of |v| and |Ω| at the ends: d|v|/dt = v·a/|v|, d|Ω|/dt = Ω·α/|Ω| (null where the
  // speed is zero and |v| has no derivative).
  Json slopes = Json::object();
  for (int i = 0; i < 2; ++i) {
    const Kinematics<double> k = kinematics(bez, i == 0 ? file.t0 : file.t1, ref);
    const double v = k.velocity.norm(), w = k.angular_velocity_world.norm();
    slopes[i == 0 ? "t0" : "t1"] = {
        {"speed", v > 0 ? Json(k.velocity.dot(k.acceleration) / v) : Json()},
        {"angular_speed",
         w > 0 ? Json(k.angular_velocity_world.dot(k.angular_acceleration_world) / w) : Json()}};
  }
  m["end_slopes"] = slopes;
  Json speed = Json::array(), angular_speed = Json::array();
  for (double t : ts) {
    const Kinematics<double> k = kinematics(bez, t, ref);
    speed.push_back(k.velocity.norm());
    angular_speed.push_back(k.angular_velocity_world.norm());
  }
  m["speed"] = speed;
  m["angular_speed"] = angular_speed;
  const Extremum<double> vmax = max_speed(bez, ref), wmax = max_angular_speed(bez);
  m["peak_speed"] = {{"t", vmax.t}, {"value", vmax.value}};
  m["peak_angular_speed"] = {{"t", wmax.t}, {"value", wmax.value}};
  // The worst miss of each kind of constraint (Euclidean norms; the rotation as an angle).
  double dr = 0, drot = 0, dv = 0, dw = 0, da = 0, dalpha = 0;
  bool any_rate = false;
  for (const fitting::PoseConstraint& c : spec.poses) {
    const Kinematics<double> k = kinematics(bez, c.t, ref);
    dr = std::max(dr, (k.position - c.pose.transform_point(ref)).norm());
    drot = std::max(drot, rotation_angle_between_poses(k.pose, c.pose));
    if (c.twist) {
      dv = std::max(dv, (k.velocity - c.twist->velocity).norm());
      dw = std::max(dw, (k.angular_velocity_world - c.twist->angular_velocity).norm());
    }
    if (c.rate) {
      any_rate = true;
      da = std::max(da, (k.acceleration - c.rate->acceleration).norm());
      dalpha = std::max(dalpha,
                        (k.angular_acceleration_world - c.rate->angular_acceleration).norm());
    }
  }
  Json res = {{"position", dr}, {"rotation_rad", drot}, {"velocity", dv}, {"angular_velocity", dw}};
  if (any_rate) {
    res["acceleration"] = da;
    res["angular_acceleration"] = dalpha;
  }
  m["residuals"] = res;
  m["energy_acc"] = covariant_acceleration_energy(bez, io::body_or_default(spec));
  m["path_length"] = path_length(bez, ref, file.t0, file.t1, kPathLengthSamples);
  return m;
}

// The largest |a| and |α| at the two ends of an extension_motion_json.
Json worst_end_acceleration_json(const Json& m) {
  double a = 0, alpha = 0;
  for (const char* end : {"t0", "t1"}) {
    a = std::max(a, json_v3(m["end_accelerations"][end]["acceleration"]).norm());
    alpha = std::max(alpha, json_v3(m["end_accelerations"][end]["angular_acceleration"]).norm());
  }
  return {{"acceleration", a}, {"angular_acceleration", alpha}};
}

}  // namespace

Json zero_end_acceleration_extension(const Json& e, const std::string& ptr) {
  if (!e.is_object()) throw InputError(ptr, "must be an object");
  const Json spec_json = example_solve_spec(e);
  const io::SolveSpec spec = parse_spec_at(spec_json, ptr);
  const io::MotionFile file = solve_spec(spec, ptr);
  // The same constraints plus a = 0 and α = 0 at both ends; the degree is the default one (it
  // counts the accelerations: minimal_bezier_degree).
  Json zero_json = spec_json;
  zero_json.erase("degree");
  const Json zero3 = Json::array({0.0, 0.0, 0.0});
  const Json added = {{"acceleration", zero3}, {"angular_acceleration", zero3}};
  Json& poses = zero_json["poses"];
  for (Json* p : {&poses.front(), &poses.back()})
    for (auto it = added.begin(); it != added.end(); ++it) (*p)[it.key()] = it.value();
  io::SolveSpec zero_spec;
  io::MotionFile zero_file;
  try {
    zero_spec = io::parse_spec(zero_json);
    zero_file = app::solve(zero_spec);
  } catch (const io::InputError& err) {
    throw InputError(ptr + err.pointer(),
                     "the example with zero end accelerations (the report's extension): " +
                         err.message());
  }
  std::vector<double> ts;
  for (int i = 0; i < kPathPlotSamples; ++i)
    ts.push_back(file.t0 + (file.t1 - file.t0) * i / (kPathPlotSamples - 1));
  Json out = Json::object();
  out["figure"] = kZeroEndAccelerationFigure;
  out["added_constraints"] = {{"first_pose", added}, {"last_pose", added}, {"degree", "default"}};
  out["t"] = ts;
  out["original"] = extension_motion_json(spec, file, ts);
  out["zero_end_accelerations"] = extension_motion_json(zero_spec, zero_file, ts);
  out["worst_end_acceleration"] = {
      {"original", worst_end_acceleration_json(out["original"])},
      {"zero_end_accelerations", worst_end_acceleration_json(out["zero_end_accelerations"])}};
  return out;
}

Json example_solve_spec(const Json& e) {
  Json spec = Json::object();
  spec["motion"] = "bezier";
  for (auto it = e.begin(); it != e.end(); ++it) {
    if (std::find(std::begin(kNonSolveKeys), std::end(kNonSolveKeys), it.key()) !=
        std::end(kNonSolveKeys))
      continue;
    spec[it.key()] = it.value();
  }
  return spec;
}

Json reproduce_example(const Json& e, const std::string& ptr) {
  if (!e.is_object()) throw InputError(ptr, "must be an object");
  const Json spec_json = example_solve_spec(e);
  const io::SolveSpec spec = parse_spec_at(spec_json, ptr);
  const io::MotionFile file = solve_spec(spec, ptr);
  const BezierMotion<double> bez(file.control_poses, file.t0, file.t1);
  const SlerpMotion<double> slerp(file.control_poses, file.t0, file.t1);
  const MatrixBlendMotion mat(file.control_poses, file.t0, file.t1);
  const V3 ref = spec.reference_point;
  const double t0 = file.t0, t1 = file.t1;
  const std::size_t npose = file.control_poses.size();

  const auto printed = read_printed_poses(e, ptr, npose);
  const Json printed_table = read_printed_table(e, ptr);
  const std::vector<Variant> variants =
      read_variants(e, ptr, spec.poses.size(), printed.has_value());
  read_errata_fd_deviations(e, ptr);  // validated here; the report uses them

  Json out;
  // The unit the example gives its angles in (the spec's angle_unit): the report shows γ in it.
  const bool degrees = spec_json.contains("angle_unit") && spec_json["angle_unit"] == "deg";
  constexpr double kPi = 3.14159265358979323846;
  out["angle_unit"] = degrees ? "deg" : "rad";
  out["source"] = e.contains("source") ? e["source"] : Json();
  out["degree"] = file.degree;
  out["domain"] = {t0, t1};
  out["reference_point"] = vec(ref);
  out["inputs"] = e["poses"];
  Json cp = Json::array();
  for (const auto& p : file.control_poses) cp.push_back(pose_json(p));
  out["control_poses"] = cp;
  if (printed) {
    Json pp = Json::array(), diffs = Json::array();
    double worst = 0;
    for (std::size_t i = 0; i < npose; ++i) {
      pp.push_back(pose_json((*printed)[i]));
      Json d = Json::array();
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
    ev.omega = c.twist ? c.twist->angular_velocity
                       : V3(V3::Constant(std::numeric_limits<double>::quiet_NaN()));
    return ev;
  };
  if (!c0.twist || !c1.twist)
    throw InputError(ptr + "/poses", "the reproduction needs velocity constraints at both ends");
  const EndValues con[2] = {constraint_end(c0), constraint_end(c1)};
  out["constraints"] = {{"t0", end_json(con[0])}, {"t1", end_json(con[1])}};

  // Derived properties: exact and by finite differences.
  const double ts[2] = {t0, t1};
  Json derived = Json::object(), deviations = Json::object();
  auto deviation_json = [&](const EndValues ev[2]) {
    Json d = Json::object();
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
    Json d = Json::object();
    double worst_pose = 0;
    for (int i = 0; i < 2; ++i) {
      const double da = max_abs(exact[i].a - con[i].a),
                   dg = std::abs(exact[i].gamma - con[i].gamma);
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
      const FdRates<double> rates = fd_rates_section6(bez, ts[i], kReproductionStep, scheme);
      fd[i] = exact[i];  // r, a, γ are sampled, not differenced
      fd[i].v = fd_point_velocity(bez, ts[i], ref, kReproductionStep, scheme);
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
      const Json& pt = printed_table[i == 0 ? "t0" : "t1"];
      worst = std::max(
          {worst, max_abs(json_v3(pt["r"]) - exact[i].r), max_abs(json_v3(pt["a"]) - exact[i].a),
           std::abs(pt["gamma"].get<double>() * (degrees ? kPi / 180 : 1.0) - exact[i].gamma),
           max_abs(json_v3(pt["v"]) - exact[i].v), max_abs(json_v3(pt["Omega"]) - exact[i].omega)});
    }
    out["worst_exact_vs_printed_table"] = worst;
  } else {
    out["worst_exact_vs_printed_table"] = nullptr;
  }

  // Bézier vs slerp vs matrix method on the same control poses.
  Json comparison = Json::object();
  auto method_json = [&](const auto& motion, auto velocity_at, auto omega_at, auto rotation_at) {
    Json m = Json::object();
    double worst = 0;
    Json ends = Json::object();
    for (int i = 0; i < 2; ++i) {
      const V3 v = velocity_at(ts[i]), w = omega_at(ts[i]);
      const double dv = (v - con[i].v).norm(), dw = (w - con[i].omega).norm();
      ends[i == 0 ? "t0" : "t1"] = {
          {"v", vec(v)}, {"Omega", vec(w)}, {"v_error", dv}, {"Omega_error", dw}};
      worst = std::max({worst, dv, dw});
    }
    m["end_errors"] = ends;
    m["worst_end_error"] = worst;
    Json pe = Json::array();
    double worst_pose = 0;
    for (const auto& c : spec.poses) {
      const double dr = (body_point_at(motion, c.t, ref) - c.pose.transform_point(ref)).norm();
      const double da = rotation_angle_between(rotation_at(c.t), c.pose.rotation_matrix());
      pe.push_back({{"t", c.t}, {"position_error", dr}, {"rotation_error_rad", da}});
      worst_pose = std::max({worst_pose, dr, da});
    }
    m["pose_errors"] = pe;
    m["worst_pose_error"] = worst_pose;
    m["path_length"] = path_length(motion, ref, t0, t1, kPathLengthSamples);
    m["max_deviation_from_bezier"] =
        max_path_deviation(motion, bez, ref, t0, t1, kPathLengthSamples);
    return m;
  };
  comparison["bezier"] = method_json(
      bez, [&](double t) { return kinematics(bez, t, ref).velocity; },
      [&](double t) { return kinematics(bez, t, ref).angular_velocity_world; },
      [&](double t) { return bez.evaluate(t).rotation_matrix(); });
  comparison["slerp"] = method_json(
      slerp, [&](double t) { return kinematics(slerp, t, ref).velocity; },
      [&](double t) { return kinematics(slerp, t, ref).angular_velocity_world; },
      [&](double t) { return slerp.evaluate(t).rotation_matrix(); });
  comparison["matrix"] = method_json(
      mat, [&](double t) { return mat.velocity(t, ref); },
      [&](double t) { return mat.angular_velocity(t); },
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

  // Every method of the comparison experiment (compare.hpp, as `g4motion compare` runs them) on
  // the example's problem and body, with the same metrics; the energy ratios are to the optimum.
  // The rows leave out the timing columns, which differ from run to run: the package is the same
  // on every run.
  std::vector<std::string> all_methods;
  for (const Method& m : method_registry()) all_methods.push_back(m.name);
  CompareOptions compare_options;
  compare_options.profiles = true;
  compare_options.profile_samples = kPathPlotSamples;
  CompareProblem problem = problem_from_spec(spec, ptr.substr(ptr.rfind('/') + 1));
  // The paper's signs: its additive motions are built from the poses as printed (sign_rule.hpp).
  problem.sign_rule = fitting::PoseSignRule::given;
  const ProblemResult compared = compare_problem(problem, all_methods, compare_options);
  out["body"] = body_json(problem.body);
  Json methods = Json::object();
  for (const MethodRow& row : compared.rows) methods[row.method] = method_row_json(row, false);
  out["methods"] = methods;

  // Samples for the figures.
  Json samples = Json::object();
  Json tsamp = Json::array();
  for (int i = 0; i < kPathPlotSamples; ++i)
    tsamp.push_back(t0 + (t1 - t0) * i / (kPathPlotSamples - 1));
  samples["t"] = tsamp;
  samples["bezier"] = sampled_paths_json(bez, t0, t1, ref);
  samples["slerp"] = sampled_paths_json(slerp, t0, t1, ref);
  samples["matrix"] = sampled_paths_json(mat, t0, t1, ref);
  // The figures draw the methods the paper compares with beside the three of the comparison
  // section, with their legend labels.
  for (const MethodProfile& p : compared.profiles) {
    const Method& m = find_method(p.method);
    if (!m.has(MethodRole::paper_comparison)) continue;
    samples[p.method] = paths_json(p.paths);
    samples[p.method]["label"] = m.label;
  }
  out["samples"] = samples;
  Json frames = Json::array();
  for (std::size_t i = 0; i < npose; ++i) {
    const Pose<double>& p = file.control_poses[i];
    const double ti = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(npose - 1);
    Json f = {{"t", ti}, {"control_pose_origin", vec(p.transform_point(ref))}};
    Json ax = Json::array(), mx = Json::array();
    for (int k = 0; k < 3; ++k) {
      ax.push_back(vec(p.transform_point(V3(ref + V3::Unit(k)))));
      mx.push_back(vec(body_point_at(bez, ti, V3(ref + V3::Unit(k)))));
    }
    f["control_pose_axes"] = ax;
    f["motion_origin"] = vec(body_point_at(bez, ti, ref));
    f["motion_axes"] = mx;
    frames.push_back(f);
  }
  out["frames"] = frames;

  // The reconstructions (conventions.md, "The examples' inputs as reconstructed").
  Json notes = Json::object();
  if (printed && spec.poses.size() > 2) {
    // Interior poses as implied by the printed control poses: S(t_k) of the printed motion.
    const BezierMotion<double> pm(*printed, t0, t1);
    Json inferred = Json::array();
    for (std::size_t k = 1; k + 1 < spec.poses.size(); ++k) {
      const auto& c = spec.poses[k];
      inferred.push_back(
          {{"t", c.t},
           {"input_position", vec(c.pose.transform_point(ref))},
           {"position_from_printed_poses", vec(pm.evaluate(c.t).transform_point(ref))}});
    }
    notes["interior_positions_from_printed_poses"] = inferred;
  }
  for (const Variant& v : variants) {
    // An extra solve (e.g. with the rounded values a text prints), compared with the printed poses.
    const std::vector<Pose<double>> vp = solve_variant(spec_json, v, ptr);
    double worst = 0;
    for (std::size_t i = 0; i < npose; ++i)
      for (int k = 0; k < 8; ++k) worst = std::max(worst, std::abs((*printed)[i][k] - vp[i][k]));
    Json n = v.fields;
    n["worst_control_pose_difference"] = worst;
    notes[v.name] = n;
  }
  out["notes"] = notes;
  return out;
}

ReproductionResult reproduce_examples(const Json& doc, const std::string& examples_path) {
  if (!doc.is_object()) throw InputError("", "the examples file must be a JSON object");
  if (!doc.contains("examples") || !doc["examples"].is_object() || doc["examples"].empty())
    throw InputError("/examples", "missing, not an object, or empty");
  const ReportData report_data = read_report_data(doc);
  ReproductionResult r;
  Json& results = r.results;
  results["generator"] = "g4motion reproduce";
  results["paper"] = doc.contains("paper") ? doc["paper"] : Json();
  results["examples_file"] = examples_path;
  results["basis_order"] = {"1", "eps e01", "eps e02", "eps e03", "e12", "e13", "e23", "eps e0123"};
  results["finite_difference_step"] = kReproductionStep;
  results["deviation_measure"] =
      "largest absolute component difference of v and Omega from the constraints (t=0 and t=1)";
  results["matrix_method"] =
      "sum of Bernstein-weighted 4x4 matrices of the control poses; 3x3 block projected onto SO(3) "
      "by "
      "polar decomposition (SVD); exact derivatives";
  results["examples"] = Json::object();
  for (auto it = doc["examples"].begin(); it != doc["examples"].end(); ++it)
    results["examples"][it.key()] =
        reproduce_example(it.value(), "/examples/" + io::escape_pointer(it.key()));
  // The extension beyond the paper (reproduction.hpp), for the example it is about.
  results["extensions"] = Json::object();
  if (doc["examples"].contains(kZeroEndAccelerationExample)) {
    const std::string name = kZeroEndAccelerationExample;
    Json ext = zero_end_acceleration_extension(doc["examples"][name],
                                               "/examples/" + io::escape_pointer(name));
    ext["example"] = name;
    results["extensions"][kZeroEndAccelerationKey] = std::move(ext);
  }
  std::string where;
  if (io::find_non_finite(results, where))
    throw InputError("", "a computed value is not finite (" + where + ")");
  r.report = reproduction_report(results, report_data, examples_path);
  return r;
}

ReproductionResult reproduce_examples_file(const std::string& path) {
  return reproduce_examples(io::parse_spec_text(io::read_text_file(path)), path);
}

std::string results_text(const Json& results) { return results.dump(1) + "\n"; }

}  // namespace g4motion::experiments
