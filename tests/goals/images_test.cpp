// User images become the model's input, or a clear error naming the file.

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "intent/common/error.hpp"
#include "intent/goals/images.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::goals {
namespace {

TEST(ModelImages, AnySizeDepthAndChannelCountBecomes64x64Bgr) {
  struct Case {
    cv::Mat image;
    const char* change;
  };
  const Case cases[] = {{cv::Mat(64, 64, CV_8UC3, cv::Scalar(1, 2, 3)), nullptr},
                        {cv::Mat(128, 128, CV_8UC1, cv::Scalar(9)), "grey to 3 channels"},
                        {cv::Mat(64, 64, CV_16UC3, cv::Scalar(65535, 0, 0)), "scaled to 8 bits"},
                        {cv::Mat(64, 64, CV_8UC4, cv::Scalar(1, 2, 3, 4)), "alpha dropped"},
                        {cv::Mat(100, 60, CV_8UC3, cv::Scalar(5, 5, 5)), "centre-cropped to 60x60"},
                        {cv::Mat(32, 32, CV_8UC3, cv::Scalar(5, 5, 5)), "resized 32x32 to 64x64"}};
  for (const Case& c : cases) {
    std::string notice;
    const cv::Mat m = to_model_input(c.image, 64, "x.png", &notice);
    EXPECT_EQ(m.rows, 64);
    EXPECT_EQ(m.cols, 64);
    EXPECT_EQ(m.type(), CV_8UC3);
    if (c.change) {
      EXPECT_NE(notice.find(c.change), std::string::npos) << notice;
      EXPECT_EQ(notice.rfind("x.png", 0), 0u) << notice;
    } else {
      EXPECT_TRUE(notice.empty()) << notice;
    }
  }
  std::string notice;
  EXPECT_EQ(to_model_input(cv::Mat(64, 64, CV_16UC3, cv::Scalar(65535, 0, 0)), 64, "x", &notice).at<cv::Vec3b>(0, 0)[0],
            255);
}

TEST(ModelImages, UnreadableFilesAreErrorsNamingTheFile) {
  testing::TempDir dir;
  std::vector<unsigned char> png;
  cv::imencode(".png", cv::Mat(64, 64, CV_8UC3, cv::Scalar(1, 2, 3)), png);
  std::ofstream(dir.file("truncated.png"), std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), png.size() / 2);
  std::ofstream(dir.file("empty.png"));
  std::ofstream(dir.file("text.png")) << "not an image";
  for (const char* bad : {"truncated.png", "empty.png", "text.png", "missing.png"}) {
    try {
      read_model_image(dir.file(bad), 64, nullptr);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(image_files(dir.file("missing")), Error);
  EXPECT_EQ(image_files(dir.path()).size(), 3u);  // by extension; reading them is what fails
}

// The header of `encoded` (a PNG, JPEG or BMP) rewritten to claim `side` × `side`.
std::string claiming(const std::string& ext, int side) {
  std::vector<unsigned char> bytes;
  cv::imencode(ext, cv::Mat(8, 8, CV_8UC3, cv::Scalar(9, 8, 7)), bytes);
  std::string b(bytes.begin(), bytes.end());
  auto put_be = [&](std::size_t at, int n, std::uint32_t v) {
    for (int i = n - 1; i >= 0; --i, v >>= 8) b[at + i] = static_cast<char>(v & 0xFF);
  };
  if (ext == ".png") put_be(16, 4, side), put_be(20, 4, side);
  if (ext == ".bmp")
    for (int i = 0; i < 4; ++i)
      b[18 + i] = b[22 + i] = static_cast<char>((static_cast<std::uint32_t>(side) >> (8 * i)) & 0xFF);
  if (ext == ".jpg") {
    std::size_t sof = b.find("\xFF\xC0");
    put_be(sof + 5, 2, side), put_be(sof + 7, 2, side);
  }
  return b;
}

TEST(ModelImages, HeadersClaimingHugeImagesAreRefusedBeforeDecoding) {
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    EXPECT_EQ(decode_model_image(claiming(ext, 8), 64, "small", nullptr).rows, 64) << ext;
    try {
      decode_model_image(claiming(ext, 60000), 64, std::string("huge") + ext, nullptr);
      ADD_FAILURE() << ext << " decoded a 60000 x 60000 header";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("60000x60000"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("huge"), std::string::npos) << e.what();
    }
  }
  try {
    decode_model_image("GIF89a\x08\x00\x08\x00", 64, "anim.gif", nullptr);
    ADD_FAILURE() << "decoded a GIF";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a PNG, JPEG or BMP"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace intent::goals
