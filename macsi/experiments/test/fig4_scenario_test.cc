// The paper's Fig. 4 on MuJoCo frames (issue 5, "checks against ground truth"): the robot shows its
// hands, the caregiver puts a can down, the robot approaches and grasps it where its perception
// sees it, and lifts it. Every frame (overhead sensor, 640x480 at 30 Hz of simulated time,
// Kinect-like depth noise on) goes through ScenePerception with the robot's proprioception; only
// this test reads the simulator's ground truth, a per-pixel owner segmentation (object, each
// robot arm, the caregiver's hand).
//
// Matching, per frame: each true thing (the object; the robot's right and left arm, i.e. upper
// arm, forearm, hand and fingers; the caregiver's hand with her forearm) is scored when at least
// kMinPixels of it are visible. Things and visible entities are paired one to one by decreasing
// shared pixels (an entity that holds most of a hand is that hand's, even if it also covers part
// of the object), a pair counting when the entity holds at least a tenth of the thing's pixels (a
// robot arm may be seen as several entities: forearm, hand, fingers). An unmatched thing counts as
// a wrong category.
//  - Category: correct when the matched entity has the thing's category (robot arms: robot,
//    caregiver: human, object: object). The caregiver's hand is judged from one second after it
//    came into view, a robot arm from one second after it first moved (faster than 0.15 m/s; the
//    evidence needs motion to accrue), the object from one second after it was put down (resting
//    on the table, her hand no longer next to it: while she carries it in it is part of her
//    hand's entity, see the perception README) to the end, through the grasp and the lift.
//  - Mask: IoU of the matched entity's mask with the object's visible pixels while it stands on
//    the table, from when it is put down until the robot's hand reaches it (a robot pixel next to
//    it), the median over those frames (the frames before the static segmenter finds it count,
//    as zeros); the IoU from then until the lift is printed too.
//  - Identity: the ids the object is matched to from one second after it is put down until it is
//    lifted (1 cm above the table), through the grasp; a switch is a change of id between
//    consecutive matched frames.
#include "macsi/experiments/fig4_scenario.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/sim/ground_truth.h"

namespace macsi::experiments {
namespace {

namespace gt = sim::ground_truth;
using perception::EntityCategory;
using perception::SceneEntity;

constexpr int kWidth = 640, kHeight = 480;
constexpr int kMinPixels = 400;
constexpr double kJudgeAfterS = 1.0;

struct Score {
  int correct = 0, total = 0;
  double Rate() const { return total ? static_cast<double>(correct) / total : 0; }
};

struct Fig4Result {
  Fig4Outcome outcome;
  std::map<std::string, Score> category;  // "robot hand", "caregiver hand", "object"
  std::vector<double> object_iou;  // on the table, before the robot's hand reaches it
  std::vector<double> grasp_iou;   // from then until it is lifted
  std::vector<int> object_ids;  // matched ids through the identity window, in frame order
  int identity_frames = 0, identity_unmatched = 0;
  int64_t frames = 0;
  double put_down_s = -1, touched_s = -1, lifted_s = -1;
  double wall_s = 0;
  Vec3 true_at_take = Vec3::Zero();  // the object's root body (a can: its base) when the take begins
};

// One-to-one matching of true things to visible entities: pairs by decreasing shared pixels,
// each entity and each thing used once, a pair counting when the entity holds at least a tenth of
// the thing's visible pixels. Returns the entity of each thing (null: unmatched).
std::vector<const SceneEntity*> MatchThings(const perception::SceneEntities& scene, const std::vector<cv::Mat>& truths) {
  struct Pair {
    int px;
    size_t thing;
    const SceneEntity* entity;
  };
  std::vector<Pair> pairs;
  for (size_t i = 0; i < truths.size(); ++i) {
    const int truth_px = cv::countNonZero(truths[i]);
    for (const SceneEntity& e : scene.entities) {
      if (!e.visible || e.area_px == 0) continue;
      const cv::Rect roi = e.box & cv::Rect(0, 0, truths[i].cols, truths[i].rows);
      if (roi.area() == 0) continue;
      const int px = cv::countNonZero(truths[i](roi) & e.mask(roi - e.box.tl()));
      if (px > 0 && 10 * px >= truth_px) pairs.push_back({px, i, &e});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.px > b.px; });
  std::vector<const SceneEntity*> out(truths.size(), nullptr);
  std::set<int> used;
  for (const Pair& p : pairs)
    if (!out[p.thing] && !used.count(p.entity->id)) {
      out[p.thing] = p.entity;
      used.insert(p.entity->id);
    }
  return out;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double i = cv::countNonZero(a & b), u = cv::countNonZero(a | b);
  return u > 0 ? i / u : 0;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Fig4Result RunAndScore(const std::string& object, const std::string& side, uint64_t seed) {
  sim::SceneSpec scene;
  scene.seed = seed;
  scene.objects.push_back({object, std::nullopt, 0.0, ""});  // on the caregiver's shelf
  scene.camera = {kWidth, kHeight, 30, true};
  auto world = sim::World::Create(scene, sim::LoadDefaultCatalogue());
  const int object_index = gt::ObjectIndex(*world, object);

  Fig4ScenarioConfig config;
  config.object = object;
  config.side = side;
  config.seed = seed;
  Fig4Result res;
  const char* dump = std::getenv("MACSI_TEST_DUMP_DIR");
  std::map<std::string, double> first_seen;
  const cv::Mat near_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7));
  const auto wall_start = std::chrono::steady_clock::now();

