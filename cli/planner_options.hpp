#pragma once
// The planner options every planning verb takes (plan, eval plan, eval
// goal-plan, bench plan), registered once, with one help text and one set of
// defaults.

#include <string>

#include <CLI/CLI.hpp>

#include "intent/planning/world_plan.hpp"

namespace intent::cli {

struct PlannerArgs {
  std::string planner = "bitstar", refine = "ipopt", robot = "disc:0.25";
  double time_s = 1.0;
  int planner_iterations = 0;

  /// `base` with the planner, time budget, iterations, refinement and robot of
  /// these options. Throws intent::Error (the CLI shows the flag) for an
  /// unknown planner or robot.
  planning::WorldPlanOptions applied_to(planning::WorldPlanOptions base) const;
};

/// Which of the options a verb takes; --time and --planner-iterations always.
struct PlannerFlags {
  bool planner = true;  ///< --planner (bench plan compares them all instead)
  bool refine = true;   ///< --refine
  bool robot = true;    ///< --robot
};

void add_planner_options(CLI::App& verb, PlannerArgs& args, PlannerFlags flags = {});

}  // namespace intent::cli
