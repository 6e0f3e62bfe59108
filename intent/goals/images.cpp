#include "intent/goals/images.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <tuple>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"

namespace intent::goals {

cv::Mat to_model_input(const cv::Mat& image, int px, const std::string& name, std::string* notice) {
  if (image.empty()) throw Error(name, "", "the image is empty");
  if (image.channels() > 4) throw Error(name, "", "expected 1 to 4 channels, got " + std::to_string(image.channels()));
  std::vector<std::string> changes;
  cv::Mat m = image;
  if (m.depth() != CV_8U) {
    double scale = 1.0;
    if (m.depth() == CV_16U)
      scale = 255.0 / 65535.0;
    else if (m.depth() == CV_16S)
      scale = 255.0 / 32767.0;
    else if (m.depth() == CV_32F || m.depth() == CV_64F)
      scale = 255.0;  // floats in [0, 1]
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

namespace {

std::uint32_t big_endian(const std::string& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

std::uint32_t little_endian(const std::string& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

// The width and height a JPEG's first start-of-frame marker declares, or
// {0, 0} when the marker segments end before one.
std::pair<long long, long long> jpeg_size(const std::string& b) {
  std::size_t i = 2;  // after SOI
  while (i + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[i]) != 0xFF) return {0, 0};
    const unsigned marker = static_cast<unsigned char>(b[i + 1]);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {  // no length
      i += 2;
      continue;
    }
    const std::size_t length = big_endian(b, i + 2, 2);
    const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (start_of_frame) {
      if (i + 9 > b.size()) return {0, 0};
      return {big_endian(b, i + 7, 2), big_endian(b, i + 5, 2)};
    }
    if (length < 2) return {0, 0};
    i += 2 + length;
  }
  return {0, 0};
}

// Refuses, before decoding, what is not a PNG, JPEG or BMP and any image
// whose header declares more than the limits.
void check_image_header(const std::string& b, const std::string& name) {
  long long width = 0, height = 0;
  if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    width = big_endian(b, 16, 4), height = big_endian(b, 20, 4);
  } else if (b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8) {
    std::tie(width, height) = jpeg_size(b);
  } else if (b.size() >= 26 && b.compare(0, 2, "BM") == 0) {
    width = static_cast<std::int32_t>(little_endian(b, 18, 4));
    height = std::llabs(static_cast<std::int32_t>(little_endian(b, 22, 4)));  // negative: stored top-down
  } else {
    throw Error(name, "", "not a PNG, JPEG or BMP image");
  }
  if (width <= 0 || height <= 0) throw Error(name, "", "not a readable image (truncated or corrupted header)");
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels)
    throw Error(name, "",
                "the image is " + std::to_string(width) + "x" + std::to_string(height) + "; at most " +
                    std::to_string(kMaxImageSide) + " a side and " + std::to_string(kMaxImagePixels) +
                    " pixels are read");
}

}  // namespace

cv::Mat decode_model_image(const std::string& bytes, int px, const std::string& name, std::string* notice) {
  if (bytes.empty()) throw Error(name, "", "the file is empty");
  check_image_header(bytes, name);
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                           cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) throw Error(name, "", "not a readable image (truncated or corrupted)");
  return to_model_input(decoded, px, name, notice);
}

cv::Mat read_model_image(const std::string& path, int px, std::string* notice) {
  return decode_model_image(read_file(path), px, path, notice);
}

std::vector<std::string> image_files(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir, "", "not a directory");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp"))
      files.push_back(entry.path().string());
  }
  if (ec) throw Error(dir, "", "cannot list the directory: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir, "", "holds no images (png, jpg, jpeg, bmp)");
  return files;
}

}  // namespace intent::goals
