// Sampling concepts and scenes: positives, hard and random negatives.

#include <algorithm>
#include <cmath>

#include "intent/common/error.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {
namespace {

// Near distances and offset lengths: training values, and held-out ones between them.
const double kTrainNear[] = {14, 20}, kTestNear[] = {17};
const double kTrainOffset[] = {14, 20}, kTestOffset[] = {17};
constexpr double kOffsetTolerance = 4.0;

int random_type(ConceptSplit split, Rng& rng, const std::vector<int>& exclude = {}) {
  for (;;) {
    const int t = static_cast<int>(rng.below(kTabletopTypes));
    if (split == ConceptSplit::Train && is_held_out_type(t)) continue;
    if (std::find(exclude.begin(), exclude.end(), t) != exclude.end()) continue;
    return t;
  }
}

bool clear_of(const TabletopScene& s, double x, double y) {
  for (const TableObject& o : s.objects)
    if (std::hypot(o.x - x, o.y - y) < kObjectSeparation) return false;
  return true;
}

double coordinate(Rng& rng) { return kPlacementMargin + (kTabletopPx - 2 * kPlacementMargin) * rng.uniform(); }

// Places `type` uniformly where it fits and overlaps nothing, accepted by
// `ok`; false when no such place was found.
template <class Ok>
bool place(TabletopScene& s, int type, Rng& rng, Ok ok) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double x = coordinate(rng), y = coordinate(rng);
    if (clear_of(s, x, y) && ok(x, y)) {
      s.objects.push_back({type, x, y});
      return true;
    }
  }
  return false;
}
bool place(TabletopScene& s, int type, Rng& rng) {
  return place(s, type, rng, [](double, double) { return true; });
}
// At (x, y) exactly when it fits there.
bool place_at(TabletopScene& s, int type, double x, double y) {
  if (!placeable(s, x, y)) return false;
  s.objects.push_back({type, x, y});
  return true;
}

TabletopScene empty_scene(Rng& rng) {
  TabletopScene s;
  s.seed = rng.next_u64() >> 11;  // 53 bits: exact in JSON readers everywhere
  s.brightness = 0.75 + 0.5 * rng.uniform();
  s.light_x = 0.4 * (rng.uniform() - 0.5);
  s.light_y = 0.4 * (rng.uniform() - 0.5);
  return s;
}

TableZone random_zone(int colour, Rng& rng) {
  const double w = 20 + 6 * rng.uniform(), h = 20 + 6 * rng.uniform();
  const double x0 = 2 + (kTabletopPx - 4 - w) * rng.uniform(), y0 = 2 + (kTabletopPx - 4 - h) * rng.uniform();
  return {colour, x0, y0, x0 + w, y0 + h};
}

bool overlaps(const TableZone& a, const TableZone& b) {
  return a.x0 < b.x1 + 2 && b.x0 < a.x1 + 2 && a.y0 < b.y1 + 2 && b.y0 < a.y1 + 2;
}

// Up to `count` zones of distinct colours, none overlapping, none of colour `avoid`.
void add_zones(TabletopScene& s, int count, Rng& rng, int avoid = -1) {
  for (int k = 0; k < count; ++k) {
    const int colour = static_cast<int>(rng.below(kZoneColours));
    if (colour == avoid) continue;
    bool taken = false;
    for (const TableZone& z : s.zones) taken = taken || z.colour == colour;
    if (taken) continue;
    const TableZone z = random_zone(colour, rng);
    bool clear = true;
    for (const TableZone& other : s.zones) clear = clear && !overlaps(z, other);
    if (clear) s.zones.push_back(z);
  }
}

// Distractors up to `total` objects in all, of types not in `exclude`.
void add_distractors(TabletopScene& s, int total, ConceptSplit split, Rng& rng, const std::vector<int>& exclude) {
  std::vector<int> used = exclude;
  for (const TableObject& o : s.objects) used.push_back(o.type);
  while (static_cast<int>(s.objects.size()) < total) {
    const int t = random_type(split, rng, used);
    if (!place(s, t, rng)) return;
    used.push_back(t);
  }
}

int total_objects(Rng& rng) { return 2 + static_cast<int>(rng.below(3)); }  // 2–4

