#include "macsi/common/rgbd_frame.h"

#include <filesystem>
#include <fstream>

#include "macsi/common/error.h"

#include <gtest/gtest.h>

namespace macsi {
namespace {

namespace fs = std::filesystem;

TEST(RgbdFrameTest, DepthMillimetreRoundTripAndInvalid) {
  cv::Mat d(2, 3, CV_32F);
  d.at<float>(0, 0) = 1.2344f;
  d.at<float>(0, 1) = 0.0f;
  d.at<float>(0, 2) = 70.0f;  // beyond 16-bit mm range -> invalid
  d.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(1, 1) = 0.5f;
  d.at<float>(1, 2) = 0.0004f;  // rounds to 0 mm -> invalid
  cv::Mat mm = DepthToMillimetres(d);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 1234);
  EXPECT_EQ(mm.at<uint16_t>(0, 1), 0);
  EXPECT_EQ(mm.at<uint16_t>(0, 2), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 0), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 1), 500);
  EXPECT_EQ(mm.at<uint16_t>(1, 2), 0);
  cv::Mat back = DepthFromMillimetres(mm);
  EXPECT_FLOAT_EQ(back.at<float>(0, 0), 1.234f);
}

TEST(RgbdFrameTest, WriteReadFrameKeepsCameraAndPixels) {
  const fs::path dir = fs::temp_directory_path() / "macsi_rgbd_frame_test";
  fs::remove_all(dir);
  RgbdFrame f;
  f.bgr = cv::Mat(4, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(4, 5, CV_32F, cv::Scalar(0.75));
  f.camera.intrinsics = {100, 101, 2.5, 1.5, 5, 4};
  f.camera.T_robot_camera = Pose(Eigen::Translation3d(0.1, 0.2, 0.3) * YawQuat(0.4));
  WriteRgbdFrame(dir, f);
  EXPECT_TRUE(fs::exists(dir / "depth_vis.png"));
  RgbdFrame g = ReadRgbdFrame(dir);
  EXPECT_EQ(cv::norm(f.bgr, g.bgr, cv::NORM_INF), 0);
  EXPECT_NEAR(cv::norm(f.depth, g.depth, cv::NORM_INF), 0, 1e-6);
  EXPECT_EQ(g.camera.intrinsics, f.camera.intrinsics);
  EXPECT_TRUE(g.camera.T_robot_camera.isApprox(f.camera.T_robot_camera, 1e-12));
  fs::remove_all(dir);
}

TEST(RgbdFrameTest, ProjectBackProjectInverse) {
  CameraIntrinsics k{500, 500, 320, 240, 640, 480};
  Vec3 p(0.1, -0.2, 1.5);
  Vec2 uv = k.Project(p);
  EXPECT_TRUE(k.BackProject(uv.x(), uv.y(), p.z()).isApprox(p, 1e-12));
}

TEST(RgbdFrameTest, MalformedCameraJsonIsAClearError) {
  const fs::path p = fs::temp_directory_path() / "macsi_bad_camera.json";
  {
    std::ofstream(p) << "{\"fx\": 1, ";
  }
  try {
    ReadCameraJson(p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
  fs::remove(p);
}

// A frame folder without its colour image, or with a file that is no image, is one clear error.
TEST(RgbdFrameTest, MissingOrCorruptImageIsAClearError) {
  const fs::path dir = fs::temp_directory_path() / "macsi_bad_frame";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto message = [&] {
    try {
      ReadRgbdFrame(dir);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message().find("rgb.png: no such file"), std::string::npos) << message();
  {
    std::ofstream(dir / "rgb.png") << "not a png";
  }
  EXPECT_NE(message().find("rgb.png: not a readable image"), std::string::npos) << message();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace macsi
