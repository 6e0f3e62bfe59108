// Goal concepts: names, specs, parsing and the oracle.

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {

namespace {

constexpr std::array<EnumName<ConceptFamily>, 4> kFamilyNames{{{ConceptFamily::Present, "present"},
                                                               {ConceptFamily::Zone, "zone"},
                                                               {ConceptFamily::Near, "near"},
                                                               {ConceptFamily::Offset, "offset"}}};
constexpr std::array<EnumName<ConceptSplit>, 2> kConceptSplitNames{
    {{ConceptSplit::Train, "train"}, {ConceptSplit::Test, "test"}}};

}  // namespace

std::string to_string(ConceptFamily family) { return name_of(kFamilyNames, family); }

ConceptFamily parse_family(const std::string& name, const std::string& field) {
  return value_of(kFamilyNames, name, field);
}

std::string to_string(ConceptSplit split) { return name_of(kConceptSplitNames, split); }

ConceptSplit parse_concept_split(const std::string& name, const std::string& field) {
  return value_of(kConceptSplitNames, name, field);
}

std::string Concept::spec() const {
  std::ostringstream s;
  s << to_string(family) << "(" << a;
  switch (family) {
    case ConceptFamily::Present:
      break;
    case ConceptFamily::Zone:
      s << "," << zone;
      break;
    case ConceptFamily::Near:
      s << "," << b << "," << distance;
      break;
    case ConceptFamily::Offset:
      s << "," << b << "," << dx << "," << dy << "," << tolerance;
      break;
  }
  s << ")";
  return s.str();
}

std::string Concept::describe() const {
  char buf[160];
  const std::string A = describe_object_type(a);
  switch (family) {
    case ConceptFamily::Present:
      return A + " on the table";
    case ConceptFamily::Zone:
      return A + " inside the " + zone_colour_name(zone) + " zone";
    case ConceptFamily::Near:
      std::snprintf(buf, sizeof buf, " within %g px of the ", distance);
      return A + buf + describe_object_type(b);
    case ConceptFamily::Offset:
      std::snprintf(buf, sizeof buf, " at (%+g, %+g) px from the ", dx, dy);
      return A + buf + describe_object_type(b) + " (±" + std::to_string(static_cast<int>(tolerance)) + " px)";
  }
  return "";
}

Concept parse_concept(const std::string& spec, const std::string& field) {
  const auto open = spec.find('('), close = spec.rfind(')');
  if (open == std::string::npos || close != spec.size() - 1)
    throw Error("", field,
                "expected e.g. present(3), zone(3,1), near(3,17,14) or offset(3,17,16,0,4), got '" + spec + "'");
  Concept c;
  c.family = parse_family(spec.substr(0, open), field);
  std::vector<double> v;
  std::stringstream args(spec.substr(open + 1, close - open - 1));
  for (std::string item; std::getline(args, item, ',');) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(x))
      throw Error("", field, "expected numbers between the parentheses of '" + spec + "', got '" + item + "'");
    v.push_back(x);
  }
  const std::size_t want[] = {1, 2, 3, 5};
  if (v.size() != want[static_cast<int>(c.family)])
    throw Error("", field,
                to_string(c.family) + " takes " + std::to_string(want[static_cast<int>(c.family)]) +
                    " arguments, got " + std::to_string(v.size()) + " in '" + spec + "'");
  auto type = [&](double x) {
    if (x != std::floor(x) || x < 0 || x >= kTabletopTypes)
      throw Error("", field, "expected object types in [0, 63] in '" + spec + "'");
    return static_cast<int>(x);
  };
  c.a = type(v[0]);
  if (c.family == ConceptFamily::Zone) {
    if (v[1] != std::floor(v[1]) || v[1] < 0 || v[1] >= kZoneColours)
      throw Error("", field, "expected a zone colour in [0, 3] in '" + spec + "'");
    c.zone = static_cast<int>(v[1]);
  }
  if (c.family == ConceptFamily::Near || c.family == ConceptFamily::Offset) {
    c.b = type(v[1]);
    if (c.b == c.a) throw Error("", field, "A and B must be different object types in '" + spec + "'");
  }
  if (c.family == ConceptFamily::Near) {
    c.distance = v[2];
    if (c.distance < kObjectSeparation || c.distance > 40)
      throw Error("", field, "expected a distance in [12, 40] px in '" + spec + "'");
  }
  if (c.family == ConceptFamily::Offset) {
    c.dx = v[2], c.dy = v[3], c.tolerance = v[4];
    if (std::hypot(c.dx, c.dy) < kObjectSeparation || std::hypot(c.dx, c.dy) > 30)
      throw Error("", field, "expected an offset of length in [12, 30] px in '" + spec + "'");
    if (c.tolerance < 1 || c.tolerance > 10)
      throw Error("", field, "expected a tolerance in [1, 10] px in '" + spec + "'");
  }
  return c;
}

bool concept_holds(const Concept& c, const TabletopScene& scene) {
  const TableObject* a = scene.find(c.a);
  if (!a) return false;
  switch (c.family) {
    case ConceptFamily::Present:
      return true;
    case ConceptFamily::Zone:
      for (const TableZone& z : scene.zones)
        if (z.colour == c.zone && z.contains(a->x, a->y)) return true;
      return false;
    case ConceptFamily::Near: {
      const TableObject* b = scene.find(c.b);
      return b && std::hypot(a->x - b->x, a->y - b->y) <= c.distance;
    }
    case ConceptFamily::Offset: {
      const TableObject* b = scene.find(c.b);
      return b && std::hypot(a->x - (b->x + c.dx), a->y - (b->y + c.dy)) <= c.tolerance;
    }
  }
  return false;
}

double placement_error(const Concept& c, const TabletopScene& scene) {
  constexpr double kMissing = std::numeric_limits<double>::infinity();
  const TableObject* a = scene.find(c.a);
  if (!a) return kMissing;
  const TableObject* b = c.family == ConceptFamily::Near || c.family == ConceptFamily::Offset ? scene.find(c.b) : a;
  if (!b) return kMissing;
  switch (c.family) {
    case ConceptFamily::Present:
      return 0.0;
    case ConceptFamily::Zone: {
      double error = kMissing;
      for (const TableZone& z : scene.zones)
        if (z.colour == c.zone)
          error = std::min(
              error, std::hypot(std::max({z.x0 - a->x, a->x - z.x1, 0.0}), std::max({z.y0 - a->y, a->y - z.y1, 0.0})));
      return error;
    }
    case ConceptFamily::Near:
      return std::max(0.0, std::hypot(a->x - b->x, a->y - b->y) - c.distance);
    case ConceptFamily::Offset:
      return std::max(0.0, std::hypot(a->x - (b->x + c.dx), a->y - (b->y + c.dy)) - c.tolerance);
  }
  return kMissing;
}

}  // namespace intent::worlds
