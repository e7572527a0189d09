// What every subcommand shares: a CLI11 parser with the command's own usage text, and the map from
// errors to messages and exit statuses (io/errors.hpp). A subcommand parses, calls the library and
// reports; it holds no algorithm.
#pragma once

#include <exception>
#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace g4motion::cli {

class Command {
 public:
  /// `name` as in "g4motion NAME"; `usage` is printed for --help (to out) and after a usage error
  /// (to err).
  Command(std::string name, std::string usage);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  /// Parses `args`. Returns std::nullopt to go on, or the status to exit with: 0 after printing the
  /// usage for -h/--help, 2 after "g4motion NAME: MESSAGE" and the usage on err for a usage error.
  std::optional<int> parse(const Args& args, std::ostream& out, std::ostream& err);
  /// parse() for a command that takes only its options: an argument that is none of them is a
  /// usage error naming the first one ("unexpected argument 'X'").
  std::optional<int> parse_options_only(const Args& args, std::ostream& out, std::ostream& err);

  /// A usage error found after parsing: prints as parse() does, returns 2.
  int usage_error(const std::string& message, std::ostream& err) const;

  /// Prints "g4motion NAME: [CONTEXT: ]WHAT" on err and returns io::exit_status(e).
  int fail(const std::exception& e, std::ostream& err, const std::string& context = "") const;

 private:
  std::string name_, usage_;
  CLI::App app_;
};

}  // namespace g4motion::cli
