#include "intent/goals/goal_net.hpp"

#include <cmath>

#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/goals/anchored_head.hpp"
#include "intent/goals/cell_head.hpp"

namespace intent::goals {
namespace {

struct ParamShape {
  std::string name;
  std::vector<std::int64_t> shape;
  std::int64_t fan_in;  // 0: a constant `fill` (layer-norm scale 1, shift 0; the cells head)
  double fill = 0.0;
  cells::HeadRole role = cells::HeadRole::MetaTrained;  // see GoalNet::meta_trained
};

// Convolution + layer-norm tensors of trunk layer `layer`.
void add_conv(std::vector<ParamShape>& p, int layer, std::int64_t cin, std::int64_t cout) {
  const std::string k = "conv" + std::to_string(layer + 1);
  p.push_back({k + ".w", {cout, cin, 3, 3}, cin * 9});
  p.push_back({k + ".b", {cout}, cin * 9});
  p.push_back({k + ".ln_scale", {cout}, 0, 1.0});
  p.push_back({k + ".ln_shift", {cout}, 0, 0.0});
}

// The cells trunk: strides 2, 2, 1, 1 (the last dilated 2, for context around a 10-px object).
constexpr int kCellLayers = 4;
constexpr int kCellStride[kCellLayers] = {2, 2, 1, 1}, kCellDilation[kCellLayers] = {1, 1, 1, 2};
constexpr std::ptrdiff_t kCellHeadBegin = 4 * kCellLayers + 2;  // after the trunk and the read-out

std::vector<ParamShape> shapes_of(const GoalNetSpec& s) {
  const std::int64_t C = s.channels, H = s.hidden, in = s.coords ? 5 : 3;
  std::vector<ParamShape> p;
  if (s.architecture == GoalArchitecture::Cells) {
    for (int layer = 0; layer < kCellLayers; ++layer) add_conv(p, layer, layer == 0 ? in : C, C);
    p.push_back({"readout.w", {cells::kReadout, C, 1, 1}, C});
    p.push_back({"readout.b", {cells::kReadout}, C});
    for (const cells::HeadTensor& h : cells::head_tensors(s.head)) p.push_back({h.name, h.shape, 0, h.initial, h.role});
    return p;
  }
  for (int layer = 0; layer < 3; ++layer) add_conv(p, layer, layer == 0 ? in : C, C);
  const std::int64_t read = (s.pooled ? 3 : 2) * C;  // keypoints, and each channel's mean when pooled
  p.push_back({"fc1.w", {H, read}, read});
  p.push_back({"fc1.b", {H}, read});
  p.push_back({"fc2.w", {H, H}, H});
  p.push_back({"fc2.b", {H}, H});
  p.push_back({"out.w", {2, H}, H});
  p.push_back({"out.b", {2}, H});
  return p;
}

// Conv, layer norm over C×H×W with a per-channel scale and shift, ReLU; tensors p[k..k+3].
torch::Tensor conv_block(const torch::Tensor& x, const std::vector<torch::Tensor>& p, std::size_t k, int stride,
                         int dilation) {
  torch::Tensor y = torch::conv2d(x, p[k], p[k + 1], stride, dilation, dilation);
  const torch::Tensor mean = y.mean({1, 2, 3}, true);
  const torch::Tensor var = (y - mean).pow(2).mean({1, 2, 3}, true);
  y = (y - mean) * torch::rsqrt(var + 1e-5) * p[k + 2].view({1, -1, 1, 1}) + p[k + 3].view({1, -1, 1, 1});
  return torch::relu(y);
}

}  // namespace

GoalNet::GoalNet(const GoalNetSpec& spec, std::uint64_t seed) : spec_(spec) {
  check_goal_net_spec(spec);
  torch::NoGradGuard no_grad;
  auto generator = at::detail::createCPUGenerator(seed);
  for (const ParamShape& p : shapes_of(spec)) {
    torch::Tensor t = torch::empty(p.shape, torch::kFloat32);
    if (p.fan_in == 0) {
      t.fill_(p.fill);
    } else {
      const double bound = 1.0 / std::sqrt(static_cast<double>(p.fan_in));
      t.uniform_(-bound, bound, generator);
    }
    params_.push_back(t.requires_grad_(true));
  }
}

GoalNet::GoalNet(const GoalNetSpec& spec, std::vector<torch::Tensor> params) : spec_(spec), params_(std::move(params)) {
  check_goal_net_spec(spec);
  const std::vector<ParamShape> shapes = shapes_of(spec);
  if (shapes.size() != params_.size())
    throw Error("", "parameters",
                "expected " + std::to_string(shapes.size()) + " tensors, got " + std::to_string(params_.size()));
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (params_[i].sizes().vec() != shapes[i].shape || params_[i].scalar_type() != params_[0].scalar_type())
      throw Error("", shapes[i].name, "parameter shape or type does not match the architecture");
}

std::vector<std::string> GoalNet::parameter_names(const GoalNetSpec& spec) {
  std::vector<std::string> names;
  for (const ParamShape& p : shapes_of(spec)) names.push_back(p.name);
  return names;
}

std::size_t GoalNet::head_begin() const { return spec_.architecture == GoalArchitecture::Cells ? kCellHeadBegin : 12; }

bool GoalNet::meta_trained(std::size_t j) const { return role(j) == cells::HeadRole::MetaTrained; }

cells::HeadRole GoalNet::role(std::size_t j) const { return shapes_of(spec_)[j].role; }

bool GoalNet::per_step_sizes() const {
  return spec_.architecture == GoalArchitecture::Cells && spec_.head == CellHead::Anchored;
}

double GoalNet::initial_step_scale(std::size_t j) const {
  if (spec_.architecture != GoalArchitecture::Cells) return 1.0;
  if (j < static_cast<std::size_t>(kCellHeadBegin)) return 0.0;
  return cells::head_tensors(spec_.head)[j - static_cast<std::size_t>(kCellHeadBegin)].step_scale;
}

std::int64_t GoalNet::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : params_) n += p.numel();
  return n;
}

