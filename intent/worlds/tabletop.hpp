#pragma once
// The tabletop family (DESIGN §6): 64×64 RGB pictures of 2–4 objects on a
// textured table, optionally with coloured zones, under varying light; and
// the goal concepts FLO learns (present, zone, near, offset), each with an
// oracle predicate, a positive sampler and a negative sampler.
//
// Units: pixels of the 64×64 image, x to the right, y down, (0, 0) the
// top-left corner of the top-left pixel.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "intent/common/rng.hpp"

namespace intent::worlds {

inline constexpr int kTabletopPx = 64;
inline constexpr int kTabletopShapes = 8;   // circle, ring, square, triangle, diamond, cross, hexagon, star
inline constexpr int kTabletopColours = 8;  // red, green, blue, yellow, magenta, cyan, orange, white
inline constexpr int kTabletopTypes = kTabletopShapes * kTabletopColours;  // type = shape * 8 + colour
inline constexpr int kZoneColours = 4;        // pale red, pale green, pale blue, pale yellow
inline constexpr double kObjectRadius = 5.0;  // px: every shape fits a disc of about this radius
/// Object centres stay this far from the border (px): an object is whole on the table.
inline constexpr double kPlacementMargin = kObjectRadius + 2.0;
/// The least distance between two objects' centres (px): objects never overlap.
inline constexpr double kObjectSeparation = 2.0 * kObjectRadius + 2.0;

/// The shapes, in type order: type = shape · kTabletopColours + colour.
enum class TableShape { Circle, Ring, Square, Triangle, Diamond, Cross, Hexagon, Star };
inline TableShape shape_of(int type) { return static_cast<TableShape>(type / kTabletopColours); }
inline int colour_of(int type) { return type % kTabletopColours; }

/// Object descriptors say what a concept's object must be, at three levels:
/// an object type (0–63), any object of one colour (kColourDescriptor +
/// colour) or any object of one shape (kShapeDescriptor + shape). A type is
/// its own descriptor, so every type-level concept reads as before.
inline constexpr int kColourDescriptor = kTabletopTypes;                       // 64–71
inline constexpr int kShapeDescriptor = kColourDescriptor + kTabletopColours;  // 72–79
inline constexpr int kObjectDescriptors = kShapeDescriptor + kTabletopShapes;  // 80
enum class DescriptorLevel { Type, Colour, Shape };
DescriptorLevel level_of(int descriptor);
/// Whether an object of `type` fits `descriptor`.
bool descriptor_matches(int descriptor, int type);
/// Whether no object type fits both descriptors.
bool descriptors_disjoint(int a, int b);
/// How many of the 64 types fit `descriptor`: 1 or 8.
int descriptor_types(int descriptor);
/// E.g. "red circle", "red object", "circle (any colour)". Throws intent::Error outside [0, 80).
std::string describe_descriptor(int descriptor);
/// The spec token: the type's number, or the colour's or shape's name ("7", "yellow", "hexagon").
std::string descriptor_token(int descriptor);
/// Reads descriptor_token's output. Throws intent::Error naming `field` otherwise.
int parse_descriptor(const std::string& token, const std::string& field);

/// Throw intent::Error (field "type" / "zone") for a value outside [0, kTabletopTypes) / [0, kZoneColours).
void check_object_type(int type);
void check_zone_colour(int zone_colour);

/// 8 of the 64 object types are held out of meta-training: one per shape and
/// one per colour (shape s with colour (8 - 3s) mod 8), so every held-out type
/// is a new combination of a seen shape and a seen colour.
bool is_held_out_type(int type);
/// E.g. "red circle". Throws intent::Error for a type outside [0, 64).
std::string describe_object_type(int type);
std::string zone_colour_name(int zone_colour);

struct TableObject {
  int type = 0;
  double x = 0, y = 0;  ///< centre, px
};

struct TableZone {
  int colour = 0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< axis-aligned box, px
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct TabletopScene {
  std::uint64_t seed = 0;   ///< table texture
  double brightness = 1.0;  ///< global gain, [0.5, 1.5]
  double light_x = 0.0;     ///< linear light gradient across the image, [-0.5, 0.5]
  double light_y = 0.0;
  std::vector<TableZone> zones;
  std::vector<TableObject> objects;  ///< drawn in order
  /// The first object that fits `descriptor` (a type fits only itself), or null.
  const TableObject* find(int descriptor) const;
};

/// The scene as 8-bit BGR (OpenCV's order), 64 × 64; anti-aliased by drawing
/// at 4× and area-resampling. Deterministic. Throws intent::Error for an
/// unknown object type or zone colour.
cv::Mat render_tabletop(const TabletopScene& scene);

enum class ConceptFamily { Present, Zone, Near, Offset };
inline constexpr ConceptFamily kConceptFamilies[] = {ConceptFamily::Present, ConceptFamily::Zone, ConceptFamily::Near,
                                                     ConceptFamily::Offset};
std::string to_string(ConceptFamily family);  // present | zone | near | offset
/// Throws intent::Error naming `field` for another name.
ConceptFamily parse_family(const std::string& name, const std::string& field = "family");

/// A goal concept: what must hold in a scene for the goal to count as reached.
struct Concept {
  ConceptFamily family = ConceptFamily::Present;
  int a = 0;              ///< the object the concept is about: a descriptor (kObjectDescriptors)
  int b = -1;             ///< near, offset: the reference object, a descriptor disjoint from a
  int zone = -1;          ///< zone: the zone colour
  double distance = 0;    ///< near: centres at most this far apart, px
  double dx = 0, dy = 0;  ///< offset: A's centre at B's centre + (dx, dy) ...
  double tolerance = 0;   ///< ... within this distance, px

