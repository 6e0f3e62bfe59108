#pragma once
// The JSON "metadata" entry of intent's model files (DESIGN §8), checked
// without LibTorch so that the check can be fuzzed and reused by every loader.

#include <string>

#include <nlohmann/json.hpp>

namespace intent {

/// Parses `text`, the metadata of the model file `path`, and checks that it
/// is an object with "format": "intent.model" and "version": 1 and, when
/// `kind` is not empty, that "model" is an object whose "kind" is `kind`
/// (a missing "kind" reads as "reward", the kind files written before kinds
/// existed). Returns the parsed object. Throws intent::Error naming `path`
/// and the field on malformed JSON or any mismatch.
nlohmann::json parse_model_metadata(const std::string& text, const std::string& path, const std::string& kind);

}  // namespace intent