nlohmann::json GoalNet::describe() const {
  nlohmann::json j{{"kind", "goal"},
                   {"architecture", to_string(spec_.architecture)},
                   {"image_px", spec_.image_px},
                   {"channels", spec_.channels},
                   {"hidden", spec_.hidden},
                   {"coords", spec_.coords},
                   {"parameters", parameter_count()}};
  if (spec_.head != CellHead::Pooled) j["head"] = to_string(spec_.head);  // absent: pooled (older files)
  if (spec_.pooled) j["pooled"] = true;                                   // absent: keypoints alone
  nlohmann::json tensors = nlohmann::json::array();
  for (const ParamShape& p : shapes_of(spec_)) tensors.push_back({{"name", p.name}, {"shape", p.shape}});
  j["tensors"] = tensors;
  return j;
}

namespace {

torch::Tensor input_of(const GoalNetSpec& spec, const torch::Tensor& images) {
  if (images.dim() != 4 || images.size(1) != 3 || images.size(2) != spec.image_px || images.size(3) != spec.image_px)
    throw Error("", "images",
                "expected a batch N x 3 x " + std::to_string(spec.image_px) + " x " + std::to_string(spec.image_px));
  torch::Tensor x = images - 0.5;  // centred pixels
  if (spec.coords) {
    const std::int64_t n = x.size(0), px = spec.image_px;
    const torch::Tensor r = torch::linspace(-1, 1, px, x.options());
    x = torch::cat({x, r.view({1, 1, 1, px}).expand({n, 1, px, px}), r.view({1, 1, px, 1}).expand({n, 1, px, px})}, 1);
  }
  return x;
}

}  // namespace

namespace {

// The convnet's last convolution's maps, [N × C × H × W].
torch::Tensor convnet_maps(const GoalNetSpec& spec, const std::vector<torch::Tensor>& p, const torch::Tensor& images) {
  torch::Tensor x = input_of(spec, images);
  for (int layer = 0; layer < 3; ++layer) x = conv_block(x, p, 4 * static_cast<std::size_t>(layer), 2, 1);
  return x;
}

// Spatial soft-argmax of `x`: each channel's expected position under a softmax over its map, [N × 2C].
torch::Tensor keypoints(const torch::Tensor& x) {
  const std::int64_t n = x.size(0), c = x.size(1), h = x.size(2), w = x.size(3);
  const torch::Tensor attention = torch::softmax(x.reshape({n, c, h * w}), 2).reshape({n, c, h, w});
  const torch::Tensor xs = torch::linspace(-1, 1, w, x.options()), ys = torch::linspace(-1, 1, h, x.options());
  const torch::Tensor ex = (attention.sum(2) * xs).sum(2), ey = (attention.sum(3) * ys).sum(2);
  return torch::cat({ex, ey}, 1);
}

}  // namespace

