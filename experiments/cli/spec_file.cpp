#include "spec_file.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace g4motion::cli {

namespace {

using nlohmann::json;

double number(const json& j, const std::string& ptr) {
  if (!j.is_number()) throw SpecError(ptr, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw SpecError(ptr, "expected a finite number");
  return x;
}

Vector3<double> vec3(const json& j, const std::string& ptr) {
  if (!j.is_array() || j.size() != 3) throw SpecError(ptr, "expected an array of 3 numbers");
  return {number(j[0], ptr + "/0"), number(j[1], ptr + "/1"), number(j[2], ptr + "/2")};
}

const json& required(const json& obj, const char* key, const std::string& ptr) {
  if (!obj.contains(key)) throw SpecError(ptr + "/" + key, "missing");
  return obj.at(key);
}

// JSON pointer escaping of a key (RFC 6901).
std::string escape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

}  // namespace

json parse_spec_text(const std::string& text) {
  constexpr int kMaxDepth = 64;
  // Track the JSON pointer of the value being parsed, so that a number that overflows double
  // (nlohmann reports it while lexing) names its field.
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::vector<Frame> stack;
  auto pointer = [&] {
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.array ? std::to_string(f.index) : escape(f.key));
    return p;
  };
  auto value_done = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  try {
    return json::parse(text, [&](int depth, json::parse_event_t event, json& parsed) {
      if (depth > kMaxDepth) throw SpecError(pointer(), "JSON nested more than 64 levels deep");
      switch (event) {
        case json::parse_event_t::object_start: stack.push_back({false, 0, ""}); break;
        case json::parse_event_t::array_start: stack.push_back({true, 0, ""}); break;
        case json::parse_event_t::key:
          if (!stack.empty() && parsed.is_string()) stack.back().key = parsed.get<std::string>();
          break;
        case json::parse_event_t::object_end:
        case json::parse_event_t::array_end:
          if (!stack.empty()) stack.pop_back();
          value_done();
          break;
        case json::parse_event_t::value: value_done(); break;
      }
      return true;
    });
  } catch (const json::parse_error& e) {
    throw SpecError("", std::string("malformed JSON: ") + e.what());
  } catch (const json::out_of_range& e) {
    throw SpecError(pointer(), std::string("number out of the range of double: ") + e.what());
  } catch (const json::exception& e) {
    throw SpecError(pointer(), std::string("invalid JSON: ") + e.what());
  }
}

SolveSpec parse_spec(const json& j) {
  if (!j.is_object()) throw SpecError("", "a spec must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (key != "motion" && key != "degree" && key != "reference_point" && key != "angle_unit" &&
        key != "poses")
      throw SpecError("/" + escape(key), "unknown field (expected motion, degree, reference_point, "
                                         "angle_unit, poses)");
  }
  SolveSpec s;
  if (j.contains("motion")) {
    const json& m = j["motion"];
    if (!m.is_string() || (m != "bezier" && m != "bspline"))
      throw SpecError("/motion", "must be \"bezier\" or \"bspline\"");
    s.motion = m.get<std::string>();
  }
  if (j.contains("degree")) {
    const json& d = j["degree"];
    if (!d.is_number_integer()) throw SpecError("/degree", "expected an integer");
    const long long n = d.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(
                                                     d.get<std::uint64_t>(), 1u << 30))
                                               : d.get<long long>();
    const int lo = s.motion == "bspline" ? 3 : 1;
    if (n < lo || n > kMaxDegree)
      throw SpecError("/degree", "must be between " + std::to_string(lo) + " and " +
                                     std::to_string(kMaxDegree) + " for a " + s.motion + " motion");
    s.degree = static_cast<int>(n);
  }
  if (j.contains("reference_point")) s.reference_point = vec3(j["reference_point"], "/reference_point");
  double unit = 1.0;
  if (j.contains("angle_unit")) {
    const json& u = j["angle_unit"];
    if (!u.is_string() || (u != "rad" && u != "deg"))
      throw SpecError("/angle_unit", "must be \"rad\" or \"deg\"");
    if (u == "deg") unit = std::numbers::pi / 180.0;
  }
  const json& poses = required(j, "poses", "");
  if (!poses.is_array()) throw SpecError("/poses", "expected an array of poses");
  if (poses.size() < 2) throw SpecError("/poses", "at least two poses are required, got " + std::to_string(poses.size()));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string ptr = "/poses/" + std::to_string(i);
    const json& p = poses[i];
    if (!p.is_object()) throw SpecError(ptr, "expected an object");
    for (const auto& [key, value] : p.items()) {
      (void)value;
      if (key != "t" && key != "position" && key != "axis" && key != "angle" && key != "velocity" &&
          key != "angular_velocity")
        throw SpecError(ptr + "/" + escape(key),
                        "unknown field (expected t, position, axis, angle, velocity, angular_velocity)");
    }
    fitting::PoseConstraint c;
    c.t = number(required(p, "t", ptr), ptr + "/t");
    if (i > 0 && !(c.t > s.poses.back().t))
      throw SpecError(ptr + "/t", "t must be strictly increasing (previous t = " +
                                      std::to_string(s.poses.back().t) + ")");
    const Vector3<double> r = vec3(required(p, "position", ptr), ptr + "/position");
    Vector3<double> a = vec3(required(p, "axis", ptr), ptr + "/axis");
    const double angle = number(required(p, "angle", ptr), ptr + "/angle") * unit;
    const double an = a.norm();
    if (!std::isfinite(an) || !std::isfinite(angle))
      throw SpecError(ptr + "/axis", "the axis is too large to normalize");
    if (an == 0.0) {
      if (angle != 0.0) throw SpecError(ptr + "/axis", "a zero axis needs a zero angle");
      a = Vector3<double>(0, 0, 1);
    } else {
      a /= an;
    }
    c.pose = Pose<double>::from_position_axis_angle(r, a, angle);
    if (!c.pose.is_finite()) throw SpecError(ptr, "the pose is not finite in double precision");
    const bool hv = p.contains("velocity"), hw = p.contains("angular_velocity");
    if (hv != hw)
      throw SpecError(ptr + (hv ? "/angular_velocity" : "/velocity"),
                      "missing: velocity and angular_velocity come together");
    if (hv) c.twist = fitting::Twist{vec3(p["velocity"], ptr + "/velocity"),
                                     vec3(p["angular_velocity"], ptr + "/angular_velocity")};
    s.poses.push_back(c);
  }
  return s;
}

}  // namespace g4motion::cli
