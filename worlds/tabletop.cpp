#include "worlds/tabletop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/error.hpp"
#include "common/json_reader.hpp"

namespace intent::worlds {
namespace {

const char* const kShapeNames[kTabletopShapes] = {"circle", "ring", "square", "triangle",
                                                  "diamond", "cross", "hexagon", "star"};
const char* const kColourNames[kTabletopColours] = {"red", "green", "blue", "yellow", "magenta", "cyan", "orange", "white"};
const cv::Vec3f kColours[kTabletopColours] = {{40, 40, 220},  {60, 190, 60},   {220, 90, 40},  {40, 220, 235},
                                              {200, 60, 200}, {220, 210, 60},  {30, 140, 255}, {245, 245, 245}};
const char* const kZoneNames[kZoneColours] = {"pale red", "pale green", "pale blue", "pale yellow"};
const cv::Vec3f kZoneBgr[kZoneColours] = {{150, 150, 235}, {150, 225, 150}, {235, 185, 150}, {150, 230, 235}};

constexpr double kMargin = 7.0;      // object centres stay this far from the border
constexpr double kSeparation = 12.0; // between object centres: objects never overlap
constexpr int kSuper = 4;            // supersampling factor of object drawing

void check_type(int type) {
  if (type < 0 || type >= kTabletopTypes)
    throw Error("", "type", "expected an object type in [0, " + std::to_string(kTabletopTypes) + "), got " + std::to_string(type));
}
void check_zone_colour(int z) {
  if (z < 0 || z >= kZoneColours)
    throw Error("", "zone", "expected a zone colour in [0, " + std::to_string(kZoneColours) + "), got " + std::to_string(z));
}

std::vector<cv::Point> polygon(int sides, double radius, double phase, double cx, double cy, double inner = 0.0) {
  std::vector<cv::Point> p;
  const int n = inner > 0 ? 2 * sides : sides;
  for (int k = 0; k < n; ++k) {
    const double r = (inner > 0 && k % 2 == 1) ? inner : radius;
    const double a = phase + 2.0 * M_PI * k / n;
    p.emplace_back(static_cast<int>(std::lround(cx + r * std::cos(a))), static_cast<int>(std::lround(cy + r * std::sin(a))));
  }
  return p;
}

// Draws shape `shape` filled with `value` into `img` (at kSuper×) centred at (cx, cy).
void draw_shape(cv::Mat& img, int shape, double cx, double cy, const cv::Scalar& value) {
  const double R = kObjectRadius * kSuper;
  const cv::Point c(static_cast<int>(std::lround(cx)), static_cast<int>(std::lround(cy)));
  auto fill = [&](const std::vector<cv::Point>& pts) { cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, value, cv::LINE_8); };
  switch (shape) {
    case 0: cv::circle(img, c, static_cast<int>(R), value, cv::FILLED); break;
    case 1: cv::circle(img, c, static_cast<int>(0.78 * R), value, static_cast<int>(0.45 * R)); break;
    case 2: fill(polygon(4, 1.2 * R, M_PI / 4, cx, cy)); break;
    case 3: fill(polygon(3, 1.15 * R, -M_PI / 2, cx, cy + 0.15 * R)); break;
    case 4: fill(polygon(4, 1.15 * R, 0.0, cx, cy)); break;
    case 5:
      cv::rectangle(img, cv::Point(c.x - static_cast<int>(R), c.y - static_cast<int>(0.35 * R)),
                    cv::Point(c.x + static_cast<int>(R), c.y + static_cast<int>(0.35 * R)), value, cv::FILLED);
      cv::rectangle(img, cv::Point(c.x - static_cast<int>(0.35 * R), c.y - static_cast<int>(R)),
                    cv::Point(c.x + static_cast<int>(0.35 * R), c.y + static_cast<int>(R)), value, cv::FILLED);
      break;
    case 6: fill(polygon(6, 1.05 * R, 0.0, cx, cy)); break;
    default: fill(polygon(5, 1.25 * R, -M_PI / 2, cx, cy, 0.5 * R)); break;
  }
}

// Blends one object into `image` (CV_32FC3, 64×64): drawn at 4× in a small
// patch with its coverage mask, area-resampled, composited.
void blend_object(cv::Mat& image, const TableObject& o) {
  check_type(o.type);
  constexpr int half = 7, size = 2 * half;  // 14 px patch around the centre
  const int ox = static_cast<int>(std::floor(o.x)) - half, oy = static_cast<int>(std::floor(o.y)) - half;
  const double cx = (o.x - ox) * kSuper, cy = (o.y - oy) * kSuper;
  cv::Mat colour(size * kSuper, size * kSuper, CV_32FC3, cv::Scalar::all(0));
  cv::Mat mask(size * kSuper, size * kSuper, CV_32F, cv::Scalar(0));
  const cv::Vec3f bgr = kColours[o.type % kTabletopColours];
  const int shape = o.type / kTabletopColours;
  draw_shape(colour, shape, cx, cy, cv::Scalar(bgr[0] * 0.55, bgr[1] * 0.55, bgr[2] * 0.55));  // a darker rim
  draw_shape(mask, shape, cx, cy, cv::Scalar(1.0));
  // The fill, shrunk by a rim: the same shape drawn about 1 px smaller.
  cv::Mat inner(size * kSuper, size * kSuper, CV_32F, cv::Scalar(0));
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  colour.setTo(cv::Scalar(bgr[0], bgr[1], bgr[2]), inner > 0.5f);
  cv::Mat small_colour, small_mask;
  cv::resize(colour, small_colour, cv::Size(size, size), 0, 0, cv::INTER_AREA);  // premultiplied by coverage
  cv::resize(mask, small_mask, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  for (int y = 0; y < size; ++y) {
    const int iy = oy + y;
    if (iy < 0 || iy >= image.rows) continue;
    for (int x = 0; x < size; ++x) {
      const int ix = ox + x;
      if (ix < 0 || ix >= image.cols) continue;
      const float m = small_mask.at<float>(y, x);
      cv::Vec3f& px = image.at<cv::Vec3f>(iy, ix);
      px = px * (1.0f - m) + small_colour.at<cv::Vec3f>(y, x);
    }
  }
}

// Fraction of pixel [p, p+1) covered by the interval [a, b].
double coverage(int p, double a, double b) { return std::clamp(std::min(b, p + 1.0) - std::max(a, double(p)), 0.0, 1.0); }

}  // namespace

bool is_held_out_type(int type) {
  const int shape = type / kTabletopColours, colour = type % kTabletopColours;
  return colour == (8 - (3 * shape) % 8) % 8;
}

std::string describe_object_type(int type) {
  check_type(type);
  return std::string(kColourNames[type % kTabletopColours]) + " " + kShapeNames[type / kTabletopColours];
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

cv::Mat render_tabletop(const TabletopScene& scene) {
  constexpr int N = kTabletopPx;
  cv::Mat image(N, N, CV_32FC3);
  // Wood: grain stripes bent by a slow wave, with a little per-pixel noise.
  Rng rng = Rng(scene.seed).split(0x7ab1e);
  const double phase = 2 * M_PI * rng.uniform(), bend = 2 * M_PI * rng.uniform();
  const double period = 5.0 + 4.0 * rng.uniform(), tone = 0.9 + 0.2 * rng.uniform();
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double grain = std::sin(2 * M_PI * (y + 2.5 * std::sin(2 * M_PI * x / 48.0 + bend)) / period + phase);
      const double g = tone * (1.0 + 0.07 * grain + 0.05 * (rng.uniform() - 0.5));
      image.at<cv::Vec3f>(y, x) = cv::Vec3f(62, 105, 148) * static_cast<float>(g);
    }
  for (const TableZone& z : scene.zones) {
    check_zone_colour(z.colour);
    const cv::Vec3f c = kZoneBgr[z.colour];
    for (int y = std::max(0, int(z.y0)); y < std::min(N, int(z.y1) + 1); ++y)
      for (int x = std::max(0, int(z.x0)); x < std::min(N, int(z.x1) + 1); ++x) {
        const float m = static_cast<float>(0.9 * coverage(x, z.x0, z.x1) * coverage(y, z.y0, z.y1));
        cv::Vec3f& px = image.at<cv::Vec3f>(y, x);
        px = px * (1.0f - m) + c * m;
      }
  }
  for (const TableObject& o : scene.objects) blend_object(image, o);
  cv::Mat out(N, N, CV_8UC3);
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double gain = scene.brightness * (1.0 + scene.light_x * (x - N / 2.0) / N + scene.light_y * (y - N / 2.0) / N);
      const cv::Vec3f v = image.at<cv::Vec3f>(y, x) * static_cast<float>(gain);
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(v[0]), cv::saturate_cast<uchar>(v[1]), cv::saturate_cast<uchar>(v[2]));
    }
  return out;
}

