#include "intent/irl/mandril/reward_model.hpp"

#include <algorithm>
#include <sstream>

#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::irl::mandril {
namespace {

constexpr int kCellEmbedding = 32;
// The attributes of a sprite (worlds::SpriteLook): 5 shapes, 5 colours, 4 patterns.
constexpr std::int64_t kShapes = RewardModel::kAttributeWidths[0], kColours = RewardModel::kAttributeWidths[1],
                       kPatterns = RewardModel::kAttributeWidths[2];
const auto kDouble = torch::TensorOptions().dtype(torch::kFloat64);

struct ParamShape {
  std::string name;
  std::vector<std::int64_t> shape;
  std::int64_t fan_in;  ///< 0: initialised to zero
};

std::vector<ParamShape> shapes_of(const ModelSpec& s) {
  const std::int64_t F = s.n_features, H = s.hidden, E = kCellEmbedding, k = s.cell_px;
  switch (s.architecture) {
    case Architecture::Linear:
      return {{"w", {F}, F}, {"b", {1}, F}};
    case Architecture::Mlp:
      return {{"w1", {F, H}, F}, {"b1", {H}, F}, {"w2", {H}, H}, {"b2", {1}, H}};
    case Architecture::Typed:
      // u is the task's own: 0 in the prior, so that no type is told apart before the demonstrations.
      return {{"w", {s.n_terrain}, F}, {"b", {1}, F}, {"u", {F - s.n_terrain}, 0}};
    case Architecture::TypedPixels: {
      // One tower per question (terrain and objectness, shape, colour, pattern): towers of their own
      // cannot share units that detect whole sprites, which read unseen combinations of seen attributes
      // wrongly (one shared tower: 0.85 of held-out attributes).
      std::vector<ParamShape> out;
      const std::int64_t widths[] = {s.n_terrain + 1, kShapes, kColours, kPatterns};
      for (int t = 0; t < 4; ++t) {
        const std::string name = "readout." + std::to_string(t) + ".";
        out.push_back({name + "conv1.w", {H, 3, k, k}, 3 * k * k});
        out.push_back({name + "conv1.b", {H}, 3 * k * k});
        out.push_back({name + "conv2.w", {H, H, 1, 1}, H});
        out.push_back({name + "conv2.b", {H}, H});
        out.push_back({name + "head.w", {widths[t], H, 1, 1}, H});
        out.push_back({name + "head.b", {widths[t]}, H});
      }
      out.push_back({"w", {s.n_terrain}, s.n_terrain + 1});
      out.push_back({"b", {1}, s.n_terrain + 1});
      out.push_back({"u", {kShapes * kColours * kPatterns}, 0});
      return out;
    }
    case Architecture::Cell:
      // The cell's embedding e (E = hidden) and e ⊙ mean(e): how much of the
      // scene looks like this cell (a sprite's frequency, for one-hot-like e).
      return {{"conv1.w", {H, 3, k, k}, 3 * k * k}, {"conv1.b", {H}, 3 * k * k},
              {"mix.w", {H, 2 * H, 1, 1}, 2 * H},   {"mix.b", {H}, 2 * H},
              {"conv3.w", {H, H, 1, 1}, H},         {"conv3.b", {H}, H},
              {"head.w", {1, H, 1, 1}, H},          {"head.b", {1}, H}};
    default:
      return {{"conv1.w", {E, 3, k, k}, 3 * k * k}, {"conv1.b", {E}, 3 * k * k},
              {"conv2.w", {H, E, 3, 3}, E * 9},     {"conv2.b", {H}, E * 9},
              {"conv3.w", {H, H, 3, 3}, H * 9},     {"conv3.b", {H}, H * 9},
              {"head.w", {1, H, 1, 1}, H},          {"head.b", {1}, H}};
  }
}

}  // namespace

namespace {

// [S × F] double, row-major, of the column-major `f`.
torch::Tensor feature_tensor(const Eigen::MatrixXd& f) {
  torch::Tensor t = torch::empty({f.rows(), f.cols()}, kDouble);
  auto acc = t.accessor<double, 2>();
  for (Eigen::Index s = 0; s < f.rows(); ++s)
    for (Eigen::Index j = 0; j < f.cols(); ++j) acc[s][j] = f(s, j);
  return t;
}

}  // namespace

Observation observe(const worlds::TabularMdp& mdp) { return {feature_tensor(mdp.features), {}}; }

Observation observe(const worlds::GridScene& scene) {
  Observation obs;
  obs.features = feature_tensor(worlds::cell_features(scene));
  if (scene.family == "sprite") {
    static const worlds::SpriteRenderer renderer(10);
    const cv::Mat img = renderer.render(scene);
    const std::vector<float> chw = worlds::to_chw_rgb(img);
    obs.image =
        torch::from_blob(const_cast<float*>(chw.data()), {3, img.rows, img.cols}, torch::kFloat32).to(torch::kFloat64);
  }
  return obs;
}

