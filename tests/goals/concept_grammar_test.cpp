// The concept posterior's open grammar: descriptors at three levels chosen by
// the size principle, two-atom conjunctions, and the explanation check that
// says what the posterior cannot explain.

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/rng.hpp"
#include "intent/goals/concept_grammar.hpp"
#include "intent/goals/concept_posterior.hpp"
#include "intent/worlds/tabletop_compound.hpp"

namespace intent::goals {
namespace {

using worlds::ConceptFamily;

constexpr int kRed = 0, kGreen = 1, kBlue = 2, kYellowZone = 3;
int type_of(worlds::TableShape shape, int colour) {
  return static_cast<int>(shape) * worlds::kTabletopColours + colour;
}

// A scene with a yellow zone over the table's left half, `inside` in it and `outside` to its right.
worlds::TabletopScene zone_scene(int inside, int outside, double y) {
  worlds::TabletopScene s;
  s.zones = {{kYellowZone, 4, 4, 30, 60}};
  s.objects = {{inside, 16, y}, {outside, 48, 64 - y}};
  return s;
}

SceneDetections detected(const worlds::TabletopScene& s) { return exact_detections(s); }

// A random near(A, B, ρ) ∧ zone(A, z) of the test split and five of its positives' exact detections.
worlds::CompoundGoal near_and_zone(Rng& rng, std::vector<SceneDetections>& positives) {
  const worlds::CompoundGoal goal =
      worlds::sample_compound_goal(worlds::CompoundKind::NearAndZone, worlds::ConceptSplit::Test, rng);
  for (int k = 0; k < 5; ++k)
    positives.push_back(detected(worlds::sample_compound_positive(goal, worlds::ConceptSplit::Test, rng)));
  return goal;
}

TEST(ConceptGrammar, FiveDifferentRedShapesInAZoneMakeTheColourAndFiveOfOneShapeTheType) {
  const worlds::TableShape shapes[] = {worlds::TableShape::Circle, worlds::TableShape::Square,
                                       worlds::TableShape::Triangle, worlds::TableShape::Cross,
                                       worlds::TableShape::Star};
  std::vector<SceneDetections> mixed, same;
  for (int k = 0; k < 5; ++k) {
    // The distractors outside the zone vary, so no object outside it is shared.
    const int distractor = type_of(shapes[(k + 2) % 5], k % 2 ? kGreen : kBlue);
    mixed.push_back(detected(zone_scene(type_of(shapes[k], kRed), distractor, 12 + 9 * k)));
    same.push_back(detected(zone_scene(type_of(worlds::TableShape::Square, kRed), distractor, 12 + 9 * k)));
  }
  const HypothesisSummary colour = ConceptPosterior::fit(mixed, PosteriorScalars{}).summary(1).front();
  EXPECT_EQ(colour.mean.family, ConceptFamily::Zone) << colour.text;
  EXPECT_EQ(colour.mean.a, worlds::kColourDescriptor + kRed) << colour.text;
  EXPECT_EQ(colour.mean.zone, kYellowZone) << colour.text;
  EXPECT_FALSE(colour.also_mean) << colour.text;
  EXPECT_GT(colour.mass, 0.9) << colour.text;
  const HypothesisSummary type = ConceptPosterior::fit(same, PosteriorScalars{}).summary(1).front();
  EXPECT_EQ(type.mean.family, ConceptFamily::Zone) << type.text;
  EXPECT_EQ(type.mean.a, type_of(worlds::TableShape::Square, kRed)) << type.text;
  EXPECT_GT(type.mass, 0.9) << type.text;
  // What a person reads names the level.
  EXPECT_NE(colour.text.find("red object inside the pale yellow zone"), std::string::npos) << colour.text;
}

TEST(ConceptGrammar, AConjunctionsPositivesSelectItAndAQuerySatisfyingOneAtomScoresBelowEveryPositive) {
  // near(A, B, 17) ∧ zone(A, pale green), from the generator's own objects.
  Rng rng(5);
  std::vector<SceneDetections> positives;
  const worlds::CompoundGoal goal = near_and_zone(rng, positives);
  const ConceptPosterior p = ConceptPosterior::fit(positives, PosteriorScalars{});
  const HypothesisSummary top = p.summary(1).front();
  ASSERT_TRUE(top.also_mean) << top.text << " for " << goal.spec();
  const std::vector<worlds::Concept> atoms = goal.atoms();
  const bool near_first = top.mean.family == ConceptFamily::Near;
  const worlds::Concept& near = near_first ? top.mean : *top.also_mean;
  const worlds::Concept& zone = near_first ? *top.also_mean : top.mean;
  EXPECT_EQ(near.family, ConceptFamily::Near) << top.text;
  EXPECT_EQ(zone.family, ConceptFamily::Zone) << top.text;
  EXPECT_EQ(zone.a, goal.a) << top.text;
  EXPECT_EQ(zone.zone, goal.zone) << top.text;
  EXPECT_TRUE((near.a == goal.a && near.b == goal.b) || (near.a == goal.b && near.b == goal.a)) << top.text;
  EXPECT_TRUE(p.explanation().explained_count() == 5 && !p.explanation().warns()) << p.explanation().text();

  double lowest = 1e300;
  for (const SceneDetections& d : positives) lowest = std::min(lowest, p.log_odds(d));
  for (int k = 0; k < 10; ++k) {  // hard negatives alternate: only near holds, only the zone holds
    const worlds::TabletopScene s = worlds::sample_compound_hard_negative(goal, worlds::ConceptSplit::Test, rng);
    const bool near_holds = worlds::concept_holds(atoms[0], s), zone_holds = worlds::concept_holds(atoms[1], s);
    ASSERT_NE(near_holds, zone_holds) << "a hard negative satisfies exactly one atom";
    EXPECT_LT(p.log_odds(detected(s)), lowest) << (near_holds ? "only near holds" : "only the zone holds");
  }
}

TEST(ConceptGrammar, OneDetectionReadAsHalfOneTypeHalfAnotherIsNotTwoObjects) {
  // A white triangle the detector reads as half star, half cross, in the zone: "the star and the cross are in
  // the zone" would explain every positive with a tiny size if one detection could serve both atoms.
  const int star = type_of(worlds::TableShape::Star, 7), cross = type_of(worlds::TableShape::Cross, 7);
  std::vector<SceneDetections> positives;
  const worlds::TableShape outside[] = {worlds::TableShape::Ring, worlds::TableShape::Circle,
                                        worlds::TableShape::Square, worlds::TableShape::Triangle,
                                        worlds::TableShape::Diamond};
  for (int k = 0; k < 5; ++k) {
    SceneDetections scene = detected(zone_scene(star, type_of(outside[k], k), 12 + 9 * k));
    scene[0].type[static_cast<std::size_t>(star)] = 0.5, scene[0].type[static_cast<std::size_t>(cross)] = 0.5;
    positives.push_back(scene);
  }
  const ConceptPosterior p = ConceptPosterior::fit(positives, PosteriorScalars{});
  for (const Hypothesis& h : p.hypotheses())
    if (h.also) {
      EXPECT_LT(std::exp(h.log_posterior), 0.01) << grammar::spec_of(h);
    }
  worlds::Concept at_star, at_cross;
  at_star.family = at_cross.family = ConceptFamily::Zone;
  at_star.a = star, at_cross.a = cross, at_star.zone = at_cross.zone = kYellowZone;
  const SceneDetections& one = positives.front();
  EXPECT_EQ(grammar::conjunction_membership(at_star, grammar::candidates_for(one, at_star), at_cross,
                                            grammar::candidates_for(one, at_cross), 0.5),
            0.0);
}

TEST(ConceptGrammar, ScenesNoHypothesisExplainsAreFlaggedAndTheGrammarsOwnAreNot) {
  // Positives whose only shared object is absent from some: the top hypothesis leaves those unexplained.
  std::vector<SceneDetections> positives;
  const int a = type_of(worlds::TableShape::Hexagon, kRed);
  const worlds::TableShape outside[] = {worlds::TableShape::Diamond, worlds::TableShape::Circle,
                                        worlds::TableShape::Star, worlds::TableShape::Triangle,
                                        worlds::TableShape::Square};
  for (int k = 0; k < 5; ++k)
    positives.push_back(detected(zone_scene(k < 3 ? a : type_of(worlds::TableShape::Ring, 3 + k),
                                            type_of(outside[k], (4 + k) % 8), 12 + 9 * k)));
  const Explanation broken = ConceptPosterior::fit(positives, PosteriorScalars{}).explanation();
  EXPECT_TRUE(broken.warns()) << broken.text();
  EXPECT_LT(broken.explained_count(), 5) << broken.text();
  EXPECT_NE(broken.text().find("not explained"), std::string::npos) << broken.text();
  // Detections no detector is sure of (less than half an object, of no type above 0.4): flagged.
  std::vector<SceneDetections> unsure(3, SceneDetections(2));
  for (SceneDetections& scene : unsure)
    for (std::size_t i = 0; i < scene.size(); ++i) {
      scene[i].weight = 0.45, scene[i].x = 15 + 30 * static_cast<double>(i), scene[i].y = 30;
      scene[i].type.fill(0.6 / (worlds::kTabletopTypes - 1));
      scene[i].type[i] = 0.4;
      scene[i].zone[0] = 1.0;
    }
  const Explanation noise = ConceptPosterior::fit(unsure, PosteriorScalars{}).explanation();
  EXPECT_TRUE(noise.warns()) << noise.text();
  EXPECT_NE(noise.text().find("no object was confidently detected"), std::string::npos) << noise.text();
  // Every generated in-grammar goal, from the generator's own objects, is explained.
  Rng rng(3);
  for (ConceptFamily f : worlds::kConceptFamilies)
    for (worlds::DescriptorLevel level : {worlds::DescriptorLevel::Type, worlds::DescriptorLevel::Colour}) {
      const worlds::Concept c = worlds::sample_concept(f, worlds::ConceptSplit::Test, rng, level);
      std::vector<SceneDetections> own;
      for (int k = 0; k < 5; ++k) own.push_back(detected(worlds::sample_positive(c, worlds::ConceptSplit::Test, rng)));
      const Explanation e = ConceptPosterior::fit(own, PosteriorScalars{}).explanation();
      EXPECT_FALSE(e.warns()) << c.spec() << ": " << e.text();
    }
}

TEST(ConceptGrammar, MembershipIsTheBestCandidatesWhateverOrderTheDetectionsComeIn) {
  // Three detections that may be the red square, the likeliest last: membership is the likeliest's.
  const int square = type_of(worlds::TableShape::Square, kRed);
  SceneDetections scene(3);
  const double p_square[] = {0.5, 0.3, 0.9};
  for (std::size_t i = 0; i < scene.size(); ++i) {
    scene[i].x = 10 + 20 * static_cast<double>(i), scene[i].y = 30;
    scene[i].type[static_cast<std::size_t>(square)] = p_square[i];
    scene[i].type[static_cast<std::size_t>(type_of(worlds::TableShape::Star, kBlue))] = 1 - p_square[i];
    scene[i].zone[0] = 1.0;
  }
  worlds::Concept present;
  present.a = square;
  EXPECT_DOUBLE_EQ(grammar::membership(present, grammar::candidates_for(scene, present), 0.5), 0.9);
  // The same for a relation's pairs: the square nearest the blue star first, the likeliest pair last.
  worlds::Concept near;
  near.family = ConceptFamily::Near, near.a = square, near.b = type_of(worlds::TableShape::Star, kBlue);
  near.distance = 40;
  const std::vector<grammar::Candidate> pairs = grammar::candidates_for(scene, near);
  double best = 0;
  for (const grammar::Candidate& k : pairs) best = std::max(best, k.weight);
  EXPECT_DOUBLE_EQ(grammar::membership(near, pairs, 1e-3), best);
}

TEST(ConceptGrammar, AnUnmetRelationIsToldByTheDistanceOrDisplacementRead) {
  const int square = type_of(worlds::TableShape::Square, kRed), star = type_of(worlds::TableShape::Star, kBlue);
  // A red square 25 px right of a blue star, each read with probability `p`.
  auto scene = [&](double p, double dx) {
    SceneDetections d(2);
    d[0].x = 20 + dx, d[1].x = 20, d[0].y = d[1].y = 30;
    d[0].type[static_cast<std::size_t>(square)] = p, d[1].type[static_cast<std::size_t>(star)] = p;
    d[0].zone[0] = d[1].zone[0] = 1.0;
    return d;
  };
  Hypothesis near;
  near.concept.family = ConceptFamily::Near, near.concept.a = square, near.concept.b = star;
  near.concept.distance = 17;
  EXPECT_EQ(grammar::unmet_reason(near, scene(1.0, 25), 0.1, 0.2),
            "the red square and the blue star are read 25.0 px apart, more than 17.0");
  EXPECT_EQ(grammar::unmet_reason(near, scene(0.3, 10), 0.1, 0.2),
            "the red square and the blue star are read where they should be, but too uncertainly to count (p 0.09 "
            "for the pair)");
  Hypothesis offset = near;
  offset.concept.family = ConceptFamily::Offset, offset.concept.dx = -12, offset.concept.tolerance = 4;
  EXPECT_EQ(grammar::unmet_reason(offset, scene(1.0, 25), 0.1, 0.2),
            "the red square is read at (+25.0, +0.0) px from the blue star, not within 4.0 px of (-12.0, +0.0)");
}

// Ten positives of a red square in the yellow zone, one (index `odd`) spoilt by `spoil`. Ten, because the
// zone must stay the top hypothesis: with five, "a red square is present", which the spoilt one meets too,
// is as likely as a zone that four meet.
template <typename Spoil>
Explanation red_square_in_zone_except(int odd, Spoil spoil) {
  std::vector<SceneDetections> positives;
  const worlds::TableShape distractors[] = {worlds::TableShape::Ring, worlds::TableShape::Cross,
                                            worlds::TableShape::Star, worlds::TableShape::Hexagon,
                                            worlds::TableShape::Diamond};
  for (int k = 0; k < 10; ++k) {
    SceneDetections d = detected(zone_scene(type_of(worlds::TableShape::Square, kRed),
                                            type_of(distractors[k % 5], k < 5 ? kGreen : kBlue), 12 + 4.5 * k));
    if (k == odd) spoil(d);
    positives.push_back(d);
  }
  return ConceptPosterior::fit(positives, PosteriorScalars{}).explanation();
}

TEST(ConceptGrammar, AnUnexplainedPositiveSaysWhatTheDetectorReadThere) {
  const int square = type_of(worlds::TableShape::Square, kRed), triangle = type_of(worlds::TableShape::Triangle, kBlue);
  // The red square read as a blue triangle (p 0.96): the reason names the object missing and the misreading.
  const Explanation misread = red_square_in_zone_except(3, [&](SceneDetections& d) {
    d[0].type.fill(0.0);
    d[0].type[static_cast<std::size_t>(square)] = 0.04, d[0].type[static_cast<std::size_t>(triangle)] = 0.96;
  });
  ASSERT_EQ(misread.explained_count(), 9) << misread.text();
  EXPECT_FALSE(misread.explained[3]);
  ASSERT_EQ(misread.reasons.size(), 10u);
  EXPECT_EQ(misread.reasons[3],
            "no red square is read, the likeliest object reads as the blue triangle with p(red square) 0.04");
  EXPECT_NE(misread.text().find("(4: no red square is read"), std::string::npos) << misread.text();
  for (int k : {0, 1, 2, 4, 9}) EXPECT_EQ(misread.reasons[static_cast<std::size_t>(k)], "") << k;
  // The red square read where it is, outside the zone: the reason is the zone.
  const Explanation outside = red_square_in_zone_except(1, [](SceneDetections& d) {
    d[0].x = 48;
    d[0].zone.fill(0.0);
    d[0].zone[0] = 1.0;
  });
  ASSERT_FALSE(outside.explained[1]) << outside.text();
  EXPECT_EQ(outside.reasons[1], "the red square is read outside the pale yellow zone");
  // The reasons survive the file; a record whose reasons do not match its flags is refused, naming the field.
  nlohmann::json j = misread.to_json();
  EXPECT_EQ(Explanation::from_json(JsonField(j, "goal.json", "explanation")).text(), misread.text());
  j["reasons"][3] = "";
  try {
    Explanation::from_json(JsonField(j, "goal.json", "explanation"));
    ADD_FAILURE() << "an unexplained positive without a reason was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reasons[3]"), std::string::npos) << e.what();
  }
  j["reasons"] = {"", "", ""};
  EXPECT_THROW(Explanation::from_json(JsonField(j, "goal.json", "explanation")), Error);
  // A record written before there were reasons reads without them, and writes and reads again so.
  j.erase("reasons");
  const Explanation old = Explanation::from_json(JsonField(j, "goal.json", "explanation"));
  EXPECT_TRUE(old.reasons.empty());
  EXPECT_NE(old.text().find("not explained by the top hypothesis"), std::string::npos) << old.text();
  EXPECT_NO_THROW(Explanation::from_json(JsonField(old.to_json(), "goal.json", "explanation")));
}

TEST(ConceptGrammar, ConjunctionsAndCategoriesRoundTripThroughTheFileAndABrokenOneIsRefused) {
  Rng rng(8);
  std::vector<SceneDetections> positives;
  const worlds::CompoundGoal goal = near_and_zone(rng, positives);
  const ConceptPosterior p = ConceptPosterior::fit(positives, PosteriorScalars{});
  const nlohmann::json j = p.to_json();
  const ConceptPosterior q = ConceptPosterior::from_json(JsonField(j, "posterior.json", ""));
  EXPECT_EQ(q.explanation().text(), p.explanation().text());
  const SceneDetections query = detected(worlds::sample_compound_hard_negative(goal, worlds::ConceptSplit::Test, rng));
  EXPECT_EQ(q.log_odds(query), p.log_odds(query));
  // A conjunction the grammar does not have: two atoms about one object, one implying the other.
  nlohmann::json broken = j;
  broken["hypotheses"][0]["concept"] = "and(present(3),zone(3,1))";
  try {
    ConceptPosterior::from_json(JsonField(broken, "posterior.json", ""));
    FAIL() << "an implied atom was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "hypotheses[0].concept") << e.what();
  }
}

}  // namespace
}  // namespace intent::goals
