#include "macsi/perception/motion/frame_sources.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

namespace macsi::perception {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("macsi_sources_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

cv::Mat Colour(int i) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 20, 30)); }

TEST(ImageFolderSourceTest, ReadsRgbDepthAndCameraInNameOrder) {
  const fs::path dir = TempDir("folder");
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  for (int i : {2, 0, 1}) {
    const std::string name = "f" + std::to_string(i);
    cv::imwrite((dir / "rgb" / (name + ".png")).string(), Colour(i));
    if (i != 1) WriteDepthPng(dir / "depth" / (name + ".png"), cv::Mat(48, 64, CV_32F, cv::Scalar(0.5 + i)));
  }
  CameraModel cam;
  cam.intrinsics = {100, 100, 32, 24, 64, 48};
  cam.T_robot_camera.translation() = Vec3(0.1, 0, 0.8);
  WriteCameraJson(dir / "camera.json", cam);

  ImageFolderSource src(dir);
  EXPECT_EQ(src.size(), 3);
  for (int i = 0; i < 3; ++i) {
    auto f = src.Next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, i);
    EXPECT_EQ(src.FrameName(i), "f" + std::to_string(i));
    EXPECT_EQ(f->bgr.at<cv::Vec3b>(0, 0)[0], 10 * i);
    EXPECT_EQ(f->has_depth(), i != 1) << "frame " << i;
    if (f->has_depth()) {
      EXPECT_NEAR(f->depth.at<float>(3, 3), 0.5 + i, 1e-3);
    }
    EXPECT_DOUBLE_EQ(f->camera.intrinsics.fx, 100);
    EXPECT_NEAR(f->camera.T_robot_camera.translation().z(), 0.8, 1e-12);
    EXPECT_NEAR(f->time_s, i / 30.0, 1e-12);
  }
  EXPECT_FALSE(src.Next());
  fs::remove_all(dir);
}

TEST(ImageFolderSourceTest, ColourImagesDirectlyAndDefaultCamera) {
  const fs::path dir = TempDir("flat");
  cv::imwrite((dir / "a.jpg").string(), Colour(1));
  cv::imwrite((dir / "b.png").string(), Colour(2));
  std::ofstream(dir / "notes.txt") << "not an image";
  FrameSourceOptions o;
  o.first_frame = 1;
  ImageFolderSource src(dir, o);
  auto f = src.Next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 1);
  EXPECT_FALSE(f->has_depth());
  EXPECT_DOUBLE_EQ(f->camera.intrinsics.fx, 525.0 * 64 / 640);
  EXPECT_TRUE(f->camera.T_robot_camera.matrix().isIdentity());
  EXPECT_FALSE(src.Next());
  EXPECT_THROW(ImageFolderSource(dir / "missing"), Error);
  fs::remove_all(dir);
}

TEST(ImageFolderSourceTest, CameraOfAnotherSizeIsAnError) {
  const fs::path dir = TempDir("badcam");
  cv::imwrite((dir / "a.png").string(), Colour(1));
  CameraModel cam;
  cam.intrinsics = {100, 100, 32, 24, 640, 480};
  WriteCameraJson(dir / "camera.json", cam);
  ImageFolderSource src(dir);
  EXPECT_THROW(src.Next(), Error);
  fs::remove_all(dir);
}

TEST(VideoFileSourceTest, ReadsFramesWithRangeAndNames) {
  const fs::path dir = TempDir("video");
  const fs::path file = dir / "clip.avi";
  {
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, cv::Size(64, 48));
    if (!w.isOpened()) GTEST_SKIP() << "no video encoder available";
    for (int i = 0; i < 6; ++i) w.write(Colour(i));
  }
  FrameSourceOptions o;
  o.first_frame = 2;
  o.last_frame = 4;
  VideoFileSource src(file, o);
  std::vector<int64_t> seen;
  while (auto f = src.Next()) {
    seen.push_back(f->index);
    EXPECT_EQ(f->bgr.type(), CV_8UC3);
    EXPECT_NEAR(f->time_s, f->index / 15.0, 1e-9);
  }
  EXPECT_EQ(seen, (std::vector<int64_t>{2, 3, 4}));
  EXPECT_EQ(VideoFileSource::FrameName(42), "frame_000042");
  EXPECT_THROW(VideoFileSource(dir / "none.avi"), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace macsi::perception
