// intent.scene (tabletop scenes that goal classifiers score and plan moves
// in): the reader, then the rendering a classifier sees.
#include "fuzz/fuzz_reader.hpp"
#include "intent/worlds/tabletop.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return intent::fuzz::read_json(data, size, [](const nlohmann::json& doc) {
    intent::worlds::render_tabletop(intent::worlds::scene_from_json(doc, intent::fuzz::kFileName));
  });
}
