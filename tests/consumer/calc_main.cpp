// A user of g4motion::calc alone (tests/consumer/): the calc language on the algebra, without the
// fitting layer or Ceres (run_consumer.cmake checks the link line). The Section 2 relations
// e12² = −1 and e0² = 1/ε come out exactly, and a malformed program is a CalcParseError with exit
// status 2. Exit status 0 only if all three hold.
#include <cstdio>
#include <exception>
#include <string>

#include "g4motion/io/calc.hpp"
#include "g4motion/io/calc_parser.hpp"
#include "g4motion/io/errors.hpp"

int main() {
  namespace io = g4motion::io;
  try {
    const std::string rotor = io::to_text(io::evaluate_calc("e12 * e12"));
    const std::string dual = io::to_text(io::evaluate_calc("e0 * e0"));
    std::printf("e12 e12 = %s; e0 e0 = %s\n", rotor.c_str(), dual.c_str());
    bool refused = false;
    try {
      (void)io::evaluate_calc("1 +");
    } catch (const io::CalcParseError& e) {
      refused = io::exit_status(e) == 2;
    }
    if (rotor != "-1" || dual != "ε⁻¹" || !refused) {
      std::printf("calc consumer: FAILED\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calc consumer: error: %s\n", e.what());
    return 2;
  }
  std::printf("calc consumer: OK\n");
  return 0;
}
