// RewardPrior: a meta-trained reward model a user adapts to demonstrations of a new task
// (gradient steps, MAP, a Laplace posterior), and its model file.
#include "intent/irl/mandril/mandril.hpp"

#include <algorithm>
#include <optional>

#include <torch/torch.h>
#include <Eigen/QR>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/test_steps.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/linear_map.hpp"
#include "intent/irl/mandril/adaptation.hpp"
#include "intent/irl/mandril/maxent_bridge.hpp"
#include "intent/irl/mandril/prior_block.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::irl::mandril {

using torch::Tensor;
using torch::optim::Adam;

void Adaptation::validate() const {
  require_at_least(steps, -1, "steps");
  require_finite_at_least(lr, 0.0, "lr");
  if (adam && !(lr > 0)) throw Error("", "lr", "Adam adaptation needs a step size > 0");
  require_finite_at_least(proximal, 0.0, "proximal");
}

struct RewardPrior::Impl {
  RewardModel model;
  std::vector<Tensor> alphas;  // a tensor whose step sizes are all 0 is not adapted
  nlohmann::json metadata;
  int inner_steps = 1;
  InnerLoss inner_loss = InnerLoss::Mean;
  std::string source;  // the model file, for errors
  Tensor covariance;   // the head's Laplace posterior [P × P], undefined when none
  // Per tensor of the block, a learned Gaussian prior's precision (of the
  // K-demonstration loss; shaped as the tensor), all undefined when none.
  std::vector<Tensor> precisions;
};

namespace {

// Throws intent::Error naming the model's file when `mdp` is not what the
// model reads: it reads pictures or object types (not an MDP's features), or
// another number of features per state.
void check_mdp_observable(const ModelSpec& spec, const worlds::TabularMdp& mdp, const std::string& source) {
  if (reads_pixels(spec.architecture))
    throw Error(source, "metadata.model.architecture",
                "a " + to_string(spec.architecture) +
                    " prior reads worlds' pictures, not an MDP's features: meta-train an mlp, linear or typed prior "
                    "on MDPs");
  if (spec.architecture == Architecture::Typed && typed_terrain_columns(mdp.feature_names, "mdp") != spec.n_terrain)
    throw Error(source, "metadata.model.n_terrain",
                "the typed prior reads " + std::to_string(spec.n_terrain) +
                    " terrain columns and then object-type columns (\"object:...\"); this MDP's features do not "
                    "have that layout");
  if (mdp.features.cols() != spec.n_features)
    throw Error(source, "metadata.model.n_features",
                "the prior reads " + std::to_string(spec.n_features) + " features per state; this MDP has " +
                    std::to_string(mdp.features.cols()));
}

// Throws intent::Error naming the model's file when `scene` is not what the
// model reads: per-cell features of another width, or no sprite picture of
// the size a pixel model was trained on.
void check_observable(const ModelSpec& spec, const worlds::GridScene& scene, const std::string& source) {
  const std::string field = "metadata.model.architecture";
  if (reads_pixels(spec.architecture)) {
    if (scene.family != "sprite")
      throw Error(source, field,
                  "a pixel reward prior (" + to_string(spec.architecture) +
                      ") reads the pictures of sprite worlds; this world is of family '" + scene.family +
                      "' (meta-train a prior on that family)");
    if (reads_any_grid_size(spec.architecture) ? spec.cell_px != 10 : spec.grid * spec.cell_px != scene.size * 10)
      throw Error(source, "metadata.model.grid",
                  "the prior reads " + std::to_string(spec.grid) + "x" + std::to_string(spec.grid) +
                      " worlds; this one is " + std::to_string(scene.size) + "x" + std::to_string(scene.size));
    return;
  }
  const int features = scene.n_terrain_types() + scene.n_object_types;
  if (spec.architecture == Architecture::Typed && spec.n_terrain != scene.n_terrain_types())
    throw Error(source, "metadata.model.n_terrain",
                "the prior reads " + std::to_string(spec.n_terrain) + " terrain types; this world has " +
                    std::to_string(scene.n_terrain_types()));
  if (features != spec.n_features)
    throw Error(source, "metadata.model.n_features",
                "the prior reads " + std::to_string(spec.n_features) + " features per cell; this world has " +
                    std::to_string(features));
}

// [P] the direction of the block along which the reward of every scene moves
// by the same constant (J·v = 1): MaxEnt cannot see it, so it has no place in
// the posterior. typed: every terrain weight (each cell's terrain weights sum to 1);
// the others: the last bias.
Eigen::VectorXd shift_direction(const RewardModel& model) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(head_size(model));
  const Architecture a = model.spec().architecture;
  if (is_typed(a))  // terrain one-hot or probabilities: they sum to 1
    v.head(model.spec().n_terrain).setOnes();
  else
    v[v.size() - 1] = 1.0;
  return v;
}

