#include "g4motion/io/motion_file.hpp"

#include <string>

#include "g4motion/io/files.hpp"
#include "g4motion/io/limits.hpp"

namespace g4motion::io {

MotionFile parse_motion_file(const Json& j) {
  if (!j.is_object()) throw InputError("", "a motion file must be a JSON object");
  reject_unknown_fields(j, "",
                        {"motion", "degree", "control_poses", "knots", "domain", "reference_point",
                         "comment", "metadata"},
                        "");
  MotionFile m;
  if (!j.contains("motion"))
    throw InputError("/motion", "missing (\"bezier\", \"bspline\" or \"slerp\")");
  if (!j["motion"].is_string() ||
      (j["motion"] != "bezier" && j["motion"] != "bspline" && j["motion"] != "slerp"))
    throw InputError("/motion", "must be \"bezier\", \"bspline\" or \"slerp\"");
  m.kind = j["motion"].get<std::string>();

  if (!j.contains("degree")) throw InputError("/degree", "missing");
  const auto& jd = j["degree"];
  if (!jd.is_number_integer()) throw InputError("/degree", "expected an integer");
  const auto degree = jd.get<long long>();
  if (degree < 1 || degree > kMaxDegree)
    throw InputError("/degree", "must be between 1 and " + std::to_string(kMaxDegree));
  m.degree = static_cast<int>(degree);

  if (!j.contains("control_poses")) throw InputError("/control_poses", "missing");
  const auto& jp = j["control_poses"];
  if (!jp.is_array()) throw InputError("/control_poses", "expected an array of poses");
  const std::size_t n_poses = jp.size();
  if (n_poses > limits::kMaxPoses)
    throw InputError("/control_poses", std::to_string(n_poses) +
                                           " control poses, more than the limit of " +
                                           std::to_string(limits::kMaxPoses));
  if (m.kind != "bspline" && n_poses != static_cast<std::size_t>(m.degree) + 1)
    throw InputError("/control_poses", "a degree-" + std::to_string(m.degree) + " " + m.kind +
                                                " motion needs " + std::to_string(m.degree + 1) +
                                                " control poses, got " + std::to_string(n_poses));
  if (m.kind == "bspline" && n_poses < static_cast<std::size_t>(m.degree) + 1)
    throw InputError("/control_poses", "a degree-" + std::to_string(m.degree) +
                                           " B-spline needs at least " +
                                           std::to_string(m.degree + 1) + " control poses, got " +
                                           std::to_string(n_poses));
  for (std::size_t i = 0; i < n_poses; ++i) {
    const std::string ptr = "/control_poses/" + std::to_string(i);
    const std::vector<double> c = read_numbers(jp[i], ptr, 8);
    Pose<double> p(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]);
    if (m.kind == "slerp" && !(p.norm().scalar > 0.0))
      throw InputError(ptr,
                       "a slerp control pose needs a non-zero rotational part (weight S̄S > 0)");
    m.control_poses.push_back(p);
  }

  if (m.kind == "bspline") {
    if (!j.contains("knots")) throw InputError("/knots", "missing (required for a bspline)");
    const std::size_t expected = n_poses + static_cast<std::size_t>(m.degree) + 1;
    if (!j["knots"].is_array()) throw InputError("/knots", "expected an array of numbers");
    if (j["knots"].size() != expected)
      throw InputError("/knots", "expected " + std::to_string(expected) +
                                          " knots (control poses + degree + 1), got " +
                                          std::to_string(j["knots"].size()));
    m.knots = read_numbers(j["knots"], "/knots", expected);
    for (std::size_t i = 1; i < m.knots.size(); ++i)
      if (m.knots[i] < m.knots[i - 1])
        throw InputError("/knots/" + std::to_string(i), "knots must be non-decreasing");
    m.t0 = m.knots[static_cast<std::size_t>(m.degree)];
    m.t1 = m.knots[n_poses];
    if (!(m.t1 > m.t0))
      throw InputError("/knots", "the domain [knots[degree], knots[poses]] is empty");
  } else if (j.contains("knots")) {
    throw InputError("/knots", "only a bspline motion has knots");
  }

  if (j.contains("domain")) {
    const std::vector<double> d = read_numbers(j["domain"], "/domain", 2);
    if (!(d[1] > d[0])) throw InputError("/domain", "needs t0 < t1");
    if (m.kind == "bspline" && (d[0] != m.t0 || d[1] != m.t1))
      throw InputError("/domain", "a bspline's domain is [knots[degree], knots[poses]]");
    m.t0 = d[0];
    m.t1 = d[1];
  }
  if (j.contains("reference_point")) {
    const std::vector<double> r = read_numbers(j["reference_point"], "/reference_point", 3);
    m.reference_point = Vector3<double>(r[0], r[1], r[2]);
  }
  (void)make_motion(m);  // the remaining checks (knot multiplicities)
  return m;
}

MotionFile parse_motion_file_text(const std::string& text) {
  return parse_motion_file(parse_json(text, "not valid JSON"));
}

MotionFile read_motion_file(const std::string& path) {
  return parse_motion_file_text(read_text_file(path));
}

Json to_json(const MotionFile& m) {
  Json j;
  j["motion"] = m.kind;
  j["degree"] = m.degree;
  Json poses = Json::array();
  for (const auto& p : m.control_poses) {
    Json c = Json::array();
    for (int i = 0; i < 8; ++i) c.push_back(p[i]);
    poses.push_back(c);
  }
  j["control_poses"] = poses;
  if (m.kind == "bspline") j["knots"] = m.knots;
  j["domain"] = {m.t0, m.t1};
  j["reference_point"] = {m.reference_point.x(), m.reference_point.y(), m.reference_point.z()};
  return j;
}

std::string motion_file_text(const MotionFile& m) { return to_json(m).dump(2) + "\n"; }

void write_motion_file(const std::string& path, const MotionFile& m) {
  write_file_atomically(path, motion_file_text(m));
}

MotionFile make_motion_file(const BezierMotion<double>& b, const Vector3<double>& r) {
  return {"bezier", b.degree(), b.control_poses(), {}, b.t0(), b.t1(), r};
}
MotionFile make_motion_file(const BSplineMotion<double>& b, const Vector3<double>& r) {
  return {"bspline", b.degree(), b.control_poses(), b.knots(), b.t0(), b.t1(), r};
}
MotionFile make_motion_file(const SlerpMotion<double>& b, const Vector3<double>& r) {
  return {"slerp", b.degree(), b.control_poses(), {}, b.t0(), b.t1(), r};
}

AnyMotion make_motion(const MotionFile& m) {
  try {
    if (m.kind == "bezier") return BezierMotion<double>(m.control_poses, m.t0, m.t1);
    if (m.kind == "slerp") return SlerpMotion<double>(m.control_poses, m.t0, m.t1);
    if (m.kind == "bspline") return BSplineMotion<double>(m.control_poses, m.knots, m.degree);
  } catch (const std::invalid_argument& e) {
    throw InputError(m.kind == "bspline" ? "/knots" : "/control_poses", e.what());
  }
  throw InputError("/motion", "must be \"bezier\", \"bspline\" or \"slerp\"");
}

}  // namespace g4motion::io