// ---------------------------------------------------------------------------
// Concepts
// ---------------------------------------------------------------------------
std::string family_name(ConceptFamily family) {
  switch (family) {
    case ConceptFamily::Present: return "present";
    case ConceptFamily::Zone: return "zone";
    case ConceptFamily::Near: return "near";
    case ConceptFamily::Offset: return "offset";
  }
  return "";
}

ConceptFamily parse_family(const std::string& name, const std::string& field) {
  for (ConceptFamily f : kConceptFamilies)
    if (family_name(f) == name) return f;
  throw Error("", field, "expected present, zone, near or offset, got '" + name + "'");
}

ConceptSplit parse_concept_split(const std::string& name, const std::string& field) {
  if (name == "train") return ConceptSplit::Train;
  if (name == "test") return ConceptSplit::Test;
  throw Error("", field, "expected train or test, got '" + name + "'");
}

std::string Concept::spec() const {
  std::ostringstream s;
  s << family_name(family) << "(" << a;
  switch (family) {
    case ConceptFamily::Present: break;
    case ConceptFamily::Zone: s << "," << zone; break;
    case ConceptFamily::Near: s << "," << b << "," << distance; break;
    case ConceptFamily::Offset: s << "," << b << "," << dx << "," << dy << "," << tolerance; break;
  }
  s << ")";
  return s.str();
}

