#include "intent/worlds/world_io.hpp"

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::worlds {

nlohmann::json world_to_json(const GridScene& scene) {
  nlohmann::json j = new_document("intent.world", 1);
  j["family"] = scene.family;
  if (!scene.split.empty()) j["split"] = scene.split;
  j["seed"] = scene.seed;
  j["size"] = scene.size;
  j["slip"] = scene.slip;
  j["horizon"] = scene.horizon;
  j["discount"] = scene.discount;
  j["terrain_types"] = scene.terrain_names;
  j["object_types"] = scene.n_object_types;
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < scene.size; ++r)
    rows.push_back(
        std::vector<int>(scene.terrain.begin() + r * scene.size, scene.terrain.begin() + (r + 1) * scene.size));
  j["terrain"] = rows;
  nlohmann::json objects = nlohmann::json::array();
  for (int c = 0; c < scene.cells(); ++c)
    if (scene.object[c] >= 0)
      objects.push_back({{"row", c / scene.size}, {"col", c % scene.size}, {"type", scene.object[c]}});
  j["objects"] = objects;
  nlohmann::json solids = nlohmann::json::array();
  for (const Solid& s : scene.solids) {
    if (s.shape == Solid::Shape::Box)
      solids.push_back({{"shape", "box"}, {"center", {s.x, s.y}}, {"size", {s.width, s.height}}, {"angle", s.angle}});
    else
      solids.push_back({{"shape", "disc"}, {"center", {s.x, s.y}}, {"radius", s.radius}});
  }
  j["solids"] = solids;
  if (scene.task) {
    const GridTask& t = *scene.task;
    j["task"] = {{"goal", t.goal_type},
                 {"obstacles", {t.obstacle_types[0], t.obstacle_types[1]}},
                 {"preferred_terrain", t.preferred_terrain},
                 {"terrain_reward", t.terrain_reward},
                 {"goal_reward", t.goal_reward},
                 {"obstacle_reward", t.obstacle_reward}};
  }
  return j;
}

namespace {

// One entry of "solids": a box (center, size, angle) or a disc (center, radius).
Solid solid_from_json(const JsonField& s) {
  Solid solid;
  const std::string shape = s.at("shape").string();
  const std::vector<double> center = s.at("center").numbers(2);
  solid.x = center[0];
  solid.y = center[1];
  if (shape == "box") {
    solid.shape = Solid::Shape::Box;
    const JsonField size = s.at("size");
    const std::vector<double> wh = size.numbers(2);
    if (!(wh[0] > 0 && wh[1] > 0)) size.fail("two positive numbers [width, height]");
    solid.width = wh[0];
    solid.height = wh[1];
    solid.angle = s.has("angle") ? s.at("angle").number() : 0.0;
  } else if (shape == "disc") {
    solid.shape = Solid::Shape::Disc;
    solid.radius = s.at("radius").number_in(1e-9, 1e9, "a positive number");
  } else {
    s.at("shape").fail("\"box\" or \"disc\"");
  }
  return solid;
}

// "task": goal and obstacle object types, the preferred terrain, the rewards.
GridTask task_from_json(const JsonField& t, int n_object_types, int n_terrain) {
  GridTask task;
  task.goal_type = static_cast<int>(t.at("goal").integer(0, n_object_types - 1));
  const auto obstacles = t.at("obstacles").integers(0, n_object_types - 1, 2);
  task.obstacle_types = {static_cast<int>(obstacles[0]), static_cast<int>(obstacles[1])};
  task.preferred_terrain = static_cast<int>(t.at("preferred_terrain").integer(0, n_terrain - 1));
  task.terrain_reward = t.at("terrain_reward").numbers(n_terrain);
  task.goal_reward = t.has("goal_reward") ? t.at("goal_reward").number_in(-1e6, 1e6) : GridTask{}.goal_reward;
  task.obstacle_reward =
      t.has("obstacle_reward") ? t.at("obstacle_reward").number_in(-1e6, 1e6) : GridTask{}.obstacle_reward;
  return task;
}

}  // namespace

GridScene world_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file, "");
  root.expect_format("intent.world", 1);
  GridScene scene;
  scene.family = root.at("family").string();
  if (scene.family != "grid" && scene.family != "sprite" && scene.family != "nav2d")
    root.at("family").fail("one of \"grid\", \"sprite\", \"nav2d\"");
  if (root.has("split")) {
    scene.split = root.at("split").string();
    if (scene.split != "train" && scene.split != "test-seen" && scene.split != "test-unseen")
      root.at("split").fail("one of \"train\", \"test-seen\", \"test-unseen\"");
  }
  scene.seed = root.has("seed") ? root.at("seed").unsigned_integer() : 0;
  scene.size = static_cast<int>(root.at("size").integer(2, 4096));
  const int n = scene.size;
  scene.slip = root.has("slip") ? root.at("slip").number_in(0.0, 0.999999, "a number in [0, 1)") : 0.0;
  scene.horizon = static_cast<int>(root.at("horizon").integer(1, 1000000));
  scene.discount = root.at("discount").number_in(0.0, 1.0, "a number in [0, 1]");

  const JsonField terrain_types = root.at("terrain_types");
  const std::size_t n_terrain = terrain_types.array_size();
  if (n_terrain < 1 || n_terrain > 64) terrain_types.fail("an array of 1 to 64 terrain names");
  for (std::size_t i = 0; i < n_terrain; ++i) scene.terrain_names.push_back(terrain_types.at(i).string());
  scene.n_object_types = static_cast<int>(root.at("object_types").integer(1, 100000));

  const JsonField terrain = root.at("terrain");
  terrain.expect_array_size(n);
  scene.terrain.reserve(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r)
    for (std::int64_t t : terrain.at(r).integers(0, static_cast<std::int64_t>(n_terrain) - 1, n))
      scene.terrain.push_back(static_cast<int>(t));

  scene.object.assign(static_cast<std::size_t>(n) * n, -1);
  const JsonField objects = root.at("objects");
  for (std::size_t i = 0; i < objects.array_size(); ++i) {
    const JsonField o = objects.at(i);
    const int r = static_cast<int>(o.at("row").integer(0, n - 1));
    const int c = static_cast<int>(o.at("col").integer(0, n - 1));
    const int type = static_cast<int>(o.at("type").integer(0, scene.n_object_types - 1));
    if (scene.object[r * n + c] >= 0)
      throw Error(file, o.path(),
                  "cell (" + std::to_string(r) + ", " + std::to_string(c) + ") already holds an object");
    scene.object[r * n + c] = type;
  }

  if (root.has("solids"))
    for (std::size_t i = 0; i < root.at("solids").array_size(); ++i)
      scene.solids.push_back(solid_from_json(root.at("solids").at(i)));

  if (root.has("task")) scene.task = task_from_json(root.at("task"), scene.n_object_types, static_cast<int>(n_terrain));
  validate_scene(scene, file);
  return scene;
}

GridScene read_world(const std::string& path) { return world_from_json(read_json_file(path), path); }

void write_world(const std::string& path, const GridScene& scene) { write_json_file(path, world_to_json(scene)); }

}  // namespace intent::worlds
