#include "macsi/perception/motion/plane_fit.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "macsi/perception/motion/synthetic_scene.h"
#include "macsi/perception/motion/test/visp_dataset.h"
#include "macsi/perception/motion/workspace.h"

namespace macsi::perception {
namespace {

SyntheticScene TableWithBoxes() {
  SyntheticScene s;
  s.camera = OverheadCamera();
  for (int i = 0; i < 4; ++i) {
    SyntheticBody b;
    b.half_size = Vec3(0.04, 0.05, 0.06);
    b.pose.translation() = Vec3(0.45 + 0.1 * i, -0.2 + 0.13 * i, 0.06);
    b.label = static_cast<uint16_t>(i + 1);
    s.bodies.push_back(b);
  }
  return s;
}

double AngleDeg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

TEST(PlaneFitTest, FindsTheSyntheticTableUnderNoiseAndClutter) {
  const SyntheticScene scene = TableWithBoxes();
  SyntheticNoise noise;
  noise.depth_sigma_per_m2 = 0.0015;
  noise.depth_step_per_m2 = 0.003;
  noise.hole_rate = 3;
  Rng rng(7);
  const SyntheticFrame f = RenderSynthetic(scene, noise, &rng);
  const Plane truth = Plane{Vec3::UnitZ(), 0}.Transformed(scene.camera.T_robot_camera.inverse());

  for (bool with_hint : {true, false}) {
    Rng fit_rng(1);
    const std::optional<Vec3> up = with_hint ? UpInCamera(scene.camera) : std::nullopt;
    const auto fit = FitPlane(f.frame.depth, f.frame.camera.intrinsics, PlaneFitConfig{}, up, fit_rng);
    ASSERT_TRUE(fit) << "hint " << with_hint;
    EXPECT_LT(AngleDeg(fit->plane.normal, truth.normal), 1.0);
    EXPECT_NEAR(fit->plane.offset, truth.offset, 0.005);
    EXPECT_LT(fit->inlier_rms_m, 0.004);
  }
}

TEST(PlaneFitTest, TiltLimitRejectsAWallThatIsLargerThanTheTable) {
  // a camera looking at a big vertical board standing on a small visible strip of table
  SyntheticScene s;
  s.camera = OverheadCamera(0.1, 0.45, 0.9);
  SyntheticBody wall;
  wall.half_size = Vec3(0.01, 0.8, 0.5);
  wall.pose.translation() = Vec3(0.7, 0, 0.5);
  s.bodies.push_back(wall);
  const SyntheticFrame f = RenderSynthetic(s);
  Rng rng(3);
  const auto wall_fit = FitPlane(f.frame.depth, f.frame.camera.intrinsics, PlaneFitConfig{}, std::nullopt, rng);
  ASSERT_TRUE(wall_fit);
  const Vec3 up = *UpInCamera(s.camera);
  EXPECT_GT(AngleDeg(wall_fit->plane.normal, up), 60) << "without a hint the wall dominates";
  const auto table_fit = FitPlane(f.frame.depth, f.frame.camera.intrinsics, PlaneFitConfig{}, up, rng);
  ASSERT_TRUE(table_fit);
  EXPECT_LT(AngleDeg(table_fit->plane.normal, up), 1.0);
}

TEST(PlaneFitTest, EmptyDepthGivesNoPlane) {
  Rng rng(1);
  CameraIntrinsics k{500, 500, 320, 240, 640, 480};
  EXPECT_FALSE(FitPlane(cv::Mat::zeros(480, 640, CV_32F), k, PlaneFitConfig{}, std::nullopt, rng));
}

TEST(WorkspaceTest, RefitsWhenTheCameraMovesAndMasksWhatIsFar) {
  SyntheticScene scene = TableWithBoxes();
  Workspace ws{WorkspaceConfig{}};
  RgbdFrame f = RenderSynthetic(scene).frame;
  ws.Update(f);
  ASSERT_TRUE(ws.table());
  EXPECT_EQ(ws.num_fits(), 1);
  ws.Update(f);
  EXPECT_EQ(ws.num_fits(), 1) << "a still camera keeps its fit";
  // the floor beyond the table is far below it: out of the workspace; boxes are in
  const SyntheticFrame truth = RenderSynthetic(scene);
  int box_px = 0, box_in = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      if (truth.labels.at<uint16_t>(v, u)) {
        ++box_px;
        box_in += ws.mask().at<uint8_t>(v, u) != 0;
      }
  EXPECT_GT(box_in, 0.99 * box_px);
  EXPECT_EQ(ws.mask().at<uint8_t>(2, 2), 0) << "top-left corner sees the floor";

  // the head moves: the camera pose changes and the plane is re-estimated in the new view
  scene.camera = OverheadCamera(0.05, 0.9, 0.55);
  f = RenderSynthetic(scene).frame;
  ws.Update(f);
  EXPECT_EQ(ws.num_fits(), 2);
  const Plane truth_plane = Plane{Vec3::UnitZ(), 0}.Transformed(scene.camera.T_robot_camera.inverse());
  EXPECT_LT(AngleDeg(ws.table()->plane.normal, truth_plane.normal), 1.0);

  // an unknown camera pose moving: the depth no longer fits the old plane, which triggers a refit
  SyntheticScene unknown = scene;
  Workspace ws2{WorkspaceConfig{}};
  RgbdFrame g = RenderSynthetic(unknown).frame;
  g.camera.T_robot_camera = Pose::Identity();
  ws2.Update(g);
  ASSERT_TRUE(ws2.table());
  unknown.camera = OverheadCamera(0.1, 0.6, 0.8);
  g = RenderSynthetic(unknown).frame;
  g.camera.T_robot_camera = Pose::Identity();
  ws2.Update(g);
  EXPECT_EQ(ws2.num_fits(), 2);
}

TEST(WorkspaceTest, WithoutDepthEverythingIsWorkspace) {
  Workspace ws{WorkspaceConfig{}};
  RgbdFrame f;
  f.bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  ws.Update(f);
  EXPECT_EQ(cv::countNonZero(ws.mask()), 48 * 64);
  EXPECT_FALSE(ws.table());
}

// Real Kinect-like data: visp-images-data castel (SR300), the castle platform as the table.
class CastelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::VispMbtDepthDir();
    if (!dir_) GTEST_SKIP() << "visp-images-data is not installed (apt install visp-images-data)";
  }
  std::optional<std::filesystem::path> dir_;
};

