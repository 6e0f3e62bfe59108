#include "intent/worlds/sprites.hpp"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"

namespace intent::worlds {
namespace {

constexpr int kShapes = 5, kColours = 5, kPatterns = 4, kTerrainVariants = 4;
constexpr int kSupersample = 8;
// BGR, chosen to stand out against both grass and dirt.
const cv::Scalar kColourBgr[kColours] = {
    {40, 40, 225}, {230, 110, 30}, {40, 220, 245}, {245, 245, 245}, {190, 50, 160}};
const char* const kColourNames[kColours] = {"red", "blue", "yellow", "white", "purple"};
const char* const kShapeNames[kShapes] = {"circle", "square", "triangle", "diamond", "cross"};
const char* const kPatternNames[kPatterns] = {"solid", "hollow", "dotted", "two-tone"};
const cv::Scalar kTerrainBgr[] = {{60, 150, 80}, {60, 100, 145}};

// Index -> combination, fixed once: a seeded shuffle with our own RNG, so it is
// the same on every machine and compiler.
const std::array<int, kSprites>& look_permutation() {
  static const std::array<int, kSprites> perm = [] {
    std::vector<int> v(kSprites);
    std::iota(v.begin(), v.end(), 0);
    Rng rng(0x5b41e5);
    rng.shuffle(v);
    std::array<int, kSprites> a{};
    std::copy(v.begin(), v.end(), a.begin());
    return a;
  }();
  return perm;
}

// The contrasting colour for patterns: dark on light colours, white on dark ones.
cv::Scalar contrast(int colour) {
  return (colour == 2 || colour == 3) ? cv::Scalar(30, 30, 30) : cv::Scalar(250, 250, 250);
}

std::vector<cv::Point> shape_outline(int shape, int size) {
  const int c = size / 2, r = size * 42 / 100, t = size * 19 / 100;
  switch (shape) {
    case 2:
      return {{c, c - r}, {c + r, c + r * 8 / 10}, {c - r, c + r * 8 / 10}};
    case 3:
      return {{c, c - r}, {c + r, c}, {c, c + r}, {c - r, c}};
    case 4:
      return {{c - t, c - r}, {c + t, c - r}, {c + t, c - t}, {c + r, c - t}, {c + r, c + t}, {c + t, c + t},
              {c + t, c + r}, {c - t, c + r}, {c - t, c + t}, {c - r, c + t}, {c - r, c - t}, {c - t, c - t}};
    default:
      return {};
  }
}

// Draws the shape into a single-channel mask (value 255): filled, or as an
// outline `thickness` wide when thickness > 0.
void draw_shape(cv::Mat& mask, int shape, int thickness = 0) {
  const int size = mask.rows, c = size / 2, r = size * 42 / 100;
  const int line = thickness > 0 ? thickness : cv::FILLED;
  if (shape == 0) {
    cv::circle(mask, {c, c}, thickness > 0 ? r - thickness / 2 : r, 255, line, cv::LINE_AA);
  } else if (shape == 1) {
    const int h = r * 85 / 100 - (thickness > 0 ? thickness / 2 : 0);
    cv::rectangle(mask, {c - h, c - h}, {c + h, c + h}, 255, line);
  } else if (thickness > 0) {
    cv::polylines(mask, std::vector<std::vector<cv::Point>>{shape_outline(shape, size)}, true, 255, thickness,
                  cv::LINE_AA);
  } else {
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{shape_outline(shape, size)}, 255, cv::LINE_AA);
  }
}

cv::Mat area_resample(const cv::Mat& big, int px) {
  cv::Mat small;
  cv::resize(big, small, cv::Size(px, px), 0, 0, cv::INTER_AREA);
  return small;
}

}  // namespace

SpriteLook sprite_look(int sprite) {
  if (sprite < 0 || sprite >= kSprites)
    throw Error("", "sprite", "expected a sprite index in [0, 99], got " + std::to_string(sprite));
  const int combo = look_permutation()[sprite];
  return {combo / (kColours * kPatterns), (combo / kPatterns) % kColours, combo % kPatterns};
}

std::string describe_sprite(int sprite) {
  const SpriteLook look = sprite_look(sprite);
  return std::string(kColourNames[look.colour]) + " " + kPatternNames[look.pattern] + " " + kShapeNames[look.shape];
}

const std::vector<std::string>& sprite_terrain_names() {
  static const std::vector<std::string> names{"grass", "dirt"};
  return names;
}

