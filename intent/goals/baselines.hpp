#pragma once
// The baselines FLO is compared with (DESIGN §5), all scoring images by how
// much they look like the K positives (higher = more likely a success).
// This header does not include LibTorch.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace intent::goals {

/// −min_k ‖x − p_k‖₂ over RGB pixels in [0, 1]. Images: 8-bit BGR of one size.
/// Throws intent::Error for no positives or mismatched sizes.
std::vector<double> pixel_distance_scores(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& images);

struct AutoencoderConfig {
  int iterations = 3000;
  int batch = 32;
  int latent = 64;
  double lr = 1e-3;
  std::uint64_t seed = 0;
  int threads = 1;
  nlohmann::json provenance = nlohmann::json::object();
  /// Throws intent::Error naming the option for values out of range.
  void validate() const;
};

/// A convolutional autoencoder of tabletop scenes (training split object
/// types only): encoder 3 × (conv 3×3 stride 2, 32, ReLU), FC `latent`;
/// decoder FC, 3 × transposed conv; sigmoid; trained on the mean squared
/// pixel error of freshly rendered random scenes.
class Autoencoder {
 public:
  /// Trains, shows progress, writes `out` and `out`.curves.png; returns the model.
  static Autoencoder train(const AutoencoderConfig& config, const std::string& out);
  /// Throws intent::Error naming the file for missing, damaged or foreign archives.
  static Autoencoder load(const std::string& path);
  /// [N × latent] codes, row-major.
  std::vector<std::vector<float>> encode(const std::vector<cv::Mat>& images) const;
  /// Reconstructions (8-bit BGR), for looking at.
  std::vector<cv::Mat> reconstruct(const std::vector<cv::Mat>& images) const;
  const nlohmann::json& metadata() const;

  struct Impl;

 private:
  explicit Autoencoder(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

/// −min_k ‖x − p_k‖₂ over embeddings (rows of one length, e.g.
/// GoalClassifier::embeddings). Throws intent::Error for no positives or rows
/// of different lengths.
std::vector<double> nearest_positive_scores(const std::vector<std::vector<float>>& positives,
                                            const std::vector<std::vector<float>>& images);

/// −min_k ‖z(x) − z(p_k)‖₂ in the autoencoder's latent space.
std::vector<double> embedding_distance_scores(const Autoencoder& encoder, const std::vector<cv::Mat>& positives,
                                              const std::vector<cv::Mat>& images);

struct ScratchConfig {
  int steps = 60;  ///< full-batch Adam steps
  double lr = 3e-3;
  std::uint64_t seed = 0;  ///< initialisation
  /// Throws intent::Error naming the first field out of range: steps < 0, lr not positive and finite.
  void validate() const;
};
/// p(success) from the reference classifier trained from a random
/// initialisation on `positives` (label 1) against `negatives` (label 0, e.g.
/// random scenes), then applied to `images`.
std::vector<double> scratch_scores(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives,
                                   const std::vector<cv::Mat>& images, const ScratchConfig& config);

}  // namespace intent::goals
