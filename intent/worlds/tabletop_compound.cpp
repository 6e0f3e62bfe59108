// Compound goals: near-and-zone conjunctions, between, left-of and same-type pairs, their oracle and samplers.

#include "intent/worlds/tabletop_compound.hpp"

#include <cmath>
#include <sstream>

#include "intent/common/error.hpp"
#include "intent/worlds/tabletop_scene_building.hpp"

namespace intent::worlds {

using namespace scene_building;  // NOLINT(google-build-using-namespace): the helpers this file is built of

namespace {

constexpr double kBetweenTolerance = 3.0;  // px from the segment
constexpr double kBetweenFrom = 0.25;      // ... a quarter ...
constexpr double kBetweenTo = 0.75;        // ... to three quarters of the way from B to C
constexpr double kLeftOfMargin = 4.0;      // px between A's centre and B's, left-of
constexpr double kPairApart = 6.0;         // px beyond ρ between a same-type pair's hard negative's As
constexpr int kAttempts = 1000;

Concept near_atom(const CompoundGoal& g) {
  Concept c;
  c.family = ConceptFamily::Near;
  c.a = g.a, c.b = g.b, c.distance = g.distance;
  return c;
}

// A's position along the segment from B to C (0 at B, 1 at C) and its distance from the segment's line, px.
std::pair<double, double> along_and_off(const TableObject& a, const TableObject& b, const TableObject& c) {
  const double ux = c.x - b.x, uy = c.y - b.y, length = std::hypot(ux, uy);
  const double t = ((a.x - b.x) * ux + (a.y - b.y) * uy) / (length * length);
  const double off = std::abs((a.x - b.x) * uy - (a.y - b.y) * ux) / length;
  return {t, off};
}

// `s` with one zone of `colour` containing (x, y) at least 0.5 px inside, replacing any other zone it meets.
void put_zone_around(TabletopScene& s, int colour, double x, double y, Rng& rng) {
  const double w = 20 + 6 * rng.uniform(), h = 20 + 6 * rng.uniform();
  auto corner = [&](double centre, double size) {
    const double lo = std::max(2.0, centre - size + 0.5), hi = std::min(kTabletopPx - 2 - size, centre - 0.5);
    return lo + (hi - lo) * rng.uniform();
  };
  const double x0 = corner(x, w), y0 = corner(y, h);
  const TableZone zone{colour, x0, y0, x0 + w, y0 + h};
  std::vector<TableZone> kept{zone};
  for (const TableZone& z : s.zones)
    if (z.colour != colour && !overlaps(z, zone)) kept.push_back(z);
  s.zones = kept;
}

// `s` without zones of `colour` at (x, y), and with one of that colour elsewhere where one fits.
void put_zone_away_from(TabletopScene& s, int colour, double x, double y, Rng& rng) {
  std::vector<TableZone> kept;
  for (const TableZone& z : s.zones)
    if (z.colour != colour) kept.push_back(z);
  s.zones = kept;
  for (int attempt = 0; attempt < 50; ++attempt) {
    const TableZone z = random_zone(colour, rng);
    bool clear = !(x >= z.x0 - 2 && x <= z.x1 + 2 && y >= z.y0 - 2 && y <= z.y1 + 2);
    for (const TableZone& other : s.zones) clear = clear && !overlaps(z, other);
    if (clear) {
      s.zones.push_back(z);
      return;
    }
  }
}

// One attempt at a between scene: A at `t` along the segment from B to C and `off` px beside it.
bool try_between(const CompoundGoal& g, ConceptSplit split, double t, double off, Rng& rng, TabletopScene& s) {
  s = empty_scene(rng);
  add_zones(s, static_cast<int>(rng.below(3)), rng);
  const int total = std::max(3, total_objects(rng));
  if (!place(s, g.b, rng)) return false;
  const TableObject b = s.objects.back();
  const double length = 30 + 14 * rng.uniform(), angle = 2 * M_PI * rng.uniform();
  const double ux = std::cos(angle), uy = std::sin(angle);
  if (!place_at(s, g.c, b.x + length * ux, b.y + length * uy)) return false;
  if (!place_at(s, g.a, b.x + t * length * ux - off * uy, b.y + t * length * uy + off * ux)) return false;
  add_distractors(s, total, split, rng, {g.a, g.b, g.c});
  shuffle_objects(s, rng);
  return true;
}

// One attempt at a left-of scene: A and B anywhere, then A on the left of B (or, `a_left` false, on its right).
bool try_left_of(const CompoundGoal& g, ConceptSplit split, bool a_left, Rng& rng, TabletopScene& s) {
  s = empty_scene(rng);
  add_zones(s, static_cast<int>(rng.below(3)), rng);
  const int total = total_objects(rng);
  if (!place(s, g.a, rng) || !place(s, g.b, rng)) return false;
  TableObject &a = s.objects[0], &b = s.objects[1];
  if ((a.x < b.x) != a_left) std::swap(a.x, b.x), std::swap(a.y, b.y);
  add_distractors(s, total, split, rng, {g.a, g.b});
  shuffle_objects(s, rng);
  return true;
}

// One attempt at a same-type pair scene: A twice, within ρ of each other (`near`) or beyond ρ + 6 px.
bool try_pair(const CompoundGoal& g, ConceptSplit split, bool near, Rng& rng, TabletopScene& s) {
  s = empty_scene(rng);
  add_zones(s, static_cast<int>(rng.below(3)), rng);
  const int total = std::max(3, total_objects(rng));
  if (!place(s, g.a, rng)) return false;
  const TableObject first = s.objects.back();
  if (near) {
    const double d = kObjectSeparation + (g.distance - kObjectSeparation) * rng.uniform(),
                 angle = 2 * M_PI * rng.uniform();
    if (!place_at(s, g.a, first.x + d * std::cos(angle), first.y + d * std::sin(angle))) return false;
  } else if (!place(s, g.a, rng, [&](double x, double y) {
               return std::hypot(x - first.x, y - first.y) > g.distance + kPairApart;
             })) {
    return false;
  }
  add_distractors(s, total, split, rng, {g.a});
  shuffle_objects(s, rng);
  return true;
}

template <class Draw>
TabletopScene first_fitting(const CompoundGoal& g, bool positive, Draw draw) {
  TabletopScene s;
  for (int attempt = 0; attempt < kAttempts; ++attempt)
    if (draw(s) && g.holds(s) == positive) return s;
  throw Error("", "goal",
              "no " + std::string(positive ? "positive" : "negative") + " scene fits '" + g.spec() + "' on the table");
}

}  // namespace

std::string CompoundGoal::spec() const {
  std::ostringstream s;
  if (kind == CompoundKind::Between) {
    s << "between(" << a << "," << b << "," << c << ")";
  } else if (kind == CompoundKind::LeftOf) {
    s << "left_of(" << a << "," << b << ")";
  } else if (kind == CompoundKind::SameTypePair) {
    s << "pair(" << a << "," << distance << ")";
  } else {
    const std::vector<Concept> both = atoms();
    s << "and(" << both[0].spec() << "," << both[1].spec() << ")";
  }
  return s.str();
}

std::vector<Concept> CompoundGoal::atoms() const {
  if (kind != CompoundKind::NearAndZone) return {};
  Concept in_zone;
  in_zone.family = ConceptFamily::Zone;
  in_zone.a = a, in_zone.zone = zone;
  return {near_atom(*this), in_zone};
}

bool CompoundGoal::holds(const TabletopScene& scene) const {
  if (kind == CompoundKind::NearAndZone) {
    for (const Concept& atom : atoms())
      if (!concept_holds(atom, scene)) return false;
    return true;
  }
  if (kind == CompoundKind::SameTypePair) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      for (std::size_t j = i + 1; j < scene.objects.size(); ++j)
        if (scene.objects[i].type == a && scene.objects[j].type == a &&
            std::hypot(scene.objects[i].x - scene.objects[j].x, scene.objects[i].y - scene.objects[j].y) <= distance)
          return true;
    return false;
  }
  if (kind == CompoundKind::LeftOf) {
    const TableObject *oa = scene.find(a), *ob = scene.find(b);
    return oa && ob && oa->x <= ob->x - kLeftOfMargin;
  }
  const TableObject *oa = scene.find(a), *ob = scene.find(b), *oc = scene.find(c);
  if (!oa || !ob || !oc) return false;
  const auto [t, off] = along_and_off(*oa, *ob, *oc);
  return t >= kBetweenFrom && t <= kBetweenTo && off <= kBetweenTolerance;
}

