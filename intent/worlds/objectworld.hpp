#pragma once
// ObjectWorld (Levine, Popović and Koltun 2011): the standard benchmark for
// rewards that are nonlinear in the features. Objects of two colours lie on a
// grid; each cell's features are its distances to the nearest object of each
// colour, and the true reward is +1 within distance 3 of colour 0 and 2 of
// colour 1, −1 within 3 of colour 0 alone, and 0 elsewhere — a conjunction of
// thresholds that no linear function of the distances represents.

#include <cstdint>

#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

struct ObjectWorldConfig {
  int size = 16;          ///< N: N × N cells, N in [4, 256]
  int objects = 12;       ///< objects placed on distinct cells, in [2, N²]; colours alternate 0, 1, 0, ...
  double intended = 0.7;  ///< probability of the intended move (5 actions, see five_action_grid_transitions)
  int horizon = 0;        ///< T; 0: 2N
  double discount = 0.99;
  std::uint64_t seed = 0;  ///< object cells

  /// Throws intent::Error naming the first field out of range: size outside [4, 256], objects outside
  /// [2, size²], intended outside [0, 1], horizon < 0, discount outside [0, 1].
  void validate() const;
};

/// The MDP with its true reward (mdp.reward), features [S × 2] named
/// "distance to colour 0" and "distance to colour 1" (Euclidean, in cells),
/// and a start distribution uniform over all cells. Deterministic in the
/// config. Throws intent::Error for a size or object count out of range.
TabularMdp objectworld(const ObjectWorldConfig& config);

}  // namespace intent::worlds
