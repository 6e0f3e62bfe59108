#pragma once
// FLO (DESIGN §5): a goal classifier meta-learned with MAML so that a few
// gradient steps on K *positive* images alone turn it into a detector of a
// new goal concept. This header does not include LibTorch.

#include <cstdint>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "intent/common/meta_learning.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/familiarity.hpp"
#include "intent/goals/flo_calibration.hpp"
#include "intent/goals/goal_net_spec.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::goals {

/// The order in which the concept families enter meta-training.
enum class Curriculum {
  None,    ///< every batch mixes all families evenly
  Ladder,  ///< the first family alone for the first eighth of the run, then one more each eighth
};
/// "none" | "ladder".
std::string to_string(Curriculum curriculum);
/// Throws intent::Error naming `field` for another name.
Curriculum parse_curriculum(const std::string& name, const std::string& field = "curriculum");

/// The shared fields (intent/common/meta_learning.hpp) with FLO's defaults: 4000
/// iterations, learned step sizes starting at the architecture's α, width
/// 40, validation every 250.
struct FloConfig : MetaLearningConfig {
  FloConfig() { iterations = 4000, inner_lr = 0.0, learn_alpha = true, hidden = 40, validation_every = 250; }

  GoalArchitecture architecture = GoalArchitecture::Cells;
  std::vector<worlds::ConceptFamily> families{std::begin(worlds::kConceptFamilies), std::end(worlds::kConceptFamilies)};
  /// Ladder with the default families: present alone for the first eighth,
  /// then zone, then near join, all four from the half-way point.
  Curriculum curriculum = Curriculum::None;
  /// K support positives; with several, the concepts take them in turn (so
  /// that what is learned, the calibration above all, holds at each K).
  std::vector<int> shots{5};
  int query = 8;  ///< query positives and as many negatives per concept
  // inner_lr 0: the architecture's default α (convnet 0.1, cells 10).
  // learn_alpha: learned step sizes (Meta-SGD), free in sign, so the step on
  // positives need not raise p(success) everywhere: for convnet one per
  // parameter entry, initialised to inner_lr; for cells one per head tensor
  // (whose prototype entries must treat every object type alike), initialised
  // to inner_lr × GoalNet::initial_step_scale and learned 10× faster.
  bool head_only = false;  ///< convnet: the inner loop adapts only the fully connected head (cells always do)
  /// Brightness ×[0.8, 1.2] of every training image, and its scene shifted by
  /// up to ±8 px where the objects stay on the table (worlds::shifted_on_table).
  bool augment = true;
  bool coords = false;  ///< coordinate channels on the input
  bool pooled = false;  ///< convnet: the head reads each channel's mean beside the keypoints (GoalNetSpec::pooled)
  /// Iterations of supervised trunk pretraining before meta-training on
  /// random training scenes (0: none). convnet: from the soft-argmax
  /// keypoints, a linear read-out of which shapes, colours and zone colours
  /// a scene holds and where (an image set: which train concept a picture is
  /// a positive of); cells: the per-cell read-out's targets
  /// (cells::dense_loss).
  int pretrain_trunk = 0;
  /// cells: the weight of the read-out's supervised loss on every meta-training
  /// scene, added to the meta-loss, so that meta-training keeps the read-out
  /// saying what is where (0: none).
  double dense_weight = 1.0;
  /// cells: the weight of the read-out's colour-free loss (cells::DenseTerms::ColourFree)
  /// on recoloured copies of the pretraining scenes — random channel
  /// mixing, so shapes are read alike in any colour (0: none).
  double recolour_weight = 0.0;
  /// cells: the pretraining's shape loss on the recoloured copies alone, so
  /// that the read-out never learns which shapes the palette's colours come in.
  bool recoloured_shapes_only = false;
  /// cells: the pretraining's extra zone cross-entropy over the cells objects own (cells::dense_loss; 0: none).
  double object_zone_weight = 0.0;
  int channels = 32;
  /// Validation tasks: concepts of the tabletop's training split, or tasks
  /// of the image set's validation concepts in turn.
  int validation_concepts = 32;
  /// An image set (intent/goals/image_set.hpp) whose train concepts
  /// meta-training draws in turn instead of tabletop concepts ("": none).
  /// convnet only; no scene shifts or curriculum (those need the generator's
  /// scenes); trunk pretraining classifies the train concepts' positives.
  std::string image_set;
  /// The side images are converted to: 64 for tabletop scenes; 16..512 for an image set.
  int image_px = 64;
  /// With an image set: meta-train on each train concept's quarter turns and
  /// mirror images too, as concepts of their own (with_dihedral_concepts).
  bool dihedral_concepts = false;
  /// cells: the head (GoalNetSpec::head). anchored: the trunk is not
  /// meta-trained (the head's background means are its features'; no dense
  /// loss), the step sizes are per inner step, and the prior adapts with
  /// inner_steps at test time too; it needs `trunk` or pretrain_trunk.
  CellHead head = CellHead::Pooled;
  /// cells: a cells goal model (goal meta-train or posterior-prior) whose
  /// trunk and read-out this prior starts from, instead of pretraining ("": none).
  std::string trunk;

