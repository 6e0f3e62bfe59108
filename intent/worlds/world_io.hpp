#pragma once
// intent.world files (DESIGN §8).

#include <string>

#include <nlohmann/json.hpp>

#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

/// Reads and validates an intent.world file. Throws intent::Error naming the
/// file and field on any problem (see validate_scene).
GridScene read_world(const std::string& path);
/// Parses an already-loaded document; `file` is used in error messages.
GridScene world_from_json(const nlohmann::json& document, const std::string& file);

nlohmann::json world_to_json(const GridScene& scene);
/// Atomic write (temp file + rename).
void write_world(const std::string& path, const GridScene& scene);

}  // namespace intent::worlds
