// The values of module calls survive encoding exactly: through JSON, images and the CDR codec.
#include "macsi/experiments/distributed/module_wire.h"

#include <cmath>

#include <gtest/gtest.h>

#include "macsi/middleware/cdr.h"

namespace macsi::experiments::wire {
namespace {

namespace msg = middleware::msg;

// A payload as a request through the CDR codec and back.
Payload ThroughRequest(Payload p) {
  const msg::ModuleRequest r = ToRequest("op", 3, std::move(p));
  const std::vector<uint8_t> bytes = middleware::EncodeCdr(r);
  msg::ModuleRequest back;
  std::string error;
  EXPECT_TRUE(middleware::DecodeCdr(bytes, &back, &error)) << error;
  EXPECT_EQ(back, r);
  return FromRequest(back);
}

Payload ThroughReply(Payload p) {
  msg::ModuleReply reply;
  ToReply(std::move(p), &reply);
  const std::vector<uint8_t> bytes = middleware::EncodeCdr(reply);
  msg::ModuleReply back;
  std::string error;
  EXPECT_TRUE(middleware::DecodeCdr(bytes, &back, &error)) << error;
  return FromReply(back);
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return a.empty() || std::memcmp(a.clone().data, b.clone().data, a.total() * a.elemSize()) == 0;
}

StillLook SomeLook() {
  StillLook l;
  l.frame.bgr = cv::Mat(48, 64, CV_8UC3);
  cv::randu(l.frame.bgr, 0, 255);
  l.frame.depth = cv::Mat(48, 64, CV_32F);
  cv::randu(l.frame.depth, 0.4f, 1.7f);
  l.frame.depth.at<float>(3, 4) = 0;
  l.frame.camera.intrinsics = {61.2345678901234, 61.2345678901233, 31.5, 23.5, 64, 48};
  l.frame.camera.T_robot_camera = Pose::Identity();
  l.frame.camera.T_robot_camera.rotate(Eigen::AngleAxisd(0.4363323129985824, Vec3(0.1, -1, 0.2).normalized()));
  l.frame.camera.T_robot_camera.translation() = Vec3(0.1 / 3, -0.7, 1.0 / 7);
  l.frame.time_s = 12.345678901234567;
  l.frame.index = 42;
  l.proprioception.time_s = 12.345678901234567;
  l.proprioception.joint_names = {"torso_yaw", "neck_pan"};
  l.proprioception.q = {0.1 / 3, -2.0 / 7};
  l.proprioception.qd = {1e-17, -0.0};
  l.proprioception.hands[1].pose.translation() = Vec3(0.3, -0.2 / 3, 0.05);
  l.proprioception.hands[0].finger_aperture = 2.0 / 3;
  return l;
}

TEST(DistributedModuleWire, LookIsExact) {
  const StillLook a = SomeLook();
  Payload p;
  PutLook(a, &p);
  const StillLook b = GetLook(ThroughRequest(std::move(p)));
  EXPECT_TRUE(SameMat(a.frame.bgr, b.frame.bgr));
  EXPECT_TRUE(SameMat(a.frame.depth, b.frame.depth));
  EXPECT_EQ(a.frame.camera.intrinsics, b.frame.camera.intrinsics);
  EXPECT_TRUE(a.frame.camera.T_robot_camera.matrix() == b.frame.camera.T_robot_camera.matrix());
  EXPECT_EQ(a.frame.time_s, b.frame.time_s);
  EXPECT_EQ(a.frame.index, b.frame.index);
  EXPECT_EQ(a.proprioception.q, b.proprioception.q);
  EXPECT_EQ(a.proprioception.qd, b.proprioception.qd);
  EXPECT_EQ(a.proprioception.joint_names, b.proprioception.joint_names);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(a.proprioception.hands[i].pose.matrix() == b.proprioception.hands[i].pose.matrix());
    EXPECT_EQ(a.proprioception.hands[i].finger_aperture, b.proprioception.hands[i].finger_aperture);
  }
}

TEST(DistributedModuleWire, FrameWithoutDepth) {
  StillLook a = SomeLook();
  a.frame.depth = cv::Mat();
  Payload p;
  PutLook(a, &p);
  EXPECT_TRUE(GetLook(ThroughReply(std::move(p))).frame.depth.empty());
}

TEST(DistributedModuleWire, SceneIsExact) {
  StillScene a;
  a.table_found = true;
  for (int i = 0; i < 2; ++i) {
    ObjectCandidate o;
    o.mask = cv::Mat::zeros(48, 64, CV_8U);
    o.mask(cv::Rect(5 + i, 6, 10, 12)) = 255;
    o.box = cv::Rect(5 + i, 6, 10, 12);
    o.area_px = 120;
    o.centroid_robot = Vec3(0.3 + i / 3.0, -0.1, 0.04);
    o.height_m = 0.1 / 3;
    o.touches_border = i == 1;
    a.objects.push_back(o);
  }
  Payload p;
  PutScene(a, &p);
  const StillScene b = GetScene(ThroughReply(std::move(p)));
  ASSERT_EQ(b.objects.size(), 2u);
  EXPECT_TRUE(b.table_found);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(SameMat(a.objects[i].mask, b.objects[i].mask));
    EXPECT_EQ(a.objects[i].box, b.objects[i].box);
    EXPECT_EQ(a.objects[i].centroid_robot, b.objects[i].centroid_robot);
    EXPECT_EQ(a.objects[i].height_m, b.objects[i].height_m);
    EXPECT_EQ(a.objects[i].touches_border, b.objects[i].touches_border);
  }
}

