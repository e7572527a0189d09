#include "g4motion/io/errors.hpp"

namespace g4motion::io {

int exit_status(const std::exception& e) noexcept {
  if (const auto* g = dynamic_cast<const Error*>(&e)) return static_cast<int>(g->status());
  if (dynamic_cast<const std::invalid_argument*>(&e) || dynamic_cast<const std::domain_error*>(&e))
    return static_cast<int>(ExitStatus::invalid_input);
  return static_cast<int>(ExitStatus::io_error);
}

}  // namespace g4motion::io