// Draws objects in a random order, so that the concept's objects are not always first.
void shuffle_objects(TabletopScene& s, Rng& rng) { rng.shuffle(s.objects); }

// A look-alike of `type`: the same shape in another colour or the same colour
// in another shape, of the split's types.
int look_alike(int type, ConceptSplit split, Rng& rng) {
  const int shape = type / kTabletopColours, colour = type % kTabletopColours;
  for (;;) {
    const int t = rng.below(2) ? shape * kTabletopColours + static_cast<int>(rng.below(kTabletopColours))
                               : static_cast<int>(rng.below(kTabletopShapes)) * kTabletopColours + colour;
    if (t != type && !(split == ConceptSplit::Train && is_held_out_type(t))) return t;
  }
}

// A point at a uniformly random distance in [r0, r1] and direction from (x, y).
std::pair<double, double> around(double x, double y, double r0, double r1, Rng& rng) {
  const double r = r0 + (r1 - r0) * rng.uniform(), t = 2 * M_PI * rng.uniform();
  return {x + r * std::cos(t), y + r * std::sin(t)};
}

// How a negative breaks the concept (sample_hard_negative draws one).
enum class Violation {
  NearMiss,  ///< A just outside the relation's boundary
  Far,       ///< A clearly outside it (offset: also mirrored or turned 90°)
  Identity,  ///< a look-alike of A satisfies the relation; A is elsewhere or absent
};

// Where A may go for the relation of `c` with reference `b` (zone: the
// concept's zone) to hold (`inside`), to be missed narrowly or clearly.
struct Region {
  const Concept& c;
  const TableObject* b;
  const TableZone* zone;
  // Distance outside the zone box (0 inside), px.
  double zone_gap(double x, double y) const {
    const double gx = std::max({zone->x0 - x, x - zone->x1, 0.0}), gy = std::max({zone->y0 - y, y - zone->y1, 0.0});
    return std::hypot(gx, gy);
  }
  double target_gap(double x, double y) const {
    return c.family == ConceptFamily::Near ? std::hypot(x - b->x, y - b->y) - c.distance
                                           : std::hypot(x - (b->x + c.dx), y - (b->y + c.dy)) - c.tolerance;
  }
  // Positives come within 0.5 px (offset: 5% of the tolerance) of the boundary.
  bool inside(double x, double y) const {
    if (c.family == ConceptFamily::Zone)
      return std::min({x - zone->x0, zone->x1 - x, y - zone->y0, zone->y1 - y}) >= 0.5;
    if (c.family == ConceptFamily::Near) return target_gap(x, y) <= -0.5;
    return target_gap(x, y) <= -0.05 * c.tolerance;
  }
  // Near misses: 0.5–4 px outside the zone or the near distance; offset: tol + 0.5 … 2·tol from the target.
  bool near_miss(double x, double y) const {
    if (c.family == ConceptFamily::Zone) {
      const double g = zone_gap(x, y);
      return g >= 0.5 && g <= 4.0;
    }
    const double g = target_gap(x, y), hi = c.family == ConceptFamily::Near ? 4.0 : c.tolerance;
    return g >= 0.5 && g <= hi;
  }
  bool far(double x, double y) const {
    return c.family == ConceptFamily::Zone ? zone_gap(x, y) > 4.0
                                           : target_gap(x, y) > (c.family == ConceptFamily::Near ? 4.0 : c.tolerance);
  }
};

// Places `type` where the relation holds; offsets are sampled around the target, the rest by rejection.
bool place_inside(TabletopScene& s, int type, const Region& region, Rng& rng) {
  if (region.c.family != ConceptFamily::Offset)
    return place(s, type, rng, [&](double x, double y) { return region.inside(x, y); });
  const double r = 0.95 * region.c.tolerance * std::sqrt(rng.uniform()), t = 2 * M_PI * rng.uniform();
  return place_at(s, type, region.b->x + region.c.dx + r * std::cos(t), region.b->y + region.c.dy + r * std::sin(t));
}

