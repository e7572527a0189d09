// The one translation of the fitting layer's errors into io's located errors
// (app/spec_errors.hpp): the class, the JSON pointer and the suggested degree come from the
// ConstraintError's data (kind, index, field, suggested degree), whatever its message says.
#include "g4motion/app/spec_errors.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "g4motion/fitting/end_construction.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/motion/common.hpp"

namespace {

using g4motion::fitting::ConstraintError;
using K = ConstraintError::Kind;
using F = ConstraintError::Field;
namespace io = g4motion::io;

// What rethrow_as_spec_error makes of `thrower`'s exception: its exact type and the error.
struct Translated {
  const std::type_info* type = nullptr;
  std::string pointer, message;
  std::optional<int> degree;
  std::optional<double> omega_norm;
};

Translated translate(const std::function<void()>& thrower) {
  try {
    g4motion::app::with_spec_errors(thrower);
  } catch (const io::InputError& e) {
    Translated t{&typeid(e), e.pointer(), e.message(), std::nullopt, std::nullopt};
    if (const auto* f = dynamic_cast<const io::InfeasibleEndError*>(&e)) {
      t.degree = f->degree();
      t.omega_norm = f->omega_norm();
    }
    return t;
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

Translated translate(const ConstraintError& e) {
  return translate([&] { throw e; });
}

TEST(SpecErrors, ThePointerIsTheFieldOfTheConstraint) {
  // The message names nothing the pointer is made from.
  const std::string m = "message";
  EXPECT_EQ(translate(ConstraintError(K::invalid, m, 2, F::t)).pointer, "/poses/2/t");
  EXPECT_EQ(translate(ConstraintError(K::invalid, m, 2, F::pose)).pointer, "/poses/2");
  EXPECT_EQ(translate(ConstraintError(K::invalid, m, 2)).pointer, "/poses/2");
  EXPECT_EQ(translate(ConstraintError(K::invalid, m)).pointer, "/poses");
  EXPECT_EQ(translate(ConstraintError(K::invalid, m, 0, F::velocity)).pointer, "/poses/0/velocity");
  EXPECT_EQ(translate(ConstraintError(K::unsupported, m, 4, F::acceleration)).pointer,
            "/poses/4/acceleration");
  EXPECT_EQ(translate(ConstraintError(K::infeasible, m, 1, F::angular_velocity)).pointer,
            "/poses/1/angular_velocity");
  EXPECT_EQ(translate(ConstraintError(K::infeasible, m, 1, F::angular_acceleration)).pointer,
            "/poses/1/angular_acceleration");
  EXPECT_EQ(translate(ConstraintError(K::degree_too_small, m, {}, F::degree, 5)).pointer,
            "/degree");
  EXPECT_EQ(translate(ConstraintError(K::invalid, m, 3, F::knots)).pointer, "/poses");
  // A singular system is about all the constraints, whichever row broke down.
  EXPECT_EQ(translate(ConstraintError(K::singular, m, 3, F::pose)).pointer, "/poses");
}

TEST(SpecErrors, TheClassIsTheKind) {
  const std::string m = "message";
  EXPECT_EQ(*translate(ConstraintError(K::invalid, m, 0, F::velocity)).type,
            typeid(io::InputError));
  EXPECT_EQ(*translate(ConstraintError(K::degree_too_small, m, {}, F::degree, 5)).type,
            typeid(io::InputError));
  EXPECT_EQ(*translate(ConstraintError(K::unsupported, m, 1, F::acceleration)).type,
            typeid(io::UnmetConstraintError));
  EXPECT_EQ(*translate(ConstraintError(K::singular, m)).type, typeid(io::UnmetConstraintError));
  EXPECT_EQ(*translate(ConstraintError(K::infeasible, m, 0, F::angular_velocity, 6)).type,
            typeid(io::InfeasibleEndError));
  // The singular message says what to try.
  const std::string singular =
      translate(ConstraintError(K::singular, "the system is singular")).message;
  EXPECT_EQ(singular, "the system is singular; try another degree or move the interior parameters");
}

TEST(SpecErrors, AnInfeasibleEndCarriesTheDegreeThatWorks) {
  const auto degree = [](int suggested) {
    return translate(ConstraintError(K::infeasible, "m", 0, F::angular_velocity, suggested)).degree;
  };
  EXPECT_EQ(degree(6), std::optional<int>(6));
  EXPECT_EQ(degree(g4motion::kMaxDegree), std::optional<int>(g4motion::kMaxDegree));
  EXPECT_EQ(degree(0), std::nullopt);                         // none known
  EXPECT_EQ(degree(g4motion::kMaxDegree + 1), std::nullopt);  // none a motion may have
}

TEST(SpecErrors, OtherLibraryErrorsAreLocatedAtThePoses) {
  const Translated theorem =
      translate([] { throw g4motion::fitting::InfeasibleEndError("beyond 2n/h", 7.0, 3.0); });
  EXPECT_EQ(*theorem.type, typeid(io::InfeasibleEndError));
  EXPECT_EQ(theorem.pointer, "/poses");
  EXPECT_EQ(theorem.omega_norm, std::optional<double>(7.0));
  EXPECT_EQ(theorem.degree, std::nullopt);
  const Translated invalid = translate([] { throw std::invalid_argument("bad"); });
  EXPECT_EQ(*invalid.type, typeid(io::InputError));
  EXPECT_EQ(invalid.pointer, "/poses");
  const Translated domain = translate([] { throw std::domain_error("no"); });
  EXPECT_EQ(*domain.type, typeid(io::UnmetConstraintError));
  EXPECT_EQ(domain.pointer, "/poses");
}

TEST(SpecErrors, IoErrorsAndOthersPassUnchanged) {
  const Translated located =
      translate([] { throw io::UnmetConstraintError("/poses/3", "missed"); });
  EXPECT_EQ(*located.type, typeid(io::UnmetConstraintError));
  EXPECT_EQ(located.pointer, "/poses/3");
  EXPECT_EQ(located.message, "missed");
  EXPECT_THROW(g4motion::app::with_spec_errors([]() -> int { throw std::runtime_error("other"); }),
               std::runtime_error);
  EXPECT_EQ(g4motion::app::with_spec_errors([] { return 42; }), 42);
}

TEST(SpecErrors, BelowRelatesWholePointerTokens) {
  const io::InputError e("/poses/1/position/2", "m");
  EXPECT_EQ(e.below("/poses/1/position"), std::optional<std::string>("/2"));
  EXPECT_EQ(e.below("/poses/1/position/2"), std::optional<std::string>(""));
  EXPECT_EQ(e.below(""), std::optional<std::string>("/poses/1/position/2"));
  EXPECT_EQ(e.below("/poses/1/pos"), std::nullopt);  // a token is not a prefix of another
  EXPECT_EQ(e.below("/poses/10"), std::nullopt);
  EXPECT_EQ(io::InputError("/poses/10", "m").below("/poses/1"), std::nullopt);
}

}  // namespace