CompoundGoal sample_compound_goal(CompoundKind kind, ConceptSplit split, Rng& rng) {
  CompoundGoal g;
  g.kind = kind;
  const Concept near = sample_concept(ConceptFamily::Near, split, rng);
  g.a = near.a, g.b = near.b;
  if (kind == CompoundKind::NearAndZone || kind == CompoundKind::SameTypePair) g.distance = near.distance;
  if (kind == CompoundKind::NearAndZone) g.zone = static_cast<int>(rng.below(kZoneColours));
  if (kind == CompoundKind::Between) g.c = random_type(split, rng, {g.a, g.b});
  return g;
}

TabletopScene sample_compound_positive(const CompoundGoal& g, ConceptSplit split, Rng& rng) {
  return first_fitting(g, true, [&](TabletopScene& s) {
    if (g.kind == CompoundKind::Between)
      return try_between(g, split, 0.3 + 0.4 * rng.uniform(), 2.5 * (2 * rng.uniform() - 1), rng, s);
    if (g.kind == CompoundKind::LeftOf) return try_left_of(g, split, true, rng, s);
    if (g.kind == CompoundKind::SameTypePair) return try_pair(g, split, true, rng, s);
    s = sample_positive(near_atom(g), split, rng);
    const TableObject* a = s.find(g.a);
    put_zone_around(s, g.zone, a->x, a->y, rng);
    return true;
  });
}

