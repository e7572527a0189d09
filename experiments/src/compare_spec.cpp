// Spec files as comparison problems (compare_spec.hpp).
#include "g4motion/experiments/compare_spec.hpp"

#include <filesystem>
#include <string>

#include "g4motion/io/errors.hpp"

namespace g4motion::experiments {

CompareProblem problem_from_spec(const io::SolveSpec& spec, const std::string& name) {
  // The matrix, Lie-group and optimal methods take poses and velocities only: a spec with
  // accelerations would be compared on constraints some methods ignore.
  for (std::size_t i = 0; i < spec.poses.size(); ++i)
    if (spec.poses[i].rate)
      throw io::InputError(
          "/poses/" + std::to_string(i) + "/acceleration",
          "compare does not take accelerations (the compared methods meet poses and "
          "velocities only); solve this spec with g4motion solve");
  CompareProblem p;
  p.name = name;
  p.problem.poses = spec.poses;
  p.problem.reference_point = spec.reference_point;
  p.body = io::body_or_default(spec);
  if (spec.sign_rule) p.sign_rule = *spec.sign_rule;
  return p;
}

std::string problem_name_of_path(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  if (name.size() > 5 && name.ends_with(".json")) name.resize(name.size() - 5);
  return name;
}

}  // namespace g4motion::experiments
