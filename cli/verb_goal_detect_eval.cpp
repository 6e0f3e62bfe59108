// intent goal detect-eval: the detection benchmark of a cells trunk, per
// object type, held-out types beside training ones.

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/eval/detection_eval.hpp"

namespace intent::cli {
namespace {

using eval::DetectionTally;

nlohmann::json number_or_null(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

nlohmann::json tally_json(const DetectionTally& t) {
  return {{"objects", t.objects},
          {"recall", number_or_null(t.recall())},
          {"type_accuracy", number_or_null(t.type_accuracy())},
          {"shape_accuracy", number_or_null(t.shape_accuracy())},
          {"colour_accuracy", number_or_null(t.colour_accuracy())},
          {"zone_accuracy", number_or_null(t.zone_accuracy())},
          {"mean_type_probability", number_or_null(t.mean_type_probability())},
          {"mean_position_error_px", number_or_null(t.mean_position_error())}};
}

std::string tally_cells(const DetectionTally& t) {
  char out[160];
  std::snprintf(out, sizeof out, "%d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f", t.objects, t.recall(),
                t.type_accuracy(), t.shape_accuracy(), t.colour_accuracy(), t.zone_accuracy(),
                t.mean_type_probability(), t.mean_position_error());
  return out;
}

constexpr const char* kTallyHeader =
    "objects | found | type | shape | colour | zone | p(true type) | position error (px)";

// Writes the files; returns summary.json's content.
nlohmann::json write_report(const eval::DetectionEvalConfig& config, const eval::DetectionEvalReport& report,
                            const std::string& dir) {
  const DetectionTally held_out = report.pooled(true), training = report.pooled(false);
  std::ostringstream csv, md, confusions;
  csv << "type,name,held_out,objects,recall,type_accuracy,shape_accuracy,colour_accuracy,zone_accuracy,"
         "mean_type_probability,mean_position_error_px\n";
  for (int t = 0; t < worlds::kTabletopTypes; ++t) {
    const DetectionTally& r = report.per_type[static_cast<std::size_t>(t)];
    csv << t << "," << worlds::describe_object_type(t) << "," << worlds::is_held_out_type(t) << "," << r.objects << ","
        << r.recall() << "," << r.type_accuracy() << "," << r.shape_accuracy() << "," << r.colour_accuracy() << ","
        << r.zone_accuracy() << "," << r.mean_type_probability() << "," << r.mean_position_error() << "\n";
  }
  confusions << "type,name,read_as,read_as_name,count\n";
  nlohmann::json top = nlohmann::json::array();
  md << "# Detection benchmark: " << config.prior << "\n\n"
     << report.scenes << " test-split scenes (" << config.scenes_per_type
     << " per object type, its first object of that type), seed " << config.seed
     << ". Shares of objects (a missed object counts as wrong); p(true type) and the position error are means over "
        "the objects found. A detection is an object's when its weight is ≥ 0.5 and its centre within "
     << config.match_px << " px. False detections: " << report.false_detections << ".\n\n| types | " << kTallyHeader
     << " |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n| held out | " << tally_cells(held_out)
     << " |\n| training | " << tally_cells(training) << " |\n\n## Held-out types\n\n| type | " << kTallyHeader
     << " |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (int t = 0; t < worlds::kTabletopTypes; ++t)
    if (worlds::is_held_out_type(t))
      md << "| " << worlds::describe_object_type(t) << " | "
         << tally_cells(report.per_type[static_cast<std::size_t>(t)]) << " |\n";
  md << "\n## Zones under the objects found (rows: the zone under the centre; columns: read as)\n\n| zone |";
  auto zone_name = [](int z) { return z == 0 ? std::string("none") : worlds::zone_colour_name(z - 1); };
  for (int z = 0; z < goals::kDetectionZones; ++z) md << " " << zone_name(z) << " |";
  md << "\n|---|";
  for (int z = 0; z < goals::kDetectionZones; ++z) md << "---:|";
  md << "\n";
  for (int z = 0; z < goals::kDetectionZones; ++z) {
    md << "| " << zone_name(z) << " |";
    for (int y = 0; y < goals::kDetectionZones; ++y)
      md << " " << report.zone_confusions[static_cast<std::size_t>(z)][static_cast<std::size_t>(y)] << " |";
    md << "\n";
  }
  md << "\n## Most frequent confusions\n\n| type | read as | count | held out |\n|---|---|---:|---|\n";
  for (const auto& c : report.top_confusions(64)) {
    const std::string truth = worlds::describe_object_type(c.truth), read = worlds::describe_object_type(c.read_as);
    confusions << c.truth << "," << truth << "," << c.read_as << "," << read << "," << c.count << "\n";
    if (top.size() < 16) {
      md << "| " << truth << " | " << read << " | " << c.count << " | "
         << (worlds::is_held_out_type(c.truth) ? "yes" : "no") << " |\n";
      top.push_back({{"type", truth}, {"read_as", read}, {"count", c.count}});
    }
  }
  write_file_atomic(dir + "/per_type.csv", csv.str());
  write_file_atomic(dir + "/confusions.csv", confusions.str());
  write_file_atomic(dir + "/summary.md", md.str());
  const nlohmann::json summary = {{"prior", config.prior},
                                  {"scenes", report.scenes},
                                  {"seed", config.seed},
                                  {"false_detections", report.false_detections},
                                  {"held_out", tally_json(held_out)},
                                  {"training", tally_json(training)},
                                  {"top_confusions", top}};
  write_json_file(dir + "/summary.json", summary);
  return summary;
}

}  // namespace

void add_goal_detect_eval(CLI::App& goal) {
  struct Args {
    eval::DetectionEvalConfig config;
    std::string out;
    double require = 0;
  };
  auto args = std::make_shared<Args>();
  auto& c = args->config;
  CLI::App* verb = goal.add_subcommand(
      "detect-eval",
      "The detection benchmark of a goal model's cells trunk: per object type (held out of meta-training or not),\n"
      "the share of objects found and read with the right type, shape, colour and zone, the position error, and\n"
      "the most frequent confusions. Writes per_type.csv, confusions.csv, summary.md and summary.json; prints\n"
      "summary.json. Exits 1 when --require-held-out-accuracy is not met.");
  verb->add_option("--prior", c.prior, "A goal model with a cells trunk (a posterior prior or a FLO prior)")
      ->required();
  verb->add_option("--scenes-per-type", c.scenes_per_type, "Scenes per object type (64 types)")->capture_default_str();
  verb->add_option("--seed", c.seed, "Seed of the scenes")->capture_default_str();
  verb->add_option("--match-px", c.match_px, "The farthest a detection's centre may be from its object's (px)")
      ->capture_default_str();
  verb->add_option("--require-held-out-accuracy", args->require,
                   "Exit 1 when the held-out types' type accuracy is below this share (a gate)")
      ->capture_default_str();
  verb->add_option("--out", args->out, "Output directory (created if missing)")->required();
  verb->callback([args] {
    args->config.validate();
    if (!(args->require >= 0 && args->require <= 1))
      throw Error("", "require-held-out-accuracy", "expected a share in [0, 1]");
    create_output_directory(args->out, "--out");
    const eval::DetectionEvalReport report = eval::evaluate_detections(args->config);
    std::printf("%s\n", write_report(args->config, report, args->out).dump(2).c_str());
    const double accuracy = report.pooled(true).type_accuracy();
    if (accuracy < args->require) {
      std::fprintf(stderr, "intent: held-out type accuracy %.4f is below the required %.4f\n", accuracy, args->require);
      exit_status() = 1;
    }
  });
}

}  // namespace intent::cli
