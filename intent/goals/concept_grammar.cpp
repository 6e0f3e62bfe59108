#include "intent/goals/concept_grammar.hpp"

#include <algorithm>
#include <cmath>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"

namespace intent::goals::grammar {

using worlds::Concept;
using worlds::ConceptFamily;

namespace {

// The sizes |h| (DESIGN §5.1): the probability that a given object type is
// on a random table (about 3 objects of some 60 types), that an object of a
// given colour or shape is (1 − (7/8)³), that an object lies in a given
// zone, and the area objects are placed in; a relation's size is the share
// of that area its displacements cover. The family priors, which are
// meta-learned, absorb what these constants get wrong.
constexpr double kPresence = 0.05;
constexpr double kCategoryPresence = 0.33;
constexpr double kInZone = 0.15;
constexpr double kPlacementArea =
    (worlds::kTabletopPx - 2 * worlds::kPlacementMargin) * (worlds::kTabletopPx - 2 * worlds::kPlacementMargin);
constexpr double kMinLength = worlds::kObjectSeparation;  // no two objects are closer
constexpr double kNegligible = 1e-3;  // detections and pairs whose weight is below this count as absent

bool is_relation(const Concept& c) { return c.family == ConceptFamily::Near || c.family == ConceptFamily::Offset; }

// Soft "value <= limit". Below e^-50 it is 0: far under any noise floor ε ≥ 1e-12 times the largest 1/|h|,
// and the exp it saves is most of fit's time on the offsets' grids.
double soft_at_most(double value, double limit, double softness) {
  const double z = (limit - value) / softness;
  return z < -50 ? 0.0 : logistic(z);
}

std::vector<int> objects_of(const Concept& c) {
  return is_relation(c) ? std::vector<int>{c.a, c.b} : std::vector<int>{c.a};
}

}  // namespace

std::vector<int> shared_objects(const Concept& x, const Concept& y) {
  std::vector<int> out;
  for (int u : objects_of(x))
    for (int v : objects_of(y))
      if (u == v) out.push_back(u);
  return out;
}

GroupKey key_of(const Concept& c) { return {static_cast<int>(c.family), c.a, c.b, c.zone}; }

HypothesisKey key_of(const Hypothesis& h) {
  return {key_of(h.concept), h.also ? key_of(*h.also) : GroupKey{-1, -1, -1, -1}};
}

double descriptor_probability(const Detection& d, int descriptor) {
  if (worlds::level_of(descriptor) == worlds::DescriptorLevel::Type)
    return d.weight * d.type[static_cast<std::size_t>(descriptor)];
  double p = 0;
  for (int t = 0; t < worlds::kTabletopTypes; ++t)
    if (worlds::descriptor_matches(descriptor, t)) p += d.type[static_cast<std::size_t>(t)];
  return d.weight * p;
}

double log_presence(int descriptor) {
  return std::log(worlds::level_of(descriptor) == worlds::DescriptorLevel::Type ? kPresence : kCategoryPresence);
}

double log_atom_size(const Concept& c) {
  switch (c.family) {
    case ConceptFamily::Present:
      return log_presence(c.a);
    case ConceptFamily::Zone:
      return log_presence(c.a) + std::log(kInZone);
    case ConceptFamily::Near:
      return log_presence(c.a) + log_presence(c.b) +
             std::log(
                 std::clamp(M_PI * (c.distance * c.distance - kMinLength * kMinLength) / kPlacementArea, 1e-3, 1.0));
    case ConceptFamily::Offset:
      return log_presence(c.a) + log_presence(c.b) +
             std::log(std::min(1.0, M_PI * c.tolerance * c.tolerance / kPlacementArea));
  }
  return 0.0;
}

double log_size(const Hypothesis& h) {
  if (!h.also) return log_atom_size(h.concept);
  double s = log_atom_size(h.concept) + log_atom_size(*h.also);
  for (int shared : shared_objects(h.concept, *h.also)) s -= log_presence(shared);
  return s;
}

bool conjoinable(const Concept& x, const Concept& y) {
  if (is_relation(x) && is_relation(y)) return false;
  for (int u : objects_of(x))
    for (int v : objects_of(y))
      if (u != v && !worlds::descriptors_disjoint(u, v)) return false;
  if (shared_objects(x, y).empty()) return true;
  // They share an object: present() of it is implied by the other atom, and so is a second unary atom's object.
  if (x.family == ConceptFamily::Present || y.family == ConceptFamily::Present) return false;
  return is_relation(x) || is_relation(y);
}

std::vector<Candidate> candidates_for(const SceneDetections& scene, const Concept& c) {
  std::vector<Candidate> out;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    double wa = descriptor_probability(scene[i], c.a);
    if (c.family == ConceptFamily::Zone) wa *= scene[i].zone[static_cast<std::size_t>(c.zone + 1)];
    if (wa <= kNegligible) continue;
    if (!is_relation(c)) {
      out.push_back({wa, 0, 0, static_cast<int>(i), -1});
      continue;
    }
    for (std::size_t j = 0; j < scene.size(); ++j) {
      const double w = i == j ? 0.0 : wa * descriptor_probability(scene[j], c.b);
      if (w > kNegligible)
        out.push_back({w, scene[i].x - scene[j].x, scene[i].y - scene[j].y, static_cast<int>(i), static_cast<int>(j)});
    }
  }
  // Heaviest first, which membership's early exit relies on; stable, so ties keep the detections' order.
  std::stable_sort(out.begin(), out.end(), [](const Candidate& u, const Candidate& v) { return u.weight > v.weight; });
  return out;
}