  /// Whether meta-training leaves the trunk as given or pretrained (the anchored head).
  bool keeps_trunk() const { return head == CellHead::Anchored; }
  /// Throws intent::Error naming the field for values out of range.
  void validate() const;
  nlohmann::json to_json() const;
};

struct FloSummary {
  int iterations = 0;
  double seconds = 0.0;
  double validation_auc = -1.0;  ///< of the model written (the best validation), -1 if none
  double validation_accuracy = -1.0;
  int test_steps = 1;         ///< adaptation steps chosen on the validation concepts
  int collapse_warnings = 0;  ///< times the query loss sat at ln 2
  int resumed_from = 0;       ///< the checkpoint's iteration count a resumed run began at (0: from scratch)
};

/// Meta-trains and writes `out` (the parameters with the best validation
/// ROC-AUC seen by this process), `out`.pretrained.pt (with pretrain_trunk or
/// trunk: the net after trunk pretraining or as given, before meta-training,
/// for the baselines that isolate what meta-learning adds), `out`.ckpt (atomic checkpoints every
/// checkpoint_every_s and at the end; `out`.pretrain.ckpt likewise during
/// trunk pretraining), `out`.curves.csv and `out`.curves.png.
/// With `resume`, continues from `out`.ckpt when it exists and matches the
/// configuration (the iteration count may grow), else from
/// `out`.pretrain.ckpt when it exists, bit for bit. Warns on stderr
/// when the query loss sits at ln 2 (the collapse to a constant 0.5). Throws
/// intent::Error for a bad configuration, a mismatched checkpoint, or I/O failure.
FloSummary flo_meta_train(const FloConfig& config, const std::string& out, bool resume);

/// LibTorch's intra-op threads for what follows (scoring, adaptation).
void set_compute_threads(int threads);

/// The most gradient steps GoalClassifier::adapted takes (a goal prior's test_steps is at most this too).
inline constexpr int kMaxAdaptationSteps = 100;

/// A goal classifier as a user holds it: a meta-learned prior or a model
/// adapted to one concept. Two methods: "flo", the meta-learned head adapted
/// by gradient steps on the positives, and "posterior", the concept
/// posterior (intent/goals/concept_posterior.hpp) over the trunk's detections, which
/// a prior holds as its meta-learned scalars and an adapted model as its
/// hypothesis table. Immutable; copies share the parameters.
class GoalClassifier {
 public:
  /// Throws intent::Error naming the file for missing, damaged or foreign archives.
  static GoalClassifier load(const std::string& path);

