#include "command.hpp"

#include <algorithm>
#include <charconv>
#include <utility>
#include <vector>

#include "g4motion/io/errors.hpp"

namespace g4motion::cli {

std::optional<std::uint64_t> integer_in(const std::string& text, std::uint64_t lo,
                                        std::uint64_t hi) {
  std::uint64_t value = 0;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi)
    return std::nullopt;
  return value;
}

Command::Command(std::string name, std::string usage)
    : name_(std::move(name)), usage_(std::move(usage)), app_("g4motion " + name_) {
  app_.set_help_flag("-h,--help");
  app_.allow_windows_style_options(false);
}

std::optional<int> Command::parse(const Args& args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app_.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << usage_;
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage_error(explain(e), err);
  }
  return std::nullopt;
}

std::optional<int> Command::parse_options_only(const Args& args, std::ostream& out,
                                               std::ostream& err) {
  app_.allow_extras();  // reported below, with the first one named
  if (const std::optional<int> status = parse(args, out, err)) return status;
  if (!app_.remaining().empty()) {
    return unexpected_argument(app_.remaining().front(), err);
  }
  return std::nullopt;
}

std::string Command::explain(const CLI::ParseError& e) const {
  const std::string what = e.what();
  const auto after = [&](const std::string& prefix) -> std::optional<std::string> {
    if (what.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    return what.substr(prefix.size());
  };
  // CLI11 2.x: "Could not convert: NAME = VALUE" (a value its type does not take).
  if (const auto rest = after("Could not convert: ")) {
    const auto eq = rest->find(" = ");
    const std::string option = rest->substr(0, eq),
                      value = eq == std::string::npos ? "" : rest->substr(eq + 3);
    std::string allowed;
    if (const CLI::Option* opt = app_.get_option_no_throw(option)) {
      allowed = opt->get_description();
      const std::string type = opt->get_type_name();
      if (allowed.empty())
        allowed = type == "UINT"    ? "a whole number (0, 1, 2, ...)"
                  : type == "INT"   ? "an integer"
                  : type == "FLOAT" ? "a number"
                                    : "a value of type " + type;
    }
    return option + ": '" + value + "' is not allowed: expected " +
           (allowed.empty() ? "another value" : allowed);
  }
  // "The following argument(s) was/were not expected: A B".
  for (const char* prefix :
       {"The following argument was not expected: ", "The following arguments were not expected: "})
    if (const auto rest = after(prefix)) return unexpected(rest->substr(0, rest->find(' ')));
  // "NAME: 1 required TYPE missing" (an option at the end without its value).
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
    const auto colon = what.find(": ");
    const std::string option = what.substr(0, colon);
    if (what.find(" required ") != std::string::npos && what.find(" missing") != std::string::npos)
      return option + " needs a value";
    if (what.find(": At Most ") != std::string::npos) return option + " is given more than once";
  }
  return what;
}

std::string Command::unexpected(const std::string& arg) const {
  if (arg.empty() || arg[0] != '-') return "unexpected argument '" + arg + "'";
  std::string options;
  for (const CLI::Option* opt : app_.get_options())
    for (const std::string& l : opt->get_lnames())
      if (l != "help") options += (options.empty() ? "--" : ", --") + l;
  return "unknown option '" + arg + "'" +
         (options.empty() ? " (it takes none)" : " (options: " + options + ")");
}

int Command::unexpected_argument(const std::string& arg, std::ostream& err) const {
  return usage_error(unexpected(arg), err);
}

int Command::usage_error(const std::string& message, std::ostream& err) const {
  err << "g4motion " << name_ << ": " << message << "\nsee 'g4motion " << name_ << " --help'\n";
  return static_cast<int>(io::ExitStatus::invalid_input);
}

int Command::bad_value(const std::string& option, const std::string& value,
                       const std::string& allowed, std::ostream& err) const {
  return usage_error(option + ": '" + value + "' is not allowed: expected " + allowed, err);
}

int Command::fail(const std::exception& e, std::ostream& err, const std::string& context) const {
  err << "g4motion " << name_ << ": " << (context.empty() ? "" : context + ": ") << e.what() << '\n';
  return io::exit_status(e);
}

}  // namespace g4motion::cli
