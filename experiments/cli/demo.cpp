// Placeholder until the 'demo' subcommand lands.
#include <ostream>

#include "commands.hpp"

namespace g4motion::cli {
int run_demo(const Args&, std::ostream&, std::ostream& err) {
  err << "g4motion demo: not implemented yet\n";
  return 1;
}
}  // namespace g4motion::cli
