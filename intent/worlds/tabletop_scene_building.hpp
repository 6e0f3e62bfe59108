#pragma once
// Building tabletop scenes: the placement helpers the concept samplers
// (tabletop_sampling.cpp) and the compound-goal samplers
// (tabletop_compound.cpp) share. Internal to intent/worlds.

#include <algorithm>
#include <cmath>
#include <vector>

#include "intent/common/rng.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds::scene_building {

inline int random_type(ConceptSplit split, Rng& rng, const std::vector<int>& exclude = {}) {
  for (;;) {
    const int t = static_cast<int>(rng.below(kTabletopTypes));
    if (split == ConceptSplit::Train && is_held_out_type(t)) continue;
    if (std::find(exclude.begin(), exclude.end(), t) != exclude.end()) continue;
    return t;
  }
}

inline bool clear_of(const TabletopScene& s, double x, double y) {
  for (const TableObject& o : s.objects)
    if (std::hypot(o.x - x, o.y - y) < kObjectSeparation) return false;
  return true;
}

inline double coordinate(Rng& rng) { return kPlacementMargin + (kTabletopPx - 2 * kPlacementMargin) * rng.uniform(); }

// Places `type` uniformly where it fits and overlaps nothing, accepted by
// `ok`; false when no such place was found.
template <class Ok>
inline bool place(TabletopScene& s, int type, Rng& rng, Ok ok) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double x = coordinate(rng), y = coordinate(rng);
    if (clear_of(s, x, y) && ok(x, y)) {
      s.objects.push_back({type, x, y});
      return true;
    }
  }
  return false;
}
inline bool place(TabletopScene& s, int type, Rng& rng) {
  return place(s, type, rng, [](double, double) { return true; });
}
// At (x, y) exactly when it fits there.
inline bool place_at(TabletopScene& s, int type, double x, double y) {
  if (!placeable(s, x, y)) return false;
  s.objects.push_back({type, x, y});
  return true;
}

inline TabletopScene empty_scene(Rng& rng) {
  TabletopScene s;
  s.seed = rng.next_u64() >> 11;  // 53 bits: exact in JSON readers everywhere
  s.brightness = 0.75 + 0.5 * rng.uniform();
  s.light_x = 0.4 * (rng.uniform() - 0.5);
  s.light_y = 0.4 * (rng.uniform() - 0.5);
  return s;
}

inline TableZone random_zone(int colour, Rng& rng) {
  const double w = 20 + 6 * rng.uniform(), h = 20 + 6 * rng.uniform();
  const double x0 = 2 + (kTabletopPx - 4 - w) * rng.uniform(), y0 = 2 + (kTabletopPx - 4 - h) * rng.uniform();
  return {colour, x0, y0, x0 + w, y0 + h};
}

inline bool overlaps(const TableZone& a, const TableZone& b) {
  return a.x0 < b.x1 + 2 && b.x0 < a.x1 + 2 && a.y0 < b.y1 + 2 && b.y0 < a.y1 + 2;
}

// Up to `count` zones of distinct colours, none overlapping, none of colour `avoid`.
inline void add_zones(TabletopScene& s, int count, Rng& rng, int avoid = -1) {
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
inline void add_distractors(TabletopScene& s, int total, ConceptSplit split, Rng& rng,
                            const std::vector<int>& exclude) {
  std::vector<int> used = exclude;
  for (const TableObject& o : s.objects) used.push_back(o.type);
  while (static_cast<int>(s.objects.size()) < total) {
    const int t = random_type(split, rng, used);
    if (!place(s, t, rng)) return;
    used.push_back(t);
  }
}

inline int total_objects(Rng& rng) { return 2 + static_cast<int>(rng.below(3)); }  // 2–4

// Draws objects in a random order, so that the concept's objects are not always first.
inline void shuffle_objects(TabletopScene& s, Rng& rng) { rng.shuffle(s.objects); }

}  // namespace intent::worlds::scene_building