// [P × (P − 1)] an orthonormal basis of the block's directions orthogonal to `shift`.
Eigen::MatrixXd complement_basis(const Eigen::VectorXd& shift) {
  const Eigen::Index P = shift.size();
  Eigen::MatrixXd a(P, P);
  a.col(0) = shift.normalized();
  a.rightCols(P - 1) = Eigen::MatrixXd::Identity(P, P).leftCols(P - 1);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return (qr.householderQ() * Eigen::MatrixXd::Identity(P, P)).rightCols(P - 1);
}

}  // namespace

RewardPrior RewardPrior::with_posterior(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                        double prior_precision) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, "demos");
  const Observation obs = observe(scene);  // rendered once, for the reward and the Jacobian
  Eigen::VectorXd at;                      // the reward at this model's parameters
  {
    torch::NoGradGuard no_grad;
    at = to_eigen(impl_->model.forward(obs));
  }
  // The posterior of the directions the demonstrations can inform: a prior
  // variance along the shift would add the same σ to every cell.
  const Eigen::MatrixXd q = complement_basis(shift_direction(impl_->model));
  const Eigen::MatrixXd jq = head_jacobian(impl_->model, obs) * q;
  if (!(prior_precision >= 0 && std::isfinite(prior_precision)))
    throw Error("", "prior_precision", "expected a number >= 0 (0: the implicit prior of the gradient steps)");
  const Eigen::MatrixXd sigma =
      q *
      (prior_precision > 0
           ? laplace_covariance(mdp, stats, at, jq, prior_precision)
           : laplace_covariance(mdp, stats, at, jq,
                                Eigen::MatrixXd(q.transpose() * block_precision(stats.count, 0).asDiagonal() * q))) *
      q.transpose();
  Impl impl = *impl_;
  impl.covariance = torch::from_blob(const_cast<double*>(sigma.data()), {sigma.rows(), sigma.cols()},
                                     torch::kFloat64)
                        .clone();  // symmetric: column-major data is its own row-major transpose
  impl.metadata["posterior"] = {{"block", "head"},
                                {"without", "the constant shift"},
                                {"parameters", sigma.rows()},
                                {"prior_precision", prior_precision},
                                {"demonstrations", demos.trajectories.size()}};
  return RewardPrior(std::make_shared<const Impl>(std::move(impl)));
}

Eigen::VectorXd RewardPrior::implicit_precision(int demonstrations, int steps) const {
  const double scale = inner_scale(impl_->inner_loss, std::max(1, demonstrations));
  Eigen::VectorXd precision(head_size(impl_->model));
  Eigen::Index e = 0;
  for (std::size_t j : posterior_block(impl_->model)) {
    const Tensor& param = impl_->model.parameters()[j];
    const Eigen::VectorXd alpha = to_eigen(impl_->alphas[j].expand_as(param));
    for (Eigen::Index i = 0; i < alpha.size(); ++i, ++e)
      precision[e] = alpha[i] > 0 ? 1.0 / (steps * alpha[i] * scale) : 1e12;  // never adapted: fixed
  }
  return precision;
}

Eigen::VectorXd RewardPrior::block_precision(int demonstrations, int implicit_steps) const {
  if (has_learned_precision() && implicit_steps == 0) return flattened(impl_->precisions);
  const int k = std::max(1, demonstrations);
  return k * implicit_precision(k, implicit_steps > 0 ? implicit_steps : impl_->inner_steps);
}

bool RewardPrior::has_learned_precision() const { return !impl_->precisions.empty(); }

bool RewardPrior::has_posterior() const { return impl_->covariance.defined(); }

Eigen::VectorXd RewardPrior::reward_sd(const worlds::GridScene& scene) const {
  if (!has_posterior())
    throw Error(impl_->source, "posterior",
                "the model holds no posterior; adapt it with a posterior (uncertainty) to compute one");
  check_observable(impl_->model.spec(), scene, impl_->source);
  const Tensor c = impl_->covariance.contiguous();
  const Eigen::Map<const Eigen::MatrixXd> sigma(c.data_ptr<double>(), c.size(0), c.size(1));
  return irl::reward_sd(head_jacobian(impl_->model, observe(scene)), sigma);
}

