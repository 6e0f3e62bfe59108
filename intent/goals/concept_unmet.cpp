// Why a positive does not meet the top hypothesis, in words (DESIGN §5.1):
// what goal learn's warning tells a person to look for in the picture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "intent/goals/concept_grammar.hpp"

namespace intent::goals::grammar {

using worlds::Concept;
using worlds::ConceptFamily;

namespace {

std::string format(const char* pattern, double x, double y = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, x, y);
  return buf;
}

// "no orange hexagon is read, the likeliest object reads as the orange circle with p(orange hexagon) 0.04", or
// "" when some detection reads as `descriptor` with probability >= threshold.
std::string missing_object(int descriptor, const SceneDetections& scene, double threshold) {
  const std::string name = worlds::describe_descriptor(descriptor);
  if (scene.empty()) return "no object is read";
  const auto likeliest = std::max_element(scene.begin(), scene.end(), [&](const Detection& x, const Detection& y) {
    return descriptor_probability(x, descriptor) < descriptor_probability(y, descriptor);
  });
  const double p = descriptor_probability(*likeliest, descriptor);
  if (p >= threshold) return "";
  const int read_as =
      static_cast<int>(std::max_element(likeliest->type.begin(), likeliest->type.end()) - likeliest->type.begin());
  return "no " + name + " is read, the likeliest object reads as the " + worlds::describe_descriptor(read_as) +
         " with p(" + name + ") " +
         // Rounded down, so that a probability just under the threshold does not print as the threshold.
         (p < 0.01 ? std::string("below 0.01") : format("%.2f", std::floor(p * 100 + 1e-9) / 100));
}

// How the heaviest candidate of `atom` misses it, as read, or "" when some candidate meets it.
std::string missed_atom(const Concept& atom, const SceneDetections& scene, double threshold, double softness) {
  const std::vector<Candidate> candidates = candidates_for(scene, atom);
  if (membership(atom, candidates, softness) >= threshold) return "";
  const std::string A = "the " + worlds::describe_descriptor(atom.a);
  if (atom.family == ConceptFamily::Zone)
    return A + " is read outside the " + worlds::zone_colour_name(atom.zone) + " zone";
  // present(A) is met wherever A is read, which unmet_reason checks first.
  if (atom.family == ConceptFamily::Present) return "";
  const std::string B = "the " + worlds::describe_descriptor(atom.b);
  if (candidates.empty()) return A + " and " + B + " are read only as one object";
  const Candidate& k = candidates.front();
  const double apart = std::sqrt(k.dx * k.dx + k.dy * k.dy),
               off = std::sqrt((k.dx - atom.dx) * (k.dx - atom.dx) + (k.dy - atom.dy) * (k.dy - atom.dy));
  if (atom.family == ConceptFamily::Near ? apart <= atom.distance : off <= atom.tolerance)
    return A + " and " + B + " are read where they should be, but too uncertainly to count (p " +
           format("%.2f", k.weight) + " for the pair)";
  if (atom.family == ConceptFamily::Near)
    return A + " and " + B + " are read " + format("%.1f", apart) + " px apart, more than " +
           format("%.1f", atom.distance);
  return A + " is read at " + format("(%+.1f, %+.1f)", k.dx, k.dy) + " px from " + B + ", not within " +
         format("%.1f", atom.tolerance) + " px of " + format("(%+.1f, %+.1f)", atom.dx, atom.dy);
}

}  // namespace

std::string unmet_reason(const Hypothesis& h, const SceneDetections& scene, double threshold, double softness) {
  std::vector<const Concept*> atoms{&h.concept};
  if (h.also) atoms.push_back(&*h.also);
  for (const Concept* atom : atoms)
    for (int object : {atom->a, atom->b})
      if (object >= 0) {
        const std::string missing = missing_object(object, scene, threshold);
        if (!missing.empty()) return missing;
      }
  for (const Concept* atom : atoms) {
    const std::string missed = missed_atom(*atom, scene, threshold, softness);
    if (!missed.empty()) return missed;
  }
  if (h.also && conjunction_membership(h.concept, candidates_for(scene, h.concept), *h.also,
                                       candidates_for(scene, *h.also), softness) < threshold) {
    const std::vector<int> shared = shared_objects(h.concept, *h.also);
    return shared.empty() ? "only one object meets both atoms, which name two"
                          : "no single " + worlds::describe_descriptor(shared.front()) + " meets both atoms";
  }
  return "it meets the top hypothesis only at the edge of its parameters";
}

}  // namespace intent::goals::grammar