RewardModel::RewardModel(const ModelSpec& spec, std::uint64_t seed) : spec_(spec) {
  check_model_spec(spec);
  torch::NoGradGuard no_grad;
  auto generator = at::detail::createCPUGenerator(seed);
  for (const ParamShape& p : shapes_of(spec)) {
    if (p.fan_in == 0) {
      params_.push_back(torch::zeros(p.shape, kDouble).requires_grad_(true));
      continue;
    }
    const double bound = 1.0 / std::sqrt(static_cast<double>(p.fan_in));
    params_.push_back(at::empty(p.shape, kDouble).uniform_(-bound, bound, generator).requires_grad_(true));
  }
}

RewardModel::RewardModel(const ModelSpec& spec, std::vector<torch::Tensor> params)
    : spec_(spec), params_(std::move(params)) {
  check_model_spec(spec);
  const std::vector<ParamShape> shapes = shapes_of(spec);
  if (shapes.size() != params_.size())
    throw Error("", "parameters",
                "expected " + std::to_string(shapes.size()) + " tensors for a " + to_string(spec.architecture) +
                    " model, got " + std::to_string(params_.size()));
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (params_[i].sizes().vec() != shapes[i].shape || params_[i].scalar_type() != torch::kFloat64)
      throw Error("", shapes[i].name, "parameter shape or type does not match the architecture");
}

std::vector<std::string> RewardModel::parameter_names() const {
  std::vector<std::string> names;
  for (const ParamShape& p : shapes_of(spec_)) names.push_back(p.name);
  return names;
}

std::int64_t RewardModel::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : params_) n += p.numel();
  return n;
}

nlohmann::json RewardModel::describe() const {
  nlohmann::json j{{"architecture", to_string(spec_.architecture)},
                   {"n_features", spec_.n_features},
                   {"grid", spec_.grid},
                   {"cell_px", spec_.cell_px},
                   {"hidden", spec_.hidden},
                   {"parameters", parameter_count()}};
  if (spec_.architecture == Architecture::Typed || spec_.architecture == Architecture::TypedPixels)
    j["n_terrain"] = spec_.n_terrain;
  nlohmann::json tensors = nlohmann::json::array();
  for (const ParamShape& p : shapes_of(spec_)) tensors.push_back({{"name", p.name}, {"shape", p.shape}});
  j["tensors"] = tensors;
  return j;
}

torch::Tensor RewardModel::forward(const std::vector<torch::Tensor>& p, const Observation& obs) const {
  switch (spec_.architecture) {
    case Architecture::Linear:
      if (!obs.features.defined() || obs.features.size(1) != spec_.n_features)
        throw Error("", "features", "expected " + std::to_string(spec_.n_features) + " features per state");
      return torch::mv(obs.features, p[0]) + p[1];
    case Architecture::Mlp:
      if (!obs.features.defined() || obs.features.size(1) != spec_.n_features)
        throw Error("", "features", "expected " + std::to_string(spec_.n_features) + " features per state");
      return torch::mv(torch::relu(torch::mm(obs.features, p[0]) + p[1]), p[2]) + p[3];
    case Architecture::Typed:
    case Architecture::TypedPixels: {
      // In this order of operations the shipped typed priors were trained: keep it.
      const TypedParts t = typed_parts(p, obs);
      const std::size_t w = spec_.architecture == Architecture::Typed ? 0 : kReadoutTensors;
      if (spec_.architecture == Architecture::Typed)
        return torch::mv(t.terrain, p[w]) + t.object * p[w + 1] + torch::mv(t.type, p[w + 2]);
      return torch::mv(t.terrain, p[w]) + t.object * (p[w + 1] + torch::mv(t.type, p[w + 2]));
    }
    default: {
      check_image(obs);
      torch::Tensor x = obs.image.unsqueeze(0) - 0.5;                // centred pixels: ReLU units start on both sides
      x = torch::relu(torch::conv2d(x, p[0], p[1], spec_.cell_px));  // [1 × E × N × N], one embedding per cell
      if (spec_.architecture == Architecture::Cell) {
        x = torch::cat({x, x * x.mean({2, 3}, true)}, 1);
        x = torch::relu(torch::conv2d(x, p[2], p[3]));
        x = torch::relu(torch::conv2d(x, p[4], p[5]));
      } else {
        x = torch::relu(torch::conv2d(x, p[2], p[3], 1, 1));
        x = torch::relu(torch::conv2d(x, p[4], p[5], 1, 1));
      }
      x = torch::conv2d(x, p[6], p[7]);
      return x.reshape({-1});  // [N·N], row-major cells = states
    }
  }
}

