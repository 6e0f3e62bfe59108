#pragma once
// Image sets written in tests (intent.image-set): folders of textures that
// are bright or dark, tinted with a hue, so that which concept an image
// shows is trivially separable.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "intent/common/rng.hpp"

namespace intent::testing {

/// A px × px texture: per-pixel values uniform in [200, 255] (bright) or
/// [0, 55] (dark), the channel `hue` (0 blue, 1 green, 2 red) kept and the
/// others at 60%.
inline cv::Mat texture(bool bright, int hue, int px, Rng& rng) {
  cv::Mat m(px, px, CV_8UC3);
  for (int y = 0; y < px; ++y)
    for (int x = 0; x < px; ++x) {
      const double v = (bright ? 200.0 : 0.0) + 55.0 * rng.uniform();
      for (int c = 0; c < 3; ++c) m.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(c == hue ? v : 0.6 * v);
    }
  return m;
}

/// `count` px × px pictures of uniform noise (8-bit BGR), from `seed`.
inline std::vector<cv::Mat> noise_pictures(int count, int px, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> out;
  for (int k = 0; k < count; ++k) {
    cv::Mat m(px, px, CV_8UC3);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    out.push_back(m);
  }
  return out;
}

/// Writes `pictures` into `folder` (created) as 0.png, 1.png, ...; returns `folder`.
inline std::string write_pictures(const std::string& folder, const std::vector<cv::Mat>& pictures) {
  std::filesystem::create_directories(folder);
  for (std::size_t k = 0; k < pictures.size(); ++k) cv::imwrite(folder + "/" + std::to_string(k) + ".png", pictures[k]);
  return folder;
}

/// Writes `count` textures into `folder` (created) as PNGs of side `px`.
inline void write_textures(const std::string& folder, bool bright, int hue, int px, int count, Rng& rng) {
  std::filesystem::create_directories(folder);
  for (int k = 0; k < count; ++k)
    cv::imwrite(folder + "/" + std::to_string(100 + k) + ".png", texture(bright, hue, px, rng));
}

/// One concept of a brightness set: `bright` positives of `hue` and the opposite brightness as its negatives.
struct BrightnessConcept {
  std::string dir, split;
  bool bright;
  int hue;
};

/// Writes the set of `concepts` into `root` (positives and negatives/ of `count` images each, side `px`)
/// with its index images.json; deterministic in `seed`.
inline void write_brightness_set(const std::string& root, const std::vector<BrightnessConcept>& concepts, int px,
                                 int count, std::uint64_t seed) {
  Rng rng(seed);
  nlohmann::json index{{"format", "intent.image-set"}, {"version", 1}, {"concepts", nlohmann::json::array()}};
  for (const BrightnessConcept& c : concepts) {
    write_textures(root + "/" + c.dir + "/positives", c.bright, c.hue, px, count, rng);
    write_textures(root + "/" + c.dir + "/negatives", !c.bright, c.hue, px, count, rng);
    index["concepts"].push_back({{"dir", c.dir}, {"split", c.split}});
  }
  std::ofstream(root + "/images.json") << index.dump(1);
}

/// Bright and dark concepts in red and in green to train on (each hue both ways, so that no hue says which
/// brightness is the goal: the support must), and bright blue held out as the test concept.
inline std::vector<BrightnessConcept> bright_dark_concepts() {
  return {{"bright-red", "train", true, 2},
          {"dark-red", "train", false, 2},
          {"bright-green", "train", true, 1},
          {"dark-green", "train", false, 1},
          {"bright-blue", "test", true, 0}};
}

}  // namespace intent::testing
