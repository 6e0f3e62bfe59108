#pragma once
// intent.reward files: a per-state reward, with the grid shape when it has one.
//
//   {"format": "intent.reward", "version": 1, "model": "tabular" | "linear" | ...,
//    "n_states": S, "values": [...S], optional "grid": [rows, cols],
//    optional "weights": [...F] and "feature_names": [...F] (linear models),
//    optional "mlp": {"hidden": [...], "parameters": [...P], "feature_mean": [...F],
//                     "feature_scale": [...F]} (mlp models: the network itself),
//    optional "states_digest": "16 hex digits" (worlds::state_digest of the MDP
//                     the values describe),
//    optional "info": {...} (how it was obtained: iterations, loss, ...)}

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

struct RewardFile {
  std::string model;
  Eigen::VectorXd values;  ///< [S]
  Eigen::VectorXd sd;      ///< [S] posterior standard deviation of each value, or empty (none computed)
  int grid_rows = 0;       ///< 0 when not a grid
  int grid_cols = 0;
  Eigen::VectorXd weights;  ///< [F] for linear models, else empty
  std::vector<std::string> feature_names;
  /// mlp models (else empty): the tanh network on standardised features,
  /// (φ − feature_mean) / feature_scale, with hidden widths `mlp_hidden` and
  /// parameters laid out as irl::MlpReward's.
  std::vector<int> mlp_hidden;
  Eigen::VectorXd mlp_parameters;
  Eigen::VectorXd feature_mean, feature_scale;  ///< [F]; scale > 0
  /// worlds::state_digest of the MDP whose states `values` describe; empty in
  /// files written before it was recorded.
  std::string states_digest;
  nlohmann::json info = nlohmann::json::object();
};

/// Reads an intent.reward file; throws intent::Error naming file and field on
/// malformed JSON, wrong format/version, a size mismatch (an mlp's parameter
/// count included), NaN/inf values, a negative standard deviation or a
/// feature scale <= 0.
RewardFile read_reward(const std::string& path);
RewardFile reward_from_json(const nlohmann::json& document, const std::string& file);
nlohmann::json reward_to_json(const RewardFile& reward);
/// Throws intent::Error naming `file` unless `reward`'s values describe the
/// states of `mdp` (which `target` names in the message): as many states and,
/// where the file records one, the same state_digest.
void check_reward_fits(const RewardFile& reward, const TabularMdp& mdp, const std::string& file,
                       const std::string& target);
/// The same for states known by their count and state_digest alone.
void check_reward_fits(const RewardFile& reward, int n_states, const std::string& digest, const std::string& file,
                       const std::string& target);
/// Atomic write (temp file + rename).
void write_reward(const std::string& path, const RewardFile& reward);

}  // namespace intent::worlds
