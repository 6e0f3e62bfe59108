#include "cli/planner_options.hpp"

#include "cli/task_input.hpp"
#include "intent/planning/collision.hpp"
#include "intent/planning/ompl_planner.hpp"

namespace intent::cli {

planning::WorldPlanOptions PlannerArgs::applied_to(planning::WorldPlanOptions base) const {
  base.planner = planning::parse_planner(planner);
  base.time_s = time_s;
  base.planner_iterations = planner_iterations;
  base.refine = refine == "ipopt";
  base.robot = planning::Footprint::parse(robot);
  return base;
}

void add_planner_options(CLI::App& verb, PlannerArgs& args, PlannerFlags flags) {
  if (flags.planner)
    verb.add_option("--planner", args.planner,
                    "rrtstar, informedrrtstar, bitstar, prmstar, fmt; worlds also grid-optimal, grid-soft")
        ->capture_default_str();
  verb.add_option("--time", args.time_s, "Planning time budget per plan, seconds (at most 3600)")
      ->capture_default_str();
  verb.add_option("--planner-iterations", args.planner_iterations,
                  "Also stop OMPL after this many iterations (FMT*: samples), --time a ceiling: a budget independent "
                  "of the machine's load (0: --time alone)")
      ->capture_default_str();
  if (flags.refine)
    verb.add_option("--refine", args.refine, "Trajectory refinement: ipopt or none")
        ->check(CLI::IsMember({"ipopt", "none"}))
        ->capture_default_str();
  if (flags.robot)
    verb.add_option("--robot", args.robot, "Robot footprint: disc:R or box:WxH (cells; a box plans in SE(2))")
        ->capture_default_str();
}

}  // namespace intent::cli
