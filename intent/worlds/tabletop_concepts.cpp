// Goal concepts: names, specs, parsing and the oracle.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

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
  s << to_string(family) << "(" << descriptor_token(a);
  switch (family) {
    case ConceptFamily::Present:
      break;
    case ConceptFamily::Zone:
      s << "," << zone;
      break;
    case ConceptFamily::Near:
      s << "," << descriptor_token(b) << "," << distance;
      break;
    case ConceptFamily::Offset:
      s << "," << descriptor_token(b) << "," << dx << "," << dy << "," << tolerance;
      break;
  }
  s << ")";
  return s.str();
}

std::string Concept::describe() const {
  char buf[160];
  const std::string A = describe_descriptor(a);
  switch (family) {
    case ConceptFamily::Present:
      return A + " on the table";
    case ConceptFamily::Zone:
      return A + " inside the " + zone_colour_name(zone) + " zone";
    case ConceptFamily::Near:
      std::snprintf(buf, sizeof buf, " within %g px of the ", distance);
      return A + buf + describe_descriptor(b);
    case ConceptFamily::Offset:
      std::snprintf(buf, sizeof buf, " at (%+g, %+g) px from the ", dx, dy);
      return A + buf + describe_descriptor(b) + " (±" + std::to_string(static_cast<int>(tolerance)) + " px)";
  }
  return "";
}

namespace {

// The comma-separated arguments of `spec` between its parentheses, trimmed.
std::vector<std::string> arguments_of(const std::string& spec, std::size_t open, std::size_t close) {
  std::vector<std::string> out;
  std::stringstream args(spec.substr(open + 1, close - open - 1));
  for (std::string item; std::getline(args, item, ',');) {
    const std::size_t from = item.find_first_not_of(" \t"), to = item.find_last_not_of(" \t");
    out.push_back(from == std::string::npos ? "" : item.substr(from, to - from + 1));
  }
  return out;
}

double number_argument(const std::string& item, const std::string& spec, const std::string& field) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != item.size() || !std::isfinite(x))
    throw Error("", field, "expected a number in '" + spec + "', got '" + item + "'");
  return x;
}

}  // namespace

Concept parse_concept(const std::string& spec, const std::string& field) {
  const auto open = spec.find('('), close = spec.rfind(')');
  if (open == std::string::npos || close != spec.size() - 1)
    throw Error("", field,
                "expected e.g. present(3), zone(yellow,1), near(3,17,14) or offset(3,17,16,0,4), got '" + spec + "'");
  Concept c;
  c.family = parse_family(spec.substr(0, open), field);
  const std::vector<std::string> v = arguments_of(spec, open, close);
  const std::size_t want[] = {1, 2, 3, 5};
  if (v.size() != want[static_cast<int>(c.family)])
    throw Error("", field,
                to_string(c.family) + " takes " + std::to_string(want[static_cast<int>(c.family)]) +
                    " arguments, got " + std::to_string(v.size()) + " in '" + spec + "'");
  auto number = [&](std::size_t i) { return number_argument(v[i], spec, field); };
  c.a = parse_descriptor(v[0], field);
  if (c.family == ConceptFamily::Zone) {
    const double z = number(1);
    if (z != std::floor(z) || z < 0 || z >= kZoneColours)
      throw Error("", field, "expected a zone colour in [0, 3] in '" + spec + "'");
    c.zone = static_cast<int>(z);
  }
  if (c.family == ConceptFamily::Near || c.family == ConceptFamily::Offset) {
    c.b = parse_descriptor(v[1], field);
    if (!descriptors_disjoint(c.a, c.b))
      throw Error("", field, "A and B must name objects no type fits both of, in '" + spec + "'");
  }
  if (c.family == ConceptFamily::Near) {
    c.distance = number(2);
    if (c.distance < kObjectSeparation || c.distance > 40)
      throw Error("", field, "expected a distance in [12, 40] px in '" + spec + "'");
  }
  if (c.family == ConceptFamily::Offset) {
    c.dx = number(2), c.dy = number(3), c.tolerance = number(4);
    if (std::hypot(c.dx, c.dy) < kObjectSeparation || std::hypot(c.dx, c.dy) > 30)
      throw Error("", field, "expected an offset of length in [12, 30] px in '" + spec + "'");
    if (c.tolerance < 1 || c.tolerance > 10)
      throw Error("", field, "expected a tolerance in [1, 10] px in '" + spec + "'");
  }
  return c;
}

namespace {

// How far A at `a` is from where `c` holds with B at `b` (unused for present and zone), px.
double error_at(const Concept& c, const TabletopScene& scene, const TableObject& a, const TableObject& b) {
  switch (c.family) {
    case ConceptFamily::Present:
      return 0.0;
    case ConceptFamily::Zone: {
      double error = std::numeric_limits<double>::infinity();
      for (const TableZone& z : scene.zones)
        if (z.colour == c.zone)
          error = std::min(
              error, std::hypot(std::max({z.x0 - a.x, a.x - z.x1, 0.0}), std::max({z.y0 - a.y, a.y - z.y1, 0.0})));
      return error;
    }
    case ConceptFamily::Near:
      return std::max(0.0, std::hypot(a.x - b.x, a.y - b.y) - c.distance);
    case ConceptFamily::Offset:
      return std::max(0.0, std::hypot(a.x - (b.x + c.dx), a.y - (b.y + c.dy)) - c.tolerance);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

bool concept_holds(const Concept& c, const TabletopScene& scene) { return placement_error(c, scene) == 0.0; }

double placement_error(const Concept& c, const TabletopScene& scene) {
  const bool relation = c.family == ConceptFamily::Near || c.family == ConceptFamily::Offset;
  double error = std::numeric_limits<double>::infinity();
  for (const TableObject& a : scene.objects) {
    if (!descriptor_matches(c.a, a.type)) continue;
    if (!relation) error = std::min(error, error_at(c, scene, a, a));
    for (const TableObject& b : scene.objects)
      if (relation && &a != &b && descriptor_matches(c.b, b.type)) error = std::min(error, error_at(c, scene, a, b));
  }
  return error;
}

}  // namespace intent::worlds