RewardPrior RewardPrior::load(const std::string& path) {
  LoadedModel loaded = load_model(path);
  const std::size_t n = loaded.model.parameters().size();
  std::vector<Tensor> alphas(n);
  for (std::size_t j = 0; j < n; ++j)
    for (auto& [name, t] : loaded.extra)
      if (name == "alpha." + std::to_string(j)) alphas[j] = t.to(torch::kFloat64);
  for (std::size_t j = 0; j < n; ++j)
    if (!alphas[j].defined() || (alphas[j].numel() != 1 && alphas[j].sizes() != loaded.model.parameters()[j].sizes()))
      throw Error(path, "extra.alpha." + std::to_string(j),
                  "the model's inner step sizes are missing or of the wrong shape");
  const JsonField metadata(loaded.metadata, path, "metadata");
  int inner_steps = 1;
  InnerLoss inner_loss = InnerLoss::Mean;
  if (metadata.has("training")) {
    const JsonField training = metadata.at("training");
    if (training.has("inner_steps")) inner_steps = static_cast<int>(training.at("inner_steps").integer(0, 100));
    for (const char* key : {"test_steps", "adaptation_steps"})  // the second: priors written before the one rule
      if (metadata.has(key)) {
        inner_steps = static_cast<int>(metadata.at(key).integer(0, 1000));
        break;
      }
    if (training.has("inner_loss")) {
      try {
        inner_loss = parse_inner_loss(training.at("inner_loss").string());
      } catch (const Error& e) {
        throw Error(path, "metadata.training.inner_loss", e.message());
      }
    }
  }
  Tensor covariance;
  for (auto& [name, t] : loaded.extra)
    if (name == "posterior.covariance") covariance = t.to(torch::kFloat64);
  const std::int64_t head = head_size(loaded.model);
  if (covariance.defined() && covariance.sizes() != torch::IntArrayRef{head, head})
    throw Error(
        path, "extra.posterior.covariance",
        "expected a " + std::to_string(head) + " x " + std::to_string(head) + " covariance over the model's head");
  std::vector<Tensor> precisions;
  const std::vector<std::size_t> block = posterior_block(loaded.model);
  for (std::size_t j : block)
    for (auto& [name, t] : loaded.extra)
      if (name == "prior.precision." + std::to_string(j)) precisions.push_back(t.to(torch::kFloat64));
  if (!precisions.empty()) {
    if (precisions.size() != block.size())
      throw Error(path, "extra.prior.precision", "expected a learned precision for every tensor of the block or none");
    for (std::size_t i = 0; i < block.size(); ++i)
      if (precisions[i].sizes() != loaded.model.parameters()[block[i]].sizes() ||
          !(torch::isfinite(precisions[i]).all().item<bool>() && (precisions[i] > 0).all().item<bool>()))
        throw Error(path, "extra.prior.precision." + std::to_string(block[i]),
                    "expected finite precisions > 0 shaped as the parameter tensor");
  }
  return RewardPrior(std::make_shared<const Impl>(
      Impl{loaded.model, alphas, loaded.metadata, inner_steps, inner_loss, path, covariance, precisions}));
}

RewardPrior RewardPrior::random(const std::string& architecture, const worlds::GridScene& scene, std::uint64_t seed,
                                double inner_lr, int hidden) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = scene.n_terrain_types() + scene.n_object_types;
  spec.n_terrain = scene.n_terrain_types();
  spec.grid = scene.size;
  spec.hidden = hidden;
  return random_of(spec, scene.family, seed, inner_lr);
}

RewardPrior RewardPrior::random(const std::string& architecture, const worlds::TabularMdp& mdp, std::uint64_t seed,
                                double inner_lr, int hidden) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = static_cast<int>(mdp.features.cols());
  spec.hidden = hidden;
  if (reads_pixels(spec.architecture))
    throw Error("", "architecture", "an MDP's states have features, not pictures: use mlp, linear or typed");
  if (spec.architecture == Architecture::Typed) {
    spec.n_terrain = typed_terrain_columns(mdp.feature_names, "mdp");
    if (spec.n_terrain < 0)
      throw Error("", "architecture",
                  "a typed reward reads object-type columns, named \"object:...\"; this MDP has none");
  }
  return random_of(spec, "mdp", seed, inner_lr);
}

