#pragma once
// Budgets of the tests that run anytime planners. They stop on a count of
// planner iterations (PlanRequest::iterations, `--planner-iterations`), so
// that what a test sees does not depend on how fast or loaded the machine is
// (ctest -j, sanitizers); the time is only a ceiling against a hang.

#include <string>

namespace intent::testing {

inline constexpr double kPlannerCeilingSeconds = 300.0;

/// ` --planner-iterations N --time <ceiling>`, for a command line.
inline std::string planner_budget_args(int iterations) {
  return " --planner-iterations " + std::to_string(iterations) + " --time " + std::to_string(kPlannerCeilingSeconds);
}

}  // namespace intent::testing
