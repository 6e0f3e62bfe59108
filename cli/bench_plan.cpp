// intent bench plan: the OMPL planners (and Ipopt after them) on random nav2d
// worlds with the true reward, against the fine-grid optimum (DESIGN §9).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cli/planner_options.hpp"
#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/statistics.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/nav2d.hpp"

namespace intent::cli {
namespace {

struct PlanBenchArgs {
  int worlds = 20;
  int size = 8;
  int walls = 3;
  PlannerArgs planner_args;  ///< its --time, --planner-iterations and --robot
  std::uint64_t seed = 0;
  std::vector<std::string> planners;
  std::string log = "plan-bench.log";
};

using Run = std::map<std::string, std::string>;  // OMPL benchmark properties: "name TYPE" -> value

std::string real(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

// OMPL's benchmark log (ompl::tools::Benchmark::saveResultsToStream's layout),
// which ompl_benchmark_statistics.py turns into a Planner Arena database.
std::string benchmark_log(const PlanBenchArgs& args, const std::map<std::string, std::vector<Run>>& runs,
                          double seconds) {
  char host[256] = "UNKNOWN";
  gethostname(host, sizeof host - 1);
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%b-%d %H:%M:%S", std::gmtime(&now));
  std::ostringstream out;
  out << "OMPL version 1.5.2\n"
      << "Experiment intent-nav2d\n"
      << "4 experiment properties\n"
      << "worlds INTEGER = " << args.worlds << "\n"
      << "size INTEGER = " << args.size << "\n"
      << "walls INTEGER = " << args.walls << "\n"
      << "robot STRING = " << args.planner_args.robot << "\n"
      << "Running on " << host << "\n"
      << "Starting at " << date << "\n"
      << "<<<|\nintent bench plan: random grid worlds with walls, true reward, cost = integral of softplus(r_max - r) "
         "+ eps\n|>>>\n"
      << "<<<|\n|>>>\n"
      << args.seed << " is the random seed\n"
      << args.planner_args.time_s << " seconds per run\n"
      << "8192 MB per run\n"
      << args.worlds << " runs per planner\n"
      << seconds << " seconds spent to collect the data\n"
      << "0 enum types\n"
      << runs.size() << " planners\n";
  for (const auto& [planner, list] : runs) {
    out << "geometric_" << planner << "\n0 common properties\n";
    std::set<std::string> union_of_names;  // unsolved runs lack the cost properties
    for (const Run& run : list)
      for (const auto& [name, value] : run) union_of_names.insert(name);
    const std::vector<std::string> names(union_of_names.begin(), union_of_names.end());
    out << names.size() << " properties for each run\n";
    for (const std::string& name : names) out << name << "\n";
    out << list.size() << " runs\n";
    for (const Run& run : list) {
      for (const std::string& name : names) {
        const auto it = run.find(name);
        if (it != run.end()) out << it->second;
        out << "; ";
      }
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

// One planner's figures over the worlds.
struct PlannerRow {
  std::vector<double> first, ratio, refined_ratio, refine_s;
  int solved = 0, collisions = 0, refined = 0;
};

void print_plan_table(const PlanBenchArgs& args, const std::vector<std::string>& planners,
                      const std::map<std::string, PlannerRow>& rows, int reachable) {
  std::printf(
      "\nintent bench plan: %d random %dx%d worlds with %d walls, true reward, robot %s, %.2f s per run;\n"
      "cost = integral of c(x) along the path, / the 8x fine-grid Dijkstra optimum (%d of %d worlds reachable)\n\n",
      args.worlds, args.size, args.size, args.walls, args.planner_args.robot.c_str(), args.planner_args.time_s,
      reachable, args.worlds);
  std::printf("%-16s %7s %12s %22s %22s %10s %9s %10s\n", "planner", "solved", "first sol. s", "cost/optimum med [IQR]",
              "+Ipopt med [IQR]", "refined", "Ipopt s", "collisions");
  for (const std::string& name : planners) {
    const PlannerRow& row = rows.at(name);
    auto range = [](const std::vector<double>& v) {
      char text[64];
      std::snprintf(text, sizeof text, "%.3f [%.3f, %.3f]", quantile(v, 0.5), quantile(v, 0.25), quantile(v, 0.75));
      return std::string(text);
    };
    std::printf("%-16s %3d/%-3d %12.3f %22s %22s %6d/%-3d %9.3f %10d\n", name.c_str(), row.solved, args.worlds,
                quantile(row.first, 0.5), range(row.ratio).c_str(), range(row.refined_ratio).c_str(), row.refined,
                row.solved, quantile(row.refine_s, 0.5), row.collisions);
  }
  std::printf("\nOMPL benchmark log (with objective cost): %s  (ompl_benchmark_statistics.py %s -d plan.db)\n",
              args.log.c_str(), args.log.c_str());
}

void run_plan_bench(const PlanBenchArgs& args) {
  const planning::Footprint robot = planning::Footprint::parse(args.planner_args.robot);
  std::vector<std::string> planners = args.planners;
  if (planners.empty())
    for (planning::Planner p : planning::ompl_planners()) planners.push_back(planning::to_string(p));
  std::map<std::string, PlannerRow> rows;
  std::map<std::string, std::vector<Run>> runs;
  const auto t0 = std::chrono::steady_clock::now();
  Progress progress("plan bench", static_cast<long>(args.worlds) * static_cast<long>(planners.size()), "runs");
  int reachable = 0;
  std::int64_t done = 0;
  std::uint64_t next_seed = args.seed * 1000003;
  for (int w = 0; w < args.worlds; ++w) {
    const worlds::GridScene scene = worlds::random_nav2d_world(args.size, args.walls, next_seed);
    const Eigen::VectorXd reward = worlds::true_reward(scene);
    const planning::CostField field = planning::world_cost_field(reward, scene.size);
    const planning::CollisionWorld world(scene, robot);
    const Eigen::Vector2d goal = planning::reward_goal(reward, scene.size);
    const Eigen::Vector2d start = planning::default_start(scene, world, goal);
    const planning::ReferencePath optimum = planning::fine_grid_optimum(field, world, start, goal, 8);
    reachable += optimum.found;
    for (const std::string& name : planners) {
      planning::WorldPlanOptions options;
      options.planner = planning::parse_planner(name);
      options.time_s = args.planner_args.time_s;
      options.planner_iterations = args.planner_args.planner_iterations;
      options.seed = args.seed;
      options.robot = robot;
      options.start = start;
      options.goal = goal;
      options.goal_tolerance = 0.05;
      const planning::WorldPlan plan = planning::plan_in_world(scene, reward, options);
      PlannerRow& row = rows[name];
      Run run{{"world INTEGER", std::to_string(w)},
              {"time REAL", real(plan.plan.seconds)},
              {"solved BOOLEAN", plan.plan.solved() ? "1" : "0"}};
      if (plan.plan.solved()) {
        ++row.solved;
        const bool clean =
            planning::path_valid(world, plan.plan.path, 0.05) && planning::path_valid(world, plan.path(), 0.05);
        row.collisions += !clean;
        row.first.push_back(plan.plan.first_solution_s);
        run["first solution time REAL"] = real(plan.plan.first_solution_s);
        run["best cost REAL"] = real(plan.plan.cost);
        run["refined cost REAL"] = real(plan.cost());
        run["refine time REAL"] = real(plan.refined ? plan.refined->seconds : 0.0);
        run["collisions INTEGER"] = clean ? "0" : "1";
        if (plan.refined) {
          row.refine_s.push_back(plan.refined->seconds);
          row.refined += plan.refined->refined();
        }
        if (optimum.found) {
          row.ratio.push_back(plan.plan.cost / optimum.cost);
          row.refined_ratio.push_back(plan.cost() / optimum.cost);
          run["cost ratio REAL"] = real(row.ratio.back());
          run["refined cost ratio REAL"] = real(row.refined_ratio.back());
        }
      }
      runs[name].push_back(run);
      progress.update(++done);
    }
  }
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomic(args.log, benchmark_log(args, runs, seconds));
  print_plan_table(args, planners, rows, reachable);
}

}  // namespace

void add_plan_bench(CLI::App& bench) {
  auto args = std::make_shared<PlanBenchArgs>();
  CLI::App* plan = bench.add_subcommand(
      "plan", "Planners on random nav2d worlds: time to first solution, cost / fine-grid optimum, Ipopt, collisions");
  plan->add_option("--worlds", args->worlds, "Random worlds")->check(CLI::Range(1, 10000))->capture_default_str();
  add_planner_options(*plan, args->planner_args, PlannerFlags{false, false, true});
  plan->add_option("--size", args->size, "Grid size N")->check(CLI::Range(4, 64))->capture_default_str();
  plan->add_option("--walls", args->walls, "Walls per world")->check(CLI::Range(0, 64))->capture_default_str();
  plan->add_option("--planners", args->planners, "Planners, comma-separated (default: all OMPL planners)")
      ->delimiter(',');
  plan->add_option("--seed", args->seed, "Seed of the worlds and of OMPL")->capture_default_str();
  plan->add_option("--log", args->log, "OMPL benchmark log to write")->capture_default_str();
  plan->callback([args] {
    for (const std::string& p : args->planners)
      if (!planning::is_ompl(planning::parse_planner(p, "--planners")))
        throw Error("", "--planners", "the benchmark compares OMPL's planners; '" + p + "' is a grid rollout");
    run_plan_bench(*args);
  });
}

}  // namespace intent::cli