RewardPrior RewardPrior::random_of(const ModelSpec& spec, const std::string& family, std::uint64_t seed,
                                   double inner_lr) {
  RewardModel model(spec, seed);
  std::vector<Tensor> alphas(model.parameters().size(), torch::full({}, inner_lr, torch::kFloat64));
  nlohmann::json meta{{"kind", "random"}, {"family", family}, {"model", model.describe()}};
  return RewardPrior(
      std::make_shared<const Impl>(Impl{model,
                                        alphas,
                                        meta,
                                        1,
                                        InnerLoss::Mean,
                                        "a randomly initialised " + to_string(spec.architecture) + " model",
                                        {},
                                        {}}));
}

RewardPrior RewardPrior::map_adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                     int implicit_steps) const {
  const RewardModel& model = impl_->model;
  const Architecture a = model.spec().architecture;
  if (!is_typed(a))
    throw Error(
        impl_->source, "metadata.model.architecture",
        "MAP adaptation needs a reward linear in the tensors it adapts (typed, typed-pixels), not " + to_string(a));
  if (implicit_steps < 0) throw Error("", "implicit_steps", "expected an integer >= 0 (0: the prior's own)");
  check_observable(model.spec(), scene, impl_->source);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, "demos");
  const Eigen::MatrixXd features = head_jacobian(model, observe(scene));  // r = J·φ over the block, exactly
  MaxEntObjective objective(mdp, {stats});
  const LinearMapResult map =
      linear_map(objective, features, block_values(model), block_precision(stats.count, implicit_steps));
  std::vector<Tensor> params;
  for (const Tensor& p : model.parameters()) params.push_back(p.detach().clone());
  Eigen::Index k = 0;
  for (std::size_t j : posterior_block(model)) {
    auto flat = params[j].view(-1);
    for (std::int64_t e = 0; e < flat.numel(); ++e, ++k) flat[e] = map.weights[k];
  }
  for (Tensor& p : params) p.set_requires_grad(true);
  Impl impl = *impl_;
  impl.model = RewardModel(model.spec(), params);
  impl.metadata["kind"] = "adapted";
  impl.metadata["adaptation"] = {{"method", "map"},
                                 {"prior", implicit_steps == 0 && has_learned_precision() ? "learned" : "implicit"},
                                 {"implicit_steps", implicit_steps},
                                 {"demonstrations", demos.trajectories.size()},
                                 {"newton_iterations", map.iterations},
                                 {"gradient_norm", map.gradient_norm},
                                 {"converged", map.converged}};
  impl.covariance = Tensor();  // a posterior is of the model it was computed at
  return RewardPrior(std::make_shared<const Impl>(std::move(impl)));
}

Eigen::VectorXd RewardPrior::reward(const worlds::TabularMdp& mdp) const {
  check_mdp_observable(impl_->model.spec(), mdp, impl_->source);
  torch::NoGradGuard no_grad;  // as reward(scene)
  return to_eigen(impl_->model.forward(observe(mdp)));
}

Eigen::VectorXd RewardPrior::reward(const worlds::GridScene& scene) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  torch::NoGradGuard no_grad;  // non-finite values (a diverged adaptation) are returned as they are
  const Tensor r = impl_->model.forward(observe(scene));
  if (r.numel() != scene.cells())
    throw Error("", "model",
                "the model gives " + std::to_string(r.numel()) + " rewards, the scene has " +
                    std::to_string(scene.cells()) + " cells");
  return to_eigen(r);
}

RewardPrior RewardPrior::adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                 const Adaptation& adaptation) const {
  const int steps = adaptation.steps >= 0 ? adaptation.steps : impl_->inner_steps;
  return adaptation_path(scene, demos, adaptation, {steps}).front();
}

RewardPrior RewardPrior::adapted(const worlds::TabularMdp& mdp, const worlds::Demonstrations& demos,
                                 const Adaptation& adaptation) const {
  const int steps = adaptation.steps >= 0 ? adaptation.steps : impl_->inner_steps;
  return adaptation_path(mdp, demos, adaptation, {steps}).front();
}

std::vector<RewardPrior> RewardPrior::adaptation_path(const worlds::GridScene& scene,
                                                      const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                                      const std::vector<int>& at_steps) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  return path_in(worlds::grid_mdp(scene), observe(scene), demos, adaptation, at_steps);
}

std::vector<RewardPrior> RewardPrior::adaptation_path(const worlds::TabularMdp& mdp,
                                                      const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                                      const std::vector<int>& at_steps) const {
  check_mdp_observable(impl_->model.spec(), mdp, impl_->source);
  return path_in(mdp, observe(mdp), demos, adaptation, at_steps);
}

