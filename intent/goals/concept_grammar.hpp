#pragma once
// The concept posterior's grammar (DESIGN §5.1): what an atom's objects are
// in a scene's detections, how well a scene meets an atom, the size |h| of
// an atom and of a two-atom conjunction, and which atoms may be conjoined.
// Internal to intent/goals; the posterior (concept_posterior.cpp) and its
// tests use it. This header does not include LibTorch.

#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "intent/goals/concept_posterior.hpp"

namespace intent::goals::grammar {

/// The most hypotheses a posterior keeps (and a file may hold).
inline constexpr std::size_t kMaxHypotheses = 4096;

/// Atoms grouped by everything but their continuous parameters (family, A,
/// B, zone): one candidate list per scene serves a group, and a person reads
/// a group as one hypothesis. A hypothesis's key pairs its atoms' keys, the
/// second all -1 for a single atom.
using GroupKey = std::tuple<int, int, int, int>;
using HypothesisKey = std::pair<GroupKey, GroupKey>;
GroupKey key_of(const worlds::Concept& atom);
HypothesisKey key_of(const Hypothesis& h);

/// The probability that detection `d` is an object that fits `descriptor`
/// (worlds::kObjectDescriptors): its weight times the type probabilities of
/// the types that fit.
double descriptor_probability(const Detection& d, int descriptor);

/// log of the probability that a random table holds an object that fits `descriptor`.
double log_presence(int descriptor);
/// log |h| of one atom: the fraction of random scenes where it holds.
double log_atom_size(const worlds::Concept& atom);
/// log |h| of a hypothesis: an atom's, or a conjunction's under independence
/// of its atoms, with the presence of an object both atoms name counted once.
double log_size(const Hypothesis& h);

/// The object descriptors both atoms name.
std::vector<int> shared_objects(const worlds::Concept& x, const worlds::Concept& y);

/// Whether `x` ∧ `y` is a hypothesis of the grammar: at most one relation;
/// every object of one atom is the same descriptor as, or disjoint from,
/// every object of the other (so the size's independence holds); and
/// neither atom is implied by the other (present(A) with anything about A,
/// two unary atoms about one object).
bool conjoinable(const worlds::Concept& x, const worlds::Concept& y);

/// What a scene offers an atom's objects: the probability of each detection
/// of A (unary; zone: times its zone probability) or of each ordered pair
/// (A, B) with A's displacement from B.
struct Candidate {
  double weight;
  double dx, dy;  ///< pairs: x_A - x_B, px
  int i, j;       ///< the detections of A and of B (-1: unary)
};
/// Heaviest first.
std::vector<Candidate> candidates_for(const SceneDetections& scene, const worlds::Concept& atom);

/// m: how well the scene's best candidate meets `atom`, in [0, 1]; distances
/// have soft boundaries of width `softness` px.
double membership(const worlds::Concept& atom, const std::vector<Candidate>& candidates, double softness);

/// m of the conjunction x ∧ y: the best product of the two atoms' factors
/// over candidates that give an object both atoms name one detection and
/// distinct objects distinct detections (one object detected as half star,
/// half cross is not a star and a cross).
double conjunction_membership(const worlds::Concept& x, const std::vector<Candidate>& cx, const worlds::Concept& y,
                              const std::vector<Candidate>& cy, double softness);

/// Why `scene` does not meet `h`, in words, for a positive the explanation
/// check leaves unexplained: the first of h's objects that no detection
/// reads as with probability >= `threshold`, with what the likeliest one
/// reads as instead ("no orange hexagon is read, the likeliest object reads
/// as the orange circle with p(orange hexagon) 0.04"); with every object read,
/// the first atom whose best candidate misses (the zone, the distance, the
/// displacement, as read); else that one object would have to meet both
/// atoms. Distances have soft boundaries of width `softness` px.
std::string unmet_reason(const Hypothesis& h, const SceneDetections& scene, double threshold, double softness);

/// log p(scene | h) / p(scene) for membership m: the size principle with a noise floor.
double log_likelihood_ratio(double m, double log_size, double noise);

/// A hypothesis's spec: the atom's (worlds::Concept::spec), or "and(X,Y)".
std::string spec_of(const Hypothesis& h);
/// Reads spec_of's output into h.concept and h.also. Throws intent::Error
/// naming `field` for a bad spec or a conjunction the grammar does not have.
void parse_spec(const std::string& spec, const std::string& field, Hypothesis& h);

}  // namespace intent::goals::grammar
