// The image set a FLO run trains on and the familiarity record of its training pictures.
#include "intent/goals/flo_training_data.hpp"

#include <algorithm>
#include <cstdio>

#include <torch/torch.h>

#include "intent/common/distributed.hpp"
#include "intent/common/error.hpp"

namespace intent::goals {

using torch::Tensor;

std::optional<ImageSet> read_training_images(FloConfig& config) {
  if (config.image_set.empty()) return std::nullopt;
  std::string notice;
  ImageSet set = read_image_set(config.image_set, config.image_px, &notice);
  if (!notice.empty() && distributed::is_root()) std::fprintf(stderr, "goal meta-train: note: %s\n", notice.c_str());
  if (config.dihedral_concepts) set = with_dihedral_concepts(set);
  const std::vector<std::size_t> train = set.of(worlds::TaskSetSplit::Train),
                                 validation = set.of(worlds::TaskSetSplit::Validation);
  if (train.empty()) throw Error(set.index, "concepts", "expected at least one concept of split train");
  const int most_shots = *std::max_element(config.shots.begin(), config.shots.end());
  require_positives(set, train, most_shots);
  require_positives(set, validation, most_shots);
  if (validation.empty() && config.validation_every > 0) {
    config.validation_every = 0;
    if (distributed::is_root())
      std::fprintf(stderr,
                   "goal meta-train: note: %s has no validation concepts: the prior of the last iteration is "
                   "written\n",
                   set.index.c_str());
  }
  return set;
}

nlohmann::json image_set_record(const ImageSet& set) {
  nlohmann::json concepts = nlohmann::json::array();
  for (const ImageConcept& c : set.concepts)
    concepts.push_back({{"name", c.name}, {"split", worlds::to_string(c.split)}, {"positives", c.positives.size()}});
  return {{"index", set.index}, {"concepts", concepts}};
}

nlohmann::json training_familiarity(const GoalNet& net, std::uint64_t seed, const ImageSet* images) {
  constexpr std::size_t kImages = 512;
  Rng rng = Rng(seed).split(0xfa41);
  std::vector<cv::Mat> pictures;
  if (images) {
    for (std::size_t c : images->of(worlds::TaskSetSplit::Train))
      for (const auto* folder : {&images->concepts[c].positives, &images->concepts[c].negatives})
        pictures.insert(pictures.end(), folder->begin(), folder->end());
    rng.draw_front(pictures, std::min(kImages, pictures.size()));
    pictures.resize(std::min(kImages, pictures.size()));
  } else {
    std::vector<worlds::TabletopScene> scenes;
    for (std::size_t k = 0; k < kImages; ++k)
      scenes.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
    for (const worlds::TabletopScene& s : scenes) pictures.push_back(worlds::render_tabletop(s));
  }
  if (pictures.size() < 2 * kFamiliarityNeighbours) return nullptr;  // too few to rank anything against
  torch::NoGradGuard no_grad;
  const Tensor batch = image_batch(pictures);
  nlohmann::json record;
  for (const auto& [name, z] : {std::pair{"trunk", net.descriptor(net.parameters(), batch)},
                                std::pair{"pictures", picture_statistics(batch)}}) {
    const std::vector<std::vector<float>> rows = tensor_rows(z);
    const auto half = rows.begin() + static_cast<std::ptrdiff_t>((rows.size() + 1) / 2);
    record[name] = Familiarity::fit({rows.begin(), half}, {half, rows.end()}).to_json();
  }
  return record;
}

}  // namespace intent::goals
