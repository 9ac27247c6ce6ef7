#include "macsi/perception/motion/scene_entities.h"

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/perception/motion/config_io.h"
#include "macsi/perception/motion/motion_pipeline.h"

namespace macsi::perception {
namespace {

SceneEntities TwoConnected() {
  SceneEntities s;
  s.image_size = cv::Size(40, 30);
  SceneEntity hand;
  hand.id = 3;
  hand.category = EntityCategory::kRobotPart;
  hand.box = cv::Rect(5, 5, 4, 3);
  hand.mask = cv::Mat(3, 4, CV_8U, cv::Scalar(255));
  hand.area_px = 12;
  hand.connected_to = {8};
  hand.moving = true;
  hand.centroid_robot = Vec3(0.5, -0.1, 0.12);
  SceneEntity object = hand;
  object.id = 8;
  object.category = EntityCategory::kObject;
  object.box = cv::Rect(9, 5, 2, 2);
  object.mask = cv::Mat(2, 2, CV_8U, cv::Scalar(255));
  object.connected_to = {3};
  object.centroid_robot.reset();
  s.entities = {hand, object};
  return s;
}

TEST(SceneEntitiesTest, LabelsFollowFig4) {
  const SceneEntities s = TwoConnected();
  EXPECT_EQ(s.entities[0].Label(s.entities), "r+o");
  EXPECT_EQ(s.entities[1].Label(s.entities), "r+o");
  SceneEntity alone;
  alone.category = EntityCategory::kHumanPart;
  EXPECT_EQ(alone.Label({}), "h");
  EXPECT_STREQ(CategoryLetter(EntityCategory::kObject), "o");
  EXPECT_EQ(CategoryFromName("robot"), EntityCategory::kRobotPart);
  EXPECT_THROW(CategoryFromName("alien"), Error);
}

TEST(SceneEntitiesTest, FullMaskAndJson) {
  const SceneEntities s = TwoConnected();
  const cv::Mat full = FullMask(s.entities[0], s.image_size);
  EXPECT_EQ(cv::countNonZero(full), 12);
  EXPECT_EQ(full.at<uint8_t>(5, 5), 255);
  EXPECT_EQ(full.at<uint8_t>(4, 5), 0);
  const nlohmann::json j = ToJson(s, "frame_000007");
  EXPECT_EQ(j["frame"], "frame_000007");
  ASSERT_EQ(j["entities"].size(), 2u);
  EXPECT_EQ(j["entities"][0]["id"], 3);
  EXPECT_EQ(j["entities"][0]["category"], "robot");
  EXPECT_EQ(j["entities"][0]["label"], "r+o");
  EXPECT_EQ(j["entities"][0]["box"], nlohmann::json({5, 5, 4, 3}));
  EXPECT_DOUBLE_EQ(j["entities"][0]["centroid"][2].get<double>(), 0.12);
  EXPECT_TRUE(j["entities"][1]["centroid"].is_null());
  EXPECT_EQ(j["entities"][1]["connected_to"], nlohmann::json({3}));
  const cv::Mat drawn = DrawSceneEntities(cv::Mat(30, 40, CV_8UC3, cv::Scalar(0, 0, 0)), s);
  EXPECT_GT(cv::countNonZero(drawn.reshape(1)), 0);
}

TEST(ConfigIoTest, RoundTripAndStrictKeys) {
  MotionPipelineConfig c;
  c.features.max_tracks = 321;
  c.workspace.plane.threshold_m = 0.007;
  const std::string yaml = ConfigToYaml(c);
  const MotionPipelineConfig back = LoadConfig<MotionPipelineConfig>(LoadYamlString(yaml, "t.yaml"), "t.yaml");
  EXPECT_EQ(back.features.max_tracks, 321);
  EXPECT_DOUBLE_EQ(back.workspace.plane.threshold_m, 0.007);
  EXPECT_EQ(ConfigToYaml(back), yaml);
  // a partial file keeps the other defaults; a misspelt key is an error naming its path
  const auto partial = LoadConfig<MotionPipelineConfig>(LoadYamlString("features: {max_tracks: 5}\n", "p.yaml"), "p.yaml");
  EXPECT_EQ(partial.features.max_tracks, 5);
  EXPECT_EQ(partial.motion.min_cluster_tracks, MotionConfig{}.min_cluster_tracks);
  try {
    LoadConfig<MotionPipelineConfig>(LoadYamlString("features: {max_trakcs: 5}\n", "bad.yaml"), "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: features"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_trakcs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace macsi::perception