  /// The spec, e.g. "present(3)", "zone(3,1)", "near(3,17,14)", "offset(3,17,16,0,4)";
  /// colour and shape descriptors by name: "zone(yellow,3)", "near(hexagon,17,14)".
  std::string spec() const;
  /// E.g. "red square 16 px right of blue circle (±4 px)".
  std::string describe() const;
};

/// Parses a spec as written by Concept::spec. Throws intent::Error naming
/// `field` for bad syntax, unknown types or out-of-range values.
Concept parse_concept(const std::string& spec, const std::string& field = "concept");

/// The oracle: whether `concept` holds in `scene` for some object that fits A
/// (and some other object that fits B).
bool concept_holds(const Concept& concept, const TabletopScene& scene);
/// How far A's centre is from where `concept` would hold with everything else
/// where it is, px: 0 where it holds; outside the nearest zone of the
/// concept's colour (zone), beyond the near distance (near), beyond the
/// tolerance around the offset's target (offset). Infinity when A, B or such
/// a zone is missing.
double placement_error(const Concept& concept, const TabletopScene& scene);

/// Train concepts use only the 56 training object types and the training
/// offsets and distances; test concepts are about a held-out object type
/// (and, for offsets and distances, held-out values), with scenes that mix
/// held-out and training types.
enum class ConceptSplit { Train, Test };
std::string to_string(ConceptSplit split);  // train | test
ConceptSplit parse_concept_split(const std::string& name, const std::string& field = "split");

/// A random concept of `family` for `split`, its object A at `level`: a
/// type (held-out ones for test), or the colour or shape of such a type. B
/// stays a type, of another colour and shape than A.
Concept sample_concept(ConceptFamily family, ConceptSplit split, Rng& rng,
                       DescriptorLevel level = DescriptorLevel::Type);
/// A scene where `concept` holds, with 2–4 objects in all; a colour or shape
/// descriptor is drawn as a random type that fits it, scene by scene. Positives reach
/// to the boundary: A up to 0.5 px inside the zone's edge or the near
/// distance, up to 0.95 of the tolerance from an offset's target; `present`
/// positives hold a look-alike of A beside it one time in three.
TabletopScene sample_positive(const Concept& concept, ConceptSplit split, Rng& rng);
/// A scene with the concept's objects where it does not hold. present: a
/// look-alike of A (the same shape or the same colour) instead of A. The
/// relational families draw, in 2/5, 3/10 and 3/10 of the scenes, a near
/// miss (A 0.5–4 px outside the zone or the near distance; offset: 0.5 px
/// beyond the tolerance to twice it from the target, half of them in the
/// offset's own direction at a wrong length), a clear miss (offset: mostly
/// the same length mirrored or turned 90°), or a look-alike of A where A
/// should be, with A clearly elsewhere or absent.
TabletopScene sample_hard_negative(const Concept& concept, ConceptSplit split, Rng& rng);
/// A random scene of the split's object types (the concept may hold in it).
TabletopScene sample_random_scene(ConceptSplit split, Rng& rng);
/// A random scene (sample_random_scene) in which the concept does not hold.
TabletopScene sample_random_negative(const Concept& concept, ConceptSplit split, Rng& rng);
/// A negative: a hard negative or, with probability 1/2, a random negative.
TabletopScene sample_negative(const Concept& concept, ConceptSplit split, Rng& rng);

/// A scene of a concept with what it is for the concept.
struct LabelledScene {
  TabletopScene scene;
  bool positive = false;
  std::string kind;  ///< "positive", "hard negative" or "random negative"
};
/// What `intent scenes` draws for `concept` in `split`: `positives`
/// positives, then `negatives` negatives, alternately hard (the even ones)
/// and random scenes where the concept does not hold; from `seed` alone.
/// Throws intent::Error naming "positives" or "negatives" for a count
/// outside [0, 10000].
std::vector<LabelledScene> concept_scenes(const Concept& concept, ConceptSplit split, int positives, int negatives,
                                          std::uint64_t seed);
/// The concept `intent scenes --concept` names: a spec (parse_concept), or an
/// index N, the N-th random concept of `family` in `split` for `seed`.
/// Throws intent::Error naming "concept" for a bad spec, "concept_family"
/// for a family that is not a ConceptFamily's name.
Concept named_concept(const std::string& spec_or_index, const std::string& family, ConceptSplit split,
                      std::uint64_t seed);

/// Whether an object centred at (x, y) lies where the scene generator puts
/// objects: kPlacementMargin from the border, kObjectSeparation from every
/// object of `scene` but the one at index `except` (-1: none).
bool placeable(const TabletopScene& scene, double x, double y, int except = -1);

/// `scene` with its objects and zones moved together by one random
/// whole-pixel shift of up to ±`max_shift` px per axis that keeps every
/// object centre kPlacementMargin from the border (the shift is 0 on an axis
/// where none fits). The table texture and lighting stay; every concept holds
/// in the result exactly when it holds in `scene`.
TabletopScene shifted_on_table(const TabletopScene& scene, int max_shift, Rng& rng);

/// `intent.scene` documents (DESIGN §8 style): lighting, zones, objects.
nlohmann::json scene_to_json(const TabletopScene& scene);
/// Throws intent::Error naming `file` and the field on bad input.
TabletopScene scene_from_json(const nlohmann::json& document, const std::string& file);

}  // namespace intent::worlds