TabletopScene sample_compound_hard_negative(const CompoundGoal& g, ConceptSplit split, Rng& rng) {
  const bool first_way = rng.below(2) == 0;
  return first_fitting(g, false, [&](TabletopScene& s) {
    if (g.kind == CompoundKind::Between) {
      if (first_way)
        return try_between(g, split, 0.3 + 0.4 * rng.uniform(), (rng.below(2) ? 1 : -1) * (6 + 6 * rng.uniform()), rng,
                           s);
      const double beyond = 1.35 + 0.3 * rng.uniform();
      return try_between(g, split, rng.below(2) ? beyond : 1 - beyond, 2.5 * (2 * rng.uniform() - 1), rng, s);
    }
    if (g.kind == CompoundKind::LeftOf) return try_left_of(g, split, false, rng, s);
    if (g.kind == CompoundKind::SameTypePair) return try_pair(g, split, false, rng, s);
    s = sample_positive(near_atom(g), split, rng);
    const TableObject a = *s.find(g.a);
    if (first_way) {  // only the near atom holds
      put_zone_away_from(s, g.zone, a.x, a.y, rng);
      return true;
    }
    put_zone_around(s, g.zone, a.x, a.y, rng);  // only the zone atom holds: B moved beyond ρ + 4 px
    const int b = static_cast<int>(s.find(g.b) - s.objects.data());
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double x = coordinate(rng), y = coordinate(rng);
      if (placeable(s, x, y, b) && std::hypot(x - a.x, y - a.y) > g.distance + 4) {
        s.objects[static_cast<std::size_t>(b)].x = x, s.objects[static_cast<std::size_t>(b)].y = y;
        return true;
      }
    }
    return false;
  });
}

TabletopScene sample_compound_random_negative(const CompoundGoal& g, ConceptSplit split, Rng& rng) {
  return first_fitting(g, false, [&](TabletopScene& s) {
    s = sample_random_scene(split, rng);
    return true;
  });
}

}  // namespace intent::worlds
