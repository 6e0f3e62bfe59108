#include "goals/images.hpp"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace intent::goals {

cv::Mat to_model_input(const cv::Mat& image, int px, const std::string& name, std::string* notice) {
  if (image.empty()) throw Error(name, "", "the image is empty");
  if (image.channels() > 4) throw Error(name, "", "expected 1 to 4 channels, got " + std::to_string(image.channels()));
  std::vector<std::string> changes;
  cv::Mat m = image;
  if (m.depth() != CV_8U) {
    double scale = 1.0;
    if (m.depth() == CV_16U) scale = 255.0 / 65535.0;
    else if (m.depth() == CV_16S) scale = 255.0 / 32767.0;
    else if (m.depth() == CV_32F || m.depth() == CV_64F) scale = 255.0;  // floats in [0, 1]
    m.convertTo(m, CV_MAKETYPE(CV_8U, m.channels()), scale);
    changes.push_back("scaled to 8 bits");
  }
  if (m.channels() == 1 || m.channels() == 2) {
    if (m.channels() == 2) {
      cv::Mat grey;
      cv::extractChannel(m, grey, 0);
      m = grey;
    }
    cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
    changes.push_back("grey to 3 channels");
  } else if (m.channels() == 4) {
    cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
    changes.push_back("alpha dropped");
  }
  if (m.rows != m.cols) {
    const int side = std::min(m.rows, m.cols);
    m = m(cv::Rect((m.cols - side) / 2, (m.rows - side) / 2, side, side)).clone();
    changes.push_back("centre-cropped to " + std::to_string(side) + "x" + std::to_string(side));
  }
  if (m.rows != px) {
    const std::string from = std::to_string(m.cols) + "x" + std::to_string(m.rows);
    cv::resize(m, m, cv::Size(px, px), 0, 0, m.rows > px ? cv::INTER_AREA : cv::INTER_LINEAR);
    changes.push_back("resized " + from + " to " + std::to_string(px) + "x" + std::to_string(px));
  }
  if (notice && !changes.empty()) {
    std::string line = name + ": ";
    for (std::size_t i = 0; i < changes.size(); ++i) line += (i ? ", " : "") + changes[i];
    *notice = line;
  }
  return m;
}

cv::Mat read_model_image(const std::string& path, int px, std::string* notice) {
  const std::string bytes = read_file(path);
  if (bytes.empty()) throw Error(path, "", "the file is empty");
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) throw Error(path, "", "not a readable image (truncated, or not PNG/JPEG/...)");
  return to_model_input(decoded, px, path, notice);
}

std::vector<std::string> image_files(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir, "", "not a directory");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() &&
        (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" || ext == ".webp"))
      files.push_back(entry.path().string());
  }
  if (ec) throw Error(dir, "", "cannot list the directory: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir, "", "holds no images (png, jpg, bmp, tif, webp)");
  return files;
}

}  // namespace intent::goals