std::string Concept::describe() const {
  char buf[160];
  const std::string A = describe_object_type(a);
  switch (family) {
    case ConceptFamily::Present: return A + " on the table";
    case ConceptFamily::Zone: return A + " inside the " + zone_colour_name(zone) + " zone";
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
    throw Error("", field, "expected e.g. present(3), zone(3,1), near(3,17,14) or offset(3,17,16,0,4), got '" + spec + "'");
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
    throw Error("", field, family_name(c.family) + " takes " + std::to_string(want[static_cast<int>(c.family)]) +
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
    if (c.distance < kSeparation || c.distance > 40) throw Error("", field, "expected a distance in [12, 40] px in '" + spec + "'");
  }
  if (c.family == ConceptFamily::Offset) {
    c.dx = v[2], c.dy = v[3], c.tolerance = v[4];
    if (std::hypot(c.dx, c.dy) < kSeparation || std::hypot(c.dx, c.dy) > 30)
      throw Error("", field, "expected an offset of length in [12, 30] px in '" + spec + "'");
    if (c.tolerance < 1 || c.tolerance > 10) throw Error("", field, "expected a tolerance in [1, 10] px in '" + spec + "'");
  }
  return c;
}

bool concept_holds(const Concept& c, const TabletopScene& scene) {
  const TableObject* a = scene.find(c.a);
  if (!a) return false;
  switch (c.family) {
    case ConceptFamily::Present: return true;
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

// ---------------------------------------------------------------------------
// Sampling
// ---------------------------------------------------------------------------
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

bool fits(double x, double y) { return x >= kMargin && x <= kTabletopPx - kMargin && y >= kMargin && y <= kTabletopPx - kMargin; }

bool clear_of(const TabletopScene& s, double x, double y) {
  for (const TableObject& o : s.objects)
    if (std::hypot(o.x - x, o.y - y) < kSeparation) return false;
  return true;
}

double coordinate(Rng& rng) { return kMargin + (kTabletopPx - 2 * kMargin) * rng.uniform(); }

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
      auto inside = [&](double x, double y) { return x >= z.x0 + 2 && x <= z.x1 - 2 && y >= z.y0 + 2 && y <= z.y1 - 2; };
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
        auto wrong = [&](double x, double y) { return std::hypot(x - (b.x + c.dx), y - (b.y + c.dy)) >= c.tolerance + 4; };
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
  throw Error("", "concept", "no " + std::string(positive ? "positive" : "negative") + " scene fits '" + c.spec() + "' on the table");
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
    case ConceptFamily::Present: break;
    case ConceptFamily::Zone: c.zone = static_cast<int>(rng.below(kZoneColours)); break;
    case ConceptFamily::Near:
      c.b = random_type(split, rng, {c.a});
      c.distance = train ? kTrainNear[rng.below(2)] : kTestNear[0];
      break;
    case ConceptFamily::Offset: {
      c.b = random_type(split, rng, {c.a});
      const double length = train ? kTrainOffset[rng.below(2)] : kTestOffset[0];
      const double angle = M_PI / 4 * static_cast<double>(rng.below(8));
      c.dx = std::round(length * std::cos(angle)) + 0.0, c.dy = std::round(length * std::sin(angle)) + 0.0;  // + 0: no -0
      c.tolerance = kOffsetTolerance;
      break;
    }
  }
  return c;
}

TabletopScene sample_positive(const Concept& c, ConceptSplit split, Rng& rng) { return sample_scene(c, split, true, rng); }
TabletopScene sample_hard_negative(const Concept& c, ConceptSplit split, Rng& rng) { return sample_scene(c, split, false, rng); }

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

// ---------------------------------------------------------------------------
// intent.scene
// ---------------------------------------------------------------------------
nlohmann::json scene_to_json(const TabletopScene& scene) {
  nlohmann::json j = new_document("intent.scene", 1);
  j["family"] = "tabletop";
  j["size"] = {kTabletopPx, kTabletopPx};
  j["seed"] = scene.seed;
  j["brightness"] = scene.brightness;
  j["light"] = {scene.light_x, scene.light_y};
  nlohmann::json zones = nlohmann::json::array(), objects = nlohmann::json::array();
  for (const TableZone& z : scene.zones)
    zones.push_back({{"colour", z.colour}, {"name", zone_colour_name(z.colour)}, {"box", {z.x0, z.y0, z.x1, z.y1}}});
  for (const TableObject& o : scene.objects)
    objects.push_back({{"type", o.type}, {"name", describe_object_type(o.type)}, {"center", {o.x, o.y}}});
  j["zones"] = zones;
  j["objects"] = objects;
  return j;
}

TabletopScene scene_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file, "");
  root.expect_format("intent.scene", 1);
  if (root.at("family").string() != "tabletop") root.at("family").fail("\"tabletop\"");
  TabletopScene s;
  s.seed = static_cast<std::uint64_t>(root.at("seed").integer(0, std::numeric_limits<std::int64_t>::max()));
  s.brightness = root.at("brightness").number_in(0.5, 1.5);
  const std::vector<double> light = root.at("light").numbers(2);
  for (std::size_t k = 0; k < 2; ++k) root.at("light").at(k).number_in(-0.5, 0.5);
  s.light_x = light[0], s.light_y = light[1];
  const JsonField zones = root.at("zones");
  for (std::size_t i = 0; i < zones.array_size(); ++i) {
    TableZone z;
    z.colour = static_cast<int>(zones.at(i).at("colour").integer(0, kZoneColours - 1));
    const JsonField box = zones.at(i).at("box");
    box.expect_array_size(4);
    double corner[4];
    for (std::size_t k = 0; k < 4; ++k) corner[k] = box.at(k).number_in(0, kTabletopPx);  // on the table, in px
    z.x0 = corner[0], z.y0 = corner[1], z.x1 = corner[2], z.y1 = corner[3];
    if (!(z.x0 < z.x1 && z.y0 < z.y1)) zones.at(i).at("box").fail("[x0, y0, x1, y1] with x0 < x1 and y0 < y1");
    s.zones.push_back(z);
  }
  const JsonField objects = root.at("objects");
  for (std::size_t i = 0; i < objects.array_size(); ++i) {
    TableObject o;
    o.type = static_cast<int>(objects.at(i).at("type").integer(0, kTabletopTypes - 1));
    const JsonField center = objects.at(i).at("center");
    center.expect_array_size(2);
    o.x = center.at(std::size_t{0}).number_in(0, kTabletopPx);
    o.y = center.at(std::size_t{1}).number_in(0, kTabletopPx);
    s.objects.push_back(o);
  }
  return s;
}

}  // namespace intent::worlds
