#include "intent/worlds/png.hpp"

#include <string_view>

#include <png.h>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"

namespace intent::worlds {

// libpng's simplified API rather than OpenCV's imgcodecs: the latter brings
// GDAL and its ~130 shared libraries into every process that links it (0.15 s
// of start-up for each CLI call), for PNG output alone.
void write_png(const std::string& path, const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw Error(path, "", "cannot encode the image as PNG (expected 8-bit, 1 or 3 channels)");
  const cv::Mat pixels = image.isContinuous() ? image : image.clone();
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(pixels.cols);
  png.height = static_cast<png_uint_32>(pixels.rows);
  png.format = pixels.channels() == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_GRAY;
  const png_int_32 stride = static_cast<png_int_32>(pixels.step[0]);
  png_alloc_size_t size = 0;
  // The first call measures, the second encodes.
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, pixels.data, stride, nullptr))
    throw Error(path, "", std::string("cannot encode the image as PNG: ") + png.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels.data, stride, nullptr))
    throw Error(path, "", std::string("cannot encode the image as PNG: ") + png.message);
  bytes.resize(size);
  write_file_atomic(path, bytes);
}

}  // namespace intent::worlds
