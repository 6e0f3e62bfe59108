// intent.scene documents: writing and validated reading.

#include <limits>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {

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