// The robot frame for castel: the castle model frame with its up axis (+y, the camera's side)
// as z, from the dataset's initial pose of the castle (in the depth camera).
Pose CastelCameraPose(const std::filesystem::path& dir) {
  const Pose depth_T_castle = testing::ReadCastelInitialPose(dir);
  Pose depth_T_colour = Pose::Identity();
  {
    std::ifstream f(dir / "castel" / "depth_M_color.txt");
    Mat4 m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) f >> m(r, c);
    depth_T_colour.matrix() = m;
  }
  Pose castle_T_robot = Pose::Identity();
  castle_T_robot.linear().col(0) = Vec3::UnitZ();
  castle_T_robot.linear().col(1) = Vec3::UnitX();
  castle_T_robot.linear().col(2) = Vec3::UnitY();
  return castle_T_robot.inverse() * depth_T_castle.inverse() * depth_T_colour;
}

TEST_F(CastelTest, PlatformPlaneFitsTheRealDepthWithinOneCentimetre) {
  RgbdFrame f = testing::ReadCastel(*dir_, 0);
  const cv::Mat platform = testing::ReadPolygonMask(testing::TestdataDir() / "castel_platform_polygon.txt", f.bgr.size());
  for (bool known_pose : {true, false}) {
    f.camera.T_robot_camera = known_pose ? CastelCameraPose(*dir_) : Pose::Identity();
    Workspace ws{WorkspaceConfig{}};
    ws.Update(f);
    ASSERT_TRUE(ws.table()) << "known pose " << known_pose;
    const PlaneFit& fit = *ws.table();
    // independent check: the hand-marked platform region lies on the plane
    int n = 0, within = 0;
    double ss = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const float z = f.depth.at<float>(v, u);
        if (!platform.at<uint8_t>(v, u) || !(z > 0)) continue;
        const double r = fit.plane.SignedDistance(f.camera.intrinsics.BackProject(u, v, z));
        ++n;
        within += std::abs(r) < 0.01;
        ss += r * r;
      }
    ASSERT_GT(n, 5000);
    const double region_rms = std::sqrt(ss / n);
    std::printf("[castel] known pose %d: inlier RMS %.2f mm (median |r| %.2f mm, %d/%d samples), "
                "platform region RMS %.2f mm, %.1f%% within 1 cm, tilt %.1f deg\n",
                known_pose, 1e3 * fit.inlier_rms_m, 1e3 * fit.inlier_median_abs_m, fit.num_inliers,
                fit.num_samples, 1e3 * region_rms, 100.0 * within / n, fit.tilt_deg);
    EXPECT_LE(fit.inlier_rms_m, 0.01);
    EXPECT_LE(region_rms, 0.01);
    EXPECT_GE(within, 0.9 * n);
    if (known_pose) {
      EXPECT_LT(fit.tilt_deg, 10);
    }
  }
}

TEST_F(CastelTest, PlaneIsReestimatedAlongTheMovingSequence) {
  Workspace ws{WorkspaceConfig{}};
  for (int i = 0; i < 30; i += 3) {
    ws.Update(testing::ReadCastel(*dir_, i));
    ASSERT_TRUE(ws.table()) << "frame " << i;
    EXPECT_LE(ws.table()->inlier_rms_m, 0.01) << "frame " << i;
  }
}

}  // namespace
}  // namespace macsi::perception
