#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace intent::worlds {

/// Encodes `image` (8-bit, 1 or 3 channels, BGR) as PNG and writes it atomically
/// (temp file + rename). Throws intent::Error naming `path` on failure.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace intent::worlds
