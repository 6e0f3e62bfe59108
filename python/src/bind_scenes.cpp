// intent.Scene and intent.scenes: tabletop pictures of goal concepts, as `intent scenes` draws them.

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "intent/common/json_reader.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/tabletop.hpp"
#include "python/src/core_bindings.hpp"

namespace intent::python {

using worlds::LabelledScene;

namespace {

std::vector<LabelledScene> scenes(const std::string& concept, const std::string& concept_family,
                                  const std::string& split, int positives, int negatives, std::uint64_t seed) {
  const worlds::ConceptSplit s = worlds::parse_concept_split(split, "split");
  return worlds::concept_scenes(worlds::named_concept(concept, concept_family, s, seed), s, positives, negatives, seed);
}

// The intent.scene document `intent scenes` writes for a scene (its label and kind; the concept is the caller's).
nlohmann::json scene_document(const LabelledScene& s) {
  nlohmann::json doc = worlds::scene_to_json(s.scene);
  doc["label"] = s.positive ? 1 : 0;
  doc["kind"] = s.kind;
  return doc;
}

LabelledScene load_scene(const std::string& path) {
  const nlohmann::json doc = read_json_file(path);
  LabelledScene s{worlds::scene_from_json(doc, path), false, ""};
  const JsonField root(doc, path, "");
  if (root.has("label")) s.positive = root.at("label").integer(0, 1) == 1;
  if (root.has("kind")) s.kind = root.at("kind").string();
  return s;
}

constexpr const char* kScenesDoc =
    R"doc(The scenes `intent scenes --concept C --concept-family F --split S --positives P --negatives N --seed K`
draws, the same for the same arguments: P positives, then N negatives (alternately hard and random). concept:
a spec (e.g. "near(3,17,14)", "zone(yellow,3)") or an index N, the N-th random concept of concept_family
(present, zone, near, offset) in split (train or test). Raises IntentError naming the argument.

Examples
--------
>>> scenes = intent.scenes("zone(yellow,3)", positives=2, negatives=2, seed=1)
>>> [(s.positive, s.kind) for s in scenes]
[(True, 'positive'), (True, 'positive'), (False, 'hard negative'), (False, 'random negative')]
>>> scenes[0].render().shape, scenes[0].render().dtype
((64, 64, 3), dtype('uint8')))doc";

}  // namespace

void bind_scenes(py::module_& m) {
  py::class_<LabelledScene>(m, "Scene", R"doc(A 64 x 64 tabletop scene (intent.scene): objects, zones, lighting, and
what it is for its concept.

Examples
--------
>>> scene = intent.scenes("present(13)", positives=1, negatives=0)[0]
>>> scene.positive, [o["type"] for o in scene.objects].count(13) >= 1
(True, True))doc")
      .def_static("load", &load_scene, py::arg("path"), "Reads an intent.scene file (label and kind when it has them)")
      .def_readonly("positive", &LabelledScene::positive, "Whether the concept holds")
      .def_readonly("kind", &LabelledScene::kind, "positive, hard negative or random negative (empty when unknown)")
      .def_property_readonly(
          "objects",
          [](const LabelledScene& s) {
            py::list out;
            for (const worlds::TableObject& o : s.scene.objects) {
              py::dict d;
              d["type"] = o.type, d["x"] = o.x, d["y"] = o.y;
              out.append(d);
            }
            return out;
          },
          "The objects, drawn in order: type (shape * 8 + colour) and centre x, y in px")
      .def_property_readonly(
          "zones",
          [](const LabelledScene& s) {
            py::list out;
            for (const worlds::TableZone& z : s.scene.zones)
              out.append(py::make_tuple(z.colour, z.x0, z.y0, z.x1, z.y1));
            return out;
          },
          "The coloured zones: (colour, x0, y0, x1, y1) in px")
      .def(
          "render", [](const LabelledScene& s) { return rgb_array(worlds::render_tabletop(s.scene)); },
          "[64, 64, 3] uint8 RGB: the picture `intent scenes` writes")
      .def(
          "save_png",
          [](const LabelledScene& s, const std::string& path) {
            worlds::write_png(path, worlds::render_tabletop(s.scene));
          },
          py::arg("path"), "Writes render()'s picture as a PNG (atomically), as `intent scenes` does")
      .def(
          "save", [](const LabelledScene& s, const std::string& path) { write_json_file(path, scene_document(s)); },
          py::arg("path"), "Writes the intent.scene file (atomically), with its label and kind");
  m.def("scenes", &scenes, py::arg("concept") = "0", py::arg("concept_family") = "present", py::arg("split") = "test",
        py::arg("positives") = 5, py::arg("negatives") = 5, py::arg("seed") = 0, kScenesDoc);
}

}  // namespace intent::python
