#include "intent/irl/mlp_reward.hpp"

#include <cmath>
#include <string>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"

namespace intent::irl {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Each column's standard deviation over the states; 1 for a constant column (only centred).
Eigen::RowVectorXd column_scale(const Eigen::MatrixXd& features) {
  const Eigen::RowVectorXd mean = features.colwise().mean();
  Eigen::RowVectorXd scale = Eigen::RowVectorXd::Ones(features.cols());
  for (Eigen::Index f = 0; f < features.cols(); ++f) {
    const double sd = std::sqrt((features.col(f).array() - mean[f]).square().mean());
    if (sd > 1e-12) scale[f] = sd;
  }
  return scale;
}

}  // namespace

MlpReward::MlpReward(const Eigen::MatrixXd& features, std::vector<int> hidden)
    : MlpReward(features, std::move(hidden), features.colwise().mean(), column_scale(features)) {}

MlpReward::MlpReward(const Eigen::MatrixXd& features, std::vector<int> hidden, Eigen::RowVectorXd mean,
                     Eigen::RowVectorXd scale)
    : mean_(std::move(mean)), scale_(std::move(scale)), hidden_(std::move(hidden)) {
  if (features.cols() == 0) throw Error("", "features", "an mlp reward needs per-state features; the MDP has none");
  for (int w : hidden_)
    if (w < 1) throw Error("", "hidden", "expected widths >= 1, got " + std::to_string(w));
  if (mean_.size() != features.cols() || scale_.size() != features.cols() || !(scale_.array() > 0).all())
    throw Error("", "feature_scale",
                "expected a mean and a scale > 0 for each of the " + std::to_string(features.cols()) + " features");
  inputs_ = standardised(features);
  widths_.push_back(static_cast<int>(features.cols()));
  widths_.insert(widths_.end(), hidden_.begin(), hidden_.end());
  widths_.push_back(1);
  for (std::size_t l = 0; l + 1 < widths_.size(); ++l) n_parameters_ += (widths_[l] + 1) * widths_[l + 1];
}

void MlpReward::check(const Eigen::VectorXd& theta) const {
  if (theta.size() != n_parameters_)
    throw Error("", "theta",
                "expected " + std::to_string(n_parameters_) + " mlp parameters, got " + std::to_string(theta.size()));
}

Eigen::VectorXd MlpReward::initial_parameters(std::uint64_t seed) const {
  Rng rng(seed);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(n_parameters_);
  int offset = 0;
  for (std::size_t l = 0; l + 1 < widths_.size(); ++l) {
    const int in = widths_[l], out = widths_[l + 1];
    const double limit = std::sqrt(6.0 / (in + out));
    for (int k = 0; k < in * out; ++k) theta[offset + k] = limit * (2.0 * rng.uniform() - 1.0);
    offset += (in + 1) * out;  // the biases stay 0
  }
  return theta;
}

Eigen::MatrixXd MlpReward::standardised(const Eigen::MatrixXd& features) const {
  if (features.cols() != mean_.size())
    throw Error("", "features",
                "expected " + std::to_string(mean_.size()) + " features per state (those the mlp was built on), got " +
                    std::to_string(features.cols()));
  return (features.rowwise() - mean_).array().rowwise() / scale_.array();
}

std::vector<Eigen::MatrixXd> MlpReward::forward(const Eigen::VectorXd& theta, Eigen::MatrixXd inputs) const {
  check(theta);
  std::vector<Eigen::MatrixXd> h{std::move(inputs)};
  int offset = 0;
  for (std::size_t l = 0; l + 1 < widths_.size(); ++l) {
    const int in = widths_[l], out = widths_[l + 1];
    const Eigen::Map<const RowMajor> W(theta.data() + offset, in, out);
    const Eigen::Map<const Eigen::RowVectorXd> b(theta.data() + offset + in * out, out);
    offset += (in + 1) * out;
    Eigen::MatrixXd z = h.back() * W;
    z.rowwise() += b;
    const bool output = l + 2 == widths_.size();
    h.push_back(output ? z : Eigen::MatrixXd(z.array().tanh()));
  }
  return h;
}

Eigen::VectorXd MlpReward::reward(const Eigen::VectorXd& theta) const { return forward(theta, inputs_).back().col(0); }

Eigen::VectorXd MlpReward::reward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& features) const {
  return forward(theta, standardised(features)).back().col(0);
}

Eigen::VectorXd MlpReward::pullback(const Eigen::VectorXd& theta, const Eigen::VectorXd& g) const {
  if (g.size() != inputs_.rows())
    throw Error("", "gradient",
                "expected a value per state (" + std::to_string(inputs_.rows()) + "), got " + std::to_string(g.size()));
  const std::vector<Eigen::MatrixXd> h = forward(theta, inputs_);
  Eigen::VectorXd out(n_parameters_);
  // Layer offsets, to walk them backwards.
  std::vector<int> offsets{0};
  for (std::size_t l = 0; l + 1 < widths_.size(); ++l)
    offsets.push_back(offsets.back() + (widths_[l] + 1) * widths_[l + 1]);
  Eigen::MatrixXd delta = g;  // ∂loss/∂z of the output layer: [S × 1]
  for (int l = static_cast<int>(widths_.size()) - 2; l >= 0; --l) {
    const int in = widths_[l], o = widths_[l + 1];
    Eigen::Map<RowMajor> dW(out.data() + offsets[l], in, o);
    Eigen::Map<Eigen::RowVectorXd> db(out.data() + offsets[l] + in * o, o);
    dW = h[l].transpose() * delta;
    db = delta.colwise().sum();
    if (l == 0) break;
    const Eigen::Map<const RowMajor> W(theta.data() + offsets[l], in, o);
    delta = (delta * W.transpose()).array() * (1.0 - h[l].array().square());  // through tanh of layer l
  }
  return out;
}

}  // namespace intent::irl