  /// The side of the square images it takes (8-bit BGR).
  int image_px() const;
  /// "flo" or "posterior".
  const std::string& method() const;
  /// The gradient steps `adapted` takes by default: chosen on validation concepts in training.
  int test_steps() const;
  /// flo: this model after `steps` gradient steps (-1: the number chosen on
  /// validation concepts in training; at most kMaxAdaptationSteps) on the
  /// cross-entropy of `positives` labelled "success". posterior: the concept
  /// posterior of the positives' detections (`steps` is not used). Throws
  /// intent::Error for steps outside [-1, kMaxAdaptationSteps], no positives,
  /// images of the wrong size, or (posterior) positives in which nothing was
  /// detected.
  GoalClassifier adapted(const std::vector<cv::Mat>& positives, int steps = -1) const;
  /// p(success) of each image, batched: σ(log_odds). Throws intent::Error for images of the wrong size.
  std::vector<double> probabilities(const std::vector<cv::Mat>& images) const;
  /// The log-odds of success of each image (flo: the head's logit, through calibration();
  /// posterior: ConceptPosterior::log_odds; an unadapted posterior prior:
  /// its bias), finite where p saturates in float32. Throws as probabilities.
  std::vector<double> log_odds(const std::vector<cv::Mat>& images) const;
  /// The trunk's detected objects in each image (cells nets). Throws
  /// intent::Error for a convnet or images of the wrong size.
  std::vector<SceneDetections> detections(const std::vector<cv::Mat>& images) const;
  /// An adapted posterior model's posterior; null for every other model.
  const ConceptPosterior* posterior() const;
  /// The indices of the objects of `scene` this adapted posterior model's
  /// goal is about (ConceptPosterior::subjects, the likeliest first) as the
  /// trunk reads the scene: for each, the rendered scene's detection most
  /// likely to be it, matched to the object nearest its centre — so a type
  /// the trunk misreads in the positives is misread alike here. An adapted
  /// flo model with the anchored head: its detections (those more likely
  /// objects than not) in order of its subject weights, matched likewise.
  /// Distinct; empty for every other model or when no detection can be one.
  /// Throws intent::Error for a scene that does not render (worlds::render_tabletop).
  std::vector<int> subject_objects(const worlds::TabletopScene& scene) const;
  /// A posterior prior's or model's scalars. Throws intent::Error for a flo model.
  const PosteriorScalars& posterior_scalars() const;
  /// A posterior prior: this model's trunk with `scalars`; `info` is added to
  /// its metadata. Throws intent::Error for a convnet or invalid scalars.
  GoalClassifier with_posterior(const PosteriorScalars& scalars, const nlohmann::json& info) const;
  /// The trunk's embedding of each image (GoalNet::features), one row per
  /// image. Throws intent::Error for images of the wrong size.
  std::vector<std::vector<float>> embeddings(const std::vector<cv::Mat>& images) const;
  /// This model with its head (the tensors adapted at test time in a cells
  /// net, the fully connected layers in a convnet) trained by `steps`
  /// full-batch Adam steps of step size `lr` on the class-balanced
  /// cross-entropy of `positives` (success) against `negatives`; the trunk
  /// stays. Throws intent::Error for an empty class or images of the wrong size.
  GoalClassifier head_fitted(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives, int steps,
                             double lr) const;
  /// Writes a LibTorch archive (atomic); `info` (an object, or null for
  /// nothing) is added to the metadata, replacing keys it names.
  void save(const std::string& path, const nlohmann::json& info) const;
  const nlohmann::json& metadata() const;
  /// Whether `images` look like those this prior was trained on
  /// (intent/goals/familiarity.hpp), by its trunk's descriptor
  /// (GoalNet::descriptor) and the pictures' own statistics, the lower
  /// confidence of the two; none for a model without the record (priors
  /// written before it or trained on a handful of pictures, FLO models
  /// adapted from a prior). Throws intent::Error for no images or images of
  /// the wrong size.
  std::optional<FamiliarityCheck> familiarity(const std::vector<cv::Mat>& images) const;
  /// This prior with a familiarity record of its training pictures, made as
  /// goal meta-train makes it from the stream of `seed`: the train concepts'
  /// pictures of the image set `image_set`, or ("") random tabletop training
  /// scenes; for priors written before the record existed. The parameters
  /// stay. Throws intent::Error for an adapted model (its trunk may have
  /// moved), for fewer than 2·kFamiliarityNeighbours training pictures, or
  /// as read_image_set does.
  GoalClassifier with_familiarity(const std::string& image_set, std::uint64_t seed) const;
  /// This flo prior with a calibration table (intent/goals/flo_calibration.hpp): a model adapted from it
  /// to K positives maps its log-odds through the table's map for the K nearest in log K, and records
  /// which (metadata adapted.calibration). `info` (an object or null) joins the record. The parameters
  /// stay, so rankings within a concept do too. Throws intent::Error for a posterior prior, an adapted
  /// model, or an invalid table (CalibrationTable::validate).
  GoalClassifier with_calibration(const CalibrationTable& table, const nlohmann::json& info) const;
  /// The map this adapted flo model applies to its log-odds; the identity for every other model.
  LogisticCalibration calibration() const;

  struct Impl;

 private:
  explicit GoalClassifier(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace intent::goals
