// The one error hierarchy of g4motion's readers, writers and commands, and its one map to process
// exit statuses. Nothing in the io layer prints: every failure is one of these exceptions, and a
// command turns it into a message on standard error and exit_status().
//
//   Error (std::runtime_error)           status
//   ├── IoError                          1  a file or stream could not be read or written
//   ├── InputError                       2  invalid input, located by a JSON pointer
//   │   └── UnmetConstraintError         3  valid input whose constraints cannot be met as asked
//   │       └── InfeasibleEndError       3  an end (Theorem 5.1, or its accelerations) with no unit
//   │                                       solution at this degree; says the degree that works
//   └── SourceError                      2  an expression (g4motion calc) error at a character offset
//       ├── CalcParseError (calc_parser.hpp)  a malformed expression
//       └── CalcEvalError (calc.hpp)          an expression that cannot be evaluated
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace g4motion::io {

/// Process exit statuses of the g4motion commands.
enum class ExitStatus : int { ok = 0, io_error = 1, invalid_input = 2, unmet_constraints = 3 };

/// The base of every error the io layer and the commands report.
class Error : public std::runtime_error {
 public:
  Error(ExitStatus status, const std::string& what) : std::runtime_error(what), status_(status) {}
  ExitStatus status() const noexcept { return status_; }

 private:
  ExitStatus status_;
};

/// A file or stream that could not be read or written (exit status 1).
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(ExitStatus::io_error, message) {}
};

/// Invalid input located by the JSON pointer of the offending field (RFC 6901; "" is the whole
/// document). what() is "<pointer>: <message>", with "(document)" for the empty pointer.
class InputError : public Error {
 public:
  InputError(std::string pointer, const std::string& message)
      : InputError(ExitStatus::invalid_input, std::move(pointer), message) {}
  const std::string& pointer() const noexcept { return pointer_; }
  const std::string& message() const noexcept { return message_; }
  /// The same error with `prefix` put before its pointer (a document embedded in another).
  InputError under(const std::string& prefix) const { return InputError(prefix + pointer_, message_); }
  /// Where the error is below the field at `pointer`: the rest of its pointer ("" for that field
  /// itself, "/1" for its element 1), unset when it is elsewhere. A relation of JSON pointers
  /// (RFC 6901: whole reference tokens), for a document assembled from parts.
  std::optional<std::string> below(const std::string& pointer) const {
    if (pointer_.compare(0, pointer.size(), pointer) != 0) return std::nullopt;
    if (pointer_.size() > pointer.size() && pointer_[pointer.size()] != '/') return std::nullopt;
    return pointer_.substr(pointer.size());
  }

 protected:
  InputError(ExitStatus status, std::string pointer, const std::string& message)
      : Error(status, (pointer.empty() ? std::string("(document)") : pointer) + ": " + message),
        pointer_(std::move(pointer)),
        message_(message) {}

 private:
  std::string pointer_;
  std::string message_;
};

/// Constraints that are valid but cannot be met as asked (exit status 3), located like InputError
/// at the field at fault; the message says what would work.
class UnmetConstraintError : public InputError {
 public:
  UnmetConstraintError(std::string pointer, const std::string& message)
      : InputError(ExitStatus::unmet_constraints, std::move(pointer), message) {}
};

/// An end velocity or acceleration with no unit solution at the degree asked for (Theorem 5.1:
/// |Ω| ≥ 2n/(t1 − t0); past it, |B_r| ≥ 1 for the third control pose), located at the field at
/// fault. degree() is the smallest degree that meets every constraint, unset when none up to
/// kMaxDegree does or the motion kind has none to offer; omega_norm() and rate() are |Ω| and the
/// end rate n/(t1 − t0) when the error comes from Theorem 5.1 alone (an end control pose built
/// directly, not through a spec).
class InfeasibleEndError : public UnmetConstraintError {
 public:
  InfeasibleEndError(std::string pointer, const std::string& message, std::optional<int> degree,
                     std::optional<double> omega_norm = {}, std::optional<double> rate = {})
      : UnmetConstraintError(std::move(pointer), message),
        degree_(degree),
        omega_norm_(omega_norm),
        rate_(rate) {}
  std::optional<int> degree() const noexcept { return degree_; }
  std::optional<double> omega_norm() const noexcept { return omega_norm_; }
  std::optional<double> rate() const noexcept { return rate_; }

 private:
  std::optional<int> degree_;
  std::optional<double> omega_norm_, rate_;
};

/// An error in an expression (g4motion calc) at a character offset: what() is the message alone;
/// position() is the 0-based offset of the offending character in the source.
class SourceError : public Error {
 public:
  SourceError(std::size_t position, const std::string& message)
      : Error(ExitStatus::invalid_input, message), position_(position) {}
  std::size_t position() const noexcept { return position_; }

 private:
  std::size_t position_;
};

/// The exit status for an error: its own for io::Error, 2 (invalid input) for std::invalid_argument
/// and std::domain_error escaping a library call on user data, 1 for anything else.
int exit_status(const std::exception& e) noexcept;

}  // namespace g4motion::io
