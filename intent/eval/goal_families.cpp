#include "intent/eval/goal_families.hpp"

#include <array>

#include <opencv2/imgproc.hpp>

#include "intent/common/error.hpp"
#include "intent/worlds/tabletop_compound.hpp"

namespace intent::eval {

namespace {

const char* const kFamilyList =
    "present, zone, near, offset, each with -colour or -shape (e.g. zone-colour), near-and-zone, between, left-of, "
    "pair, noise, blurred or recoloured";

// The compound families and their kinds.
const std::array<std::pair<const char*, worlds::CompoundKind>, 4> kCompoundFamilies{
    {{"near-and-zone", worlds::CompoundKind::NearAndZone},
     {"between", worlds::CompoundKind::Between},
     {"left-of", worlds::CompoundKind::LeftOf},
     {"pair", worlds::CompoundKind::SameTypePair}}};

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

// A 64×64 picture of uniform noise: no scene at all.
cv::Mat noise_picture(Rng& rng) {
  cv::Mat out(worlds::kTabletopPx, worlds::kTabletopPx, CV_8UC3);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x)
      for (int ch = 0; ch < 3; ++ch) out.at<cv::Vec3b>(y, x)[ch] = static_cast<unsigned char>(rng.below(256));
  return out;
}

// blurred and recoloured: a type-level goal of a random family whose positives come from elsewhere. Outside
// what a model trained on the renderer should claim to explain, so `truth` stays empty.
DrawnGoal foreign_goal(const std::string& family, worlds::ConceptSplit split, Rng& rng) {
  const worlds::Concept c = worlds::sample_concept(worlds::kConceptFamilies[rng.below(4)], split, rng);
  DrawnGoal g = concept_goal(c, split, c.a);
  g.spec = family + "(" + c.spec() + ")";
  g.truth.clear();
  if (family == "blurred") {
    g.picture = [](const worlds::TabletopScene& s, Rng&) {
      cv::Mat out;
      cv::GaussianBlur(worlds::render_tabletop(s), out, cv::Size(), 2.0);
      return out;
    };
  } else {  // one channel permutation for the goal's every picture, never the identity
    static constexpr std::array<std::array<int, 3>, 5> kPermutations{
        {{0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    const std::array<int, 3> order = kPermutations[rng.below(kPermutations.size())];
    g.picture = [order](const worlds::TabletopScene& s, Rng&) {
      cv::Mat channels[3], out;
      cv::split(worlds::render_tabletop(s), channels);
      const cv::Mat permuted[3] = {channels[order[0]], channels[order[1]], channels[order[2]]};
      cv::merge(permuted, 3, out);
      return out;
    };
  }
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
  if (parse_concept_family(family, f, level)) return;
  for (const auto& [name, kind] : kCompoundFamilies)
    if (family == name) return;
  for (const char* other : {"noise", "blurred", "recoloured"})
    if (family == other) return;
  throw Error("", "families", std::string("expected ") + kFamilyList + ", got '" + family + "'");
}

std::uint64_t goal_family_stream(const std::string& family) {
  check_goal_family(family);
  worlds::ConceptFamily f;
  worlds::DescriptorLevel level;
  if (parse_concept_family(family, f, level))
    return 10 * static_cast<std::uint64_t>(level) + static_cast<std::uint64_t>(f);
  return family == "near-and-zone" ? 30
         : family == "between"     ? 31
         : family == "noise"       ? 32
         : family == "blurred"     ? 33
         : family == "recoloured"  ? 34
         : family == "left-of"     ? 35
                                   : 36;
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
  if (family == "blurred" || family == "recoloured") return foreign_goal(family, split, rng);
  for (const auto& [name, kind] : kCompoundFamilies)
    if (family == name) return compound_goal(worlds::sample_compound_goal(kind, split, rng), split);
  DrawnGoal g;  // noise: scenes only as the negatives
  g.spec = "noise";
  g.cluster = index;
  g.picture = [](const worlds::TabletopScene&, Rng& rng) { return noise_picture(rng); };
  g.holds = [](const worlds::TabletopScene&) { return false; };
  g.hard_negative = g.random_negative = [split](Rng& rng) { return worlds::sample_random_scene(split, rng); };
  g.positive = [](Rng&) { return worlds::TabletopScene{}; };
  return g;
}

}  // namespace intent::eval
