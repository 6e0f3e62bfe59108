#pragma once
// The reference gridworld of the solver benchmark (DESIGN §9).

#include <cstdint>

#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

/// N×N cells, 5 actions (stay, up, down, left, right); the intended move happens
/// with probability 0.9, otherwise one of the other four uniformly; moves off
/// the grid stay put. Start uniform over the left column, reward N(0, 1) per
/// state from `seed` (in mdp.reward), discount 1. Throws intent::Error for n < 2.
TabularMdp reference_gridworld(int n, int horizon = 64, std::uint64_t seed = 0);

/// The transitions of an N×N grid with 5 actions (stay, up, down, left,
/// right): the intended move with probability `intended`, otherwise one of the
/// other four uniformly; moves off the grid stay put. Rows a·N² + s.
SparseRows five_action_grid_transitions(int n, double intended);

}  // namespace intent::worlds
