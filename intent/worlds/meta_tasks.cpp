#include "intent/worlds/meta_tasks.hpp"

#include <algorithm>
#include <deque>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"

namespace intent::worlds {
namespace {

constexpr int kLayoutAttempts = 200;

}  // namespace

namespace {

constexpr std::array<EnumName<TaskSplit>, 3> kSplitNames{
    {{TaskSplit::Train, "train"}, {TaskSplit::TestSeen, "test-seen"}, {TaskSplit::TestUnseen, "test-unseen"}}};

}  // namespace

std::string to_string(TaskSplit split) { return name_of(kSplitNames, split); }

TaskSplit parse_split(const std::string& name, const std::string& field) { return value_of(kSplitNames, name, field); }

std::vector<int> role_objects(const GridTask& task, ObjectCounts counts, int per_obstacle, int distractors,
                              const std::vector<int>& others, Rng& rng) {
  if (counts == ObjectCounts::Fixed) {
    std::vector<int> drawn(others.empty() ? 0 : distractors);
    for (int& d : drawn) d = others[rng.below(others.size())];
    return task_objects(task, per_obstacle, drawn);
  }
  const int m = std::max(1, per_obstacle / 3);
  auto copies = [&](int lo, int hi) {
    return lo + static_cast<int>(rng.below(static_cast<std::uint64_t>(hi - lo + 1)));
  };
  std::vector<int> objects(static_cast<std::size_t>(copies(1, 3)), task.goal_type);
  for (int type : task.obstacle_types) objects.insert(objects.end(), copies(m, 3 * m), type);
  std::vector<int> pool = others;
  const std::size_t types = std::min<std::size_t>(2, pool.size());
  rng.draw_front(pool, types);
  for (std::size_t k = 0; k < types; ++k) objects.insert(objects.end(), copies(m, 3 * m), pool[k]);
  return objects;
}

bool is_test_seen_combination(int goal, int obstacle_a, int obstacle_b) {
  const std::uint64_t key = (static_cast<std::uint64_t>(goal) << 16) |
                            (static_cast<std::uint64_t>(std::min(obstacle_a, obstacle_b)) << 8) |
                            static_cast<std::uint64_t>(std::max(obstacle_a, obstacle_b));
  return Rng(key ^ 0x7e57'5eedULL).next_u64() % 8 == 0;
}

void lay_out_reachable(GridScene& scene, const std::vector<int>& objects, Rng& rng) {
  for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
    scene.terrain = random_terrain(scene.size, scene.n_terrain_types(), rng);
    place_objects(scene, objects, rng);
    if (goal_reachable_everywhere(scene)) return;
  }
  throw Error("", "size",
              "no layout in " + std::to_string(kLayoutAttempts) +
                  " attempts lets every cell reach the goal; use a larger grid or fewer obstacles");
}

GridScene rearrange(const GridScene& scene, std::uint64_t seed) {
  if (!scene.task) throw Error("", "task", "only a scene with a task can be rearranged");
  if (!scene.split.empty()) parse_split(scene.split, "split");
  GridScene out = scene;
  out.seed = seed;
  // The goal first, then the rest in a canonical order: the result depends on
  // the scene's objects, not on where they were.
  std::vector<int> objects;
  std::size_t goals = 0;
  for (int o : scene.object)
    if (o == scene.task->goal_type)
      ++goals;
    else if (o >= 0)
      objects.push_back(o);
  std::sort(objects.begin(), objects.end());
  objects.insert(objects.begin(), std::max<std::size_t>(goals, 1), scene.task->goal_type);
  Rng rng(seed);
  lay_out_reachable(out, objects, rng);
  return out;
}

bool goal_reachable_everywhere(const GridScene& scene) {
  const int n = scene.size;
  std::vector<char> blocked(scene.cells(), 0);
  for (int c : obstacle_cells(scene)) blocked[c] = 1;
  std::vector<int> distance(scene.cells(), -1);
  std::deque<int> frontier;
  for (int c : goal_cells(scene)) distance[c] = 0, frontier.push_back(c);
  if (frontier.empty()) return false;
  while (!frontier.empty()) {
    const int c = frontier.front();
    frontier.pop_front();
    for (const auto& move : grid_moves()) {
      const int r = c / n + move[0], col = c % n + move[1];
      if (r < 0 || r >= n || col < 0 || col >= n) continue;
      const int next = r * n + col;
      if (blocked[next] || distance[next] >= 0) continue;
      distance[next] = distance[c] + 1;
      frontier.push_back(next);
    }
  }
  for (int c = 0; c < scene.cells(); ++c)
    if (!blocked[c] && (distance[c] < 0 || distance[c] > scene.horizon - 1)) return false;
  return true;
}

TabularMdp support_mdp(const MetaTask& task) { return task.support_mdp ? *task.support_mdp : grid_mdp(task.support); }

TabularMdp query_mdp(const MetaTask& task) { return task.query_mdp ? *task.query_mdp : grid_mdp(task.query); }

std::vector<int> support_starts(const MetaTask& task) {
  return task.support_mdp ? std::vector<int>{} : start_cells(task.support);
}

MetaTask MetaTaskStream::task(std::uint64_t batch, std::uint64_t index) const {
  Rng rng = root_.split(batch).split(index);
  const GridTask task = sample_task(rng);
  MetaTask meta;
  meta.support = sample_environment(task, rng.next_u64());
  meta.query = rearrange(meta.support, rng.next_u64());
  return meta;
}

std::vector<MetaTask> MetaTaskStream::batch(std::uint64_t batch, int size) const {
  std::vector<MetaTask> tasks;
  tasks.reserve(size);
  for (int i = 0; i < size; ++i) tasks.push_back(task(batch, static_cast<std::uint64_t>(i)));
  return tasks;
}

}  // namespace intent::worlds
