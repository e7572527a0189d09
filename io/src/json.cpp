#include "g4motion/io/json.hpp"

#include "g4motion/io/limits.hpp"

#include <cmath>
#include <set>

namespace g4motion::io {

std::string escape_pointer(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

Json parse_json(const std::string& text, std::string_view syntax_prefix) {
  // Track the JSON pointer of the value being parsed, so that a number that overflows double
  // (nlohmann reports it while lexing) or too deep a nesting names its field.
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys;  ///< the keys of the object so far (duplicates are refused)
  };
  if (text.size() > limits::kMaxInputBytes)
    throw InputError("", "the input is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                             std::to_string(limits::kMaxInputBytes >> 20) + " MiB for one input");
  std::vector<Frame> stack;
  auto pointer = [&] {
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.array ? std::to_string(f.index) : escape_pointer(f.key));
    return p;
  };
  auto value_done = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  try {
    return Json::parse(text, [&](int depth, Json::parse_event_t event, Json& parsed) {
      if (depth > kMaxJsonDepth)
        throw InputError(pointer(), "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
      switch (event) {
        case Json::parse_event_t::object_start: stack.push_back({false, 0, "", {}}); break;
        case Json::parse_event_t::array_start: stack.push_back({true, 0, "", {}}); break;
        case Json::parse_event_t::key:
          if (!stack.empty() && parsed.is_string()) {
            Frame& object = stack.back();
            object.key = parsed.get<std::string>();
            // nlohmann keeps the last of duplicate keys silently; a reader would then see another
            // document than its author does.
            if (!object.keys.insert(object.key).second)
              throw InputError(pointer(), "duplicate key \"" + object.key +
                                              "\" (each key may appear once in an object)");
          }
          break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end:
          if (!stack.empty()) stack.pop_back();
          value_done();
          break;
        case Json::parse_event_t::value: value_done(); break;
      }
      return true;
    });
  } catch (const Json::parse_error& e) {
    throw InputError("", std::string(syntax_prefix) + ": " + e.what());
  } catch (const Json::out_of_range& e) {
    throw InputError(pointer(), std::string("number out of the range of double: ") + e.what());
  } catch (const Json::exception& e) {
    throw InputError(pointer(), std::string("invalid JSON: ") + e.what());
  }
}

double read_number(const Json& j, const std::string& pointer) {
  if (!j.is_number()) throw InputError(pointer, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InputError(pointer, "expected a finite number");
  return x;
}

Vector3<double> read_vector3(const Json& j, const std::string& pointer) {
  if (!j.is_array() || j.size() != 3) throw InputError(pointer, "expected an array of 3 numbers");
  return {read_number(j[0], pointer + "/0"), read_number(j[1], pointer + "/1"), read_number(j[2], pointer + "/2")};
}

std::vector<double> read_numbers(const Json& j, const std::string& pointer, std::size_t expected) {
  if (!j.is_array()) throw InputError(pointer, "expected an array of " + std::to_string(expected) + " numbers");
  if (expected != 0 && j.size() != expected)
    throw InputError(pointer, "expected " + std::to_string(expected) + " numbers, got " + std::to_string(j.size()));
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(read_number(j[i], pointer + "/" + std::to_string(i)));
  return out;
}

const Json& require_field(const Json& obj, const char* key, const std::string& pointer) {
  if (!obj.contains(key)) throw InputError(pointer + "/" + key, "missing");
  return obj.at(key);
}

void reject_unknown_fields(const Json& obj, const std::string& pointer,
                           std::initializer_list<std::string_view> allowed, const std::string& detail) {
  for (const auto& [key, value] : obj.items()) {
    (void)value;
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    if (!known) throw InputError(pointer + "/" + escape_pointer(key), "unknown field" + detail);
  }
}

bool find_non_finite(const Json& j, std::string& where, const std::string& pointer) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) {
      where = pointer;
      return true;
    }
    return false;
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (find_non_finite(j[i], where, pointer + "/" + std::to_string(i))) return true;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (find_non_finite(it.value(), where, pointer + "/" + it.key())) return true;
  }
  return false;
}

}  // namespace g4motion::io
