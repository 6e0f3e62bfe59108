#include "intent/worlds/demonstrations.hpp"

#include <tuple>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::worlds {

Demonstrations demos_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file, "");
  root.expect_format("intent.demos", 1);
  Demonstrations demos;
  demos.world = root.has("world") ? root.at("world").string() : "";
  demos.n_states = static_cast<int>(root.at("n_states").integer(1, INT32_MAX));
  demos.n_actions = static_cast<int>(root.at("n_actions").integer(1, 1 << 16));
  const JsonField trajectories = root.at("trajectories");
  const std::size_t K = trajectories.array_size();
  if (K == 0) trajectories.fail("at least one trajectory");
  for (std::size_t k = 0; k < K; ++k) {
    const JsonField t = trajectories.at(k);
    Trajectory traj;
    for (std::int64_t s : t.at("states").integers(0, demos.n_states - 1)) traj.states.push_back(static_cast<int>(s));
    if (traj.states.empty()) t.at("states").fail("at least one state");
    for (std::int64_t a : t.at("actions").integers(0, demos.n_actions - 1)) traj.actions.push_back(static_cast<int>(a));
    const std::size_t L = traj.states.size();
    if (traj.actions.size() != L && traj.actions.size() + 1 != L)
      t.at("actions").fail(std::to_string(L) + " or " + std::to_string(L - 1) +
                           " actions (one per state, the last may be missing)");
    demos.trajectories.push_back(std::move(traj));
  }
  return demos;
}

Demonstrations read_demos(const std::string& path) { return demos_from_json(read_json_file(path), path); }

nlohmann::json demos_to_json(const Demonstrations& demos) {
  nlohmann::json j = new_document("intent.demos", 1);
  j["world"] = demos.world;
  j["n_states"] = demos.n_states;
  j["n_actions"] = demos.n_actions;
  nlohmann::json trajectories = nlohmann::json::array();
  for (const Trajectory& t : demos.trajectories) trajectories.push_back({{"states", t.states}, {"actions", t.actions}});
  j["trajectories"] = trajectories;
  return j;
}

void write_demos(const std::string& path, const Demonstrations& demos) { write_json_file(path, demos_to_json(demos)); }

void check_demos_fit(const Demonstrations& demos, const TabularMdp& mdp, const std::string& file) {
  if (demos.n_states != mdp.n_states)
    throw Error(file, "n_states",
                "the demonstrations have " + std::to_string(demos.n_states) + " states, the MDP " +
                    std::to_string(mdp.n_states));
  if (demos.n_actions != mdp.n_actions)
    throw Error(file, "n_actions",
                "the demonstrations have " + std::to_string(demos.n_actions) + " actions, the MDP " +
                    std::to_string(mdp.n_actions));
  if (demos.trajectories.empty()) throw Error(file, "trajectories", "expected at least one trajectory");
  for (std::size_t k = 0; k < demos.trajectories.size(); ++k) {
    const Trajectory& t = demos.trajectories[k];
    const std::string field = "trajectories[" + std::to_string(k) + "]";
    // What a file's reader checks, again: demonstrations built in code or from Python come here directly.
    const std::size_t L = t.states.size();
    if (L == 0) throw Error(file, field + ".states", "expected at least one state");
    if (t.actions.size() != L && t.actions.size() + 1 != L)
      throw Error(file, field + ".actions",
                  "expected " + std::to_string(L) + " or " + std::to_string(L - 1) +
                      " actions (one per state, the "
                      "last may be missing), got " +
                      std::to_string(t.actions.size()));
    for (const auto& [values, name, n] :
         {std::tuple{&t.states, ".states", mdp.n_states}, std::tuple{&t.actions, ".actions", mdp.n_actions}})
      for (int v : *values)
        if (v < 0 || v >= n)
          throw Error(file, field + name,
                      "expected indices in [0, " + std::to_string(n) + "), got " + std::to_string(v));
    if (t.states.size() > static_cast<std::size_t>(mdp.horizon))
      throw Error(
          file, field + ".states",
          "has " + std::to_string(t.states.size()) + " states, more than the horizon " + std::to_string(mdp.horizon));
    for (std::size_t i = 0; i + 1 < t.states.size(); ++i) {
      if (mdp.probability(t.states[i], t.actions[i], t.states[i + 1]) <= 0.0)
        throw Error(file, field,
                    "step " + std::to_string(i) + " goes from state " + std::to_string(t.states[i]) + " by action " +
                        std::to_string(t.actions[i]) + " to state " + std::to_string(t.states[i + 1]) +
                        ", which the MDP gives probability 0");
    }
  }
}

}  // namespace intent::worlds
