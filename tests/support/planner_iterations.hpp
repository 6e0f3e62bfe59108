#pragma once
// Iteration budgets of the planning tests, per OMPL planner: about the work
// each planner does in a third of a second here (RRT*'s iterations grow dear
// with its tree; BIT*'s are cheap; FMT*'s are its batch of samples).

#include "intent/planning/ompl_planner.hpp"

namespace intent::testing {

inline int planner_iterations(planning::Planner planner) {
  switch (planner) {
    case planning::Planner::RrtStar:
    case planning::Planner::InformedRrtStar:
      return 700;
    case planning::Planner::BitStar:
      return 5000;
    case planning::Planner::PrmStar:
      return 1000;
    default:
      return 1000;  // FMT*: samples
  }
}

}  // namespace intent::testing
