// The range checks every options struct's validate() is made of: each refuses what it must (NaN, the
// infinities, values past a bound) naming the parameter, and lets the rest through.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"

namespace intent {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class Check>
void expect_refused(Check check, const char* what) {
  try {
    check();
    ADD_FAILURE() << "accepted " << what;
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "p") << what;
  }
}

TEST(OptionChecks, FiniteAtLeastRefusesNanInfinitiesAndValuesBelowTheBound) {
  EXPECT_NO_THROW(require_finite_at_least(0.0, 0.0, "p"));
  EXPECT_NO_THROW(require_finite_at_least(1e300, 0.0, "p"));
  expect_refused([] { require_finite_at_least(kNan, 0.0, "p"); }, "NaN");
  expect_refused([] { require_finite_at_least(kInf, 0.0, "p"); }, "+inf");
  expect_refused([] { require_finite_at_least(-1e-300, 0.0, "p"); }, "a value below the bound");
}

TEST(OptionChecks, NumberInRangeIsClosedAndRefusesNan) {
  EXPECT_NO_THROW(require_number_in_range(0.0, 0.0, 1.0, "p"));
  EXPECT_NO_THROW(require_number_in_range(1.0, 0.0, 1.0, "p"));
  expect_refused([] { require_number_in_range(kNan, 0.0, 1.0, "p"); }, "NaN");
  expect_refused([] { require_number_in_range(std::nextafter(1.0, 2.0), 0.0, 1.0, "p"); }, "just above");
}

TEST(OptionChecks, FiniteAndPositiveAndKnownRefuseWhatTheySay) {
  EXPECT_NO_THROW(require_finite(-1e300, "p"));
  expect_refused([] { require_finite(-kInf, "p"); }, "-inf");
  expect_refused([] { require_positive(0.0, "p"); }, "zero");
  expect_refused([] { require_positive(kNan, "p"); }, "NaN");
  EXPECT_NO_THROW(require_known("state", "p"));
  expect_refused([] { require_known("", "p"); }, "an enum value without a name");
  expect_refused([] { require_in_range(5, 0, 4, "p"); }, "an integer past the range");
}

}  // namespace
}  // namespace intent
