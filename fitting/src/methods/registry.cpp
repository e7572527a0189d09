// The registry (methods.hpp): the list of methods, in the order of results.csv, and the lookups.
#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "g4motion/fitting/methods.hpp"

// One line per method: NAME has its file methods/NAME.cpp defining Method NAME_method().
#define G4MOTION_REGISTERED_METHODS(X) \
  X(g4_bezier)                         \
  X(g4_bspline)                        \
  X(slerp_same_poses)                  \
  X(screw_bezier)                      \
  X(product_bezier)                    \
  X(belta_kumar)                       \
  X(zefran_kumar)

namespace g4motion::fitting {

namespace methods {
#define G4MOTION_DECLARE_METHOD(name) Method name##_method();
G4MOTION_REGISTERED_METHODS(G4MOTION_DECLARE_METHOD)
#undef G4MOTION_DECLARE_METHOD
}  // namespace methods

std::string_view to_string(MethodRole role) {
  switch (role) {
    case MethodRole::reference_optimum:
      return "reference_optimum";
    case MethodRole::path_reference:
      return "path_reference";
    case MethodRole::expensive:
      return "expensive";
    case MethodRole::rebuild_for_frame_changes:
      return "rebuild_for_frame_changes";
    case MethodRole::paper_comparison:
      return "paper_comparison";
  }
  return "";
}

std::string_view to_string(MethodProperty property) {
  switch (property) {
    case MethodProperty::meets_constraints:
      return "meets_constraints";
    case MethodProperty::world_invariant:
      return "world_invariant";
    case MethodProperty::body_invariant:
      return "body_invariant";
    case MethodProperty::sign_invariant:
      return "sign_invariant";
  }
  return "";
}

bool Method::has(MethodRole role) const {
  return std::find(roles.begin(), roles.end(), role) != roles.end();
}

bool Method::claims(MethodProperty property) const {
  return std::find(properties.begin(), properties.end(), property) != properties.end();
}

namespace {

std::vector<Method> make_registry() {
  std::vector<Method> r;
#define G4MOTION_REGISTER_METHOD(name) r.push_back(methods::name##_method());
  G4MOTION_REGISTERED_METHODS(G4MOTION_REGISTER_METHOD)
#undef G4MOTION_REGISTER_METHOD
  // The unique roles are held by one method at most.
  for (const MethodRole role : {MethodRole::reference_optimum, MethodRole::path_reference})
    if (std::count_if(r.begin(), r.end(), [&](const Method& m) { return m.has(role); }) > 1)
      throw std::logic_error("more than one method claims the role " +
                             std::string(to_string(role)));
  return r;
}

}  // namespace

const std::vector<Method>& method_registry() {
  static const std::vector<Method> registry = make_registry();
  return registry;
}

const Method& find_method(std::string_view name) {
  for (const Method& m : method_registry())
    if (m.name == name) return m;
  std::string known;
  for (const Method& m : method_registry()) known += (known.empty() ? "" : ", ") + m.name;
  throw std::invalid_argument("unknown method '" + std::string(name) + "' (known: " + known + ")");
}

const Method* method_with(MethodRole role) {
  for (const Method& m : method_registry())
    if (m.has(role)) return &m;
  return nullptr;
}

std::vector<std::string> default_methods() {
  std::vector<std::string> out;
  for (const Method& m : method_registry())
    if (!m.has(MethodRole::expensive)) out.push_back(m.name);
  return out;
}

std::vector<std::string> parse_method_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    const std::string name = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    if (name.empty()) throw std::invalid_argument("empty method name in '" + list + "'");
    (void)find_method(name);
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw std::invalid_argument("method '" + name + "' given twice");
    out.push_back(name);
  }
  if (out.empty()) throw std::invalid_argument("no method given");
  return out;
}

}  // namespace g4motion::fitting
