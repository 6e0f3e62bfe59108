#include "planning/ompl_planner.hpp"

#include <algorithm>
#include <chrono>

#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "common/error.hpp"
#include "planning/fine_grid.hpp"

namespace intent::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

Eigen::Vector2d point(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

// The integral of c along a motion (trapezoid rule at the validity resolution),
// with ε · length as the admissible heuristic: c >= ε everywhere.
class CostFieldObjective : public ob::StateCostIntegralObjective {
 public:
  CostFieldObjective(const ob::SpaceInformationPtr& si, const CostField& field)
      : ob::StateCostIntegralObjective(si, true), field_(field) {
    const double epsilon = field.epsilon();
    setCostToGoHeuristic([epsilon](const ob::State* s, const ob::Goal* goal) {
      return ob::Cost(epsilon * goal->as<ob::GoalRegion>()->distanceGoal(s));
    });
  }
  ob::Cost stateCost(const ob::State* s) const override {
    const Eigen::Vector2d p = point(s);
    return ob::Cost(field_.cost(p.x(), p.y()));
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(field_.epsilon() * si_->distance(a, b));
  }

 private:
  const CostField& field_;
};

// FCL decides motions too, with poses at most 1/50 cell apart.
class FclMotionValidator : public ob::MotionValidator {
 public:
  FclMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld& world) : ob::MotionValidator(si), world_(world) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const Eigen::Vector2d p = point(a), q = point(b);
    const bool ok = world_.motion_valid({p.x(), p.y(), 0}, {q.x(), q.y(), 0}, 0.02);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector2d p = point(a), q = point(b);
    const int n = std::max(1, static_cast<int>(std::ceil((q - p).norm() / 0.02)));
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector2d r = p + (q - p) * (static_cast<double>(k) / n);
      if (!world_.valid({r.x(), r.y(), 0})) {
        last_valid.second = static_cast<double>(k - 1) / n;
        if (last_valid.first) si_->getStateSpace()->interpolate(a, b, last_valid.second, last_valid.first);
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  const CollisionWorld& world_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
  if (name == "informedrrtstar") return std::make_shared<og::InformedRRTstar>(si);
  if (name == "bitstar") return std::make_shared<og::BITstar>(si, "kBITstar");  // 1.5.2 renames the default k-nearest BIT* so, with a warning
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  if (name == "fmt") {
    // FMT* samples a fixed batch, then extends; a radius above the default
    // (1.1) connects a narrow passage from the first batch.
    auto fmt = std::make_shared<og::FMT>(si);
    fmt->setNumSamples(2000);
    fmt->setRadiusMultiplier(1.5);
    fmt->setHeuristics(true);
    return fmt;
  }
  std::string known;
  for (const std::string& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("", "--planner", "expected one of " + known + ", got '" + name + "'");
}

}  // namespace

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"rrtstar", "informedrrtstar", "bitstar", "prmstar", "fmt"};
  return names;
}

PlanResult plan_path(const CostField& field, const CollisionWorld& world, const PlanRequest& request) {
  if (!(request.time_s > 0)) throw Error("", "--time", "expected a positive number of seconds");
  const double n = world.size();
  for (const Eigen::Vector2d* p : {&request.start, &request.goal})
    if (!(p->x() >= 0 && p->x() <= n && p->y() >= 0 && p->y() <= n))
      throw Error("", "start/goal", "outside the " + std::to_string(world.size()) + "x" + std::to_string(world.size()) + " plane");
  static const bool seeded = [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(request.seed == 0 ? 1 : request.seed);  // OMPL reads 0 as "no seed"
    return true;
  }();
  (void)seeded;

  PlanResult result;
  result.planner = request.planner;
  if (std::find(planner_names().begin(), planner_names().end(), request.planner) == planner_names().end())
    make_planner(request.planner, nullptr);  // throws, naming the known planners
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, n);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&world](const ob::State* s) {
    const Eigen::Vector2d p = point(s);
    return world.valid({p.x(), p.y(), 0});
  });
  si->setMotionValidator(std::make_shared<FclMotionValidator>(si, world));
  si->setStateValidityCheckingResolution(0.02 / si->getMaximumExtent());  // for the objective's interpolation
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  start[0] = request.start.x(), start[1] = request.start.y();
  goal[0] = request.goal.x(), goal[1] = request.goal.y();
  if (!si->isValid(start.get())) return result.message = "the start is inside an obstacle", result;
  if (!si->isValid(goal.get())) return result.message = "the goal is inside an obstacle", result;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, request.goal_tolerance);
  auto objective = std::make_shared<CostFieldObjective>(si, field);
  pdef->setOptimizationObjective(objective);
  const auto t0 = std::chrono::steady_clock::now();
  pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
    if (result.first_solution_s < 0) result.first_solution_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  ob::PlannerPtr planner = make_planner(request.planner, si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(request.time_s);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.message = "no path to the goal found in " + std::to_string(request.time_s) + " s (" + status.asString() + ")";
    return result;
  }
  auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  if (result.first_solution_s < 0) result.first_solution_s = result.seconds;
  // Simplify by the objective, not by length (OMPL 1.5.2's SimpleSetup would use length); keep the cheaper.
  og::PathGeometric simplified(*path);
  og::PathSimplifier(si, pdef->getGoal(), objective).shortcutPath(simplified);
  auto points = [](const og::PathGeometric& p) {
    std::vector<Eigen::Vector2d> out;
    for (std::size_t k = 0; k < p.getStateCount(); ++k) out.push_back(point(p.getState(k)));
    return out;
  };
  result.path = points(*path);
  const std::vector<Eigen::Vector2d> shorter = points(simplified);
  result.cost = path_cost(field, result.path);
  if (simplified.check() && path_cost(field, shorter) < result.cost) result.path = shorter, result.cost = path_cost(field, shorter);
  result.solved = true;
  return result;
}

}  // namespace intent::planning
