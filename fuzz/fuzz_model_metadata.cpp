// Model metadata (the JSON entry of every .pt file intent writes): the format
// check, then the reward-model and goal-model records the loaders build their
// networks from, before any tensor is read, and a goal model's concept
// posterior (a prior's scalars or an adapted model's hypothesis table) and a
// FLO model's calibration (a prior's table, an adapted model's map).
#include "fuzz/fuzz_reader.hpp"
#include "intent/common/model_metadata.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/flo_calibration.hpp"
#include "intent/goals/goal_net_spec.hpp"
#include "intent/irl/mandril/model_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace intent;
  fuzz::read_text(data, size, [](const std::string& text) {
    irl::mandril::model_spec_from_metadata(parse_model_metadata(text, fuzz::kFileName, "reward"), fuzz::kFileName);
  });
  return fuzz::read_text(data, size, [](const std::string& text) {
    const nlohmann::json metadata = parse_model_metadata(text, fuzz::kFileName, "goal");
    goals::goal_model_record(metadata, fuzz::kFileName);
    const JsonField root(metadata, fuzz::kFileName, "metadata");
    goals::read_calibration(root);
    if (!root.has("posterior")) return;
    const JsonField posterior = root.at("posterior");
    if (posterior.has("hypotheses"))
      goals::ConceptPosterior::from_json(posterior);
    else
      goals::PosteriorScalars::from_json(posterior.at("scalars"));
  });
}
