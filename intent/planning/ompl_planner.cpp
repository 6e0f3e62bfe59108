#include "intent/planning/ompl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>
#include <utility>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/planning/fine_grid.hpp"
#include "intent/planning/refine.hpp"

namespace intent::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

#ifdef INTENT_SANITIZED_BUILD
constexpr double kBuildSlowdown = 4.0;  // ASan + UBSan instrumentation, measured ~3-4x on collision checks
#else
constexpr double kBuildSlowdown = 1.0;
#endif

// States are (x, y) for a disc robot (rotation changes nothing) and SE(2)
// poses for a box; `se2` says which.
Pose pose(const ob::State* s, bool se2) {
  if (se2) {
    const auto* q = s->as<ob::SE2StateSpace::StateType>();
    return {q->getX(), q->getY(), q->getYaw()};
  }
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], 0.0};
}

// A disc of `tolerance` around the goal position, any heading; sampleable, as
// BIT* and the informed samplers require.
class PositionGoal : public ob::GoalSampleableRegion {
 public:
  PositionGoal(const ob::SpaceInformationPtr& si, const Eigen::Vector2d& goal, double tolerance, bool se2)
      : ob::GoalSampleableRegion(si), goal_(goal), se2_(se2) {
    setThreshold(tolerance);
  }
  double distanceGoal(const ob::State* s) const override {
    const Pose q = pose(s, se2_);
    return std::hypot(q.x - goal_.x(), q.y - goal_.y());
  }
  // Uniform over the disc and the headings, redrawn (up to 100 times) until the robot fits.
  void sampleGoal(ob::State* s) const override {
    for (int attempt = 0; attempt < 100; ++attempt) {
      draw(s);
      if (si_->isValid(s)) return;
    }
  }
  unsigned int maxSampleCount() const override { return 32; }  // BIT* and PRM* add every goal sample to their graphs

 private:
  void draw(ob::State* s) const {
    const double r = getThreshold() * std::sqrt(rng_.uniform01()), a = rng_.uniformReal(-M_PI, M_PI);
    const double x = goal_.x() + r * std::cos(a), y = goal_.y() + r * std::sin(a);
    if (se2_) {
      auto* q = s->as<ob::SE2StateSpace::StateType>();
      q->setXY(x, y), q->setYaw(rng_.uniformReal(-M_PI, M_PI));
    } else {
      auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      v->values[0] = x, v->values[1] = y;
    }
    si_->enforceBounds(s);
  }
  Eigen::Vector2d goal_;
  bool se2_;
  mutable ompl::RNG rng_;
};

// The integral of c along a motion: path_cost's trapezoid rule over the
// translation, plus ε/10 per radian turned (SE(2)) so that no motion is free
// (OMPL's heuristics and pruning need strictly positive costs). ε · distance
// is the admissible heuristic: c >= ε everywhere.
class CostFieldObjective : public ob::StateCostIntegralObjective {
 public:
  CostFieldObjective(const ob::SpaceInformationPtr& si, const CostField& field, bool se2)
      : ob::StateCostIntegralObjective(si, true), field_(field), se2_(se2) {
    const double epsilon = field.epsilon();
    setCostToGoHeuristic([epsilon](const ob::State* s, const ob::Goal* goal) {
      const auto* region = goal->as<ob::GoalRegion>();
      return ob::Cost(epsilon * std::max(0.0, region->distanceGoal(s) - region->getThreshold()));
    });
  }
  ob::Cost stateCost(const ob::State* s) const override {
    const Pose q = pose(s, se2_);
    return ob::Cost(field_.cost(q.x, q.y));
  }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    const Pose p = pose(a, se2_), q = pose(b, se2_);
    const double turn = std::abs(std::remainder(q.theta - p.theta, 2 * M_PI));
    return ob::Cost(path_cost(field_, {{p.x, p.y}, {q.x, q.y}}) + 0.1 * field_.epsilon() * turn);
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    const Pose p = pose(a, se2_), q = pose(b, se2_);
    return ob::Cost(field_.epsilon() * std::hypot(q.x - p.x, q.y - p.y));
  }

 private:
  const CostField& field_;
  bool se2_;
};