SpriteRenderer::SpriteRenderer(int cell_px) : px_(cell_px) {
  if (px_ < 4 || px_ > 256)
    throw Error("", "cell_px", "expected a cell size in [4, 256] pixels, got " + std::to_string(px_));
  const int big = px_ * kSupersample;
  for (int i = 0; i < kSprites; ++i) {
    const SpriteLook look = sprite_look(i);
    cv::Mat silhouette = cv::Mat::zeros(big, big, CV_8UC1);
    draw_shape(silhouette, look.shape);
    cv::Mat colour(big, big, CV_8UC3, kColourBgr[look.colour]);
    cv::Mat alpha = silhouette.clone();
    // A thin dark rim keeps light sprites visible on light terrain.
    cv::Mat inner;
    cv::erode(silhouette, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {kSupersample + 1, kSupersample + 1}));
    colour.setTo(cv::Scalar(25, 25, 25), silhouette - inner > 128);
    const cv::Scalar second = contrast(look.colour);
    if (look.pattern == 1) {  // hollow: only an outline 1.6 px wide, the terrain shows inside
      alpha.setTo(0);
      draw_shape(alpha, look.shape, kSupersample * 16 / 10);
      colour.setTo(kColourBgr[look.colour]);
    } else if (look.pattern == 2) {  // a contrasting centre dot
      cv::circle(colour, {big / 2, big / 2}, big * 14 / 100, second, cv::FILLED, cv::LINE_AA);
    } else if (look.pattern == 3) {  // two-tone: right half in the contrasting colour
      cv::Mat right = colour(cv::Rect(big / 2, 0, big - big / 2, big));
      cv::Mat right_inner = inner(cv::Rect(big / 2, 0, big - big / 2, big));
      right.setTo(second, right_inner > 128);
    }
    Tile tile;
    area_resample(colour, px_).convertTo(tile.bgr, CV_32FC3, 1.0 / 255);
    area_resample(alpha, px_).convertTo(tile.alpha, CV_32FC1, 1.0 / 255);
    sprites_.push_back(tile);
  }
  // Terrain: a base colour with seeded low-amplitude noise and a few darker
  // specks (grass blades, pebbles), in several variants per type.
  for (int t = 0; t < static_cast<int>(sprite_terrain_names().size()); ++t) {
    std::vector<cv::Mat> variants;
    for (int v = 0; v < kTerrainVariants; ++v) {
      Rng rng(0x7e77a1 + 97 * t + v);
      cv::Mat tile(px_, px_, CV_32FC3);
      for (int y = 0; y < px_; ++y)
        for (int x = 0; x < px_; ++x) {
          const double shade = 1.0 + 0.08 * (rng.uniform() - 0.5) + (rng.uniform() < 0.08 ? -0.18 : 0.0);
          for (int ch = 0; ch < 3; ++ch)
            tile.at<cv::Vec3f>(y, x)[ch] = static_cast<float>(std::clamp(kTerrainBgr[t][ch] / 255.0 * shade, 0.0, 1.0));
        }
      variants.push_back(tile);
    }
    terrain_.push_back(variants);
  }
}

cv::Mat SpriteRenderer::render(const GridScene& scene) const {
  const int n = scene.size;
  cv::Mat canvas(n * px_, n * px_, CV_32FC3);
  Rng variants(scene.seed ^ 0x9e3779b97f4a7c15ULL);
  for (int c = 0; c < scene.cells(); ++c) {
    const int terrain = scene.terrain[c];
    if (terrain < 0 || terrain >= static_cast<int>(terrain_.size()))
      throw Error("", "terrain",
                  "sprite scenes have terrain types 0 (grass) and 1 (dirt), got " + std::to_string(terrain));
    cv::Mat cell = canvas(cv::Rect((c % n) * px_, (c / n) * px_, px_, px_));
    terrain_[terrain][variants.below(kTerrainVariants)].copyTo(cell);
    const int sprite = scene.object[c];
    if (sprite < 0) continue;
    if (sprite >= kSprites)
      throw Error("", "objects", "object type " + std::to_string(sprite) + " is not a sprite (0..99)");
    const Tile& tile = sprites_[sprite];
    for (int y = 0; y < px_; ++y)
      for (int x = 0; x < px_; ++x) {
        const float a = tile.alpha.at<float>(y, x);
        cell.at<cv::Vec3f>(y, x) = a * tile.bgr.at<cv::Vec3f>(y, x) + (1.0f - a) * cell.at<cv::Vec3f>(y, x);
      }
  }
  cv::Mat out;
  canvas.convertTo(out, CV_8UC3, 255.0);
  return out;
}

cv::Mat SpriteRenderer::sprite_on(int sprite, int terrain) const {
  GridScene one;
  one.size = 1;
  one.terrain = {terrain};
  one.object = {sprite};
  sprite_look(sprite);  // validates the index
  return render(one);
}

cv::Mat SpriteRenderer::contact_sheet(int zoom) const {
  constexpr int kCols = 10, kLabel = 16, kPad = 6;
  const int tile = px_ * zoom;
  const int cell_w = 2 * tile + 3 * kPad, cell_h = tile + kLabel + 2 * kPad;
  cv::Mat sheet(kSprites / kCols * cell_h + 30, kCols * cell_w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < kSprites; ++i) {
    const int x0 = (i % kCols) * cell_w, y0 = (i / kCols) * cell_h;
    for (int t = 0; t < 2; ++t) {
      cv::Mat big;
      cv::resize(sprite_on(i, t), big, cv::Size(tile, tile), 0, 0, cv::INTER_NEAREST);
      big.copyTo(sheet(cv::Rect(x0 + kPad + t * (tile + kPad), y0 + kPad, tile, tile)));
    }
    const bool held_out = is_held_out_sprite(i);
    if (held_out)
      cv::rectangle(sheet, {x0 + 2, y0 + 2}, {x0 + cell_w - 3, y0 + cell_h - 3}, cv::Scalar(30, 30, 220), 2);
    cv::putText(sheet, std::to_string(i) + (held_out ? " held out" : ""), {x0 + kPad, y0 + cell_h - kPad - 2},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, held_out ? cv::Scalar(30, 30, 200) : cv::Scalar(40, 40, 40), 1,
                cv::LINE_AA);
  }
  cv::putText(sheet,
              "SpriteWorld sprites at " + std::to_string(px_) + " px (x" + std::to_string(zoom) +
                  "), on grass and dirt; 0-79 meta-train, 80-99 held out (red)",
              {kPad, sheet.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  return sheet;
}

std::vector<float> to_chw_rgb(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC3) throw Error("", "image", "expected an 8-bit 3-channel image");
  const int H = image.rows, W = image.cols;
  std::vector<float> out(static_cast<std::size_t>(3) * H * W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) out[(static_cast<std::size_t>(c) * H + y) * W + x] = p[2 - c] / 255.0f;
    }
  return out;
}

}  // namespace intent::worlds
