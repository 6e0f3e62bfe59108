#include "intent/eval/detection_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/goals/flo.hpp"

namespace intent::eval {

namespace {

constexpr double kFoundWeight = 0.5;

double share(int count, int of) {
  return of > 0 ? static_cast<double>(count) / of : std::numeric_limits<double>::quiet_NaN();
}

template <std::size_t N>
int argmax(const std::array<double, N>& p) {
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

// The most probable shape and colour: the type probabilities summed over colours, and over shapes.
std::pair<int, int> shape_and_colour(const goals::Detection& d) {
  std::array<double, worlds::kTabletopShapes> shape{};
  std::array<double, worlds::kTabletopColours> colour{};
  for (int t = 0; t < worlds::kTabletopTypes; ++t) {
    shape[static_cast<std::size_t>(static_cast<int>(worlds::shape_of(t)))] += d.type[static_cast<std::size_t>(t)];
    colour[static_cast<std::size_t>(worlds::colour_of(t))] += d.type[static_cast<std::size_t>(t)];
  }
  return {argmax(shape), argmax(colour)};
}

// Object k of a scene and the detection matched to it: all (object,
// detection) pairs within match_px, nearest first, each side used once.
std::vector<std::pair<int, int>> match(const goals::SceneDetections& truth, const goals::SceneDetections& found,
                                       double match_px) {
  std::vector<std::tuple<double, int, int>> pairs;
  for (std::size_t k = 0; k < truth.size(); ++k)
    for (std::size_t d = 0; d < found.size(); ++d) {
      if (found[d].weight < kFoundWeight) continue;
      const double distance = std::hypot(found[d].x - truth[k].x, found[d].y - truth[k].y);
      if (distance <= match_px) pairs.emplace_back(distance, static_cast<int>(k), static_cast<int>(d));
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> object_taken(truth.size()), detection_taken(found.size());
  std::vector<std::pair<int, int>> matched;
  for (const auto& [distance, k, d] : pairs) {
    if (object_taken[static_cast<std::size_t>(k)] || detection_taken[static_cast<std::size_t>(d)]) continue;
    object_taken[static_cast<std::size_t>(k)] = detection_taken[static_cast<std::size_t>(d)] = true;
    matched.emplace_back(k, d);
  }
  return matched;
}

}  // namespace

void DetectionEvalConfig::validate() const {
  if (prior.empty()) throw Error("", "prior", "give a goal model with a cells trunk (e.g. data/goals/posterior.pt)");
  if (scenes_per_type < 1 || scenes_per_type > 1000) throw Error("", "scenes-per-type", "expected 1..1000");
  if (!(match_px > 0 && match_px <= 16)) throw Error("", "match-px", "expected a distance in (0, 16] px");
}

void DetectionTally::add(const DetectionTally& o) {
  objects += o.objects, found += o.found, type_right += o.type_right, shape_right += o.shape_right;
  colour_right += o.colour_right, zone_right += o.zone_right;
  type_probability += o.type_probability, position_error += o.position_error;
}

double DetectionTally::recall() const { return share(found, objects); }
double DetectionTally::type_accuracy() const { return share(type_right, objects); }
double DetectionTally::shape_accuracy() const { return share(shape_right, objects); }
double DetectionTally::colour_accuracy() const { return share(colour_right, objects); }
double DetectionTally::zone_accuracy() const { return share(zone_right, objects); }
double DetectionTally::mean_type_probability() const {
  return found > 0 ? type_probability / found : std::numeric_limits<double>::quiet_NaN();
}
double DetectionTally::mean_position_error() const {
  return found > 0 ? position_error / found : std::numeric_limits<double>::quiet_NaN();
}

DetectionTally DetectionEvalReport::pooled(bool held_out) const {
  DetectionTally sum;
  for (int t = 0; t < worlds::kTabletopTypes; ++t)
    if (worlds::is_held_out_type(t) == held_out) sum.add(per_type[static_cast<std::size_t>(t)]);
  return sum;
}

std::vector<DetectionEvalReport::Confusion> DetectionEvalReport::top_confusions(std::size_t limit) const {
  std::vector<Confusion> all;
  for (int t = 0; t < worlds::kTabletopTypes; ++t)
    for (int u = 0; u < worlds::kTabletopTypes; ++u) {
      const int n = confusions[static_cast<std::size_t>(t)][static_cast<std::size_t>(u)];
      if (t != u && n > 0) all.push_back({t, u, n});
    }
  std::stable_sort(all.begin(), all.end(), [](const Confusion& a, const Confusion& b) { return a.count > b.count; });
  if (all.size() > limit) all.resize(limit);
  return all;
}

void score_detections(const std::vector<worlds::TabletopScene>& scenes,
                      const std::vector<goals::SceneDetections>& detections, double match_px,
                      DetectionEvalReport& report) {
  if (scenes.size() != detections.size()) throw Error("", "detections", "expected one list of detections per scene");
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const goals::SceneDetections truth = goals::exact_detections(scenes[i]);
    const goals::SceneDetections& found = detections[i];
    std::vector<DetectionTally> object(truth.size());
    for (std::size_t k = 0; k < truth.size(); ++k) object[k].objects = 1;
    const std::vector<std::pair<int, int>> matched = match(truth, found, match_px);
    for (const auto& [k, d] : matched) {
      const goals::Detection& det = found[static_cast<std::size_t>(d)];
      const int type = scenes[i].objects[static_cast<std::size_t>(k)].type;
      const int read_as = argmax(det.type);
      const auto [shape, colour] = shape_and_colour(det);
      DetectionTally& o = object[static_cast<std::size_t>(k)];
      o.found = 1;
      o.type_right = read_as == type;
      o.shape_right = shape == static_cast<int>(worlds::shape_of(type));
      o.colour_right = colour == worlds::colour_of(type);
      const int zone = argmax(truth[static_cast<std::size_t>(k)].zone), zone_read = argmax(det.zone);
      o.zone_right = zone_read == zone;
      ++report.zone_confusions[static_cast<std::size_t>(zone)][static_cast<std::size_t>(zone_read)];
      o.type_probability = det.type[static_cast<std::size_t>(type)];
      o.position_error =
          std::hypot(det.x - truth[static_cast<std::size_t>(k)].x, det.y - truth[static_cast<std::size_t>(k)].y);
      ++report.confusions[static_cast<std::size_t>(type)][static_cast<std::size_t>(read_as)];
    }
    for (std::size_t k = 0; k < truth.size(); ++k)
      report.per_type[static_cast<std::size_t>(scenes[i].objects[k].type)].add(object[k]);
    const long strong =
        std::count_if(found.begin(), found.end(), [](const goals::Detection& d) { return d.weight >= kFoundWeight; });
    report.false_detections += static_cast<int>(strong) - static_cast<int>(matched.size());
    ++report.scenes;
  }
}

std::vector<worlds::TabletopScene> detection_eval_scenes(const DetectionEvalConfig& config) {
  std::vector<worlds::TabletopScene> scenes;
  for (int type = 0; type < worlds::kTabletopTypes; ++type) {
    Rng rng = Rng(config.seed).split(0xde7ec7).split(static_cast<std::uint64_t>(type));
    for (int i = 0; i < config.scenes_per_type; ++i) {
      worlds::TabletopScene s = worlds::sample_random_scene(worlds::ConceptSplit::Test, rng);
      s.objects.front().type = type;
      scenes.push_back(s);
    }
  }
  return scenes;
}

DetectionEvalReport evaluate_detections(const DetectionEvalConfig& config) {
  config.validate();
  const goals::GoalClassifier model = goals::GoalClassifier::load(config.prior);
  const std::vector<worlds::TabletopScene> scenes = detection_eval_scenes(config);
  DetectionEvalReport report;
  constexpr std::size_t kBatch = 64;
  Progress progress("detect-eval", static_cast<std::int64_t>(scenes.size()), "scenes");
  for (std::size_t from = 0; from < scenes.size(); from += kBatch) {
    const std::vector<worlds::TabletopScene> batch(
        scenes.begin() + static_cast<std::ptrdiff_t>(from),
        scenes.begin() + static_cast<std::ptrdiff_t>(std::min(scenes.size(), from + kBatch)));
    std::vector<cv::Mat> images;
    for (const worlds::TabletopScene& s : batch) images.push_back(worlds::render_tabletop(s));
    score_detections(batch, model.detections(images), config.match_px, report);
    progress.update(static_cast<std::int64_t>(from + batch.size()));
  }
  progress.finish();
  return report;
}

}  // namespace intent::eval
