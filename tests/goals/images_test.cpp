// User images become the model's input, or a clear error naming the file.

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/error.hpp"
#include "goals/images.hpp"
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
  EXPECT_EQ(to_model_input(cv::Mat(64, 64, CV_16UC3, cv::Scalar(65535, 0, 0)), 64, "x", &notice).at<cv::Vec3b>(0, 0)[0], 255);
}

TEST(ModelImages, UnreadableFilesAreErrorsNamingTheFile) {
  testing::TempDir dir;
  std::vector<unsigned char> png;
  cv::imencode(".png", cv::Mat(64, 64, CV_8UC3, cv::Scalar(1, 2, 3)), png);
  std::ofstream(dir.file("truncated.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size() / 2);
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

}  // namespace
}  // namespace intent::goals