TEST(DistributedModuleWire, RecognitionDecisionAndRequest) {
  appearance::Recognition r;
  r.views = {{3, 1, "gray_dog", 0.1 / 3, 0.7 / 3, 2}, {7, 2, "cubes", 1e-300, 1e-299 / 3, 1}};
  r.entities = {{1, "gray_dog", 0.7 / 3, 2}};
  r.unknown = false;
  r.keypoints = 120;
  const appearance::Recognition r2 = RecognitionFromJson(nlohmann::json::parse(RecognitionToJson(r).dump()));
  ASSERT_EQ(r2.views.size(), 2u);
  EXPECT_EQ(r2.views[0].likelihood, r.views[0].likelihood);
  EXPECT_EQ(r2.views[1].likelihood, r.views[1].likelihood);
  EXPECT_EQ(r2.views[1].probability, r.views[1].probability);
  EXPECT_EQ(r2.views[1].label, "cubes");
  EXPECT_EQ(r2.entities[0].likelihood, r.entities[0].likelihood);
  EXPECT_FALSE(r2.unknown);

  Decision d;
  d.choice.task = 1;
  d.choice.strategy = 2;
  d.choice.mode = curiosity::ChoiceMode::kProportional;
  d.choice.parameters.continuous["stroke"] = 0.0812345678901234;
  d.choice.parameters.discrete["side"] = "left";
  d.task = "yellow_car";
  d.strategy = "push";
  d.interest = {{"yellow_car", {{"push", 0.25}}}};
  const Decision d2 = DecisionFromJson(nlohmann::json::parse(DecisionToJson(d).dump()));
  EXPECT_EQ(d2.choice.task, 1);
  EXPECT_EQ(d2.choice.strategy, 2);
  EXPECT_EQ(d2.choice.mode, curiosity::ChoiceMode::kProportional);
  EXPECT_EQ(d2.choice.parameters, d.choice.parameters);
  EXPECT_EQ(d2.interest, d.interest);

  action::ActionRequest a;
  a.type = "push_left";
  a.target = Vec3(0.31234567890123, -0.1 / 3, 0.02);
  a.params["stroke"] = 0.0812345678901234;
  a.label = "yellow car";
  const action::ActionRequest a2 = ActionRequestFromJson(nlohmann::json::parse(ActionRequestToJson(a).dump()));
  EXPECT_EQ(a2.type, a.type);
  EXPECT_EQ(a2.target, a.target);
  EXPECT_EQ(a2.params, a.params);
  EXPECT_EQ(a2.label, a.label);
  EXPECT_FALSE(a2.arm.has_value());
}

}  // namespace
}  // namespace macsi::experiments::wire