// FCL decides motions too, with poses at most 1/50 cell apart.
class FclMotionValidator : public ob::MotionValidator {
 public:
  FclMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld& world, bool se2)
      : ob::MotionValidator(si), world_(world), se2_(se2) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = world_.motion_valid(pose(a, se2_), pose(b, se2_), kStep);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const Pose p = pose(a, se2_), q = pose(b, se2_);
    if (world_.motion_valid(p, q, kStep)) return ++valid_, true;
    // The last valid point: the end of the longest valid prefix of kStep pieces.
    const double turn = std::remainder(q.theta - p.theta, 2 * M_PI);
    const int n = std::max(
        1, static_cast<int>(std::ceil(std::max(std::hypot(q.x - p.x, q.y - p.y), std::abs(turn) * 0.5) / kStep)));
    auto at = [&](int k) {
      const double t = static_cast<double>(k) / n;
      return Pose{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.theta + t * turn};
    };
    int k = 0;
    while (k < n && world_.motion_valid(at(k), at(k + 1), kStep)) ++k;
    last_valid.second = static_cast<double>(k) / n;
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, last_valid.second, last_valid.first);
    ++invalid_;
    return false;
  }

 private:
  static constexpr double kStep = 0.02;
  const CollisionWorld& world_;
  bool se2_;
};

ob::PlannerPtr make_planner(Planner planner, const ob::SpaceInformationPtr& si, double time_s, int iterations) {
  // RRT*'s default range (a fifth of the plane's extent, 2.3 cells on 8 × 8)
  // steers into walls and rarely threads a one-cell corridor; 0.75 cells does.
  switch (planner) {
    case Planner::RrtStar: {
      auto rrt = std::make_shared<og::RRTstar>(si);
      rrt->setRange(0.75);
      return rrt;
    }
    case Planner::InformedRrtStar: {
      auto rrt = std::make_shared<og::InformedRRTstar>(si);
      rrt->setRange(0.75);
      return rrt;
    }
    case Planner::BitStar:
      return std::make_shared<og::BITstar>(si,
                                           "kBITstar");  // 1.5.2 renames the default k-nearest BIT* so, with a warning
    case Planner::PrmStar:
      return std::make_shared<og::PRMstar>(si);
    case Planner::Fmt:
      break;
    case Planner::GridOptimal:
    case Planner::GridSoft:
      throw Error("", "planner", "the grid planners plan in worlds only (plan_in_world)");
  }
  {
    // FMT* plans over one batch of samples fixed in advance, so the batch is
    // sized to what the budget can connect here (~1,000 FCL-checked samples a
    // second); a radius above the default (1.1) connects narrow passages.
    auto fmt = std::make_shared<og::FMT>(si);
    const double per_second =
        (si->getStateDimension() > 2 ? 1400.0 : 700.0) / kBuildSlowdown;  // SE(2) needs a denser batch
    const double samples = iterations > 0 ? iterations : per_second * time_s;
    fmt->setNumSamples(static_cast<unsigned>(std::clamp(samples, 200.0, 20000.0)));
    fmt->setRadiusMultiplier(1.5);
    fmt->setHeuristics(true);
    // With an iteration budget the batch is the budget: no samples added
    // after it (extended FMT* would sample on until the time ceiling).
    if (iterations > 0) fmt->setExtendedFMT(false);
    return fmt;
  }
}

// The plane (R² for a disc, SE(2) for a box) over [0, N]², with FCL state
// and swept-motion checks of `world`, which must outlive it.
ob::SpaceInformationPtr space_information(const CollisionWorld& world, bool se2) {
  ob::StateSpacePtr space;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(world.size());
  if (se2) {
    auto plane = std::make_shared<ob::SE2StateSpace>();
    plane->setBounds(bounds);
    space = plane;
  } else {
    auto plane = std::make_shared<ob::RealVectorStateSpace>(2);
    plane->setBounds(bounds);
    space = plane;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&world, se2](const ob::State* s) { return world.valid(pose(s, se2)); });
  si->setMotionValidator(std::make_shared<FclMotionValidator>(si, world, se2));
  si->setStateValidityCheckingResolution(0.02 / si->getMaximumExtent());
  si->setup();
  return si;
}

