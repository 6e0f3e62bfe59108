// Tabletop object types and zone colours: names, checks, the held-out types.
// Rendering, concepts, sampling and the scene format have files of their own
// (tabletop_render.cpp, tabletop_concepts.cpp, tabletop_sampling.cpp, tabletop_io.cpp).

#include "intent/worlds/tabletop.hpp"

#include "intent/common/error.hpp"

namespace intent::worlds {
namespace {

const char* const kShapeNames[kTabletopShapes] = {"circle",  "ring",  "square",  "triangle",
                                                  "diamond", "cross", "hexagon", "star"};
const char* const kColourNames[kTabletopColours] = {"red",     "green", "blue",   "yellow",
                                                    "magenta", "cyan",  "orange", "white"};
const char* const kZoneNames[kZoneColours] = {"pale red", "pale green", "pale blue", "pale yellow"};

}  // namespace

void check_object_type(int type) {
  if (type < 0 || type >= kTabletopTypes)
    throw Error("", "type",
                "expected an object type in [0, " + std::to_string(kTabletopTypes) + "), got " + std::to_string(type));
}

void check_zone_colour(int z) {
  if (z < 0 || z >= kZoneColours)
    throw Error("", "zone",
                "expected a zone colour in [0, " + std::to_string(kZoneColours) + "), got " + std::to_string(z));
}

bool is_held_out_type(int type) {
  const int shape = static_cast<int>(shape_of(type));
  return colour_of(type) == (8 - (3 * shape) % 8) % 8;
}

std::string describe_object_type(int type) {
  check_object_type(type);
  return std::string(kColourNames[colour_of(type)]) + " " + kShapeNames[static_cast<int>(shape_of(type))];
}

std::string zone_colour_name(int zone_colour) {
  check_zone_colour(zone_colour);
  return kZoneNames[zone_colour];
}

const TableObject* TabletopScene::find(int type) const {
  for (const TableObject& o : objects)
    if (o.type == type) return &o;
  return nullptr;
}

}  // namespace intent::worlds
