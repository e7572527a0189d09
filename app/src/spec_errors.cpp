#include "g4motion/app/spec_errors.hpp"

#include <optional>
#include <stdexcept>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/motion/common.hpp"

namespace g4motion::app {

std::string spec_pointer(const fitting::ConstraintError& e) {
  using F = fitting::ConstraintError::Field;
  if (e.kind() == fitting::ConstraintError::Kind::singular) return "/poses";
  if (e.field() == F::degree) return "/degree";
  if (!e.index() || e.field() == F::knots) return "/poses";
  const std::string pose = "/poses/" + std::to_string(*e.index());
  switch (e.field()) {
    case F::t:
      return pose + "/t";
    case F::velocity:
      return pose + "/velocity";
    case F::angular_velocity:
      return pose + "/angular_velocity";
    case F::acceleration:
      return pose + "/acceleration";
    case F::angular_acceleration:
      return pose + "/angular_acceleration";
    case F::constraints:
    case F::pose:
    case F::degree:
    case F::knots:
      break;
  }
  return pose;
}

void rethrow_as_spec_error() {
  try {
    throw;
  } catch (const io::Error&) {
    throw;
  } catch (const fitting::ConstraintError& e) {
    using K = fitting::ConstraintError::Kind;
    const std::string at = spec_pointer(e);
    switch (e.kind()) {
      case K::invalid:
      case K::degree_too_small:
        throw io::InputError(at, e.what());
      case K::infeasible: {
        // |Ω| ≥ 2n/(t1 − t0) (Theorem 5.1), or end accelerations whose unit third control pose
        // does not exist at this degree (end_construction.hpp, second_end_control_pose).
        const int d = e.suggested_degree();
        throw io::InfeasibleEndError(
            at, e.what(), d > 0 && d <= kMaxDegree ? std::optional<int>(d) : std::nullopt);
      }
      case K::unsupported:
        throw io::UnmetConstraintError(at, e.what());
      case K::singular:
        throw io::UnmetConstraintError(
            at, std::string(e.what()) + "; try another degree or move the interior parameters");
    }
    throw io::UnmetConstraintError(at, e.what());
  } catch (const fitting::InfeasibleEndError& e) {
    throw io::InfeasibleEndError("/poses", e.what(), std::nullopt, e.omega_norm(), e.rate());
  } catch (const std::invalid_argument& e) {
    throw io::InputError("/poses", e.what());
  } catch (const std::domain_error& e) {
    throw io::UnmetConstraintError("/poses", e.what());
  }
}

}  // namespace g4motion::app