torch::Tensor GoalNet::features(const std::vector<torch::Tensor>& p, const torch::Tensor& images) const {
  if (spec_.architecture == GoalArchitecture::Cells) return cells::pooled_embedding(cells::detect(readout(p, images)));
  const torch::Tensor maps = convnet_maps(spec_, p, images);
  return spec_.pooled ? torch::cat({keypoints(maps), maps.mean({2, 3})}, 1) : keypoints(maps);
}

torch::Tensor GoalNet::descriptor(const std::vector<torch::Tensor>& p, const torch::Tensor& images) const {
  if (spec_.architecture == GoalArchitecture::Cells) {
    const torch::Tensor cells = readout(p, images);  // what every cell is read as: objectness, types, zones
    return torch::cat({cells.mean({2, 3}), cells.amax({2, 3})}, 1);
  }
  const torch::Tensor maps = convnet_maps(spec_, p, images);
  return torch::cat({keypoints(maps), maps.mean({2, 3}), maps.amax({2, 3})}, 1);
}

torch::Tensor GoalNet::readout(const std::vector<torch::Tensor>& p, const torch::Tensor& images) const {
  if (spec_.architecture != GoalArchitecture::Cells) throw Error("", "architecture", "only cells nets have a read-out");
  torch::Tensor x = input_of(spec_, images);
  for (int layer = 0; layer < kCellLayers; ++layer)
    x = conv_block(x, p, 4 * static_cast<std::size_t>(layer), kCellStride[layer], kCellDilation[layer]);
  return torch::conv2d(x, p[kCellHeadBegin - 2], p[kCellHeadBegin - 1]);
}

torch::Tensor GoalNet::trunk(const std::vector<torch::Tensor>& p, const torch::Tensor& images) const {
  return spec_.architecture == GoalArchitecture::Cells ? readout(p, images) : features(p, images);
}

torch::Tensor GoalNet::head(const std::vector<torch::Tensor>& p, const torch::Tensor& trunk_output) const {
  if (spec_.architecture == GoalArchitecture::Cells) {
    const std::vector<torch::Tensor> head(p.begin() + kCellHeadBegin, p.end());
    const cells::Detections d = cells::detect(trunk_output);
    const torch::Tensor logit =
        spec_.head == CellHead::Anchored ? cells::anchored_logit(d, head) : cells::head_logit(d, head);
    return torch::stack({torch::zeros_like(logit), logit}, 1);
  }
  torch::Tensor h = torch::relu(torch::addmm(p[13], trunk_output, p[12].t()));
  h = torch::relu(torch::addmm(p[15], h, p[14].t()));
  return torch::addmm(p[17], h, p[16].t());
}

std::vector<torch::Tensor> adapt_head(const GoalNet& net, const std::vector<torch::Tensor>& theta,
                                      const std::vector<torch::Tensor>& alphas, const torch::Tensor& positives_trunk,
                                      int steps, bool create_graph, torch::Tensor* loss_before) {
  std::vector<torch::Tensor> phi(theta.begin(), theta.end());
  const std::size_t first = net.head_begin();
  const bool anchored = net.per_step_sizes();
  const std::size_t shift = first + cells::kShift;
  // An adapted model adapts again from its prior's logit, not its own threshold.
  if (anchored) phi[shift] = torch::zeros_like(phi[shift]);
  // The tensors that adapt: the whole head, but of the anchored head only its prototypes.
  std::vector<std::size_t> adapted;
  for (std::size_t j = first; j < phi.size(); ++j)
    if (!anchored || net.role(j) == cells::HeadRole::Prototype) adapted.push_back(j);
  const torch::Tensor labels = torch::ones({positives_trunk.size(0)}, torch::kInt64);
  for (int step = 0; step < steps; ++step) {
    const torch::Tensor loss = torch::nn::functional::cross_entropy(net.head(phi, positives_trunk), labels);
    if (step == 0 && loss_before) *loss_before = loss.detach();
    std::vector<torch::Tensor> inputs;
    for (std::size_t j : adapted) inputs.push_back(phi[j]);
    const auto grads = torch::autograd::grad({loss}, inputs, {}, true, create_graph);
    for (std::size_t k = 0; k < adapted.size(); ++k) {
      const std::size_t j = adapted[k];
      const torch::Tensor g = create_graph ? grads[k] : grads[k].detach();
      const torch::Tensor& a = alphas[j];
      phi[j] = phi[j] - (a.dim() == 1 && anchored ? a[std::min<std::int64_t>(step, a.size(0) - 1)] : a) * g;
    }
  }
  if (anchored) {
    const std::vector<torch::Tensor> head(phi.begin() + static_cast<std::ptrdiff_t>(first), phi.end());
    phi[shift] = cells::anchored_shift(cells::detect(positives_trunk), head).reshape({1});
  }
  return phi;
}

