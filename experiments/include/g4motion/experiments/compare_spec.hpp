// A spec file (io/spec.hpp) as a comparison problem (fitting/compare_problem.hpp).
#pragma once

#include <string>

#include "g4motion/fitting/compare_problem.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::experiments {

using fitting::CompareProblem;

/// A spec's poses, reference point and body (io::body_or_default), named `name`. A spec with
/// accelerations is refused (io::InputError at the first): the compared methods meet poses and
/// velocities only.
CompareProblem problem_from_spec(const io::SolveSpec& spec, const std::string& name);

/// The spec file's name without its directory and ".json".
std::string problem_name_of_path(const std::string& path);

}  // namespace g4motion::experiments
