#pragma once
// Time budgets of tests that run anytime planners: instrumented builds
// (make test-sanitize) run several times slower, so they get more time.

#include <string>

namespace intent::testing {

#ifdef INTENT_SANITIZED_BUILD
constexpr double kTimeScale = 4.0;
#else
constexpr double kTimeScale = 1.0;
#endif

/// `seconds` of this build's time.
inline double budget(double seconds) { return seconds * kTimeScale; }
/// The same, formatted for a command line.
inline std::string budget_arg(double seconds) { return std::to_string(budget(seconds)); }

}  // namespace intent::testing