  auto sink = [&](const ScenarioFrame& f) {
    const double t = f.frame.time_s;
    const cv::Mat owner = gt::OwnerSegmentation(*world, sim::kOverheadCamera);
    const cv::Mat truth_object = owner == object_index;
    const int object_px = cv::countNonZero(truth_object);
    const double lowest = gt::LowestPointAboveTable(*world, object);
    const gt::ObjectState state = gt::ObjectStateOf(*world, object);
    // put down: resting on the table, her hand not touching it in the image
    if (res.put_down_s < 0 && f.phase != "hand" && lowest < 0.01 && state.max_body_speed < 0.05 && object_px > 0) {
      cv::Mat near;
      cv::dilate(truth_object, near, near_kernel);
      if (cv::countNonZero(near & (owner == gt::kPixelCaregiver)) == 0) res.put_down_s = t;
    }
    if (res.put_down_s >= 0 && res.lifted_s < 0 && lowest > 0.01) res.lifted_s = t;
    const bool on_table = res.put_down_s >= 0 && res.lifted_s < 0;

    const struct {
      const char* name;
      int truth_code;
      cv::Mat truth;
      EntityCategory category;
    } things[] = {
        {"robot right hand", gt::kPixelRobotRightArm, owner == gt::kPixelRobotRightArm, EntityCategory::kRobotPart},
        {"robot left hand", gt::kPixelRobotLeftArm, owner == gt::kPixelRobotLeftArm, EntityCategory::kRobotPart},
        {"caregiver hand", gt::kPixelCaregiver, owner == gt::kPixelCaregiver, EntityCategory::kHumanPart},
        {"object", object_index, truth_object, EntityCategory::kObject}};
    std::vector<cv::Mat> truths;
    for (const auto& thing : things) truths.push_back(thing.truth);
    const std::vector<const SceneEntity*> matched = MatchThings(f.scene, truths);
    // the robot's hand reaches the object: a robot pixel next to it
    if (on_table && res.touched_s < 0) {
      cv::Mat near;
      cv::dilate(truth_object, near, near_kernel);
      if (cv::countNonZero(near & ((owner == gt::kPixelRobotRightArm) | (owner == gt::kPixelRobotLeftArm))) > 0)
        res.touched_s = t;
    }
    for (size_t k = 0; k < truths.size(); ++k) {
      const auto& thing = things[k];
      const int px = cv::countNonZero(thing.truth);
      if (px < kMinPixels) continue;
      const SceneEntity* m = matched[k];
      const bool is_object = thing.category == EntityCategory::kObject;
      if (is_object) {
        if (on_table) {
          const double iou = m ? IoU(perception::FullMask(*m, f.scene.image_size), thing.truth) : 0.0;
          (res.touched_s < 0 ? res.object_iou : res.grasp_iou).push_back(iou);
          if (dump)
            std::printf("  iou t=%.2f %s: %.2f id %d %s, %d px; entity %s, %d px, %d features\n", t, f.phase.c_str(),
                        iou, m ? m->id : 0, m ? perception::CategoryName(m->category) : "-", px,
                        m ? (m->moving ? "moving" : "still") : "-", m ? m->area_px : 0, m ? m->num_features : 0);
        }
        if (on_table && t >= res.put_down_s + kJudgeAfterS) {
          ++res.identity_frames;
          if (m) res.object_ids.push_back(m->id);
          else ++res.identity_unmatched;
        }
        if (res.put_down_s < 0 || t < res.put_down_s + kJudgeAfterS) continue;
      } else {
        // the caregiver's hand moves whenever it is in view; the robot's arms rest in view from
        // the start and are judged from their first motion
        const bool robot = thing.category == EntityCategory::kRobotPart;
        const Arm arm = thing.truth_code == gt::kPixelRobotLeftArm ? Arm::kLeft : Arm::kRight;
        const bool started = !robot || f.proprioception.hand(arm).linear_velocity.norm() > 0.15;
        if (!first_seen.count(thing.name) && started) {
          first_seen[thing.name] = t;
          if (dump) std::printf("  first motion of %s at %.2f s\n", thing.name, t);
        }
        if (!first_seen.count(thing.name) || t < first_seen[thing.name] + kJudgeAfterS) continue;
      }
      Score& s = res.category[thing.name];
      ++s.total;
      if (m && m->category == thing.category) ++s.correct;
      else if (dump) {
        const perception::EntityEvidence* ev = m ? f.perception.categorizer().Evidence(m->id) : nullptr;
        std::printf("  t=%.2f %s (%s): %s", t, thing.name, f.phase.c_str(),
                    m ? (std::to_string(m->id) + " " + perception::CategoryName(m->category)).c_str() : "unmatched");
        if (ev)
          std::printf(" | self %.2f still %.2f conn %.2f corr L %.2f R %.2f mi L %.2f R %.2f", ev->self_motion_s,
                      ev->still_alone_s, ev->moved_connected_s, ev->Correlation(Arm::kLeft), ev->Correlation(Arm::kRight),
                      ev->MutualInformation(Arm::kLeft).value_or(-1), ev->MutualInformation(Arm::kRight).value_or(-1));
        if (ev)
          std::printf(" | all: corr L %.2f R %.2f mi L %.2f R %.2f still-while L %.2f/%.2f R %.2f/%.2f",
                      ev->Correlation(Arm::kLeft, true), ev->Correlation(Arm::kRight, true),
                      ev->MutualInformation(Arm::kLeft, true).value_or(-1),
                      ev->MutualInformation(Arm::kRight, true).value_or(-1), ev->still_while_hand_moves_s[0],
                      ev->hand_moves_s[0], ev->still_while_hand_moves_s[1], ev->hand_moves_s[1]);
        if (ev) std::printf(" | at hand %.2f of %.2f", ev->at_hand_s, ev->alone_s);
        std::printf(" | %d px, held by", px);
        for (const SceneEntity& e : f.scene.entities) {
          if (!e.visible || e.area_px == 0) continue;
          const cv::Rect roi = e.box & cv::Rect(0, 0, thing.truth.cols, thing.truth.rows);
          const int shared = roi.area() ? cv::countNonZero(thing.truth(roi) & e.mask(roi - e.box.tl())) : 0;
          if (shared > 0) std::printf(" %d %s (%d)", e.id, perception::CategoryName(e.category), shared);
        }
        std::printf("\n");
      }
    }
    if (dump && f.frame.index % 3 == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "/fig4_s%llu_%04lld.png", static_cast<unsigned long long>(seed),
                    static_cast<long long>(f.frame.index));
      cv::imwrite(std::string(dump) + name, perception::DrawSceneEntities(f.frame.bgr, f.scene));
    }
    if (f.phase == "take" && res.true_at_take.isZero()) res.true_at_take = state.pose.translation();
    ++res.frames;
  };
  res.outcome = RunFig4Scenario(*world, config, sink);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

int IdSwitches(const std::vector<int>& ids) {
  int n = 0;
  for (size_t i = 1; i < ids.size(); ++i) n += ids[i] != ids[i - 1];
  return n;
}

// Three fixed seeds (the depth noise, the caregiver's placement and her hand's path differ), the
// figures pooled over them: one noise realisation alone says little about a per-frame rate.
TEST(Fig4ScenarioTest, CaregiverPutsObjectDownRobotGraspsItCategoriesMasksAndIdAgainstGroundTruth) {
  std::map<std::string, Score> category;
  std::vector<double> iou_medians;
  int switches = 0, identity_frames = 0;
  std::vector<uint64_t> seeds = {1, 2, 3};
  if (const char* only = std::getenv("MACSI_TEST_FIG4_SEED")) seeds = {std::strtoull(only, nullptr, 10)};  // debugging
  for (const uint64_t seed : seeds) {
    const Fig4Result r = RunAndScore("blue_soda_can", "upright", seed);
    std::printf("fig4 on MuJoCo, seed %llu: %dx%d, 30 Hz, depth noise on, %lld frames, %.1f s simulated, %.1f s wall\n",
                static_cast<unsigned long long>(seed), kWidth, kHeight, static_cast<long long>(r.frames),
                r.frames / 30.0, r.wall_s);
    const nlohmann::json outcome = ToJson(r.outcome);
    std::printf("  outcome: success %d %s; %s; target entity %s at %s, true object base (%.3f, %.3f, %.3f)\n",
                r.outcome.success, r.outcome.message.c_str(), r.outcome.present.Describe().c_str(),
                outcome["target_entity"].dump().c_str(), outcome["target"].dump().c_str(), r.true_at_take.x(),
                r.true_at_take.y(), r.true_at_take.z());
    std::printf("  object put down at %.2f s, reached by the hand at %.2f s, lifted at %.2f s\n", r.put_down_s,
                r.touched_s, r.lifted_s);
    std::printf("  object mask on the table: median IoU %.3f over %zu frames (then, in the grasp: %.3f over %zu frames)\n",
                Median(r.object_iou), r.object_iou.size(), Median(r.grasp_iou), r.grasp_iou.size());
    for (const auto& [name, sc] : r.category) {
      std::printf("  %s: category correct in %d/%d frames (%.1f%%)\n", name.c_str(), sc.correct, sc.total,
                  100 * sc.Rate());
      category[name].correct += sc.correct;
      category[name].total += sc.total;
    }
    const std::set<int> distinct(r.object_ids.begin(), r.object_ids.end());
    std::printf("  object identity, put down + 1 s to lifted: %d frames, %d unmatched, %zu distinct ids, %d id "
                "switches\n", r.identity_frames, r.identity_unmatched, distinct.size(), IdSwitches(r.object_ids));
    ASSERT_TRUE(r.outcome.success) << "seed " << seed << ": " << r.outcome.message;
    ASSERT_GE(r.put_down_s, 0) << "seed " << seed << ": the object was never put down";
    ASSERT_GE(r.lifted_s, 0) << "seed " << seed << ": the object was never lifted";
    EXPECT_GT(r.object_iou.size(), 30u) << "seed " << seed;
    iou_medians.push_back(Median(r.object_iou));
    switches += IdSwitches(r.object_ids);
    identity_frames += r.identity_frames;
  }
  std::printf("fig4 pooled over seeds 1-3:");
  for (const auto& [name, sc] : category) std::printf(" %s %.1f%% (%d/%d);", name.c_str(), 100 * sc.Rate(), sc.correct, sc.total);
  std::printf(" object id switches %d over %d frames\n", switches, identity_frames);

  for (double iou : iou_medians) EXPECT_GE(iou, 0.85);
  for (const char* name : {"robot right hand", "robot left hand", "caregiver hand", "object"}) {
    ASSERT_TRUE(category.count(name)) << name << " never scored";
    EXPECT_GT(category.at(name).total, 45) << name;
  }
  EXPECT_GE(category.at("robot left hand").Rate(), 0.95);
  EXPECT_GE(category.at("robot right hand").Rate(), 0.95);
  EXPECT_GE(category.at("caregiver hand").Rate(), 0.95);
  EXPECT_GE(category.at("object").Rate(), 0.95);
  EXPECT_GT(identity_frames, 45);
  EXPECT_EQ(switches, 0);
}

}  // namespace
}  // namespace macsi::experiments
