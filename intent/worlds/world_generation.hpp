#pragma once
// The worlds `intent world` makes, by family: one entry point that the CLI and
// Python share, so that the same arguments give the same world in both.

#include <optional>
#include <string>

#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

struct WorldSpec {
  std::string family = "grid";       ///< grid | sprite
  std::optional<std::string> split;  ///< train | test-seen | test-unseen; none: grid any types, sprite train
  /// Size, seed, slip, horizon, discount, counts (both families); object types (grid only).
  GridWorldConfig config;
};

/// The world `intent world --family F [--split S] ...` writes: grid without a
/// split generate_grid_world, grid with one generate_grid_split_world, sprite
/// generate_sprite_world (split train by default). Throws intent::Error naming
/// `family` for another family (nav2d worlds are made from a world: add_walls)
/// or `split` for an unknown split, and as the generators do.
GridScene generate_world(const WorldSpec& spec);

}  // namespace intent::worlds
