#pragma once
// Images from users for goal classifiers: any size, depth or channel count
// becomes the model's input (8-bit BGR, px × px), with a notice saying what
// was converted.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace intent::goals {

/// `image` as 8-bit BGR px × px: 16-bit and float depths are scaled to 8 bits,
/// grey (or grey + alpha) becomes 3 equal channels, an alpha channel is
/// dropped, a non-square image is centre-cropped to a square, and the square
/// is resized (area averaging when shrinking). When anything changed and
/// `notice` is not null, it receives one line naming `name` and the changes.
/// Throws intent::Error naming `name` for an empty image or >4 channels.
cv::Mat to_model_input(const cv::Mat& image, int px, const std::string& name, std::string* notice);

/// Images are at most this many pixels a side and in all (a 16-bit RGBA
/// image this size decodes to 256 MB): larger headers are refused before
/// decoding, so that a small file cannot claim gigabytes.
constexpr int kMaxImageSide = 16384;
constexpr long long kMaxImagePixels = 1LL << 25;

/// Decodes `bytes`, the contents of the PNG, JPEG or BMP file `name`, and
/// converts it as to_model_input does. Throws intent::Error naming `name`
/// when the bytes are empty, of another format, truncated or corrupted, or
/// when the header declares an image larger than the limits above.
cv::Mat decode_model_image(const std::string& bytes, int px, const std::string& name, std::string* notice);

/// Reads `path` and decodes it as decode_model_image does. Throws
/// intent::Error naming the file when it is missing or unreadable, or as
/// decode_model_image does.
cv::Mat read_model_image(const std::string& path, int px, std::string* notice);

/// The image files of `dir` (by extension: png, jpg, jpeg, bmp; any case),
/// sorted by name. Throws intent::Error when `dir` is not a
/// directory or holds none.
std::vector<std::string> image_files(const std::string& dir);

}  // namespace intent::goals
