#include "macsi/perception/categories/categorizer.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "macsi/perception/categories/hand_projection.h"
#include "macsi/perception/categories/scene_perception.h"
#include "macsi/perception/motion/synthetic_scene.h"

namespace macsi::perception {
namespace {

// --- the categoriser on hand-made entity streams ---------------------------------------------

SceneEntity Entity(int id, Vec2 velocity_px_s, bool moving, std::vector<int> connected = {}) {
  SceneEntity e;
  e.id = id;
  e.visible = true;
  e.moving = moving;
  e.image_velocity_px_s = velocity_px_s;
  e.connected_to = std::move(connected);
  return e;
}

TEST(CategorizerTest, MotionFollowingTheHandIsRobotIndependentMotionIsHumanStillIsObject) {
  const CameraModel cam = OverheadCamera();
  Categorizer cat{CategorizerConfig{}};
  const int r = 1, h = 2, o = 3;
  for (int f = 0; f < 120; ++f) {
    const double t = f / 30.0;
    Proprioception p;
    HandState& hand = p.hands[static_cast<int>(Arm::kRight)];
    hand.pose.translation() = Vec3(0.55, -0.1 + 0.1 * std::sin(t * 2), 0.1);
    hand.linear_velocity = Vec3(0, 0.2 * std::cos(t * 2), 0);
    const Vec2 vr = ProjectHands(p, cam)[1]->velocity_px_s;
    const Vec2 vh(80 * std::sin(3.1 * t + 1), 60 * std::cos(1.7 * t));
    SceneEntities scene;
    scene.time_s = t;
    scene.entities = {Entity(r, vr, vr.norm() > 20), Entity(h, vh, vh.norm() > 20), Entity(o, {0, 0}, false)};
    cat.Update(&scene, &p, cam);
    if (f == 119) {
      EXPECT_EQ(scene.entities[0].category, EntityCategory::kRobotPart);
      EXPECT_EQ(scene.entities[1].category, EntityCategory::kHumanPart);
      EXPECT_EQ(scene.entities[2].category, EntityCategory::kObject);
    }
  }
  EXPECT_GT(cat.Evidence(r)->Correlation(Arm::kRight), 0.9);
  EXPECT_LT(std::abs(cat.Evidence(h)->Correlation(Arm::kRight)), 0.5);
  ASSERT_TRUE(cat.Evidence(r)->MutualInformation(Arm::kRight));
  EXPECT_GT(*cat.Evidence(r)->MutualInformation(Arm::kRight), 0.5);
}

TEST(CategorizerTest, WithoutProprioceptionEveryMoverIsHuman) {
  Categorizer cat{CategorizerConfig{}};
  SceneEntities scene;
  for (int f = 0; f < 40; ++f) {
    scene.time_s = f / 30.0;
    scene.entities = {Entity(1, {100, 0}, true)};
    cat.Update(&scene, nullptr, OverheadCamera());
  }
  EXPECT_EQ(scene.entities[0].category, EntityCategory::kHumanPart);
}

TEST(CategorizerTest, AnObjectMovedOnlyWhileConnectedStaysAnObject) {
  Categorizer cat{CategorizerConfig{}};
  SceneEntities scene;
  for (int f = 0; f < 150; ++f) {
    scene.time_s = f / 30.0;
    const bool carried = f >= 30 && f < 90;
    const bool rolling = f >= 90 && f < 110;  // rolls on briefly after the release
    scene.entities = {Entity(7, carried || rolling ? Vec2(90, 10) : Vec2(0, 0), carried || rolling,
                             carried ? std::vector<int>{8} : std::vector<int>{}),
                      Entity(8, carried ? Vec2(90, 10) : Vec2(0, 0), carried, carried ? std::vector<int>{7} : std::vector<int>{})};
    cat.Update(&scene, nullptr, OverheadCamera());
    EXPECT_NE(scene.entities[0].category, EntityCategory::kHumanPart) << "frame " << f;
  }
  EXPECT_EQ(scene.entities[0].category, EntityCategory::kObject);
  EXPECT_GT(cat.Evidence(7)->moved_connected_s, 1.5);
}

// A piece of the caregiver's forearm comes into view moving on its own for a quarter of a second,
// then rests with her hand: a human part. An object first seen at rest that then moves as long
// alone (nudged) is not.
TEST(CategorizerTest, AnEntityThatEnteredMovingOnItsOwnStaysAPartWhenItRests) {
  Categorizer cat{CategorizerConfig{}};
  SceneEntities scene;
  for (int f = 0; f < 60; ++f) {
    scene.time_s = f / 30.0;
    const bool piece_moves = f < 8;                 // 0.27 s, under min_self_motion_s
    const bool object_moves = f >= 20 && f < 28;    // the same time, after resting
    scene.entities = {Entity(1, piece_moves ? Vec2(90, 0) : Vec2(0, 0), piece_moves),
                      Entity(2, object_moves ? Vec2(90, 0) : Vec2(0, 0), object_moves)};
    cat.Update(&scene, nullptr, OverheadCamera());
  }
  EXPECT_TRUE(cat.Evidence(1)->born_moving);
  EXPECT_LT(cat.Evidence(1)->self_motion_s, CategorizerConfig{}.min_self_motion_s);
  EXPECT_EQ(scene.entities[0].category, EntityCategory::kHumanPart);
  EXPECT_FALSE(cat.Evidence(2)->born_moving);
  EXPECT_EQ(scene.entities[1].category, EntityCategory::kObject);
}

// --- synthetic RGB-D interaction, all bodies of the same colour ------------------------------

struct Key {
  double t;
  Vec3 p;
};

// Piecewise-linear trajectory: position and velocity at time t.
Vec3 Along(const std::vector<Key>& keys, double t, Vec3* velocity) {
  *velocity = Vec3::Zero();
  if (t <= keys.front().t) return keys.front().p;
  for (size_t i = 1; i < keys.size(); ++i)
    if (t < keys[i].t) {
      const double span = keys[i].t - keys[i - 1].t;
      *velocity = (keys[i].p - keys[i - 1].p) / span;
      return keys[i - 1].p + (t - keys[i - 1].t) * *velocity;
    }
  return keys.back().p;
}

constexpr uint16_t kRobot = 1, kHuman = 2, kObject = 3;

struct Interaction {
  std::vector<Key> robot, human;
  Vec3 object_start;
  double grasp_t = 1e9, release_t = 1e9;  // the object moves with the carrier in between
  bool human_carries = false;              // the carrier: the robot's hand, else the caregiver's
  double duration = 0;
};

// The paper's Fig. 4: the caregiver's hand moves (h), the object stands alone (o), the robot's
// hand approaches (r, o), grasps and carries the object (r+o), puts it down and withdraws.
Interaction Fig4Scenario() {
  Interaction s;
  s.object_start = Vec3(0.55, -0.05, 0.03);
  s.human = {{0.0, {1.4, 0.25, 0.1}},  {0.6, {1.4, 0.25, 0.1}},  {1.2, {0.85, 0.25, 0.1}},
             {1.7, {0.78, 0.05, 0.12}}, {2.2, {0.9, 0.3, 0.1}},   {2.7, {0.8, 0.12, 0.1}},
             {3.2, {0.82, 0.35, 0.1}},  {3.8, {0.92, 0.12, 0.1}}, {4.4, {1.4, 0.3, 0.1}}};
  const Vec3 contact(0.55, -0.115, 0.045);
  s.robot = {{0.0, {0.5, -0.8, 0.15}},  {2.4, {0.5, -0.8, 0.15}}, {3.4, {0.55, -0.28, 0.12}},
             {4.2, contact},            {4.5, contact},           {5.4, {0.62, 0.05, 0.1}},
             {5.9, {0.65, 0.12, 0.1}},  {6.2, {0.65, 0.12, 0.045}}, {6.5, {0.65, 0.12, 0.045}},
             {7.4, {0.5, -0.35, 0.15}}, {8.0, {0.5, -0.35, 0.15}}};
  s.grasp_t = 4.5;
  s.release_t = 6.2;
  s.duration = 8.0;
  return s;
}

// The caregiver pushes the object along the table while the robot moves its hand elsewhere.
Interaction HumanPushScenario() {
  Interaction s;
  s.object_start = Vec3(0.62, 0.1, 0.03);
  const Vec3 contact(0.62, 0.17, 0.04);  // touching the object's left side (robot's left = +y)
  s.human = {{0.0, {1.3, 0.3, 0.1}},   {0.4, {1.3, 0.3, 0.1}},  {1.0, {0.85, 0.3, 0.1}},
             {1.5, {0.8, 0.17, 0.1}},  {2.0, contact},          {3.2, {0.62, -0.07, 0.04}},
             {3.8, {0.95, 0.25, 0.12}}, {4.5, {1.3, 0.3, 0.12}}};
  s.robot = {{0.0, {0.45, -0.8, 0.15}}, {0.5, {0.45, -0.8, 0.15}}, {1.4, {0.45, -0.3, 0.14}},
             {2.3, {0.4, -0.1, 0.16}},  {3.2, {0.5, -0.35, 0.12}}, {4.2, {0.42, -0.2, 0.15}}};
  s.grasp_t = 2.0;
  s.release_t = 3.2;
  s.human_carries = true;
  s.duration = 4.8;
  return s;
}

struct Rendered {
  SyntheticFrame frame;
  Proprioception proprioception;
};

Rendered RenderAt(const Interaction& s, double t, Rng* rng) {
  SyntheticScene scene;
  scene.camera = OverheadCamera();
  const cv::Vec3b colour(60, 140, 200);  // one colour for all: categories must come from motion
  Vec3 vr, vh, dummy;
  const Vec3 pr = Along(s.robot, t, &vr);
  const Vec3 ph = Along(s.human, t, &vh);
  SyntheticBody robot;
  robot.ellipsoid = true;
  robot.half_size = Vec3(0.045, 0.035, 0.025);
  robot.pose.translation() = pr;
  robot.bgr = colour;
  robot.label = kRobot;
  SyntheticBody human = robot;
  human.half_size = Vec3(0.05, 0.04, 0.025);
  human.pose.translation() = ph;
  human.label = kHuman;
  SyntheticBody object;
  object.half_size = Vec3(0.03, 0.03, 0.03);
  object.bgr = colour;
  object.label = kObject;
  // the object follows its carrier between grasp and release, else it stays where it is
  const std::vector<Key>& carrier = s.human_carries ? s.human : s.robot;
  const Vec3 grasp_hand = Along(carrier, s.grasp_t, &dummy);
  const double tt = std::clamp(t, std::min(s.grasp_t, s.release_t), s.release_t);
  object.pose.translation() = t < s.grasp_t ? s.object_start : s.object_start + (Along(carrier, tt, &dummy) - grasp_hand);
  scene.bodies = {object, robot, human};
  SyntheticNoise noise;
  noise.depth_sigma_per_m2 = 0.0015;
  noise.depth_step_per_m2 = 0.0028;
  noise.hole_rate = 1;
  noise.edge_dropout = 0.2;
  noise.colour_sigma = 1.5;
  Rendered out;
  out.frame = RenderSynthetic(scene, noise, rng);
  out.frame.frame.time_s = t;
  HandState& hand = out.proprioception.hands[static_cast<int>(Arm::kRight)];
  hand.pose.translation() = pr;
  hand.linear_velocity = vr;
  out.proprioception.hands[static_cast<int>(Arm::kLeft)].pose.translation() = Vec3(0.0, 0.3, 0.1);
  out.proprioception.time_s = t;
  return out;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double i = cv::countNonZero(a & b), u = cv::countNonZero(a | b);
  return u > 0 ? i / u : 0;
}

struct Score {
  int correct = 0, total = 0;
  double Rate() const { return total ? double(correct) / total : 0; }
};

struct InteractionResult {
  std::map<uint16_t, Score> score;
  int carry_frames = 0, carry_connected = 0, apart_frames = 0, apart_connected = 0;
  size_t object_ids = 0;
};

// Runs perception over a scripted interaction and scores every frame against the rendered truth.
InteractionResult RunInteraction(const Interaction& s, const std::string& name, uint64_t seed) {
  ScenePerception perception{ScenePerceptionConfig{}};
  Rng rng(seed);
  const char* dump = std::getenv("MACSI_TEST_DUMP_DIR");
  InteractionResult res;
  std::map<uint16_t, double> first_seen;
  const std::map<uint16_t, EntityCategory> expected = {{kRobot, EntityCategory::kRobotPart},
                                                       {kHuman, EntityCategory::kHumanPart},
                                                       {kObject, EntityCategory::kObject}};
  const uint16_t carrier = s.human_carries ? kHuman : kRobot;
  std::set<int> object_ids;
  const int frames = static_cast<int>(s.duration * 30);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    Rendered r = RenderAt(s, t, &rng);
    r.frame.frame.index = f;
    const SceneEntities scene = perception.Process(r.frame.frame, &r.proprioception);
    std::map<uint16_t, const SceneEntity*> match;
    for (const auto& [label, cat] : expected) {
      const cv::Mat truth = r.frame.labels == label;
      if (cv::countNonZero(truth) < 300) continue;
      if (!first_seen.count(label)) first_seen[label] = t;
      double best = 0.3;
      for (const SceneEntity& e : scene.entities) {
        if (!e.visible) continue;
        const double iou = IoU(FullMask(e, scene.image_size), truth);
        if (iou > best) {
          best = iou;
          match[label] = &e;
        }
      }
      // judged once the body has been in view for a second (the evidence needs motion to accrue)
      if (t - first_seen[label] < 1.0) continue;
      ++res.score[label].total;
      if (match.count(label) && match[label]->category == cat) ++res.score[label].correct;
    }
    if (match.count(kObject)) object_ids.insert(match[kObject]->id);
    if (match.count(kObject) && match.count(carrier)) {
      const auto& conn = match[kObject]->connected_to;
      const bool linked = std::find(conn.begin(), conn.end(), match[carrier]->id) != conn.end();
      if (t > s.grasp_t + 0.3 && t < s.release_t - 0.1) {
        ++res.carry_frames;
        res.carry_connected += linked;
      } else if (t < s.grasp_t - 0.5) {
        ++res.apart_frames;
        res.apart_connected += linked;
      }
    }
    if (dump && f % 6 == 0) {
      for (const SceneEntity& e : scene.entities)
        std::printf("[%s] t=%.2f id %d %s box %d,%d %dx%d moving %d visible %d links %zu\n", name.c_str(), t,
                    e.id, e.Label(scene.entities).c_str(), e.box.x, e.box.y, e.box.width, e.box.height,
                    e.moving, e.visible, e.connected_to.size());
    }
    if (dump && f % 6 == 0)
      cv::imwrite(std::string(dump) + "/" + name + "_" + std::to_string(1000 + f) + ".png",
                  DrawSceneEntities(r.frame.frame.bgr, scene));
  }
  res.object_ids = object_ids.size();
  for (const auto& [label, sc] : res.score)
    std::printf("[%s] %s: %d/%d frames correctly categorised (%.0f%%)\n", name.c_str(),
                CategoryName(expected.at(label)), sc.correct, sc.total, 100 * sc.Rate());
  std::printf("[%s] carried: object connected to the %s hand in %d/%d frames; before %d/%d; object "
              "ids seen: %zu\n", name.c_str(), s.human_carries ? "caregiver's" : "robot's",
              res.carry_connected, res.carry_frames, res.apart_connected, res.apart_frames, res.object_ids);
  return res;
}

void ExpectGood(InteractionResult& res) {
  EXPECT_GE(res.score[kRobot].Rate(), 0.9);
  EXPECT_GE(res.score[kHuman].Rate(), 0.9);
  EXPECT_GE(res.score[kObject].Rate(), 0.9);
  EXPECT_GT(res.carry_frames, 15);
  EXPECT_GE(res.carry_connected, 0.8 * res.carry_frames);
  EXPECT_EQ(res.apart_connected, 0);
  EXPECT_EQ(res.object_ids, 1u) << "the object keeps its id while it is moved";
}

TEST(ScenePerceptionTest, Fig4RobotGraspIsCategorisedFromMotionAndProprioception) {
  InteractionResult res = RunInteraction(Fig4Scenario(), "fig4", 11);
  ExpectGood(res);
}

TEST(ScenePerceptionTest, CaregiverPushingTheObjectIsHumanPlusObject) {
  InteractionResult res = RunInteraction(HumanPushScenario(), "push", 12);
  ExpectGood(res);
}

}  // namespace
}  // namespace macsi::perception
