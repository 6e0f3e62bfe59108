#pragma once
// intent.mdp files: a tabular MDP that a user brings (DESIGN §8).
//
//   {"format": "intent.mdp", "version": 1, "n_states": S, "n_actions": A,
//    "transitions": [[s, a, s', p], ...],     every (s, a) listed, rows sum to 1
//    "start": [p0 ...],  "horizon": T,  "discount": γ,
//    optional: "features": [[...] × S], "feature_names": [...], "reward": [...],
//              "action_names": [...], "grid": [rows, cols]}

#include <string>

#include <nlohmann/json.hpp>

#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

/// Reads and validates an intent.mdp file. Throws intent::Error naming the file
/// and field: malformed JSON, wrong format/version, states or actions out of
/// range, duplicate or missing transitions, rows not summing to 1, NaN/inf.
TabularMdp read_mdp(const std::string& path);
TabularMdp mdp_from_json(const nlohmann::json& document, const std::string& file);

nlohmann::json mdp_to_json(const TabularMdp& mdp);
/// Atomic write (temp file + rename).
void write_mdp(const std::string& path, const TabularMdp& mdp);

}  // namespace intent::worlds
