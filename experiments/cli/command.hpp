// What every subcommand shares: a CLI11 parser with the command's own usage text, and the map from
// errors to messages and exit statuses (io/errors.hpp). A subcommand parses, calls the library and
// reports; it holds no algorithm.
#pragma once

#include <cstdint>
#include <exception>
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace g4motion::cli {

/// A usage error is one line on err, "g4motion NAME: WHAT", naming the value at fault and what is
/// allowed, then "see 'g4motion NAME --help'" (the usage itself only for --help). An option's
/// value that CLI11 cannot convert reads "--opt: 'VALUE' is not allowed: expected ALLOWED", where
/// ALLOWED is the option's description (the third argument of add_option) or what its type takes.
/// `text` as an integer in [lo, hi], written with the digits 0-9 alone; std::nullopt otherwise.
/// (CLI11 2.1 reads "-1" as 2^64 - 1 and saturates past 2^64 - 1 for an unsigned option, so the
/// commands take such values as text and read them with this.)
std::optional<std::uint64_t> integer_in(const std::string& text, std::uint64_t lo,
                                        std::uint64_t hi);

class Command {
 public:
  /// `name` as in "g4motion NAME"; `usage` is printed for --help (to out).
  Command(std::string name, std::string usage);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  /// Parses `args`. Returns std::nullopt to go on, or the status to exit with: 0 after printing the
  /// usage for -h/--help, 2 after a usage error (as usage_error prints it).
  std::optional<int> parse(const Args& args, std::ostream& out, std::ostream& err);
  /// parse() for a command that takes only its options: an argument that is none of them is a
  /// usage error naming the first one (as unexpected_argument does).
  std::optional<int> parse_options_only(const Args& args, std::ostream& out, std::ostream& err);

  /// A usage error found after parsing: prints "g4motion NAME: MESSAGE" and the pointer to --help
  /// on err, returns 2.
  int usage_error(const std::string& message, std::ostream& err) const;
  /// A value that is not allowed: "OPTION: 'VALUE' is not allowed: expected ALLOWED", returns 2.
  int bad_value(const std::string& option, const std::string& value, const std::string& allowed,
                std::ostream& err) const;

  /// An argument left over by parse(): "unknown option 'ARG' (options: ...)" for an option,
  /// "unexpected argument 'ARG'" otherwise; returns 2.
  int unexpected_argument(const std::string& arg, std::ostream& err) const;

  /// Prints "g4motion NAME: [CONTEXT: ]WHAT" on err and returns io::exit_status(e).
  int fail(const std::exception& e, std::ostream& err, const std::string& context = "") const;

 private:
  /// The message of a CLI11 parse error as one line naming the value and what is allowed.
  std::string explain(const CLI::ParseError& e) const;
  std::string unexpected(const std::string& arg) const;

  std::string name_, usage_;
  CLI::App app_;
};

}  // namespace g4motion::cli
