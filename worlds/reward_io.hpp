#pragma once
// intent.reward files: a per-state reward, with the grid shape when it has one.
//
//   {"format": "intent.reward", "version": 1, "model": "tabular" | "linear" | ...,
//    "n_states": S, "values": [...S], optional "grid": [rows, cols],
//    optional "weights": [...F] and "feature_names": [...F] (linear models),
//    optional "info": {...} (how it was obtained: iterations, loss, ...)}

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace intent::worlds {

struct RewardFile {
  std::string model;
  Eigen::VectorXd values;  ///< [S]
  Eigen::VectorXd sd;      ///< [S] posterior standard deviation of each value, or empty (none computed)
  int grid_rows = 0;       ///< 0 when not a grid
  int grid_cols = 0;
  Eigen::VectorXd weights;  ///< [F] for linear models, else empty
  std::vector<std::string> feature_names;
  nlohmann::json info = nlohmann::json::object();
};

/// Reads an intent.reward file; throws intent::Error naming file and field on
/// malformed JSON, wrong format/version, a size mismatch, NaN/inf values or
/// a negative standard deviation.
RewardFile read_reward(const std::string& path);
RewardFile reward_from_json(const nlohmann::json& document, const std::string& file);
nlohmann::json reward_to_json(const RewardFile& reward);
/// Atomic write (temp file + rename).
void write_reward(const std::string& path, const RewardFile& reward);

}  // namespace intent::worlds
