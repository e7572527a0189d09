// Placeholder until the 'solve' subcommand lands.
#include <ostream>

#include "commands.hpp"

namespace g4motion::cli {
int run_solve(const Args&, std::ostream&, std::ostream& err) {
  err << "g4motion solve: not implemented yet\n";
  return 1;
}
}  // namespace g4motion::cli