bool place_near_miss(TabletopScene& s, int type, const Region& region, Rng& rng) {
  const Concept& c = region.c;
  if (c.family == ConceptFamily::Offset) {
    // Half along the offset's own direction (the right direction at a wrong length).
    const double g = c.tolerance + 0.5 + (c.tolerance - 0.5) * rng.uniform(), len = std::hypot(c.dx, c.dy);
    if (rng.below(2)) {
      const double k = (rng.below(2) ? len + g : len - g) / len;
      return place_at(s, type, region.b->x + k * c.dx, region.b->y + k * c.dy);
    }
    const auto [x, y] = around(region.b->x + c.dx, region.b->y + c.dy, g, g, rng);
    return place_at(s, type, x, y);
  }
  return place(s, type, rng, [&](double x, double y) { return region.near_miss(x, y); });
}

bool place_far(TabletopScene& s, int type, const Region& region, Rng& rng) {
  const Concept& c = region.c;
  if (c.family == ConceptFamily::Offset && rng.below(4) < 3) {
    // The same length in a wrong direction (mirrored or turned 90°): the relation, not the distance, is wrong.
    const int how = static_cast<int>(rng.below(3));
    const double ox[] = {-c.dx, -c.dy, c.dy}, oy[] = {-c.dy, c.dx, -c.dx};
    return place_at(s, type, region.b->x + ox[how], region.b->y + oy[how]);
  }
  return place(s, type, rng, [&](double x, double y) { return region.far(x, y); });
}

// One attempt at a scene with the concept's objects where it holds
// (`positive`) or is broken by `violation`; false when the layout did not fit.
bool try_scene(const Concept& c, ConceptSplit split, bool positive, Violation violation, Rng& rng, TabletopScene& s) {
  s = empty_scene(rng);
  const int total = total_objects(rng);
  std::vector<int> exclude{c.a};
  if (c.family == ConceptFamily::Present) {
    add_zones(s, static_cast<int>(rng.below(3)), rng);
    // Negatives hold a look-alike instead of A; positives sometimes hold one beside A.
    if (!place(s, positive ? c.a : look_alike(c.a, split, rng), rng)) return false;
    if (positive && rng.below(3) == 0 && !place(s, look_alike(c.a, split, rng), rng)) return false;
  } else {
    TableObject b;
    TableZone zone;
    if (c.family == ConceptFamily::Zone) {
      s.zones.push_back(random_zone(c.zone, rng));
      add_zones(s, static_cast<int>(rng.below(2)), rng, c.zone);
      zone = s.zones[0];
    } else {
      add_zones(s, static_cast<int>(rng.below(3)), rng);
      if (!place(s, c.b, rng)) return false;
      b = s.objects.back();
      exclude.push_back(c.b);
    }
    const Region region{c, &b, &zone};
    if (positive) {
      if (!place_inside(s, c.a, region, rng)) return false;
    } else if (violation == Violation::NearMiss) {
      if (!place_near_miss(s, c.a, region, rng)) return false;
    } else if (violation == Violation::Far) {
      if (!place_far(s, c.a, region, rng)) return false;
    } else {
      if (!place_inside(s, look_alike(c.a, split, rng), region, rng)) return false;
      if (rng.below(2) && !place_far(s, c.a, region, rng)) return false;
    }
  }
  add_distractors(s, total, split, rng, exclude);
  shuffle_objects(s, rng);
  return concept_holds(c, s) == positive;
}

TabletopScene sample_scene(const Concept& c, ConceptSplit split, bool positive, Rng& rng) {
  // Negatives: near misses 2/5, clear misses 3/10, look-alikes 3/10 (present: look-alikes only).
  const std::uint64_t roll = rng.below(10);
  const Violation violation = c.family == ConceptFamily::Present ? Violation::Identity
                              : roll < 4                         ? Violation::NearMiss
                              : roll < 7                         ? Violation::Far
                                                                 : Violation::Identity;
  TabletopScene s;
  for (int attempt = 0; attempt < 1000; ++attempt)
    if (try_scene(c, split, positive, violation, rng, s)) return s;
  throw Error("", "concept",
              "no " + std::string(positive ? "positive" : "negative") + " scene fits '" + c.spec() + "' on the table");
}

}  // namespace

