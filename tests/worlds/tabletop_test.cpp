// Tabletop scenes and goal concepts: the samplers produce what the oracle
// says, the splits keep held-out object types out of training, and the
// formats round-trip and reject bad input.

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/worlds/tabletop.hpp"
#include "intent/worlds/tabletop_compound.hpp"

namespace intent::worlds {
namespace {

TEST(Tabletop, HeldOutTypesCoverEveryShapeAndColourOnce) {
  std::set<int> shapes, colours;
  int count = 0;
  for (int t = 0; t < kTabletopTypes; ++t)
    if (is_held_out_type(t)) ++count, shapes.insert(t / kTabletopColours), colours.insert(t % kTabletopColours);
  EXPECT_EQ(count, 8);
  EXPECT_EQ(shapes.size(), 8u);
  EXPECT_EQ(colours.size(), 8u);
}

TEST(Tabletop, TheOracleDecidesHandBuiltScenesAtTheirBoundaries) {
  // The samplers are checked against the oracle below; here the oracle itself
  // meets scenes whose answers are known by construction.
  TabletopScene s;
  s.objects = {{3, 20, 20}, {17, 33, 20}};  // A (type 3) and B (type 17), 13 px apart on a row
  s.zones = {{1, 10, 10, 20, 30}};          // zone colour 1: x in [10, 20], y in [10, 30]
  EXPECT_TRUE(concept_holds(parse_concept("present(3)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("present(4)"), s));
  // Zone: A's centre on the zone's edge x = 20 is inside; moved past it, not;
  // a zone of another colour never counts.
  EXPECT_TRUE(concept_holds(parse_concept("zone(3,1)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("zone(3,2)"), s));
  s.objects[0].x = 20.01;
  EXPECT_FALSE(concept_holds(parse_concept("zone(3,1)"), s));
  s.objects[0].x = 20;
  // Near: the distance is inclusive (exactly 13 px holds, 12 does not).
  EXPECT_TRUE(concept_holds(parse_concept("near(3,17,13)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("near(3,17,12)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("near(3,18,20)"), s)) << "no object of type 18";
  // Offset: A at B + (dx, dy) within the tolerance, inclusive; direction matters.
  EXPECT_TRUE(concept_holds(parse_concept("offset(3,17,-13,0,1)"), s));
  EXPECT_TRUE(concept_holds(parse_concept("offset(3,17,-16,0,3)"), s));  // 3 px off, tolerance 3
  EXPECT_FALSE(concept_holds(parse_concept("offset(3,17,-16,0,2)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("offset(3,17,13,0,4)"), s));  // A is left of B, not right
  // The first object of a type is the one a concept is about.
  s.objects.push_back({3, 60, 60});
  EXPECT_TRUE(concept_holds(parse_concept("near(3,17,13)"), s));
}

TEST(Tabletop, PositivesSatisfyTheConceptAndNegativesDoNot) {
  for (ConceptFamily family : kConceptFamilies)
    for (ConceptSplit split : {ConceptSplit::Train, ConceptSplit::Test})
      for (int k = 0; k < 10; ++k) {
        Rng rng = Rng(1).split(static_cast<int>(family)).split(static_cast<int>(split)).split(k);
        const Concept c = sample_concept(family, split, rng);
        EXPECT_EQ(is_held_out_type(c.a), split == ConceptSplit::Test) << c.spec();
        for (int i = 0; i < 5; ++i) {
          const TabletopScene pos = sample_positive(c, split, rng), hard = sample_hard_negative(c, split, rng);
          const TabletopScene neg = sample_negative(c, split, rng);
          EXPECT_TRUE(concept_holds(c, pos)) << c.spec();
          EXPECT_FALSE(concept_holds(c, hard)) << c.spec();
          EXPECT_FALSE(concept_holds(c, neg)) << c.spec();
          for (const TabletopScene* s : {&pos, &hard, &neg}) {
            EXPECT_GE(s->objects.size(), 2u);
            EXPECT_LE(s->objects.size(), 4u);
            for (const TableObject& o : s->objects) {
              if (split == ConceptSplit::Train) {
                EXPECT_FALSE(is_held_out_type(o.type)) << c.spec();
              }
            }
          }
          // Hard negatives keep B; present's replace A by a look-alike.
          if (family == ConceptFamily::Present) {
            EXPECT_EQ(hard.find(c.a), nullptr);
          }
          if (c.b >= 0) {
            EXPECT_NE(hard.find(c.b), nullptr) << c.spec();
          }
        }
      }
}

// Whether `scene` holds a look-alike of A (same shape or colour, another type)
// that would satisfy the concept in A's place.
bool look_alike_satisfies(const Concept& c, const TabletopScene& scene) {
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const int t = scene.objects[k].type;
    if (t == c.a || (shape_of(t) != shape_of(c.a) && colour_of(t) != colour_of(c.a))) continue;
    // The look-alike becomes A, and A (if present) something else.
    TabletopScene swapped = scene;
    for (TableObject& o : swapped.objects)
      if (o.type == c.a) o.type = -1;
    swapped.objects[k].type = c.a;
    if (concept_holds(c, swapped)) return true;
  }
  return false;
}

TEST(Tabletop, HardNegativesMissNarrowlyClearlyOrByIdentityAndPositivesReachTheBoundary) {
  for (const char* spec : {"zone(3,1)", "near(3,17,17)", "offset(3,17,17,0,4)", "offset(3,17,12,-12,4)"}) {
    const Concept c = parse_concept(spec);
    Rng rng(8);
    int identity = 0, near_miss = 0, clear = 0;
    constexpr int kScenes = 300;
    for (int i = 0; i < kScenes; ++i) {
      const TabletopScene s = sample_hard_negative(c, ConceptSplit::Train, rng);
      const double error = placement_error(c, s);
      if (look_alike_satisfies(c, s))
        ++identity;
      else if (error > 0 && error <= 4.0)
        ++near_miss;
      else
        ++clear;
    }
    // Drawn 3/10, 2/5, 3/10.
    EXPECT_GT(identity, kScenes / 5) << spec;
    EXPECT_GT(near_miss, kScenes / 4) << spec;
    EXPECT_GT(clear, kScenes / 5) << spec;
    // Positives come close to the boundary: within 0.5 px (zone, near) or 5% of the tolerance (offset).
    double closest = 1e9;
    for (int i = 0; i < kScenes; ++i) {
      const TabletopScene s = sample_positive(c, ConceptSplit::Train, rng);
      const TableObject* a = s.find(c.a);
      const TableObject* b = c.b >= 0 ? s.find(c.b) : nullptr;
      double margin = 0;
      if (c.family == ConceptFamily::Zone) {
        const TableZone& z = s.zones[0];
        margin = std::min({a->x - z.x0, z.x1 - a->x, a->y - z.y0, z.y1 - a->y});
      } else if (c.family == ConceptFamily::Near) {
        margin = c.distance - std::hypot(a->x - b->x, a->y - b->y);
      } else {
        margin = c.tolerance - std::hypot(a->x - (b->x + c.dx), a->y - (b->y + c.dy));
      }
      EXPECT_GE(margin, 0.2 - 1e-9) << spec;
      closest = std::min(closest, margin);
    }
    EXPECT_LT(closest, 1.0) << spec;
  }
}

TEST(Tabletop, PresentPositivesSometimesHoldALookAlikeBesideA) {
  const Concept c = parse_concept("present(3)");
  Rng rng(2);
  int with = 0;
  for (int i = 0; i < 90; ++i) {
    const TabletopScene s = sample_positive(c, ConceptSplit::Train, rng);
    for (const TableObject& o : s.objects)
      with += o.type != c.a && (shape_of(o.type) == shape_of(c.a) || colour_of(o.type) == colour_of(c.a));
  }
  EXPECT_GT(with, 20);  // one in three by construction, more by chance
}

TEST(Tabletop, ShiftedScenesKeepObjectsOnTheTableAndConceptsTheirTruth) {
  Rng rng(6);
  bool moved = false;
  for (ConceptFamily family : kConceptFamilies)
    for (int k = 0; k < 20; ++k) {
      const Concept c = sample_concept(family, ConceptSplit::Train, rng);
      const TabletopScene s =
          k % 2 ? sample_positive(c, ConceptSplit::Train, rng) : sample_hard_negative(c, ConceptSplit::Train, rng);
      const TabletopScene t = shifted_on_table(s, 8, rng);
      EXPECT_EQ(concept_holds(c, t), concept_holds(c, s)) << c.spec();
      const double dx = t.objects[0].x - s.objects[0].x, dy = t.objects[0].y - s.objects[0].y;
      EXPECT_LE(std::abs(dx), 8.0 + 1e-9);
      EXPECT_LE(std::abs(dy), 8.0 + 1e-9);
      EXPECT_NEAR(dx, std::round(dx), 1e-9);
      moved = moved || dx != 0 || dy != 0;
      for (const TableObject& o : t.objects) {
        EXPECT_GE(std::min(o.x, o.y), kPlacementMargin - 1e-9) << c.spec();
        EXPECT_LE(std::max(o.x, o.y), kTabletopPx - kPlacementMargin + 1e-9) << c.spec();
      }
    }
  EXPECT_TRUE(moved);
}

TEST(Tabletop, PlacementErrorIsZeroWhereTheConceptHoldsAndTheDistanceToThereElsewhere) {
  TabletopScene s;
  s.objects = {{3, 20, 20}, {17, 36, 20}};  // 16 px apart on a row
  s.zones = {{1, 10, 10, 18, 30}};          // A is 2 px right of the zone
  EXPECT_DOUBLE_EQ(placement_error(parse_concept("zone(3,1)"), s), 2.0);
  EXPECT_EQ(placement_error(parse_concept("zone(3,2)"), s), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(placement_error(parse_concept("near(3,17,16)"), s), 0.0);
  EXPECT_DOUBLE_EQ(placement_error(parse_concept("near(3,17,13)"), s), 3.0);
  EXPECT_DOUBLE_EQ(placement_error(parse_concept("offset(3,17,-16,0,4)"), s), 0.0);
  EXPECT_DOUBLE_EQ(placement_error(parse_concept("offset(3,17,-22,0,4)"), s), 2.0);
  EXPECT_EQ(placement_error(parse_concept("present(5)"), s), std::numeric_limits<double>::infinity());
  // Zero exactly where the oracle says yes, on sampled scenes too.
  Rng rng(3);
  for (ConceptFamily family : kConceptFamilies)
    for (int k = 0; k < 10; ++k) {
      const Concept c = sample_concept(family, ConceptSplit::Test, rng);
      const TabletopScene t =
          k % 2 ? sample_positive(c, ConceptSplit::Test, rng) : sample_negative(c, ConceptSplit::Test, rng);
      EXPECT_EQ(placement_error(c, t) == 0.0, concept_holds(c, t)) << c.spec();
    }
}

TEST(Tabletop, OffsetPositivesDifferInAbsolutePosition) {
  Rng rng(4);
  const Concept c = parse_concept("offset(3,17,16,0,4)");
  double lo = 64, hi = 0;
  for (int i = 0; i < 30; ++i) {
    const TabletopScene s = sample_positive(c, ConceptSplit::Train, rng);
    lo = std::min(lo, s.find(3)->x), hi = std::max(hi, s.find(3)->x);
  }
  EXPECT_GT(hi - lo, 25.0);
}

TEST(Tabletop, RenderingIsDeterministicAndShowsTheObjects) {
  Rng rng(5);
  const TabletopScene s = sample_random_scene(ConceptSplit::Train, rng);
  const cv::Mat a = render_tabletop(s), b = render_tabletop(s);
  ASSERT_EQ(a.rows, kTabletopPx);
  ASSERT_EQ(a.cols, kTabletopPx);
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  TabletopScene bare = s;
  bare.objects.clear();
  const cv::Mat table = render_tabletop(bare);
  for (const TableObject& o : s.objects) {  // each object changes the pixel at its centre
    const cv::Vec3b p = a.at<cv::Vec3b>(static_cast<int>(o.y), static_cast<int>(o.x)),
                    q = table.at<cv::Vec3b>(static_cast<int>(o.y), static_cast<int>(o.x));
    EXPECT_GT(cv::norm(cv::Vec3d(p[0], p[1], p[2]) - cv::Vec3d(q[0], q[1], q[2])), 20.0)
        << describe_object_type(o.type);
  }
}

TEST(Tabletop, ConceptSpecsRoundTripAndBadSpecsNameTheProblem) {
  for (ConceptFamily family : kConceptFamilies) {
    Rng rng(6);
    const Concept c = sample_concept(family, ConceptSplit::Test, rng);
    EXPECT_EQ(parse_concept(c.spec()).spec(), c.spec());
    EXPECT_FALSE(c.describe().empty());
  }
  // Colours and shapes by name; A and B must be objects no type fits both of.
  for (const char* spec : {"zone(yellow,3)", "near(hexagon,17,14)", "offset(red,blue,16,0,4)", "present(star)"})
    EXPECT_EQ(parse_concept(spec).spec(), spec);
  EXPECT_EQ(parse_concept("zone(yellow,3)").describe(), "yellow object inside the pale yellow zone");
  for (const char* bad : {"present", "present(64)", "zone(3)", "zone(3,9)", "near(3,3,14)", "near(3,4,200)",
                          "offset(3,4,1,1,4)", "offset(3,4,16,0,0)", "nearby(1,2,3)", "present(x)", "present(1.5)",
                          "near(red,0,14)", "near(circle,red,14)", "zone(purple,1)", "zone(yellow,red)"}) {
    try {
      parse_concept(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "concept") << e.what();
    }
  }
}

TEST(Tabletop, CategoryConceptsHoldForAnyObjectOfTheirColourOrShapeAndTheirSamplersAgree) {
  // Positives draw A's type afresh from the descriptor; negatives hold no fitting object where the concept needs
  // one; the oracle judges by the descriptor.
  for (DescriptorLevel level : {DescriptorLevel::Colour, DescriptorLevel::Shape})
    for (ConceptFamily family : kConceptFamilies) {
      Rng rng(21);
      const Concept c = sample_concept(family, ConceptSplit::Test, rng, level);
      ASSERT_EQ(level_of(c.a), level) << c.spec();
      std::set<int> types;
      for (int k = 0; k < 12; ++k) {
        const TabletopScene positive = sample_positive(c, ConceptSplit::Test, rng);
        ASSERT_TRUE(concept_holds(c, positive)) << c.spec();
        for (const TableObject& o : positive.objects)
          if (descriptor_matches(c.a, o.type)) types.insert(o.type);
        EXPECT_FALSE(concept_holds(c, sample_hard_negative(c, ConceptSplit::Test, rng))) << c.spec();
      }
      EXPECT_GE(types.size(), 3u) << c.spec() << ": positives of a category show several of its types";
    }
  // The oracle: a zone concept of a colour holds for whichever object of that colour is in the zone.
  TabletopScene s;
  s.zones = {{1, 0, 0, 30, 64}};
  s.objects = {{2 * 8 + 3, 10, 10}, {5 * 8 + 0, 50, 50}};  // a yellow square in the zone, a red cross outside
  EXPECT_TRUE(concept_holds(parse_concept("zone(yellow,1)"), s));
  EXPECT_TRUE(concept_holds(parse_concept("zone(square,1)"), s));
  EXPECT_FALSE(concept_holds(parse_concept("zone(red,1)"), s));
  EXPECT_EQ(placement_error(parse_concept("zone(cross,1)"), s), 20.0);
}

TEST(Tabletop, CompoundGoalsSamplersAgreeWithTheirOracleAndHardNegativesBreakExactlyOneAtom) {
  for (CompoundKind kind :
       {CompoundKind::NearAndZone, CompoundKind::Between, CompoundKind::LeftOf, CompoundKind::SameTypePair}) {
    Rng rng(17);
    const CompoundGoal g = sample_compound_goal(kind, ConceptSplit::Test, rng);
    EXPECT_EQ(g.atoms().size(), kind == CompoundKind::NearAndZone ? 2u : 0u) << g.spec();
    int only_near = 0, only_zone = 0;
    for (int k = 0; k < 20; ++k) {
      EXPECT_TRUE(g.holds(sample_compound_positive(g, ConceptSplit::Test, rng))) << g.spec();
      const TabletopScene hard = sample_compound_hard_negative(g, ConceptSplit::Test, rng);
      EXPECT_FALSE(g.holds(hard)) << g.spec();
      EXPECT_FALSE(g.holds(sample_compound_random_negative(g, ConceptSplit::Test, rng))) << g.spec();
      if (kind == CompoundKind::NearAndZone) {
        const bool near = concept_holds(g.atoms()[0], hard), zone = concept_holds(g.atoms()[1], hard);
        EXPECT_NE(near, zone) << g.spec() << ": a hard negative keeps one atom";
        only_near += near, only_zone += zone;
      } else if (kind == CompoundKind::Between) {
        ASSERT_TRUE(hard.find(g.a) && hard.find(g.b) && hard.find(g.c)) << g.spec();
      } else if (kind == CompoundKind::LeftOf) {
        ASSERT_TRUE(hard.find(g.a) && hard.find(g.b)) << g.spec();
        EXPECT_GT(hard.find(g.a)->x, hard.find(g.b)->x) << g.spec() << ": A right of B";
      } else {  // the pair's two As are in the scene, apart
        EXPECT_EQ(std::count_if(hard.objects.begin(), hard.objects.end(),
                                [&](const TableObject& o) { return o.type == g.a; }),
                  2)
            << g.spec();
      }
    }
    if (kind == CompoundKind::NearAndZone) {
      EXPECT_TRUE(only_near > 3 && only_zone > 3) << only_near << " " << only_zone;
    }
  }
  // between: A on the segment's middle holds, A beside it or beyond its end does not.
  CompoundGoal between;
  between.kind = CompoundKind::Between, between.a = 0, between.b = 9, between.c = 18;
  TabletopScene s;
  s.objects = {{9, 10, 30}, {18, 50, 30}, {0, 30, 32}};
  EXPECT_TRUE(between.holds(s));
  s.objects[2].y = 36;
  EXPECT_FALSE(between.holds(s));
  s.objects[2] = {0, 58, 30};
  EXPECT_FALSE(between.holds(s));
  // left-of at any distance, by at least 4 px; a same-type pair within ρ, whatever lies between.
  CompoundGoal left;
  left.kind = CompoundKind::LeftOf, left.a = 0, left.b = 9;
  s.objects = {{9, 50, 10}, {0, 12, 55}};
  EXPECT_TRUE(left.holds(s));
  s.objects[1].x = 47;
  EXPECT_FALSE(left.holds(s));
  CompoundGoal pair;
  pair.kind = CompoundKind::SameTypePair, pair.a = 0, pair.distance = 20;
  s.objects = {{0, 10, 10}, {9, 20, 10}, {0, 29, 10}};
  EXPECT_TRUE(pair.holds(s));
  EXPECT_EQ(pair.spec(), "pair(0,20)");
  s.objects[2].x = 31;
  EXPECT_FALSE(pair.holds(s));
  s.objects.pop_back();
  EXPECT_FALSE(pair.holds(s)) << "one A is no pair";
}

TEST(Tabletop, SceneJsonRoundTripsAndRejectsBadFields) {
  Rng rng(7);
  const TabletopScene s = sample_positive(parse_concept("zone(3,1)"), ConceptSplit::Train, rng);
  const TabletopScene t = scene_from_json(scene_to_json(s), "s.json");
  EXPECT_EQ(cv::norm(render_tabletop(s), render_tabletop(t), cv::NORM_INF), 0.0);
  nlohmann::json bad = scene_to_json(s);
  bad["objects"][0]["type"] = 99;
  try {
    scene_from_json(bad, "s.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0].type"), std::string::npos) << e.what();
  }
  bad = scene_to_json(s);
  bad["brightness"] = 7;
  EXPECT_THROW(scene_from_json(bad, "s.json"), Error);
}

}  // namespace
}  // namespace intent::worlds
