// intent.world: the reader, then what infer and score build from a world
// (its MDP, per-cell features and true reward).
#include "fuzz/fuzz_reader.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/world_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return intent::fuzz::read_json(data, size, [](const nlohmann::json& doc) {
    const intent::worlds::GridScene scene = intent::worlds::world_from_json(doc, intent::fuzz::kFileName);
    intent::worlds::grid_mdp(scene);
    intent::worlds::cell_features(scene);
    intent::worlds::true_reward(scene);
  });
}
