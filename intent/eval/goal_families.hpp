#pragma once
// The goal families of the goal protocol (eval goal --families): the
// generator's four concept families with a type as A (present, zone, near,
// offset); the same with a colour or a shape as A (FAMILY-colour,
// FAMILY-shape: category goals); the conjunction near-and-zone; goals the
// concept posterior's grammar cannot state: between (A between B and C),
// left-of (A left of B at any distance) and pair (two objects of type A
// within ρ of each other); and
// positives from elsewhere, which a goal model should flag: noise (uniform
// noise, no scene at all), blurred and recoloured (a type-level goal's
// scenes, Gaussian-blurred or with their colour channels permuted, as from
// another camera or renderer; the negatives are plain scenes).
// This header does not include LibTorch.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

/// One goal drawn from a family, with the samplers of its scenes.
struct DrawnGoal {
  std::string spec;                    ///< e.g. "zone(yellow,3)", "and(near(0,17,17),zone(0,1))", "between(0,17,25)"
  int cluster = 0;                     ///< what CIs resample: A's descriptor (noise: the goal's index)
  std::vector<worlds::Concept> truth;  ///< the atoms a posterior should name; empty outside the grammar
  /// How a positive scene becomes its picture; null: worlds::render_tabletop. Noise ignores the scene
  /// (positive() then gives an empty one).
  std::function<cv::Mat(const worlds::TabletopScene&, Rng&)> picture;
  std::function<bool(const worlds::TabletopScene&)> holds;
  std::function<worlds::TabletopScene(Rng&)> positive, hard_negative, random_negative;
};

/// Throws intent::Error naming "families" for a name that is none of the above.
void check_goal_family(const std::string& family);
/// The stream of `family`'s goals: the concept family's number for the four
/// type-level families (as before there were others), numbers of their own
/// for the rest.
std::uint64_t goal_family_stream(const std::string& family);
/// Goal `index` of `family` for `split`, its choices drawn from `rng`.
DrawnGoal draw_goal(const std::string& family, worlds::ConceptSplit split, int index, Rng& rng);

}  // namespace intent::eval
