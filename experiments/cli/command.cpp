#include "command.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "g4motion/io/errors.hpp"

namespace g4motion::cli {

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
    return usage_error(e.what(), err);
  }
  return std::nullopt;
}

std::optional<int> Command::parse_options_only(const Args& args, std::ostream& out,
                                               std::ostream& err) {
  app_.allow_extras();  // reported below, with the first one named
  if (const std::optional<int> status = parse(args, out, err)) return status;
  if (!app_.remaining().empty()) {
    return usage_error("unexpected argument '" + app_.remaining().front() + "'", err);
  }
  return std::nullopt;
}

int Command::usage_error(const std::string& message, std::ostream& err) const {
  err << "g4motion " << name_ << ": " << message << '\n' << usage_;
  return static_cast<int>(io::ExitStatus::invalid_input);
}

int Command::fail(const std::exception& e, std::ostream& err, const std::string& context) const {
  err << "g4motion " << name_ << ": " << (context.empty() ? "" : context + ": ") << e.what() << '\n';
  return io::exit_status(e);
}

}  // namespace g4motion::cli
