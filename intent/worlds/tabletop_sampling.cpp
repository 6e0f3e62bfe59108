// Sampling concepts and scenes: positives, hard and random negatives.

#include <algorithm>
#include <cmath>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/worlds/tabletop.hpp"
#include "intent/worlds/tabletop_scene_building.hpp"

namespace intent::worlds {
namespace {

using namespace scene_building;  // NOLINT(google-build-using-namespace): the helpers this file is built of

// Near distances and offset lengths: training values, and held-out ones between them.
const double kTrainNear[] = {14, 20}, kTestNear[] = {17};
const double kTrainOffset[] = {14, 20}, kTestOffset[] = {17};
constexpr double kOffsetTolerance = 4.0;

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

// A type that fits `descriptor`, of the split's types (a type: itself).
int type_fitting(int descriptor, ConceptSplit split, Rng& rng) {
  if (level_of(descriptor) == DescriptorLevel::Type) return descriptor;
  for (;;) {
    const int t = random_type(split, rng);
    if (descriptor_matches(descriptor, t)) return t;
  }
}

TabletopScene sample_scene(const Concept& c, ConceptSplit split, bool positive, Rng& rng) {
  // Negatives: near misses 2/5, clear misses 3/10, look-alikes 3/10 (present: look-alikes only).
  const std::uint64_t roll = rng.below(10);
  const Violation violation = c.family == ConceptFamily::Present ? Violation::Identity
                              : roll < 4                         ? Violation::NearMiss
                              : roll < 7                         ? Violation::Far
                                                                 : Violation::Identity;
  TabletopScene s;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // The scene's own types for A and B; whether the concept holds is judged on its descriptors.
    Concept drawn = c;
    drawn.a = type_fitting(c.a, split, rng);
    if (c.b >= 0) drawn.b = type_fitting(c.b, split, rng);
    if (try_scene(drawn, split, positive, violation, rng, s) && concept_holds(c, s) == positive) return s;
  }
  throw Error("", "concept",
              "no " + std::string(positive ? "positive" : "negative") + " scene fits '" + c.spec() + "' on the table");
}

}  // namespace

Concept sample_concept(ConceptFamily family, ConceptSplit split, Rng& rng, DescriptorLevel level) {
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
  const int type_a = c.a;
  if (level == DescriptorLevel::Colour) c.a = kColourDescriptor + colour_of(type_a);
  if (level == DescriptorLevel::Shape) c.a = kShapeDescriptor + static_cast<int>(shape_of(type_a));
  // B: another type; for a colour or shape A, one that A's descriptor does not fit and no look-alike of A's type.
  auto reference = [&] {
    if (level == DescriptorLevel::Type) return random_type(split, rng, {c.a});
    for (;;) {
      const int b = random_type(split, rng, {type_a});
      if (descriptors_disjoint(c.a, b) && colour_of(b) != colour_of(type_a) && shape_of(b) != shape_of(type_a))
        return b;
    }
  };
  switch (family) {
    case ConceptFamily::Present:
      break;
    case ConceptFamily::Zone:
      c.zone = static_cast<int>(rng.below(kZoneColours));
      break;
    case ConceptFamily::Near:
      c.b = reference();
      c.distance = train ? kTrainNear[rng.below(2)] : kTestNear[0];
      break;
    case ConceptFamily::Offset: {
      c.b = reference();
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

std::vector<LabelledScene> concept_scenes(const Concept& concept, ConceptSplit split, int positives, int negatives,
                                          std::uint64_t seed) {
  require_in_range(positives, 0, 10000, "positives");
  require_in_range(negatives, 0, 10000, "negatives");
  Rng rng = Rng(seed).split(0x5ce4e5);
  std::vector<LabelledScene> out;
  for (int i = 0; i < positives; ++i) out.push_back({sample_positive(concept, split, rng), true, "positive"});
  for (int i = 0; i < negatives; ++i)
    out.push_back(i % 2 == 0 ? LabelledScene{sample_hard_negative(concept, split, rng), false, "hard negative"}
                             : LabelledScene{sample_random_negative(concept, split, rng), false, "random negative"});
  return out;
}

Concept named_concept(const std::string& spec_or_index, const std::string& family, ConceptSplit split,
                      std::uint64_t seed) {
  if (!spec_or_index.empty() && spec_or_index.size() < 19 &&
      spec_or_index.find_first_not_of("0123456789") == std::string::npos) {
    Rng rng = Rng(seed).split(std::stoull(spec_or_index));
    return sample_concept(parse_family(family, "concept_family"), split, rng);
  }
  return parse_concept(spec_or_index, "concept");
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
