#include "intent/worlds/objectworld.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/rng.hpp"
#include "intent/worlds/reference_grid.hpp"

namespace intent::worlds {

void ObjectWorldConfig::validate() const {
  require_in_range(size, 4, 256, "size");
  require_in_range(objects, 2, static_cast<long long>(size) * size, "objects");
  require_number_in_range(intended, 0.0, 1.0, "intended");
  require_at_least(horizon, 0, "horizon");
  require_number_in_range(discount, 0.0, 1.0, "discount");
}

TabularMdp objectworld(const ObjectWorldConfig& config) {
  config.validate();
  const int n = config.size;
  const int S = n * n;
  TabularMdp mdp;
  mdp.n_states = S;
  mdp.n_actions = 5;
  mdp.horizon = config.horizon > 0 ? config.horizon : 2 * n;
  mdp.discount = config.discount;
  mdp.grid_rows = n;
  mdp.grid_cols = n;
  mdp.action_names = {"stay", "up", "down", "left", "right"};
  mdp.transitions = five_action_grid_transitions(n, config.intended);
  mdp.start = Eigen::VectorXd::Constant(S, 1.0 / S);

  std::vector<int> cells(S);
  std::iota(cells.begin(), cells.end(), 0);
  Rng rng(config.seed);
  rng.draw_front(cells, config.objects);
  mdp.features = Eigen::MatrixXd::Constant(S, 2, std::numeric_limits<double>::infinity());
  for (int k = 0; k < config.objects; ++k) {
    const int colour = k % 2, object = cells[k];
    for (int s = 0; s < S; ++s) {
      const double d = std::hypot(s / n - object / n, s % n - object % n);
      mdp.features(s, colour) = std::min(mdp.features(s, colour), d);
    }
  }
  mdp.feature_names = {"distance to colour 0", "distance to colour 1"};
  mdp.reward.resize(S);
  for (int s = 0; s < S; ++s) {
    const bool near0 = mdp.features(s, 0) <= 3.0, near1 = mdp.features(s, 1) <= 2.0;
    mdp.reward[s] = near0 && near1 ? 1.0 : near0 ? -1.0 : 0.0;
  }
  return mdp;
}

}  // namespace intent::worlds
