#pragma once
// The task a verb works on: a world (whose MDP is built from the scene) or a
// user-supplied tabular MDP.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::cli {

struct TaskInput {
  std::string world_path;
  std::string mdp_path;

  /// Adds --world and --mdp (exactly one required) to `verb`.
  void add_options(CLI::App& verb);
  /// Reads and validates the chosen file. Throws intent::Error naming it.
  void load();
  /// The file the task came from, for messages.
  const std::string& source() const { return world_path.empty() ? mdp_path : world_path; }

  worlds::TabularMdp mdp;
  std::optional<worlds::GridScene> scene;  ///< when given a world
};

/// Adds --counts (fixed | random: worlds::ObjectCounts) to a verb that makes
/// tasks of the meta-learning families, writing into `counts`.
void add_counts_option(CLI::App& verb, worlds::ObjectCounts& counts);

/// A check of a number option that no library options struct validates, with the message a user
/// can read ("expected a number > 0, got 0"; CLI11's own print their bounds to 300 digits).
CLI::Validator positive_number();

/// Throws intent::Error for `option` unless its parent directory exists, so a
/// long job fails before it starts rather than when it writes.
void check_output_path(const std::string& path, const std::string& option);

/// Creates directory `dir` (and its parents) if missing. Throws intent::Error
/// naming it when that fails.
void create_output_directory(const std::string& dir, const std::string& option);

}  // namespace intent::cli