std::vector<RewardPrior> RewardPrior::path_in(const worlds::TabularMdp& mdp, const Observation& obs,
                                              const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                              const std::vector<int>& at_steps) const {
  if (at_steps.empty()) throw Error("", "at_steps", "expected at least one step count");
  for (std::size_t n = 0; n < at_steps.size(); ++n)
    if (at_steps[n] < 0 || (n > 0 && at_steps[n] < at_steps[n - 1]) ||
        (adaptation.steps >= 0 && at_steps[n] > adaptation.steps))
      throw Error("", "at_steps", "expected ascending step counts >= 0 (and within the adaptation's steps)");
  adaptation.validate();
  std::vector<MaxEntSlot> slots;
  slots.emplace_back(mdp, 1);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, "demos");
  slots[0].set_demos({stats});
  const double scale = inner_scale(impl_->inner_loss, stats.count);

  const std::vector<Tensor>& theta = impl_->model.parameters();
  std::vector<Tensor> alphas;  // the prior's own: undefined for the tensors it does not adapt
  for (const Tensor& a : impl_->alphas)
    alphas.push_back(adaptation.lr > 0             ? torch::full({}, adaptation.lr, torch::kFloat64)
                     : (a != 0).any().item<bool>() ? a
                                                   : Tensor());
  std::vector<Tensor> phi;
  for (const Tensor& t : theta) phi.push_back(t.detach().clone().set_requires_grad(true));
  std::optional<Adam> adam;
  if (adaptation.adam) adam.emplace(phi, torch::optim::AdamOptions(adaptation.lr));

  auto snapshot = [&](int done) {
    std::vector<Tensor> params;
    for (const Tensor& p : phi) params.push_back(p.detach().clone().set_requires_grad(true));
    nlohmann::json meta = impl_->metadata;
    meta["kind"] = "adapted";
    meta["adaptation"] = {{"steps", done},
                          {"demonstrations", demos.trajectories.size()},
                          {"lr", adaptation.lr},
                          {"optimizer", adaptation.adam ? "adam" : "gradient"},
                          {"proximal", adaptation.proximal}};
    Impl impl = *impl_;
    impl.model = RewardModel(impl_->model.spec(), params);
    impl.metadata = meta;
    impl.covariance = Tensor();  // a posterior is of the model it was computed at
    return RewardPrior(std::make_shared<const Impl>(std::move(impl)));
  };
  std::vector<RewardPrior> path;
  std::size_t next = 0;
  bool diverged = false;
  for (int done = 0; next < at_steps.size(); ++done) {
    while (next < at_steps.size() && at_steps[next] == done) path.push_back(snapshot(done)), ++next;
    if (next == at_steps.size()) break;
    // A diverged model (non-finite parameters or rewards) is kept as it is.
    for (const Tensor& p : phi) diverged = diverged || !torch::isfinite(p).all().item<bool>();
    if (diverged) continue;
    const Tensor rewards = impl_->model.forward(phi, obs);
    diverged = !torch::isfinite(rewards).all().item<bool>();
    if (diverged) continue;
    Tensor loss = maxent_loss(rewards.unsqueeze(0), slots[0]).sum() * scale;
    if (adaptation.proximal > 0)
      for (std::size_t j = 0; j < phi.size(); ++j)
        loss = loss + 0.5 * adaptation.proximal * (phi[j] - theta[j].detach()).pow(2).sum();
    if (adam) {
      adam->zero_grad();
      loss.backward();
      adam->step();
      continue;
    }
    adaptation_step(phi, alphas, loss, StepGraph::Detached);
  }
  return path;
}

void RewardPrior::save(const std::string& path, const nlohmann::json& info) const {
  nlohmann::json meta = impl_->metadata;
  if (!info.is_null()) meta.update(info);
  std::vector<std::pair<std::string, Tensor>> extra;
  for (std::size_t j = 0; j < impl_->alphas.size(); ++j)
    extra.emplace_back("alpha." + std::to_string(j), impl_->alphas[j]);
  if (impl_->covariance.defined()) extra.emplace_back("posterior.covariance", impl_->covariance);
  const std::vector<std::size_t> block = posterior_block(impl_->model);
  for (std::size_t i = 0; i < impl_->precisions.size(); ++i)
    extra.emplace_back("prior.precision." + std::to_string(block[i]), impl_->precisions[i]);
  save_model(path, impl_->model, meta, extra);
}

const nlohmann::json& RewardPrior::metadata() const { return impl_->metadata; }
int RewardPrior::inner_steps() const { return impl_->inner_steps; }

}  // namespace intent::irl::mandril
