// intent tasks: export tasks of the meta-training streams as a task set.

#include <algorithm>
#include <filesystem>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"
#include "intent/worlds/task_set.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::cli {

namespace {

struct TasksArgs {
  std::string family = "sprite";
  std::string split = "train";
  std::uint64_t seed = 0;
  std::uint64_t batch = 0;
  int meta_batch = 0;
  int count = 8;
  int validation = 0;
  int size = 8;
  worlds::ObjectCounts counts = worlds::ObjectCounts::Fixed;
  std::string out_dir;
};

constexpr int kSheetTasks = 16;  // pairs on sheet.png: a look at the set, not all of it

// Writes `task`'s worlds (JSON and PNG) as `stem`-a/-b into the export and adds its index entry; the first
// kSheetTasks pairs also go on the sheet.
void export_task(const TasksArgs& args, const std::string& stem, worlds::TaskSetSplit split,
                 const worlds::MetaTask& task, nlohmann::json& entries, std::vector<cv::Mat>& sheet) {
  const std::string base = args.out_dir + "/" + stem;
  worlds::write_world(base + "-a.json", task.support);
  worlds::write_world(base + "-b.json", task.query);
  const cv::Mat a = worlds::render_scene(task.support), b = worlds::render_scene(task.query);
  worlds::write_png(base + "-a.png", a);
  worlds::write_png(base + "-b.png", b);
  const worlds::GridTask& t = *task.support.task;
  entries.push_back({{"name", stem},
                     {"split", worlds::to_string(split)},
                     {"support", stem + "-a.json"},
                     {"query", stem + "-b.json"},
                     {"goal", t.goal_type},
                     {"obstacles", {t.obstacle_types[0], t.obstacle_types[1]}},
                     {"preferred_terrain", t.preferred_terrain}});
  if (static_cast<int>(sheet.size()) >= kSheetTasks) return;
  cv::Mat pair(std::max(a.rows, b.rows), a.cols + b.cols + 12, CV_8UC3, cv::Scalar(255, 255, 255));
  a.copyTo(pair(cv::Rect(0, 0, a.cols, a.rows)));
  b.copyTo(pair(cv::Rect(a.cols + 12, 0, b.cols, b.rows)));
  sheet.push_back(pair);
}

void export_tasks(const TasksArgs& args) {
  create_output_directory(args.out_dir, "--out-dir");
  const irl::mandril::TaskFamily family = irl::mandril::parse_task_family(args.family);
  const worlds::TaskSplit split = worlds::parse_split(args.split);
  const auto stream = irl::mandril::task_stream(family, args.seed, split, args.size, args.counts);
  nlohmann::json index = new_document("intent.tasks", 1);
  index["source"] = {
      {"family", args.family}, {"split", args.split},           {"seed", args.seed},
      {"batch", args.batch},   {"meta_batch", args.meta_batch}, {"counts", worlds::to_string(args.counts)}};
  index["tasks"] = nlohmann::json::array();
  std::vector<cv::Mat> sheet;
  const worlds::TaskSetSplit role =
      split == worlds::TaskSplit::Train ? worlds::TaskSetSplit::Train : worlds::TaskSetSplit::Test;
  for (int j = 0; j < args.count; ++j) {
    const auto per_batch = static_cast<std::uint64_t>(args.meta_batch > 0 ? args.meta_batch : args.count);
    const auto k = static_cast<std::uint64_t>(j);
    char stem[32];
    std::snprintf(stem, sizeof stem, "task-%03d", j);
    export_task(args, stem, role, stream->task(args.batch + k / per_batch, k % per_batch), index["tasks"], sheet);
  }
  const auto validation = irl::mandril::task_stream(family, irl::mandril::validation_stream_seed(args.seed),
                                                    worlds::TaskSplit::Train, args.size, args.counts);
  for (int i = 0; i < args.validation; ++i) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "validation-%03d", i);
    export_task(args, stem, worlds::TaskSetSplit::Validation, validation->task(0, static_cast<std::uint64_t>(i)),
                index["tasks"], sheet);
  }
  write_json_file(worlds::task_set_index(args.out_dir), index);
  cv::Mat image;
  cv::vconcat(sheet, image);
  worlds::write_png(args.out_dir + "/sheet.png", image);
}

}  // namespace

void add_tasks_verb(CLI::App& app) {
  auto args = std::make_shared<TasksArgs>();
  CLI::App* verb = app.add_subcommand(
      "tasks",
      "Export tasks of the meta-training streams as a task set (docs/formats.md): for each, the support world A\n"
      "and the rearranged query world B (JSON and PNG), the index tasks.json that meta-train --task-set and\n"
      "eval irl --task-set read, and sheet.png with the first 16 pairs side by side.");
  verb->add_option("--family", args->family, "Task family: sprite or grid")
      ->check(CLI::IsMember({"sprite", "grid"}))
      ->capture_default_str();
  verb->add_option("--split", args->split,
                   "train, test-seen or test-unseen (exported as split train, or as split test)")
      ->check(CLI::IsMember({"train", "test-seen", "test-unseen"}))
      ->capture_default_str();
  verb->add_option("--seed", args->seed, "Stream seed (as given to meta-training or to eval irl)")
      ->capture_default_str();
  verb->add_option("--batch", args->batch, "The stream's first batch exported")->capture_default_str();
  verb->add_option("--meta-batch", args->meta_batch,
                   "Tasks per batch: task j of the export is task j mod B of batch (--batch + j / B), the order\n"
                   "meta-train --task-set draws a set's tasks in with --meta-batch B (0: all of batch --batch)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  verb->add_option("--count", args->count, "Tasks to export")->check(CLI::Range(1, 100000))->capture_default_str();
  verb->add_option("--validation", args->validation,
                   "Also export the first V validation tasks of a meta-training run of this --seed (split\n"
                   "validation)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  verb->add_option("--size", args->size, "Grid size N")->check(CLI::Range(3, 64))->capture_default_str();
  add_counts_option(*verb, args->counts);
  verb->add_option("--out-dir", args->out_dir, "Output directory (created if missing)")->required();
  verb->callback([args] { export_tasks(*args); });
}

}  // namespace intent::cli
