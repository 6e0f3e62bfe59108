// intent tasks: export part of the meta-training task stream for inspection.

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
#include "intent/worlds/world_io.hpp"

namespace intent::cli {

void add_tasks_verb(CLI::App& app) {
  struct Args {
    std::string family = "sprite";
    std::string split = "train";
    std::uint64_t seed = 0;
    std::uint64_t batch = 0;
    int count = 8;
    int size = 8;
    worlds::ObjectCounts counts = worlds::ObjectCounts::Fixed;
    std::string out_dir;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand(
      "tasks",
      "Export tasks of the meta-training stream: for each, the support world A and the rearranged query world B\n"
      "(JSON and PNG), an index tasks.json, and sheet.png with every pair side by side.");
  verb->add_option("--family", args->family, "Task family: sprite or grid")
      ->check(CLI::IsMember({"sprite", "grid"}))
      ->capture_default_str();
  verb->add_option("--split", args->split, "train, test-seen or test-unseen")
      ->check(CLI::IsMember({"train", "test-seen", "test-unseen"}))
      ->capture_default_str();
  verb->add_option("--seed", args->seed, "Stream seed (as given to meta-training)")->capture_default_str();
  verb->add_option("--batch", args->batch, "Which batch of the stream")->capture_default_str();
  verb->add_option("--count", args->count, "Tasks to export")->check(CLI::Range(1, 1000))->capture_default_str();
  verb->add_option("--size", args->size, "Grid size N")->check(CLI::Range(3, 64))->capture_default_str();
  add_counts_option(*verb, args->counts);
  verb->add_option("--out-dir", args->out_dir, "Output directory (created if missing)")->required();
  verb->callback([args] {
    create_output_directory(args->out_dir, "--out-dir");
    const auto stream = irl::mandril::task_stream(irl::mandril::parse_task_family(args->family), args->seed,
                                                  worlds::parse_split(args->split), args->size, args->counts);
    nlohmann::json index = new_document("intent.tasks", 1);
    index["family"] = args->family;
    index["split"] = args->split;
    index["seed"] = args->seed;
    index["batch"] = args->batch;
    index["tasks"] = nlohmann::json::array();
    std::vector<cv::Mat> rows;
    for (int i = 0; i < args->count; ++i) {
      const worlds::MetaTask task = stream->task(args->batch, static_cast<std::uint64_t>(i));
      char stem[32];
      std::snprintf(stem, sizeof stem, "task-%03d", i);
      const std::string base = args->out_dir + "/" + stem;
      worlds::write_world(base + "-a.json", task.support);
      worlds::write_world(base + "-b.json", task.query);
      const cv::Mat a = worlds::render_scene(task.support), b = worlds::render_scene(task.query);
      worlds::write_png(base + "-a.png", a);
      worlds::write_png(base + "-b.png", b);
      const worlds::GridTask& t = *task.support.task;
      index["tasks"].push_back({{"support", std::string(stem) + "-a.json"},
                                {"query", std::string(stem) + "-b.json"},
                                {"goal", t.goal_type},
                                {"obstacles", {t.obstacle_types[0], t.obstacle_types[1]}},
                                {"preferred_terrain", t.preferred_terrain}});
      cv::Mat pair(std::max(a.rows, b.rows), a.cols + b.cols + 12, CV_8UC3, cv::Scalar(255, 255, 255));
      a.copyTo(pair(cv::Rect(0, 0, a.cols, a.rows)));
      b.copyTo(pair(cv::Rect(a.cols + 12, 0, b.cols, b.rows)));
      rows.push_back(pair);
    }
    write_json_file(args->out_dir + "/tasks.json", index);
    cv::Mat sheet;
    cv::vconcat(rows, sheet);
    worlds::write_png(args->out_dir + "/sheet.png", sheet);
  });
}

}  // namespace intent::cli
