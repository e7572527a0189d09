// Placeholder until the 'calc' subcommand lands.
#include <ostream>

#include "commands.hpp"

namespace g4motion::cli {
int run_calc(const Args&, std::ostream&, std::ostream& err) {
  err << "g4motion calc: not implemented yet\n";
  return 1;
}
}  // namespace g4motion::cli
