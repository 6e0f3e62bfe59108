#pragma once
// Compound goals for the goal protocol's grammar checks (DESIGN §5.1): a
// conjunction the concept posterior's grammar has, near(A, B, ρ) ∧ zone(A, z),
// and a relation it has not, A between B and C. Units and scenes as in
// tabletop.hpp.

#include <string>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {

enum class CompoundKind { NearAndZone, Between };

struct CompoundGoal {
  CompoundKind kind = CompoundKind::NearAndZone;
  int a = 0, b = 1;     ///< object types: A and its reference B
  int c = -1;           ///< between: the second reference
  double distance = 0;  ///< near-and-zone: ρ, px
  int zone = -1;        ///< near-and-zone: the zone colour A lies in

  /// E.g. "and(near(3,17,17),zone(3,1))", "between(3,17,25)".
  std::string spec() const;
  /// near-and-zone: both atoms hold; between: A's centre within 3 px of the
  /// segment from B to C, a quarter to three quarters of the way along.
  bool holds(const TabletopScene& scene) const;
  /// A conjunction's atoms as concepts; empty for between (no concept of the grammar states it).
  std::vector<Concept> atoms() const;
};

/// A random goal of `kind`: A a held-out type for test (a training one for
/// train), B (and C) other types of the split; ρ the split's near distance.
CompoundGoal sample_compound_goal(CompoundKind kind, ConceptSplit split, Rng& rng);
/// A scene of 2–4 objects where the goal holds.
TabletopScene sample_compound_positive(const CompoundGoal& goal, ConceptSplit split, Rng& rng);
/// A scene with the goal's objects where it does not hold. near-and-zone:
/// half where only the near atom holds (a zone of the colour elsewhere),
/// half where only the zone atom holds (B beyond ρ + 4 px); between: A 6–12
/// px off the segment from B to C, or beyond one of its ends.
TabletopScene sample_compound_hard_negative(const CompoundGoal& goal, ConceptSplit split, Rng& rng);
/// A random scene of the split where the goal does not hold.
TabletopScene sample_compound_random_negative(const CompoundGoal& goal, ConceptSplit split, Rng& rng);

}  // namespace intent::worlds
