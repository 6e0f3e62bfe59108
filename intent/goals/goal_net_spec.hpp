#pragma once
// A goal classifier's architecture and adaptation record (DESIGN §5): what
// goal meta-train writes into a model file's metadata and the loader checks
// before it reads a tensor. Torch-free, so that the check can be fuzzed.

#include <string>

#include <nlohmann/json.hpp>

namespace intent::goals {

/// convnet: the reference classifier (convolutions, soft-argmax keypoints,
/// fully connected head). cells: a 16 × 16 per-cell read-out of what is
/// where, detections, and a head over detections and their pairs
/// (intent/goals/cell_head.hpp); its images must be 64 px.
enum class GoalArchitecture { Convnet, Cells };
/// "flo-convnet" | "flo-cells", as model files record it.
std::string to_string(GoalArchitecture architecture);
/// Accepts "convnet", "cells" and the recorded names; throws intent::Error naming `field` otherwise.
GoalArchitecture parse_goal_architecture(const std::string& name, const std::string& field = "architecture");

/// The cells net's head (intent/goals/cell_head.hpp, intent/goals/anchored_head.hpp).
/// pooled: unary and all-pairs scores pooled by log-sum-exp (the first FLO
/// head). anchored: the pairs pooled are those of the detection the adapted
/// unary scores pick as the subject; features centred on their mean over
/// random scenes; per-step step sizes; a threshold relative to the support.
enum class CellHead { Pooled, Anchored };
/// "pooled" | "anchored".
std::string to_string(CellHead head);
/// Throws intent::Error naming `field` for another name.
CellHead parse_cell_head(const std::string& name, const std::string& field = "head");

struct GoalNetSpec {
  GoalArchitecture architecture = GoalArchitecture::Convnet;
  int image_px = 64;                 ///< input side; images are converted to it
  int channels = 32;                 ///< filters of each convolution (convnet 3, cells 4)
  int hidden = 40;                   ///< convnet: width of the 2 fully connected layers
  bool coords = false;               ///< append x, y coordinate channels to the input (CoordConv)
  CellHead head = CellHead::Pooled;  ///< cells nets' head
  /// convnet: the head reads each channel's mean activation beside the
  /// keypoints ([N × 3·channels]): what is in the picture as well as where
  /// (keypoints alone over a small map say little about a stroke's shape).
  bool pooled = false;
};

/// Throws intent::Error (no file) naming the field unless image_px is in
/// [16, 512] (cells: 64), channels in [1, 1024] and hidden in [1, 4096], and
/// for a convnet with an anchored head.
void check_goal_net_spec(const GoalNetSpec& spec);

/// How a goal model adapts to positives at test time.
struct GoalAdaptation {
  int test_steps = 1;      ///< gradient steps on the positives
  bool head_only = false;  ///< adapt only the fully connected head
};

struct GoalModelRecord {
  GoalNetSpec spec;
  GoalAdaptation adaptation;
};

/// The "model" and "adaptation" records of the (already format-checked)
/// metadata of the goal model `path`, range-checked (test_steps in [0, 100];
/// a cells model without "head" was written before the anchored head: pooled).
/// Throws intent::Error naming `path` and the field when one is missing, of
/// the wrong type or out of range.
GoalModelRecord goal_model_record(const nlohmann::json& metadata, const std::string& path);

}  // namespace intent::goals
