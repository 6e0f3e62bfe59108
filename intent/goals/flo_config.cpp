// FLO's configuration (DESIGN §5): the curriculum's names, the checks of
// FloConfig and the record meta-training keeps of it. Torch-free.
#include <array>
#include <cmath>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/goals/flo.hpp"

namespace intent::goals {

namespace {

std::vector<std::string> family_names(const std::vector<worlds::ConceptFamily>& families) {
  std::vector<std::string> names;
  for (worlds::ConceptFamily f : families) names.push_back(worlds::to_string(f));
  return names;
}

constexpr std::array<EnumName<Curriculum>, 2> kCurriculumNames{
    {{Curriculum::None, "none"}, {Curriculum::Ladder, "ladder"}}};

}  // namespace

std::string to_string(Curriculum curriculum) { return name_of(kCurriculumNames, curriculum); }

Curriculum parse_curriculum(const std::string& name, const std::string& field) {
  return value_of(kCurriculumNames, name, field);
}

void FloConfig::validate() const {
  if (families.empty()) throw Error("", "families", "expected at least one of present, zone, near, offset");
  for (worlds::ConceptFamily f : families) require_known(worlds::to_string(f), "families");
  require_known(to_string(architecture), "architecture");
  require_known(to_string(curriculum), "curriculum");
  validate_shared(10);
  if (shots.empty()) throw Error("", "shots", "expected at least one shot count");
  for (int k : shots) require_in_range(k, 1, 50, "shots");
  for (const auto& [value, field] :
       {std::pair{query, "query"}, {channels, "channels"}, {validation_concepts, "validation_concepts"}})
    require_at_least(value, 1, field);
  if (!(inner_lr >= 0 && std::isfinite(inner_lr)))
    throw Error("", "inner_lr", "expected a finite number >= 0 (0: the architecture's default)");
  require_finite_at_least(dense_weight, 0.0, "dense_weight");
  require_finite_at_least(recolour_weight, 0.0, "recolour_weight");
  require_finite_at_least(object_zone_weight, 0.0, "object_zone_weight");
  if (recoloured_shapes_only && !(recolour_weight > 0))
    throw Error("", "recoloured_shapes_only", "needs recolour_weight > 0 (shapes would be learned from nothing)");
  if (architecture != GoalArchitecture::Cells && (recolour_weight > 0 || object_zone_weight > 0))
    throw Error("", recolour_weight > 0 ? "recolour_weight" : "object_zone_weight",
                "is a weight of the cells read-out's pretraining loss; the convnet has no read-out");
  require_at_least(pretrain_trunk, 0, "pretrain_trunk");
  if (architecture == GoalArchitecture::Cells && pooled)
    throw Error("", "pooled", "is the convnet's: a cells net's head reads detections");
  if (architecture != GoalArchitecture::Cells && (head != CellHead::Pooled || !trunk.empty()))
    throw Error("", head != CellHead::Pooled ? "head" : "trunk", "is a cells net's; this is a convnet");
  if (!trunk.empty() && pretrain_trunk > 0)
    throw Error("", "pretrain_trunk", "a prior starts from a given trunk or pretrains one, not both");
  if (head == CellHead::Anchored && trunk.empty() && pretrain_trunk == 0)
    throw Error("", "head", "the anchored head keeps its trunk as it is: give a trunk or pretrain_trunk");
  if (image_set.empty()) {
    if (dihedral_concepts) throw Error("", "dihedral_concepts", "transforms an image set's concepts: give one");
    if (image_px != worlds::kTabletopPx)
      throw Error("", "image_px", "tabletop scenes are " + std::to_string(worlds::kTabletopPx) + " px");
    return;
  }
  require_in_range(image_px, 16, 512, "image_px");
  // What needs the generator's scenes: the cells read-out's targets, the pretraining's, shifts on the table.
  if (architecture != GoalArchitecture::Convnet)
    throw Error("", "architecture", "an image set trains the convnet (the cells net learns from scene targets)");
  if (curriculum != Curriculum::None)
    throw Error("", "curriculum", "orders the tabletop generator's families; an image set has none");
}

nlohmann::json FloConfig::to_json() const {
  nlohmann::json j = shared_json();
  j.update({{"architecture", goals::to_string(architecture)},
            {"dense_weight", dense_weight},
            {"families", family_names(families)},
            {"curriculum", to_string(curriculum)},
            {"shots", shots},
            {"query", query},
            {"head_only", head_only},
            {"augment", augment},
            {"coords", coords},
            {"channels", channels},
            {"validation_concepts", validation_concepts},
            {"pretrain_trunk", pretrain_trunk},
            {"recolour_weight", recolour_weight},
            {"recoloured_shapes_only", recoloured_shapes_only},
            {"object_zone_weight", object_zone_weight},
            {"head", goals::to_string(head)},
            {"trunk", trunk}});
  // Only with an image set, so that tabletop runs keep the configuration (and checkpoints) they had.
  if (pooled) j["pooled"] = true;  // only when set, as the image set's keys
  if (!image_set.empty())
    j.update({{"image_set", image_set}, {"image_px", image_px}, {"dihedral_concepts", dihedral_concepts}});
  return j;
}

}  // namespace intent::goals