namespace {

// The atom's factor for one candidate: its weight times how well its displacement meets the relation.
double factor(const Concept& c, const Candidate& k, double softness) {
  double g = 1.0;
  // sqrt, not hypot: displacements are tens of px, nowhere near overflow.
  if (c.family == ConceptFamily::Near)
    g = soft_at_most(std::sqrt(k.dx * k.dx + k.dy * k.dy), c.distance, softness);
  else if (c.family == ConceptFamily::Offset)
    g = soft_at_most(std::sqrt((k.dx - c.dx) * (k.dx - c.dx) + (k.dy - c.dy) * (k.dy - c.dy)), c.tolerance, softness);
  return k.weight * g;
}

// Whether candidates kx of x and ky of y agree on detections: the same for a shared object, distinct otherwise.
bool compatible(const Concept& x, const Candidate& kx, const Concept& y, const Candidate& ky) {
  const int ox[] = {x.a, x.b}, oy[] = {y.a, y.b}, dx[] = {kx.i, kx.j}, dy[] = {ky.i, ky.j};
  for (int u = 0; u < 2; ++u)
    for (int v = 0; v < 2; ++v) {
      if (dx[u] < 0 || dy[v] < 0) continue;
      if ((ox[u] == oy[v]) != (dx[u] == dy[v])) return false;
    }
  return true;
}

}  // namespace

double membership(const Concept& c, const std::vector<Candidate>& candidates, double softness) {
  double m = 0;
  for (const Candidate& k : candidates) {
    if (k.weight <= m) break;  // heaviest first (candidates_for): no later one can do better
    m = std::max(m, factor(c, k, softness));
  }
  return m;
}

double conjunction_membership(const Concept& x, const std::vector<Candidate>& cx, const Concept& y,
                              const std::vector<Candidate>& cy, double softness) {
  double m = 0;
  for (const Candidate& kx : cx) {
    if (kx.weight <= m) break;  // heaviest first: neither this nor a later one can beat the best so far
    const double fx = factor(x, kx, softness);
    for (const Candidate& ky : cy) {
      if (fx * ky.weight <= m) break;
      if (compatible(x, kx, y, ky)) m = std::max(m, fx * factor(y, ky, softness));
    }
  }
  return m;
}

double log_likelihood_ratio(double m, double log_size, double noise) {
  return std::log((1.0 - noise) * m * std::exp(-log_size) + noise);
}

std::string spec_of(const Hypothesis& h) {
  return h.also ? "and(" + h.concept.spec() + "," + h.also->spec() + ")" : h.concept.spec();
}

void parse_spec(const std::string& spec, const std::string& field, Hypothesis& h) {
  h.also.reset();
  if (spec.rfind("and(", 0) != 0 || spec.back() != ')') {
    h.concept = worlds::parse_concept(spec, field);
    return;
  }
  // The comma after the first atom's closing parenthesis splits the two.
  const std::size_t split = spec.find("),", 4);
  if (split == std::string::npos)
    throw Error("", field, "expected and(X,Y) with two atoms such as near(3,17,14), got '" + spec + "'");
  h.concept = worlds::parse_concept(spec.substr(4, split + 1 - 4), field);
  h.also = worlds::parse_concept(spec.substr(split + 2, spec.size() - split - 3), field);
  if (!conjoinable(h.concept, *h.also))
    throw Error("", field,
                "'" + spec +
                    "' is not a conjunction of the grammar (two relations, overlapping objects, or an atom "
                    "the other implies)");
}

}  // namespace intent::goals::grammar
