#pragma once
// A nonlinear reward on an MDP's per-state features for deep MaxEnt IRL
// (Wulfmeier et al. 2015): r(s) = MLP(standardised φ(s)), tanh hidden layers
// and a linear output, with all weights and biases in one parameter vector θ.
// tanh keeps r smooth in θ, which L-BFGS and the finite-difference tests of
// its pullback rely on.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace intent::irl {

class MlpReward {
 public:
  /// `features` [S × F], F >= 1 (each column is standardised to zero mean and
  /// unit variance over the states; a constant column is only centred);
  /// `hidden`: the width of each hidden layer, each >= 1 (empty: a linear
  /// model on the standardised features). Throws intent::Error (field
  /// `features` or `hidden`) for F == 0 or a width < 1.
  MlpReward(const Eigen::MatrixXd& features, std::vector<int> hidden);
  /// The same network on `features` [S × F] standardised by a given `mean`
  /// and `scale` [F] (those of the states it was trained on, as
  /// feature_mean() and feature_scale() gave them): a trained reward applied
  /// to another world. Throws intent::Error as above, and naming
  /// `feature_scale` for sizes other than F or a scale <= 0.
  MlpReward(const Eigen::MatrixXd& features, std::vector<int> hidden, Eigen::RowVectorXd mean,
            Eigen::RowVectorXd scale);

  /// P: every weight and bias, layer by layer (W_l row-major [n_in × n_out], then b_l).
  int n_parameters() const { return n_parameters_; }
  int n_states() const { return static_cast<int>(inputs_.rows()); }
  const std::vector<int>& hidden() const { return hidden_; }
  /// [F] each: x̂ = (x − mean) / scale, the standardisation of the features it was built on.
  const Eigen::RowVectorXd& feature_mean() const { return mean_; }
  const Eigen::RowVectorXd& feature_scale() const { return scale_; }

  /// θ [P] with Glorot-uniform weights drawn from `seed` and zero biases.
  Eigen::VectorXd initial_parameters(std::uint64_t seed) const;

  /// r(θ) [S]. `theta` must have n_parameters() entries (intent::Error naming `theta` otherwise).
  Eigen::VectorXd reward(const Eigen::VectorXd& theta) const;
  /// The same network on other states' features [S' × F] (another world's),
  /// standardised as the training features were: what carries a learned
  /// reward to a new layout. intent::Error naming `features` for another F.
  Eigen::VectorXd reward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& features) const;

  /// J(θ)ᵀ g [P], with J = ∂r/∂θ [S × P] and `g` [S]: the gradient with
  /// respect to θ of any loss whose gradient with respect to r is g.
  Eigen::VectorXd pullback(const Eigen::VectorXd& theta, const Eigen::VectorXd& g) const;

 private:
  // Activations of every layer at θ: H_0 = inputs, H_l = tanh(H_{l-1} W_l + b_l); the output is last.
  std::vector<Eigen::MatrixXd> forward(const Eigen::VectorXd& theta, Eigen::MatrixXd inputs) const;
  void check(const Eigen::VectorXd& theta) const;
  Eigen::MatrixXd standardised(const Eigen::MatrixXd& features) const;

  Eigen::RowVectorXd mean_, scale_;  ///< per feature: x̂ = (x - mean) / scale
  Eigen::MatrixXd inputs_;           ///< [S × F], standardised
  std::vector<int> hidden_;
  std::vector<int> widths_;  ///< F, hidden..., 1
  int n_parameters_ = 0;
};

}  // namespace intent::irl
