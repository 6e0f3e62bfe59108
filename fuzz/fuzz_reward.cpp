// intent.reward: the reader.
#include "fuzz/fuzz_reader.hpp"
#include "intent/worlds/reward_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return intent::fuzz::read_json(data, size, [](const nlohmann::json& doc) {
    intent::worlds::reward_to_json(intent::worlds::reward_from_json(doc, intent::fuzz::kFileName));
  });
}
