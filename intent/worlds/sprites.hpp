#pragma once
// SpriteWorld's pictures (DESIGN §6, `sprite`): a library of 100 procedurally
// drawn sprites, textured terrain tiles, and the renderer that turns a grid
// scene into the image a reward CNN sees.

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

inline constexpr int kSprites = 100;
inline constexpr int kTrainSprites = 80;  // sprites 0..79 meta-train; 80..99 are held out
inline bool is_held_out_sprite(int sprite) { return sprite >= kTrainSprites; }

/// What a sprite looks like: one of 5 shapes × 5 colours × 4 patterns. Sprite
/// indices map to these 100 combinations through a fixed permutation, so the
/// held-out sprites mix every shape, colour and pattern rather than being, say,
/// all crosses. Fixed forever: an index always names the same picture.
struct SpriteLook {
  int shape;    ///< 0 circle, 1 square, 2 triangle, 3 diamond, 4 cross
  int colour;   ///< 0 red, 1 blue, 2 yellow, 3 white, 4 purple
  int pattern;  ///< 0 solid, 1 hollow, 2 centre dot, 3 two-tone
};
/// Throws intent::Error for an index outside [0, 100).
SpriteLook sprite_look(int sprite);
std::string describe_sprite(int sprite);  // e.g. "red hollow circle"

/// The terrain types of sprite scenes, in index order.
const std::vector<std::string>& sprite_terrain_names();  // {"grass", "dirt"}

/// Draws sprite scenes at `cell_px` pixels per cell. Builds its sprite and
/// terrain tiles once (anti-aliased by drawing at 8× and area-resampling), so
/// rendering a scene is a few tile copies and alpha blends. Thread-safe after
/// construction (render does not modify the library).
class SpriteRenderer {
 public:
  /// Throws intent::Error for cell_px outside [4, 256].
  explicit SpriteRenderer(int cell_px = 10);

  int cell_px() const { return px_; }
  /// The scene as an 8-bit BGR image (OpenCV's channel order) of N·px × N·px.
  /// Terrain tiles vary per cell (a few textured variants, chosen from the
  /// scene's seed), so no terrain is a single colour value. Throws
  /// intent::Error if an object index is not a sprite or a terrain type is unknown.
  cv::Mat render(const GridScene& scene) const;
  /// One sprite over a terrain tile: BGR, px × px.
  cv::Mat sprite_on(int sprite, int terrain) const;
  /// A labelled contact sheet of all 100 sprites, each shown at this renderer's
  /// cell size on grass and on dirt (magnified `zoom`× without smoothing, so the
  /// pixels are the ones the model sees); held-out sprites are framed in red.
  cv::Mat contact_sheet(int zoom = 4) const;

 private:
  struct Tile {
    cv::Mat bgr;    ///< CV_32FC3, px × px
    cv::Mat alpha;  ///< CV_32FC1
  };
  int px_;
  std::vector<Tile> sprites_;                  ///< kSprites
  std::vector<std::vector<cv::Mat>> terrain_;  ///< [terrain type][variant] CV_32FC3
};

/// `image` (8-bit BGR, H × W) as a float buffer in RGB channel-major order
/// [3 × H × W], values in [0, 1]: what a CNN takes.
std::vector<float> to_chw_rgb(const cv::Mat& image);

}  // namespace intent::worlds
