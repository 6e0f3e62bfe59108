#pragma once
// Pictures of grid scenes for people: the world, demonstrations drawn on it,
// and reward maps. 8-bit BGR images, `cell_px` pixels per cell.

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

/// The scene for people, with a caption below. Grid scenes: terrain colours,
/// objects as numbered shapes, the goal ringed in gold and obstacles boxed in
/// red; solids in charcoal. Sprite scenes: exactly the pixels the reward model sees (10 px cells),
/// magnified by the largest whole factor that keeps cells within `cell_px`.
cv::Mat render_scene(const GridScene& scene, int cell_px = 48);

/// Rings the task's goal cells in gold and boxes its obstacle cells in red on
/// `image` (cells of `cell_px` pixels). Nothing when the scene has no task.
void outline_task_cells(cv::Mat& image, const GridScene& scene, int cell_px);

/// `body` with `text` below it, wrapped at spaces to the image's width.
cv::Mat with_caption(const cv::Mat& body, const std::string& text);

/// Draws the scene's solid obstacles (nav2d walls and blocks) in charcoal onto
/// `image`, whose cells are `cell_px` pixels (render_scene's and render_reward's are).
void draw_solids(cv::Mat& image, const GridScene& scene, int cell_px);

/// Draws each trajectory of `demos` (states of a grid with `grid_cols`
/// columns) as a coloured polyline through cell centres: start dot, end ring.
/// The cell size is image.cols / grid_cols, which holds for render_scene's pictures.
void draw_trajectories(cv::Mat& image, const Demonstrations& demos, int grid_cols);

/// A heat map of `values` laid out as rows × cols cells (viridis, with a colour
/// bar and its range), the scene's goal and obstacle cells outlined when
/// `scene` is given, the trajectories of `demos` when given, and `title` below.
/// Cells are at least `cell_px` and tall enough for a readable colour bar.
/// Throws intent::Error if the sizes disagree.
cv::Mat render_reward(const Eigen::VectorXd& values, int rows, int cols, const GridScene* scene,
                      const std::string& title, const Demonstrations* demos = nullptr, int cell_px = 48);

}  // namespace intent::worlds
