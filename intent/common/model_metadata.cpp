#include "intent/common/model_metadata.hpp"

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent {

nlohmann::json parse_model_metadata(const std::string& text, const std::string& path, const std::string& kind) {
  nlohmann::json metadata = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (metadata.is_discarded()) throw Error(path, "metadata", "malformed JSON");
  const JsonField root(metadata, path, "metadata");
  root.expect_format("intent.model", 1);
  if (!kind.empty()) {
    const JsonField model = root.at("model");
    if (!model.json().is_object()) model.fail("an object");
    const std::string got = model.has("kind") ? model.at("kind").string() : "reward";
    if (got != kind) throw Error(path, "metadata.model.kind", "expected a " + kind + " model, got '" + got + "'");
  }
  return metadata;
}

}  // namespace intent
