// intent.mdp: the reader, then what infer does with the MDP (soft value
// iteration needs every row of P to be a distribution over valid states).
#include "fuzz/fuzz_reader.hpp"
#include "intent/worlds/mdp_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return intent::fuzz::read_json(data, size, [](const nlohmann::json& doc) {
    const intent::worlds::TabularMdp mdp = intent::worlds::mdp_from_json(doc, intent::fuzz::kFileName);
    intent::worlds::mdp_to_json(mdp);
  });
}
