#pragma once
// What FLO meta-training reads besides its concepts' tasks: the image set a
// run trains on, and the familiarity record (intent/goals/familiarity.hpp)
// every prior keeps of its training pictures. Internal to intent_goals.

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "intent/goals/flo.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/goals/image_set.hpp"

namespace intent::goals {

/// The image set of config.image_set (with its dihedral concepts when
/// asked), checked against the run; none without one. With no validation
/// concepts, config.validation_every becomes 0 and a note says the last
/// prior is written. Throws intent::Error as read_image_set does, for a set
/// without train concepts, or for concepts with too few positives for the
/// largest shot count.
std::optional<ImageSet> read_training_images(FloConfig& config);

/// What a prior trained on `set` records of it: the index and each concept's name, split and positive count.
nlohmann::json image_set_record(const ImageSet& set);

/// The familiarity record of 512 training pictures of their own stream of
/// `seed` (`images`' train concepts' pictures, or random training scenes when
/// null): for the trunk's descriptors (GoalNet::descriptor) and the
/// pictures' statistics (picture_statistics), the first half is the bank
/// and the second is ranked. Null when there are fewer than
/// 2·kFamiliarityNeighbours pictures.
nlohmann::json training_familiarity(const GoalNet& net, std::uint64_t seed, const ImageSet* images);

}  // namespace intent::goals
