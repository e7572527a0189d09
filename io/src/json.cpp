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

namespace {

// The strictness checks of parse_json as a SAX pass over the text, before the DOM is built: the
// JSON pointer of the value being read (for errors), the nesting depth, duplicate keys, and
// numbers beyond double (nlohmann reports those as a parse error of kind out_of_range). A SAX pass
// keeps this linear: nlohmann's DOM parser with a callback scans the parent container at the end
// of every object (3.11), which made a spec of 10⁶ poses take minutes.
class StrictnessCheck : public nlohmann::json_sax<Json> {
 public:
  explicit StrictnessCheck(std::string_view syntax_prefix) : syntax_prefix_(syntax_prefix) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& object = stack_.back();
    object.key = k;
    // nlohmann keeps the last of duplicate keys silently; a reader would then see another
    // document than its author does.
    if (!object.keys.insert(k).second)
      throw InputError(pointer(),
                       "duplicate key \"" + k + "\" (each key may appear once in an object)");
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    if (dynamic_cast<const Json::out_of_range*>(&e) != nullptr)
      throw InputError(pointer(), std::string("number out of the range of double: ") + e.what());
    throw InputError("", std::string(syntax_prefix_) + ": " + e.what());
  }

 private:
  struct Frame {
    bool array;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;  ///< the keys of the object so far
  };
  std::string pointer() const {
    std::string p;
    for (const Frame& f : stack_)
      p += "/" + (f.array ? std::to_string(f.index) : escape_pointer(f.key));
    return p;
  }
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool open(bool array) {
    if (static_cast<int>(stack_.size()) >= kMaxJsonDepth)
      throw InputError(pointer(),
                       "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
    stack_.push_back({array, 0, "", {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }

  std::string_view syntax_prefix_;
  std::vector<Frame> stack_;
};

}  // namespace

Json parse_json(const std::string& text, std::string_view syntax_prefix) {
  if (text.size() > limits::kMaxInputBytes)
    throw InputError("", "the input is " + std::to_string(text.size()) +
                             " bytes, more than the limit of " +
                             std::to_string(limits::kMaxInputBytes >> 20) + " MiB for one input");
  StrictnessCheck check(syntax_prefix);
  (void)Json::sax_parse(text, &check);
  // The text is valid and within the rules: the DOM parser cannot fail now.
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError("", std::string("invalid JSON: ") + e.what());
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
  return {read_number(j[0], pointer + "/0"), read_number(j[1], pointer + "/1"),
          read_number(j[2], pointer + "/2")};
}

std::vector<double> read_numbers(const Json& j, const std::string& pointer, std::size_t expected) {
  if (!j.is_array())
    throw InputError(pointer, "expected an array of " + std::to_string(expected) + " numbers");
  if (expected != 0 && j.size() != expected)
    throw InputError(pointer, "expected " + std::to_string(expected) + " numbers, got " +
                                  std::to_string(j.size()));
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(read_number(j[i], pointer + "/" + std::to_string(i)));
  return out;
}

const Json& require_field(const Json& obj, const char* key, const std::string& pointer) {
  if (!obj.contains(key)) throw InputError(pointer + "/" + key, "missing");
  return obj.at(key);
}

void reject_unknown_fields(const Json& obj, const std::string& pointer,
                           std::initializer_list<std::string_view> allowed,
                           const std::string& detail) {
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
