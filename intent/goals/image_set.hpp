#pragma once
// Image sets (docs/formats.md, intent.image-set): goal concepts a user brings
// as folders of pictures. A directory holds the index images.json and, per
// concept, a folder with positives/ (pictures of the goal reached) and
// optionally negatives/ (pictures where it is not, or folders the index
// names); the index names each concept's folder and its split. Torch-free.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intent/common/rng.hpp"
#include "intent/goals/concept_tasks.hpp"
#include "intent/worlds/task_set.hpp"

namespace intent::goals {

struct ImageConcept {
  std::size_t position = 0;  ///< its place in the index's "concepts", from 0
  std::string name;          ///< the entry's "name", else its "dir"
  std::string dir;           ///< the concept's folder, resolved against the set's directory
  worlds::TaskSetSplit split = worlds::TaskSetSplit::Train;
  /// 8-bit BGR, px × px. negatives: the entry's "negatives" folders, else
  /// the folder's negatives/; empty when it has neither.
  std::vector<cv::Mat> positives, negatives;
  std::vector<std::string> positive_files, negative_files;
};

struct ImageSet {
  std::string index;                   ///< the index file read, for messages
  int image_px = 0;                    ///< the side every image was converted to
  std::vector<ImageConcept> concepts;  ///< in the index's order

  /// The positions of the concepts of `split`, in the index's order (empty when none).
  std::vector<std::size_t> of(worlds::TaskSetSplit split) const;
  /// Concept c's negatives: its own, or, without them, the
  /// positives of every other concept of its split (what a folder of
  /// categories means by "not this one"), in the index's order.
  std::vector<const cv::Mat*> negatives_of(std::size_t c) const;
};

/// The index of the image set in `directory`: directory/images.json.
std::string image_set_index(const std::string& directory);

/// Reads the image set in `directory` and every image its concepts' folders
/// hold (goals::image_files: png, jpg, jpeg, bmp), converted to px × px
/// 8-bit BGR as goals::to_model_input does (grey replicated to RGB, any size
/// centre-cropped and resized). When `notice` is not null and images were
/// converted, it receives one line: the first file's conversion and how many
/// more. Throws intent::Error naming the index and the entry's field (e.g.
/// "concepts[2].dir"), or the file, when: the index is not an
/// intent.image-set document of version 1, it lists no concept, two entries
/// name one folder, a folder has no positives/ folder, a folder of images
/// (positives/, negatives/ or one the entry's "negatives" names) is missing
/// or holds no image,
/// an image is missing, corrupt, truncated or too large, or a concept without
/// negatives/ is alone in its split (nothing would say what it is not).
ImageSet read_image_set(const std::string& directory, int px, std::string* notice);

/// A FLO task from `set`: concept `c`, `shots` of its positives as the
/// support, then up to `query` of its other positives and `query` of its
/// negatives (drawn without replacement while there are enough, with
/// replacement after) as the query, labelled 1 then 0. The scenes are empty.
/// Depends only on the arguments and the state of `rng`. Throws
/// intent::Error naming the concept when it has no more than `shots` positives.
ConceptTask image_task(const ImageSet& set, std::size_t c, int shots, int query, Rng& rng);

/// `set` with seven more train concepts for each of its train concepts: its
/// pictures turned by a quarter, a half and three quarters, and the mirror
/// images of those four (the dihedral group of the square), named "NAME
/// (turned 90)", "NAME (mirrored, turned 180)" and so on. A transformed
/// concept's negatives are its concept's (negatives_of) transformed alike,
/// so that a task never tells concepts apart by orientation. New concepts
/// for a set of few (Santoro et al. 2016 turn Omniglot's characters so);
/// the caller makes sure no transform of a train concept is a held-out
/// one (a 6 turned by a half is a 9).
ImageSet with_dihedral_concepts(const ImageSet& set);

/// Throws intent::Error naming the index and the entry's "dir" unless each
/// of `concepts` has more than `shots` positives (a support of `shots` and at
/// least one query positive).
void require_positives(const ImageSet& set, const std::vector<std::size_t>& concepts, int shots);

}  // namespace intent::goals
