// Placeholder until the 'sample' subcommand lands.
#include <ostream>

#include "commands.hpp"

namespace g4motion::cli {
int run_sample(const Args&, std::ostream&, std::ostream& err) {
  err << "g4motion sample: not implemented yet\n";
  return 1;
}
}  // namespace g4motion::cli