Concept sample_concept(ConceptFamily family, ConceptSplit split, Rng& rng) {
  Concept c;
  c.family = family;
  if (split == ConceptSplit::Train) {
    c.a = random_type(split, rng);
  } else {
    std::vector<int> held_out;
    for (int t = 0; t < kTabletopTypes; ++t)
      if (is_held_out_type(t)) held_out.push_back(t);
    c.a = held_out[rng.below(held_out.size())];
  }
  const bool train = split == ConceptSplit::Train;
  switch (family) {
    case ConceptFamily::Present:
      break;
    case ConceptFamily::Zone:
      c.zone = static_cast<int>(rng.below(kZoneColours));
      break;
    case ConceptFamily::Near:
      c.b = random_type(split, rng, {c.a});
      c.distance = train ? kTrainNear[rng.below(2)] : kTestNear[0];
      break;
    case ConceptFamily::Offset: {
      c.b = random_type(split, rng, {c.a});
      const double length = train ? kTrainOffset[rng.below(2)] : kTestOffset[0];
      const double angle = M_PI / 4 * static_cast<double>(rng.below(8));
      c.dx = std::round(length * std::cos(angle)) + 0.0,
      c.dy = std::round(length * std::sin(angle)) + 0.0;  // + 0: no -0
      c.tolerance = kOffsetTolerance;
      break;
    }
  }
  return c;
}

TabletopScene sample_positive(const Concept& c, ConceptSplit split, Rng& rng) {
  return sample_scene(c, split, true, rng);
}
TabletopScene sample_hard_negative(const Concept& c, ConceptSplit split, Rng& rng) {
  return sample_scene(c, split, false, rng);
}

TabletopScene sample_random_scene(ConceptSplit split, Rng& rng) {
  TabletopScene s = empty_scene(rng);
  add_zones(s, static_cast<int>(rng.below(3)), rng);
  add_distractors(s, 2 + static_cast<int>(rng.below(3)), split, rng, {});
  return s;
}

TabletopScene sample_negative(const Concept& c, ConceptSplit split, Rng& rng) {
  return rng.below(2) == 0 ? sample_hard_negative(c, split, rng) : sample_random_negative(c, split, rng);
}

TabletopScene sample_random_negative(const Concept& c, ConceptSplit split, Rng& rng) {
  for (;;) {
    TabletopScene s = sample_random_scene(split, rng);
    if (!concept_holds(c, s)) return s;
  }
}

bool placeable(const TabletopScene& scene, double x, double y, int except) {
  constexpr double lo = kPlacementMargin, hi = kTabletopPx - kPlacementMargin;
  if (x < lo || y < lo || x > hi || y > hi) return false;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (static_cast<int>(k) != except && std::hypot(scene.objects[k].x - x, scene.objects[k].y - y) < kObjectSeparation)
      return false;
  return true;
}

TabletopScene shifted_on_table(const TabletopScene& scene, int max_shift, Rng& rng) {
  double lo_x = kTabletopPx, hi_x = 0, lo_y = kTabletopPx, hi_y = 0;
  for (const TableObject& o : scene.objects)
    lo_x = std::min(lo_x, o.x), hi_x = std::max(hi_x, o.x), lo_y = std::min(lo_y, o.y), hi_y = std::max(hi_y, o.y);
  // The whole-pixel shifts d on one axis with lo + d >= margin and hi + d <= px - margin, within ±max_shift.
  auto shift = [&](double lo, double hi) {
    const int from = std::max(-max_shift, static_cast<int>(std::ceil(kPlacementMargin - lo)));
    const int to = std::min(max_shift, static_cast<int>(std::floor(kTabletopPx - kPlacementMargin - hi)));
    return from > to ? 0 : from + static_cast<int>(rng.below(static_cast<std::uint64_t>(to - from + 1)));
  };
  const int dx = scene.objects.empty() ? 0 : shift(lo_x, hi_x), dy = scene.objects.empty() ? 0 : shift(lo_y, hi_y);
  TabletopScene out = scene;
  for (TableObject& o : out.objects) o.x += dx, o.y += dy;
  for (TableZone& z : out.zones) z.x0 += dx, z.x1 += dx, z.y0 += dy, z.y1 += dy;
  return out;
}

}  // namespace intent::worlds
