#pragma once
// Compound goals for the goal protocol's grammar checks (DESIGN §5.1): a
// conjunction the concept posterior's grammar has, near(A, B, ρ) ∧ zone(A, z),
// and relations it has not: A between B and C, A left of B at any distance,
// and two objects of one type near each other. Units and scenes as in
// tabletop.hpp.

#include <string>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {

enum class CompoundKind { NearAndZone, Between, LeftOf, SameTypePair };

struct CompoundGoal {
  CompoundKind kind = CompoundKind::NearAndZone;
  int a = 0, b = 1;     ///< object types: A and its reference B (a same-type pair: b unused)
  int c = -1;           ///< between: the second reference
  double distance = 0;  ///< near-and-zone and same-type pair: ρ, px
  int zone = -1;        ///< near-and-zone: the zone colour A lies in

  /// E.g. "and(near(3,17,17),zone(3,1))", "between(3,17,25)", "left_of(3,17)", "pair(3,17)".
  std::string spec() const;
  /// near-and-zone: both atoms hold; between: A's centre within 3 px of the
  /// segment from B to C, a quarter to three quarters of the way along;
  /// left-of: A's centre at least 4 px left of B's; same-type pair: two
  /// objects of type A within ρ of each other.
  bool holds(const TabletopScene& scene) const;
  /// A conjunction's atoms as concepts; empty for the others (no concept of the grammar states them).
  std::vector<Concept> atoms() const;
};

/// A random goal of `kind`: A a held-out type for test (a training one for
/// train), B (and C) other types of the split; ρ the split's near distance.
CompoundGoal sample_compound_goal(CompoundKind kind, ConceptSplit split, Rng& rng);
/// A scene of 2–4 objects where the goal holds (a same-type pair: A twice, and up to 2 others).
TabletopScene sample_compound_positive(const CompoundGoal& goal, ConceptSplit split, Rng& rng);
/// A scene with the goal's objects where it does not hold. near-and-zone:
/// half where only the near atom holds (a zone of the colour elsewhere),
/// half where only the zone atom holds (B beyond ρ + 4 px); between: A 6–12
/// px off the segment from B to C, or beyond one of its ends; left-of: A
/// right of B; same-type pair: the two As more than ρ + 6 px apart.
TabletopScene sample_compound_hard_negative(const CompoundGoal& goal, ConceptSplit split, Rng& rng);
/// A random scene of the split where the goal does not hold.
TabletopScene sample_compound_random_negative(const CompoundGoal& goal, ConceptSplit split, Rng& rng);

}  // namespace intent::worlds
