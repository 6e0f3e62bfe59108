#include "intent/worlds/world_generation.hpp"

#include "intent/common/error.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/meta_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"

namespace intent::worlds {

GridScene generate_world(const WorldSpec& spec) {
  if (spec.family == "sprite") {
    SpriteWorldConfig config;
    config.size = spec.config.size;
    config.slip = spec.config.slip;
    config.horizon = spec.config.horizon;
    config.discount = spec.config.discount;
    config.counts = spec.config.counts;
    return generate_sprite_world(parse_split(spec.split.value_or("train")), config, spec.config.seed);
  }
  if (spec.family != "grid")
    throw Error("", "family",
                "expected grid or sprite, got '" + spec.family + "' (a nav2d world adds walls to a world)");
  if (spec.split) return generate_grid_split_world(parse_split(*spec.split), spec.config);
  return generate_grid_world(spec.config);
}

}  // namespace intent::worlds
