// The one translation of what the fitting layer throws on a spec's constraints into the io errors
// the command line reports (with an exit status) and the Python module raises (as its exception
// classes). The JSON pointer and the class come from the error's data — ConstraintError's kind,
// index, field and suggested degree — never from its message:
//
//   kind               class (exit status)            pointer
//   invalid            InputError (2)                 the field (below)
//   degree_too_small   InputError (2)                 /degree
//   infeasible         InfeasibleEndError (3)         the field; degree(): the suggested degree
//                                                     when one up to kMaxDegree works
//   unsupported        UnmetConstraintError (3)       the field
//   singular           UnmetConstraintError (3)       /poses ("; try another degree or move the
//                                                     interior parameters" appended)
//
// The field of constraint i is /poses/i/<name> for t, velocity, angular_velocity, acceleration and
// angular_acceleration, /poses/i for the pose or the constraint as a whole; without an index, and
// for the knots (made from every t), /poses; the degree is /degree. Theorem 5.1 refused directly
// (fitting::InfeasibleEndError, with |Ω| and the rate) is an InfeasibleEndError at /poses; other
// std::invalid_argument and std::domain_error are an InputError and an UnmetConstraintError at
// /poses. io errors pass unchanged.
#pragma once

#include <string>
#include <utility>

#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::app {

/// The JSON pointer of the spec field a ConstraintError is about (see the file comment).
std::string spec_pointer(const fitting::ConstraintError& e);

/// Rethrows the exception being handled as the io error of the file comment; call it only inside
/// a catch block.
[[noreturn]] void rethrow_as_spec_error();

/// f() with what it throws on the constraints translated (rethrow_as_spec_error).
template <class F>
decltype(auto) with_spec_errors(F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (...) {
    rethrow_as_spec_error();
  }
}

}  // namespace g4motion::app