std::vector<torch::Tensor> adapt_to_positives(const GoalNet& net, const std::vector<torch::Tensor>& theta,
                                              const std::vector<torch::Tensor>& alphas, const torch::Tensor& positives,
                                              int steps, std::size_t first_adapted, bool create_graph,
                                              torch::Tensor* loss_before) {
  // The trunk stays when only the head adapts: its output is computed once.
  if (first_adapted >= net.head_begin())
    return adapt_head(net, theta, alphas, net.trunk(theta, positives), steps, create_graph, loss_before);
  std::vector<torch::Tensor> phi(theta.begin(), theta.end());
  const torch::Tensor labels = torch::ones({positives.size(0)}, torch::kInt64);
  for (int step = 0; step < steps; ++step) {
    const torch::Tensor loss = torch::nn::functional::cross_entropy(net.forward(phi, positives), labels);
    if (step == 0 && loss_before) *loss_before = loss.detach();
    const std::vector<torch::Tensor> adapted(phi.begin() + static_cast<std::ptrdiff_t>(first_adapted), phi.end());
    const auto grads = torch::autograd::grad({loss}, adapted, {}, true, create_graph);
    for (std::size_t j = first_adapted; j < phi.size(); ++j) {
      const torch::Tensor g = create_graph ? grads[j - first_adapted] : grads[j - first_adapted].detach();
      phi[j] = phi[j] - alphas[j] * g;
    }
  }
  return phi;
}

torch::Tensor picture_statistics(const torch::Tensor& images) {
  const torch::Tensor across =
                          (images.narrow(3, 1, images.size(3) - 1) - images.narrow(3, 0, images.size(3) - 1)).abs(),
                      down = (images.narrow(2, 1, images.size(2) - 1) - images.narrow(2, 0, images.size(2) - 1)).abs();
  return torch::cat({images.mean({2, 3}), images.std({2, 3}), 0.5 * (across.mean({2, 3}) + down.mean({2, 3}))}, 1);
}

std::vector<std::vector<float>> tensor_rows(const torch::Tensor& z) {
  const torch::Tensor c = z.detach().to(torch::kFloat32).contiguous();
  std::vector<std::vector<float>> rows;
  for (std::int64_t i = 0; i < c.size(0); ++i)
    rows.emplace_back(c[i].data_ptr<float>(), c[i].data_ptr<float>() + c.size(1));
  return rows;
}

torch::Tensor image_batch(const std::vector<cv::Mat>& images) {
  if (images.empty()) return torch::empty({0, 3, 0, 0}, torch::kFloat32);
  const int h = images[0].rows, w = images[0].cols;
  torch::Tensor batch = torch::empty({static_cast<std::int64_t>(images.size()), 3, h, w}, torch::kFloat32);
  auto a = batch.accessor<float, 4>();
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& m = images[i];
    if (m.rows != h || m.cols != w || m.type() != CV_8UC3)
      throw Error("", "images", "expected 8-bit BGR images of one size");
    for (int y = 0; y < h; ++y) {
      const cv::Vec3b* row = m.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch) a[i][ch][y][x] = row[x][2 - ch] / 255.0f;  // BGR -> RGB
    }
  }
  return batch;
}

std::vector<std::pair<std::string, torch::Tensor>> named_tensors(const GoalNet& net,
                                                                 const std::vector<torch::Tensor>& tensors) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  const auto names = net.parameter_names();
  for (std::size_t j = 0; j < names.size(); ++j) out.emplace_back(names[j], tensors[j]);
  return out;
}

std::vector<std::pair<std::string, torch::Tensor>> alpha_entries(const GoalNet& net,
                                                                 const std::vector<torch::Tensor>& alphas) {
  auto out = named_tensors(net, alphas);
  for (auto& [name, t] : out) name = "alpha." + name;
  return out;
}

}  // namespace intent::goals
