// Tabletop object types and zone colours: names, checks, the held-out types.
// Rendering, concepts, sampling and the scene format have files of their own
// (tabletop_render.cpp, tabletop_concepts.cpp, tabletop_sampling.cpp, tabletop_io.cpp).

#include "intent/worlds/tabletop.hpp"

#include <string>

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

DescriptorLevel level_of(int d) {
  if (d < 0 || d >= kObjectDescriptors)
    throw Error(
        "", "descriptor",
        "expected an object descriptor in [0, " + std::to_string(kObjectDescriptors) + "), got " + std::to_string(d));
  return d < kColourDescriptor  ? DescriptorLevel::Type
         : d < kShapeDescriptor ? DescriptorLevel::Colour
                                : DescriptorLevel::Shape;
}

bool descriptor_matches(int d, int type) {
  switch (level_of(d)) {
    case DescriptorLevel::Type:
      return d == type;
    case DescriptorLevel::Colour:
      return colour_of(type) == d - kColourDescriptor;
    case DescriptorLevel::Shape:
      return static_cast<int>(shape_of(type)) == d - kShapeDescriptor;
  }
  return false;
}

bool descriptors_disjoint(int a, int b) {
  for (int t = 0; t < kTabletopTypes; ++t)
    if (descriptor_matches(a, t) && descriptor_matches(b, t)) return false;
  return true;
}

int descriptor_types(int d) { return level_of(d) == DescriptorLevel::Type ? 1 : kTabletopTypes / kTabletopColours; }

std::string describe_descriptor(int d) {
  switch (level_of(d)) {
    case DescriptorLevel::Type:
      return describe_object_type(d);
    case DescriptorLevel::Colour:
      return std::string(kColourNames[d - kColourDescriptor]) + " object";
    case DescriptorLevel::Shape:
      return std::string(kShapeNames[d - kShapeDescriptor]) + " (any colour)";
  }
  return "";
}

std::string descriptor_token(int d) {
  switch (level_of(d)) {
    case DescriptorLevel::Type:
      return std::to_string(d);
    case DescriptorLevel::Colour:
      return kColourNames[d - kColourDescriptor];
    case DescriptorLevel::Shape:
      return kShapeNames[d - kShapeDescriptor];
  }
  return "";
}

int parse_descriptor(const std::string& token, const std::string& field) {
  for (int d = kColourDescriptor; d < kObjectDescriptors; ++d)
    if (token == descriptor_token(d)) return d;
  std::size_t used = 0;
  int type = -1;
  try {
    type = std::stoi(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size() || type < 0 || type >= kTabletopTypes)
    throw Error("", field,
                "expected an object type in [0, 63], a colour (red, green, ..., white) or a shape (circle, ring, "
                "..., star), got '" +
                    token + "'");
  return type;
}

const TableObject* TabletopScene::find(int descriptor) const {
  for (const TableObject& o : objects)
    if (descriptor_matches(descriptor, o.type)) return &o;
  return nullptr;
}

}  // namespace intent::worlds
