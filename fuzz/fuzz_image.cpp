// Images of success (goal learn --positives): the header check, OpenCV's
// decoder and the conversion to the classifier's 64×64 BGR input.
#include "fuzz/fuzz_reader.hpp"
#include "intent/goals/images.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return intent::fuzz::read_text(data, size, [](const std::string& bytes) {
    intent::goals::decode_model_image(bytes, 64, intent::fuzz::kFileName, nullptr);
  });
}