RewardModel::TypedParts RewardModel::typed_parts(const std::vector<torch::Tensor>& p, const Observation& obs) const {
  if (spec_.architecture == Architecture::Typed) {
    if (!obs.features.defined() || obs.features.size(1) != spec_.n_features)
      throw Error("", "features", "expected " + std::to_string(spec_.n_features) + " features per state");
    const torch::Tensor types = obs.features.narrow(1, spec_.n_terrain, spec_.n_features - spec_.n_terrain);
    return {obs.features.narrow(1, 0, spec_.n_terrain), types.sum(1), types};  // one-hot: o·τ = τ
  }
  if (spec_.architecture != Architecture::TypedPixels)
    throw Error("", "architecture", "only typed models have typed features");
  const torch::Tensor logits = readout_logits(p, obs);
  const std::int64_t t = spec_.n_terrain, S = logits.size(0);
  const torch::Tensor shape = torch::softmax(logits.narrow(1, t + 1, kShapes), 1);
  const torch::Tensor colour = torch::softmax(logits.narrow(1, t + 1 + kShapes, kColours), 1);
  const torch::Tensor pattern = torch::softmax(logits.narrow(1, t + 1 + kShapes + kColours, kPatterns), 1);
  const torch::Tensor type =
      (shape.view({S, kShapes, 1, 1}) * colour.view({S, 1, kColours, 1}) * pattern.view({S, 1, 1, kPatterns}))
          .reshape({S, -1});
  return {torch::softmax(logits.narrow(1, 0, t), 1), torch::sigmoid(logits.select(1, t)), type};
}

torch::Tensor RewardModel::typed_features(const std::vector<torch::Tensor>& p, const Observation& obs) const {
  const TypedParts t = typed_parts(p, obs);
  const torch::Tensor object = t.object.unsqueeze(1);
  return torch::cat({t.terrain, object, spec_.architecture == Architecture::Typed ? t.type : object * t.type}, 1);
}

void RewardModel::check_image(const Observation& obs) const {
  const std::int64_t px = spec_.cell_px, side = static_cast<std::int64_t>(spec_.grid) * px;
  const bool square = obs.image.defined() && obs.image.dim() == 3 && obs.image.size(1) == obs.image.size(2);
  if (reads_any_grid_size(spec_.architecture)) {
    if (!square || obs.image.size(1) == 0 || obs.image.size(1) % px != 0)
      throw Error("", "image", "expected a square 3-channel image whose side is a multiple of " + std::to_string(px));
    return;
  }
  if (!square || obs.image.size(1) != side)
    throw Error("", "image", "expected a 3 x " + std::to_string(side) + " x " + std::to_string(side) + " image");
}

torch::Tensor RewardModel::readout_logits(const std::vector<torch::Tensor>& p, const Observation& obs) const {
  if (spec_.architecture != Architecture::TypedPixels)
    throw Error("", "architecture", "only a typed-pixels model has a read-out");
  check_image(obs);
  const torch::Tensor image = obs.image.unsqueeze(0) - 0.5;
  std::vector<torch::Tensor> towers;
  for (std::size_t t = 0; t < 4; ++t) {
    const std::size_t j = 6 * t;
    torch::Tensor x = torch::relu(torch::conv2d(image, p[j], p[j + 1], spec_.cell_px));
    x = torch::relu(torch::conv2d(x, p[j + 2], p[j + 3]));
    towers.push_back(torch::conv2d(x, p[j + 4], p[j + 5]));  // [1 × width × N × N]
  }
  const torch::Tensor x = torch::cat(towers, 1);
  return x.reshape({x.size(1), -1}).t();  // [N·N × out]
}

void save_model(const std::string& path, const RewardModel& model, const nlohmann::json& metadata,
                const NamedTensors& extra) {
  nlohmann::json meta = metadata;
  meta["model"] = model.describe();
  NamedTensors params;
  const auto names = model.parameter_names();
  for (std::size_t i = 0; i < names.size(); ++i) params.emplace_back(names[i], model.parameters()[i]);
  save_model_file(path, meta, params, extra);
}

LoadedModel load_model(const std::string& path) {
  ModelFile file = load_model_file(path, "reward");
  const ModelSpec spec = model_spec_from_metadata(file.metadata, path);
  try {
    std::vector<torch::Tensor> params;
    for (const ParamShape& p : shapes_of(spec))
      params.push_back(read_tensor(file.archive, "param." + p.name, path).to(torch::kFloat64).set_requires_grad(true));
    return LoadedModel{RewardModel(spec, std::move(params)), file.metadata, std::move(file.extra)};
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(path, e.field(), "does not match the architecture recorded in the metadata");
  }
}

}  // namespace intent::irl::mandril
