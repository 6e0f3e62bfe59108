#pragma once
// A reward model's architecture record (DESIGN §3): what meta-train writes
// into a model file's metadata and every loader checks before it reads a
// tensor. Torch-free, so that the check can be fuzzed.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace intent::irl::mandril {

enum class Architecture {
  Linear,  // r = features · w + b
  Mlp,     // r = relu(features · W1 + b1) · w2 + b2
  Cnn,     // fully convolutional over the rendered image, one output per cell (5×5-cell receptive field)
  Cell,    // on the rendered image, each cell's reward from its own pixels and a pooled scene context
  // r = terrain · w + o · (b + u · type), o = 1 on a cell holding an object:
  // exchangeable in the object types (u starts at 0 in every task, one step
  // size for all types), so a type never seen in training gets the prior of
  // every trained one, b the learned "an unknown object is probably bad"
  Typed,
  // typed on the rendered image: a per-cell read-out (trained on training
  // sprites only, then fixed) gives the terrain, the objectness and the
  // sprite's shape, colour and pattern; the type code is their outer product,
  // so an unseen sprite is a new combination of seen attributes
  TypedPixels
};
/// True for the architectures that read the rendered image (cnn, cell, typed-pixels).
bool reads_pixels(Architecture a);
/// True for the pixel architectures whose reward of a cell reads that cell's pixels alone (cell: and a
/// mean over the scene's cells; typed-pixels): they read scenes of any grid size at their cell size.
bool reads_any_grid_size(Architecture a);
/// True for the type-exchangeable heads (typed, typed-pixels), whose last tensor is the per-type u.
bool is_typed(Architecture a);
std::string to_string(Architecture a);
/// Throws intent::Error naming `field` unless `name` is linear, mlp, cnn, cell, typed or typed-pixels.
Architecture parse_architecture(const std::string& name, const std::string& field = "architecture");

struct ModelSpec {
  Architecture architecture = Architecture::Cnn;
  int n_features = 0;  ///< F, for linear and MLP
  int grid = 8;        ///< N, for the pixel models
  int cell_px = 10;    ///< pixels per cell, for the pixel models
  int hidden = 32;     ///< MLP width; CNN channels
  int n_terrain = 0;   ///< typed: the leading n_terrain feature columns are terrain, the rest object types
};

/// The feature-name prefix of an MDP's object-type columns ("object:3", as a
/// grid world's MDP names them; "object:chair" in a user's): a typed prior
/// reads the columns before the first such as terrain and the rest as
/// indicators of the object type a state holds.
inline constexpr const char* kObjectColumnPrefix = "object:";

/// How many terrain columns lead `feature_names` when the columns named
/// kObjectColumnPrefix... are all after them; -1 when there is no such
/// column. Throws intent::Error naming `file` and "feature_names[i]" when a
/// column without the prefix follows one with it.
int typed_terrain_columns(const std::vector<std::string>& feature_names, const std::string& file);

/// Throws intent::Error (no file) naming the field when `spec` cannot be
/// built: linear/MLP/typed without features, typed without terrain and
/// object columns, widths outside [1, 4096], a pixel
/// model without a grid in [1, 256] and a cell size in [1, 64].
void check_model_spec(const ModelSpec& spec);

/// The spec recorded under "model" in the (already format-checked) metadata
/// of the model file `path`, range-checked as above. Throws intent::Error
/// naming `path` and the field when it is missing, of the wrong type or out
/// of range.
ModelSpec model_spec_from_metadata(const nlohmann::json& metadata, const std::string& path);

}  // namespace intent::irl::mandril