// The solution of `pdef`, or its shortcut when that is valid and cheaper, as
// poses with its path_cost. Shortcut by the objective, not by length (OMPL
// 1.5.2's SimpleSetup would use length).
std::pair<std::vector<Pose>, double> solution_path(const ob::ProblemDefinition& pdef, const ob::SpaceInformationPtr& si,
                                                   const ob::OptimizationObjectivePtr& objective,
                                                   const CostField& field, bool se2) {
  const auto path = std::static_pointer_cast<og::PathGeometric>(pdef.getSolutionPath());
  og::PathGeometric simplified(*path);
  og::PathSimplifier(si, pdef.getGoal(), objective).shortcutPath(simplified);
  auto poses = [se2](const og::PathGeometric& p) {
    std::vector<Pose> out;
    for (std::size_t k = 0; k < p.getStateCount(); ++k) out.push_back(pose(p.getState(k), se2));
    return out;
  };
  std::vector<Pose> best = poses(*path);
  double cost = path_cost(field, positions(best));
  const std::vector<Pose> shorter = poses(simplified);
  const double shorter_cost = path_cost(field, positions(shorter));
  if (simplified.check() && shorter_cost < cost) {
    best = shorter;
    cost = shorter_cost;
  }
  return {best, cost};
}

}  // namespace

namespace {

// OMPL's first, in the order ompl_planners() lists them.
constexpr std::array<EnumName<Planner>, 7> kPlannerNames{{{Planner::RrtStar, "rrtstar"},
                                                          {Planner::InformedRrtStar, "informedrrtstar"},
                                                          {Planner::BitStar, "bitstar"},
                                                          {Planner::PrmStar, "prmstar"},
                                                          {Planner::Fmt, "fmt"},
                                                          {Planner::GridOptimal, "grid-optimal"},
                                                          {Planner::GridSoft, "grid-soft"}}};

}  // namespace

std::string to_string(Planner planner) { return name_of(kPlannerNames, planner); }

const std::vector<Planner>& all_planners() {
  static const std::vector<Planner> planners = [] {
    std::vector<Planner> all;
    for (const EnumName<Planner>& entry : kPlannerNames) all.push_back(entry.value);
    return all;
  }();
  return planners;
}

const std::vector<Planner>& ompl_planners() {
  static const std::vector<Planner> planners = [] {
    std::vector<Planner> ompl;
    for (Planner p : all_planners())
      if (is_ompl(p)) ompl.push_back(p);
    return ompl;
  }();
  return planners;
}

Planner parse_planner(const std::string& name, const std::string& field) {
  return value_of(kPlannerNames, name, field);
}

void PlanRequest::validate() const {
  if (!start.allFinite()) throw Error("", "start", "expected finite coordinates");
  if (!goal.allFinite()) throw Error("", "goal", "expected finite coordinates");
  require_finite(goal_tolerance, "goal_tolerance");
  require_positive(goal_tolerance, "goal_tolerance");
  require_known(to_string(planner), "planner");
  // Finite: OMPL's optimising planners use all the time they are given, so an infinite budget never returns.
  if (!(time_s > 0 && time_s <= kMaxPlanSeconds))
    throw Error("", "time_s", "expected a number of seconds in (0, " + std::to_string(int(kMaxPlanSeconds)) + "]");
  require_at_least(iterations, 0, "iterations");
}

