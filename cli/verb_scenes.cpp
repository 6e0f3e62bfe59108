// intent scenes: tabletop pictures of a goal concept, positives and negatives,
// so that a goal classifier can be tried without a camera.

#include <filesystem>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::cli {

namespace {

struct ScenesArgs {
  std::string family = "tabletop";
  std::string concept_arg = "0";
  std::string concept_family = "present";
  std::string split = "test";
  int positives = 5;
  int negatives = 5;
  std::uint64_t seed = 0;
  std::string out_dir;
};

// A sheet of the first scenes: positives on top, negatives below, magnified 3x without smoothing.
cv::Mat contact_sheet(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives) {
  const int px = worlds::kTabletopPx, gap = 4;
  const std::size_t columns = std::max<std::size_t>({positives.size(), negatives.size(), 1});
  cv::Mat sheet((px + gap) * 2, static_cast<int>(columns) * (px + gap), CV_8UC3, cv::Scalar(255, 255, 255));
  const std::vector<cv::Mat>* rows[2] = {&positives, &negatives};
  for (int r = 0; r < 2; ++r)
    for (std::size_t c = 0; c < rows[r]->size(); ++c)
      (*rows[r])[c].copyTo(sheet(cv::Rect(static_cast<int>(c) * (px + gap), r * (px + gap), px, px)));
  cv::resize(sheet, sheet, cv::Size(), 3, 3, cv::INTER_NEAREST);
  return sheet;
}

void write_scenes(const ScenesArgs& args) {
  const worlds::ConceptSplit split = worlds::parse_concept_split(args.split);
  const worlds::Concept concept = worlds::named_concept(args.concept_arg, args.concept_family, split, args.seed);
  for (const char* sub : {"", "/positives", "/negatives"}) create_output_directory(args.out_dir + sub, "--out");

  nlohmann::json index = new_document("intent.concept", 1);
  index["spec"] = concept.spec();
  index["description"] = concept.describe();
  index["split"] = args.split;
  index["seed"] = args.seed;
  index["scenes"] = nlohmann::json::array();
  std::vector<cv::Mat> row[2];
  int counts[2] = {0, 0};  // negatives, positives written
  for (const worlds::LabelledScene& s :
       worlds::concept_scenes(concept, split, args.positives, args.negatives, args.seed)) {
    const int label = s.positive ? 1 : 0, i = counts[label]++;
    char stem[32];
    std::snprintf(stem, sizeof stem, "%s-%03d", label ? "positive" : "negative", i);
    const std::string rel = std::string(label ? "positives/" : "negatives/") + stem;
    const std::string base = args.out_dir + "/" + rel;
    nlohmann::json doc = worlds::scene_to_json(s.scene);
    doc["label"] = label;
    doc["kind"] = s.kind;
    doc["concept"] = concept.spec();
    write_json_file(base + ".json", doc);
    const cv::Mat image = worlds::render_tabletop(s.scene);
    worlds::write_png(base + ".png", image);
    index["scenes"].push_back({{"image", rel + ".png"}, {"label", label}, {"kind", s.kind}});
    if (i < 10) row[label].push_back(image);
  }
  write_json_file(args.out_dir + "/concept.json", index);
  worlds::write_png(args.out_dir + "/sheet.png", contact_sheet(row[1], row[0]));
}

}  // namespace

void add_scenes_verb(CLI::App& app) {
  auto args = std::make_shared<ScenesArgs>();
  CLI::App* verb = app.add_subcommand(
      "scenes",
      "Render tabletop scenes of a goal concept: positives/positive-NNN.png (the concept holds) and\n"
      "negatives/negative-NNN.png (alternately hard negatives and random scenes where the concept does not hold),\n"
      "each with its intent.scene JSON, plus concept.json and sheet.png. Hard negatives: present, a look-alike of A\n"
      "(same shape or colour) instead of A; zone, near, offset, in 2/5, 3/10, 3/10 of them, A just outside the\n"
      "boundary (0.5-4 px; offset: 0.5 px beyond the tolerance to twice it, half in the right direction at a wrong\n"
      "length), A clearly outside (offset: mostly mirrored or turned 90 degrees), or a look-alike of A where A\n"
      "should be. Positives reach to within 0.5 px of the boundary (offset: 5% of the tolerance).\n"
      "Concepts: present(A), zone(A,Z), near(A,B,d), offset(A,B,dx,dy,tol) with objects A, B an object type in\n"
      "0..63 (type = shape*8 + colour), a colour (red green blue yellow magenta cyan orange white: any object of\n"
      "it) or a shape (circle ring square triangle diamond cross hexagon star), e.g. zone(yellow,3); zone colours\n"
      "Z in 0..3 and lengths in px of the 64x64 picture. A positive of a colour or shape draws a fitting type.\n"
      "Held out of training (--split test): A's type (one per shape and per colour: 0 13 18 31 36 41 54 59), the\n"
      "near distance and offset length 17 px (training: 14 and 20). Offset directions are the 8 multiples of\n"
      "45 degrees in both splits: no direction is held out.");
  verb->add_option("--family", args->family, "Scene family")->check(CLI::IsMember({"tabletop"}))->capture_default_str();
  verb->add_option("--concept", args->concept_arg,
                   "A concept spec, e.g. near(3,17,14), or an index N: the N-th random concept of --concept-family "
                   "in --split")
      ->capture_default_str();
  verb->add_option("--concept-family", args->concept_family, "present, zone, near or offset (with an index --concept)")
      ->capture_default_str();
  verb->add_option("--split", args->split, "train or test: which object types and offsets scenes (and concepts) use")
      ->capture_default_str();
  verb->add_option("--positives", args->positives, "Positive scenes")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  verb->add_option("--negatives", args->negatives, "Negative scenes")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  verb->add_option("--seed", args->seed, "Seed of the scenes (and of an index concept)")->capture_default_str();
  verb->add_option("--out", args->out_dir, "Output directory (created if missing)")->required();
  verb->callback([args] { write_scenes(*args); });
}

}  // namespace intent::cli
