#include "worlds/png.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace intent::worlds {

void write_png(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes)) throw Error(path, "", "cannot encode the image as PNG");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace intent::worlds
