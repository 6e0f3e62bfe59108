// Sampling concepts and scenes: positives, hard and random negatives.

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "worlds/tabletop.hpp"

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

bool fits(double x, double y) {
  constexpr double lo = kPlacementMargin, hi = kTabletopPx - kPlacementMargin;
  return x >= lo && x <= hi && y >= lo && y <= hi;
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
  if (!fits(x, y) || !clear_of(s, x, y)) return false;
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

// One attempt at a scene with the concept's objects where the relation holds
// (`positive`) or is violated; false when the layout did not fit.
bool try_scene(const Concept& c, ConceptSplit split, bool positive, Rng& rng, TabletopScene& s) {
  s = empty_scene(rng);
  const int total = total_objects(rng);
  switch (c.family) {
    case ConceptFamily::Present: {
      add_zones(s, static_cast<int>(rng.below(3)), rng);
      int a = c.a;
      if (!positive) {  // a look-alike: the same shape or the same colour
        const int shape = c.a / kTabletopColours, colour = c.a % kTabletopColours;
        do {
          a = rng.below(2) ? shape * kTabletopColours + static_cast<int>(rng.below(kTabletopColours))
                           : static_cast<int>(rng.below(kTabletopShapes)) * kTabletopColours + colour;
        } while (a == c.a || (split == ConceptSplit::Train && is_held_out_type(a)));
      }
      if (!place(s, a, rng)) return false;
      add_distractors(s, total, split, rng, {c.a});
      break;
    }
    case ConceptFamily::Zone: {
      s.zones.push_back(random_zone(c.zone, rng));
      add_zones(s, static_cast<int>(rng.below(2)), rng, c.zone);
      const TableZone z = s.zones[0];
      auto inside = [&](double x, double y) {
        return x >= z.x0 + 2 && x <= z.x1 - 2 && y >= z.y0 + 2 && y <= z.y1 - 2;
      };
      auto outside = [&](double x, double y) { return x < z.x0 - 3 || x > z.x1 + 3 || y < z.y0 - 3 || y > z.y1 + 3; };
      if (!(positive ? place(s, c.a, rng, inside) : place(s, c.a, rng, outside))) return false;
      add_distractors(s, total, split, rng, {c.a});
      break;
    }
    case ConceptFamily::Near:
    case ConceptFamily::Offset: {
      add_zones(s, static_cast<int>(rng.below(3)), rng);
      if (!place(s, c.b, rng)) return false;
      const TableObject b = s.objects.back();
      if (c.family == ConceptFamily::Near) {
        auto near = [&](double x, double y) { return std::hypot(x - b.x, y - b.y) <= c.distance - 1.5; };
        auto far = [&](double x, double y) { return std::hypot(x - b.x, y - b.y) >= c.distance + 5; };
        if (!(positive ? place(s, c.a, rng, near) : place(s, c.a, rng, far))) return false;
      } else if (positive) {
        const double r = 0.8 * c.tolerance * std::sqrt(rng.uniform()), t = 2 * M_PI * rng.uniform();
        if (!place_at(s, c.a, b.x + c.dx + r * std::cos(t), b.y + c.dy + r * std::sin(t))) return false;
      } else {
        // Half the hard negatives put A at a wrong offset of the same length
        // (mirrored or turned 90°): the relation, not the distance, is wrong.
        const int how = static_cast<int>(rng.below(4));
        const double ox[] = {-c.dx, -c.dy, c.dy}, oy[] = {-c.dy, c.dx, -c.dx};
        auto wrong = [&](double x, double y) {
          return std::hypot(x - (b.x + c.dx), y - (b.y + c.dy)) >= c.tolerance + 4;
        };
        if (how < 3) {
          if (!place_at(s, c.a, b.x + ox[how], b.y + oy[how])) return false;
        } else if (!place(s, c.a, rng, wrong)) {
          return false;
        }
      }
      add_distractors(s, total, split, rng, {c.a, c.b});
      break;
    }
  }
  shuffle_objects(s, rng);
  return concept_holds(c, s) == positive;
}

TabletopScene sample_scene(const Concept& c, ConceptSplit split, bool positive, Rng& rng) {
  TabletopScene s;
  for (int attempt = 0; attempt < 1000; ++attempt)
    if (try_scene(c, split, positive, rng, s)) return s;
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
  if (rng.below(2) == 0) return sample_hard_negative(c, split, rng);
  for (;;) {
    TabletopScene s = sample_random_scene(split, rng);
    if (!concept_holds(c, s)) return s;
  }
}

}  // namespace intent::worlds
