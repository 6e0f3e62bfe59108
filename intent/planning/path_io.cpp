#include "intent/planning/path_io.hpp"

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::planning {
namespace {

nlohmann::json waypoints_json(const std::vector<Pose>& path) {
  nlohmann::json out = nlohmann::json::array();
  for (const Pose& p : path) out.push_back({p.x, p.y, p.theta});
  return out;
}

}  // namespace

nlohmann::json path_to_json(const WorldPlan& plan, const std::string& robot, double goal_tolerance) {
  nlohmann::json j = new_document("intent.path", 1);
  const bool refined = plan.refined && plan.refined->refined();
  j["solved"] = plan.plan.solved();
  j["message"] = plan.plan.message();
  j["planner"] = to_string(plan.plan.planner);
  j["robot"] = robot;
  j["start"] = {plan.start.x(), plan.start.y()};
  j["goal"] = {plan.goal.x(), plan.goal.y()};
  j["goal_tolerance"] = goal_tolerance;
  j["waypoints"] = waypoints_json(plan.path());
  j["cost"] = plan.cost();
  if (refined) j["unrefined"] = {{"waypoints", waypoints_json(plan.plan.path)}, {"cost", plan.plan.cost}};
  if (plan.refined)
    j["refine"] = {{"refined", plan.refined->refined()},
                   {"iterations", plan.refined->iterations},
                   {"message", plan.refined->message()},
                   {"seconds", plan.refined->seconds}};
  j["timings"] = {{"first_solution_s", plan.plan.first_solution_s}, {"planning_s", plan.plan.seconds}};
  return j;
}

void write_path(const std::string& file, const nlohmann::json& document) { write_json_file(file, document); }

PathFile read_path(const std::string& file) {
  const nlohmann::json document = read_json_file(file);
  const JsonField root(document, file, "");
  root.expect_format("intent.path", 1);
  PathFile path;
  path.solved = root.at("solved").json().is_boolean() ? root.at("solved").json().get<bool>()
                                                      : throw Error(file, "solved", "expected true or false");
  path.planner = root.at("planner").string();
  path.robot = root.at("robot").string();
  if (root.has("message")) path.message = root.at("message").string();
  const std::vector<double> start = root.at("start").numbers(2), goal = root.at("goal").numbers(2);
  path.start = {start[0], start[1]}, path.goal = {goal[0], goal[1]};
  const JsonField waypoints = root.at("waypoints");
  for (std::size_t i = 0; i < waypoints.array_size(); ++i) {
    const std::vector<double> q = waypoints.at(i).numbers(3);
    path.waypoints.push_back({q[0], q[1], q[2]});
  }
  if (path.solved && path.waypoints.size() < 2)
    throw Error(file, "waypoints", "expected at least 2 waypoints in a solved path");
  path.cost = root.at("cost").number();
  return path;
}

}  // namespace intent::planning