PlanResult plan_path(const CostField& field, const CollisionWorld& world, const PlanRequest& request) {
  request.validate();
  const double n = world.size();
  for (const Eigen::Vector2d* p : {&request.start, &request.goal})
    if (!(p->x() >= 0 && p->x() <= n && p->y() >= 0 && p->y() <= n))
      throw Error("", "start/goal",
                  "outside the " + std::to_string(world.size()) + "x" + std::to_string(world.size()) + " plane");
  static const bool seeded = [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(request.seed == 0 ? 1 : request.seed);  // OMPL reads 0 as "no seed"
    return true;
  }();
  (void)seeded;

  PlanResult result;
  result.planner = request.planner;
  result.time_budget_s = request.time_s;
  result.iteration_budget = request.iterations;
  if (!is_ompl(request.planner)) make_planner(request.planner, nullptr, request.time_s, 0);  // throws
  const bool se2 = world.robot().shape == Footprint::Shape::Box;
  const ob::SpaceInformationPtr si = space_information(world, se2);
  const ob::StateSpacePtr space = si->getStateSpace();

  // The start's heading: 0, or for a box the first of 8 headings that fits.
  ob::ScopedState<> start(space);
  Pose start_pose{request.start.x(), request.start.y(), 0.0};
  for (int k = 0; se2 && k < 8 && !world.valid(start_pose); ++k) start_pose.theta = k * M_PI / 8;
  if (se2) {
    auto* q = start->as<ob::SE2StateSpace::StateType>();
    q->setXY(start_pose.x, start_pose.y), q->setYaw(start_pose.theta);
  } else {
    start[0] = start_pose.x, start[1] = start_pose.y;
  }
  if (!world.valid(start_pose)) {
    result.status = PlanStatus::StartBlocked;
    return result;
  }
  bool goal_fits = false;
  for (int k = 0; k < (se2 ? 8 : 1) && !goal_fits; ++k)
    goal_fits = world.valid({request.goal.x(), request.goal.y(), k * M_PI / 8});
  if (!goal_fits) {
    result.status = PlanStatus::GoalBlocked;
    return result;
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<PositionGoal>(si, request.goal, request.goal_tolerance, se2));
  const ob::OptimizationObjectivePtr objective = std::make_shared<CostFieldObjective>(si, field, se2);
  pdef->setOptimizationObjective(objective);
  const auto t0 = std::chrono::steady_clock::now();
  pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
    if (result.first_solution_s < 0)
      result.first_solution_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  ob::PlannerPtr planner = make_planner(request.planner, si, request.time_s, request.iterations);
  planner->setProblemDefinition(pdef);
  planner->setup();
  ob::IterationTerminationCondition iterations(static_cast<unsigned>(request.iterations));
  // FMT*'s iterations are its batch of samples (make_planner): it runs until
  // that batch is connected, with the time as the only stop.
  const bool counted = request.iterations > 0 && request.planner != Planner::Fmt;
  const ob::PlannerTerminationCondition stop =
      counted ? ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(request.time_s), iterations)
              : ob::timedPlannerTerminationCondition(request.time_s);
  const ob::PlannerStatus status = planner->solve(stop);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = PlanStatus::Timeout;  // OMPL's TIMEOUT or APPROXIMATE_SOLUTION: nothing reaches the goal region
    return result;
  }
  if (result.first_solution_s < 0) result.first_solution_s = result.seconds;
  std::tie(result.path, result.cost) = solution_path(*pdef, si, objective, field, se2);
  result.status = PlanStatus::Solved;
  return result;
}

std::string describe(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::StartBlocked:
      return "the start is inside an obstacle";
    case PlanStatus::GoalBlocked:
      return "the goal is inside an obstacle";
    case PlanStatus::Timeout:
      return "no path to the goal found in the time given";
    case PlanStatus::HorizonTooShort:
      return "the grid policy does not reach the goal within the MDP's horizon";
    case PlanStatus::CrossesSolid:
      return "the grid rollout crosses a solid obstacle (the tabular MDP does not model solids); use an OMPL planner";
    case PlanStatus::NotRun:
      return "not planned";
  }
  return "unknown planning status";
}

std::string PlanResult::message() const {
  if (status != PlanStatus::Timeout) return describe(status);
  char budget[96];
  if (iteration_budget > 0)
    std::snprintf(budget, sizeof budget, "no path to the goal found in %d iterations or %g s", iteration_budget,
                  time_budget_s);
  else
    std::snprintf(budget, sizeof budget, "no path to the goal found in %g s", time_budget_s);
  return budget;
}

}  // namespace intent::planning
