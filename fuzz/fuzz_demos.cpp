// intent.demos: the reader, then the check infer makes against the MDP the
// demonstrations claim to come from (a fixed 8×8 grid world here).
#include "fuzz/fuzz_reader.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const intent::worlds::TabularMdp mdp = intent::worlds::grid_mdp(intent::worlds::generate_grid_world({}));
  return intent::fuzz::read_json(data, size, [](const nlohmann::json& doc) {
    const intent::worlds::Demonstrations demos = intent::worlds::demos_from_json(doc, intent::fuzz::kFileName);
    intent::worlds::check_demos_fit(demos, mdp, intent::fuzz::kFileName);
  });
}
