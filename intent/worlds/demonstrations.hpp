#pragma once
// Demonstrations and their intent.demos files (DESIGN §8).
//
//   {"format": "intent.demos", "version": 1, "world": "<where they were recorded>",
//    "n_states": S, "n_actions": A,
//    "trajectories": [{"states": [s0, s1, ...], "actions": [a0, a1, ...]}, ...]}
//
// A trajectory of L states carries L actions (one per state) or L - 1 (the last
// state's action unknown). Its length counts against the MDP's horizon T.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

struct Trajectory {
  std::vector<int> states;
  std::vector<int> actions;  ///< states.size() or states.size() - 1 entries
};

struct Demonstrations {
  std::string world;  ///< free text: the world or MDP file they belong to
  int n_states = 0;
  int n_actions = 0;
  std::vector<Trajectory> trajectories;
};

/// Reads an intent.demos file; throws intent::Error naming file and field on
/// malformed JSON, wrong format/version, an empty set, empty trajectories,
/// indices out of [0, n_states) / [0, n_actions), or action counts that do not fit.
Demonstrations read_demos(const std::string& path);
Demonstrations demos_from_json(const nlohmann::json& document, const std::string& file);
nlohmann::json demos_to_json(const Demonstrations& demos);
/// Atomic write (temp file + rename).
void write_demos(const std::string& path, const Demonstrations& demos);

/// Throws intent::Error naming `file` unless `demos` can have come from `mdp`:
/// same state and action counts, at least one trajectory, each of 1 to T
/// states (T the horizon) with as many actions or one fewer, every index in
/// range, and every recorded step (s_t, a_t) -> s_{t+1} possible (P > 0)
/// under the MDP.
void check_demos_fit(const Demonstrations& demos, const TabularMdp& mdp, const std::string& file);

}  // namespace intent::worlds
