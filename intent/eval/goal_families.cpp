#include "intent/eval/goal_families.hpp"

#include "intent/common/error.hpp"
#include "intent/worlds/tabletop_compound.hpp"

namespace intent::eval {

namespace {

const char* const kFamilyList =
    "present, zone, near, offset, each with -colour or -shape (e.g. zone-colour), near-and-zone, between or noise";

// "zone-colour" -> (zone, Colour); "near" -> (near, Type). False when `family` is no concept family.
bool parse_concept_family(const std::string& family, worlds::ConceptFamily& f, worlds::DescriptorLevel& level) {
  std::string base = family;
  level = worlds::DescriptorLevel::Type;
  for (const auto& [suffix, l] :
       {std::pair{"-colour", worlds::DescriptorLevel::Colour}, std::pair{"-shape", worlds::DescriptorLevel::Shape}}) {
    const std::string s = suffix;
    if (base.size() > s.size() && base.compare(base.size() - s.size(), s.size(), s) == 0) {
      base.resize(base.size() - s.size());
      level = l;
    }
  }
  for (worlds::ConceptFamily candidate : worlds::kConceptFamilies)
    if (worlds::to_string(candidate) == base) {
      f = candidate;
      return true;
    }
  return false;
}

DrawnGoal concept_goal(const worlds::Concept& c, worlds::ConceptSplit split, int cluster) {
  DrawnGoal g;
  g.spec = c.spec();
  g.cluster = cluster;
  g.truth = {c};
  g.holds = [c](const worlds::TabletopScene& s) { return worlds::concept_holds(c, s); };
  g.positive = [c, split](Rng& rng) { return worlds::sample_positive(c, split, rng); };
  g.hard_negative = [c, split](Rng& rng) { return worlds::sample_hard_negative(c, split, rng); };
  g.random_negative = [c, split](Rng& rng) { return worlds::sample_random_negative(c, split, rng); };
  return g;
}

DrawnGoal compound_goal(const worlds::CompoundGoal& c, worlds::ConceptSplit split) {
  DrawnGoal g;
  g.spec = c.spec();
  g.cluster = c.a;
  g.truth = c.atoms();
  g.holds = [c](const worlds::TabletopScene& s) { return c.holds(s); };
  g.positive = [c, split](Rng& rng) { return worlds::sample_compound_positive(c, split, rng); };
  g.hard_negative = [c, split](Rng& rng) { return worlds::sample_compound_hard_negative(c, split, rng); };
  g.random_negative = [c, split](Rng& rng) { return worlds::sample_compound_random_negative(c, split, rng); };
  return g;
}

}  // namespace

void check_goal_family(const std::string& family) {
  worlds::ConceptFamily f;
  worlds::DescriptorLevel level;
  if (parse_concept_family(family, f, level) || family == "near-and-zone" || family == "between" || family == "noise")
    return;
  throw Error("", "families", std::string("expected ") + kFamilyList + ", got '" + family + "'");
}

std::uint64_t goal_family_stream(const std::string& family) {
  check_goal_family(family);
  worlds::ConceptFamily f;
  worlds::DescriptorLevel level;
  if (parse_concept_family(family, f, level))
    return 10 * static_cast<std::uint64_t>(level) + static_cast<std::uint64_t>(f);
  return family == "near-and-zone" ? 30 : family == "between" ? 31 : 32;
}

DrawnGoal draw_goal(const std::string& family, worlds::ConceptSplit split, int index, Rng& rng) {
  check_goal_family(family);
  worlds::ConceptFamily f;
  worlds::DescriptorLevel level;
  if (parse_concept_family(family, f, level)) {
    // Clustered by A's descriptor: goals about one type, colour or shape are not independent.
    const worlds::Concept c = worlds::sample_concept(f, split, rng, level);
    return concept_goal(c, split, c.a);
  }
  if (family != "noise")
    return compound_goal(
        worlds::sample_compound_goal(
            family == "between" ? worlds::CompoundKind::Between : worlds::CompoundKind::NearAndZone, split, rng),
        split);
  DrawnGoal g;  // noise: scenes only as the negatives
  g.spec = "noise";
  g.cluster = index;
  g.noise = true;
  g.holds = [](const worlds::TabletopScene&) { return false; };
  g.positive = g.hard_negative =
      g.random_negative = [split](Rng& rng) { return worlds::sample_random_scene(split, rng); };
  return g;
}

}  // namespace intent::eval
