#include "macsi/perception/motion/motion_pipeline.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "macsi/perception/motion/frame_sources.h"
#include "macsi/perception/motion/synthetic_scene.h"
#include "macsi/perception/motion/test/visp_dataset.h"

namespace macsi::perception {
namespace {

struct Person {
  std::string name;
  std::map<int, cv::Point2f> keys;  // frame -> position
  std::optional<cv::Point2f> At(int frame) const {
    if (keys.empty() || frame < keys.begin()->first || frame > keys.rbegin()->first) return std::nullopt;
    auto hi = keys.lower_bound(frame);
    if (hi->first == frame) return hi->second;
    auto lo = std::prev(hi);
    const float t = float(frame - lo->first) / float(hi->first - lo->first);
    return lo->second + (hi->second - lo->second) * t;
  }
};

std::vector<Person> ReadPeople(const std::filesystem::path& path, int* count) {
  std::ifstream f(path);
  EXPECT_TRUE(f) << path;
  std::vector<Person> people;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string name;
    is >> name;
    if (name == "count") {
      is >> *count;
      continue;
    }
    Person p{name, {}};
    int frame;
    float x, y;
    while (is >> frame >> x >> y) p.keys[frame] = {x, y};
    people.push_back(std::move(p));
  }
  return people;
}

// --- synthetic RGB-D sequences -----------------------------------------------------------------

SyntheticBody Cube(Vec3 centre, double half, uint16_t label) {
  SyntheticBody b;
  b.half_size = Vec3(half, half, half);
  b.pose.translation() = centre;
  b.label = label;
  return b;
}

SyntheticNoise KinectNoise() {
  SyntheticNoise n;
  n.depth_sigma_per_m2 = 0.0015;
  n.depth_step_per_m2 = 0.0028;
  n.hole_rate = 1;
  n.edge_dropout = 0.2;
  n.colour_sigma = 1.5;
  return n;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double i = cv::countNonZero(a & b), u = cv::countNonZero(a | b);
  return u > 0 ? i / u : 0;
}

// The entity whose visible mask best overlaps `truth` (IoU >= 0.3), or null.
const SceneEntity* Match(const SceneEntities& scene, const cv::Mat& truth, double* iou_out = nullptr) {
  const SceneEntity* best = nullptr;
  double best_iou = 0.3;
  for (const SceneEntity& e : scene.entities) {
    if (!e.visible) continue;
    const double iou = IoU(FullMask(e, scene.image_size), truth);
    if (iou > best_iou) {
      best_iou = iou;
      best = &e;
    }
  }
  if (iou_out) *iou_out = best ? best_iou : 0;
  return best;
}

TEST(MotionPipelineTest, StillObjectsGetStableIdsMasksAndRobotFrameCentroids) {
  SyntheticScene scene;
  scene.camera = OverheadCamera();
  scene.bodies = {Cube({0.5, -0.15, 0.03}, 0.03, 1), Cube({0.65, 0.1, 0.04}, 0.04, 2), Cube({0.8, -0.25, 0.025}, 0.025, 3)};
  MotionPipeline pipeline{MotionPipelineConfig{}};
  Rng rng(3);
  std::map<uint16_t, int> ids;
  const SyntheticFrame clean = RenderSynthetic(scene);
  for (int f = 0; f < 30; ++f) {
    SyntheticFrame sf = RenderSynthetic(scene, KinectNoise(), &rng);
    sf.frame.index = f;
    sf.frame.time_s = f / 30.0;
    const SceneEntities out = pipeline.Process(sf.frame);
    ASSERT_TRUE(out.table_robot);
    EXPECT_NEAR(out.table_robot->normal.z(), 1.0, 0.01);
    EXPECT_NEAR(out.table_robot->offset, 0.0, 0.01) << "the table top is z = 0 of the robot frame";
    for (uint16_t label : {1, 2, 3}) {
      double iou = 0;
      const SceneEntity* e = Match(out, sf.labels == label, &iou);
      ASSERT_TRUE(e) << "frame " << f << " body " << label;
      EXPECT_GE(iou, 0.8);
      EXPECT_FALSE(e->moving);
      if (f == 0) ids[label] = e->id;
      EXPECT_EQ(e->id, ids[label]) << "frame " << f;
      // the centroid of the visible surface, robot frame: from the true depth of the body's pixels
      ASSERT_TRUE(e->centroid_robot);
      Vec3 sum = Vec3::Zero();
      int n = 0;
      for (int v = 0; v < 480; ++v)
        for (int u = 0; u < 640; ++u)
          if (clean.labels.at<uint16_t>(v, u) == label) {
            sum += scene.camera.T_robot_camera *
                   scene.camera.intrinsics.BackProject(u, v, clean.frame.depth.at<float>(v, u));
            ++n;
          }
      if (f == 29) {
        EXPECT_LT((*e->centroid_robot - sum / n).norm(), 0.01) << "body " << label;
      }
    }
    if (f >= 15) {
      EXPECT_TRUE(out.scene_still);
    }
  }
}

TEST(MotionPipelineTest, MovingBoxIsAProtoObjectWhoseMaskFollowsItsDepthContour) {
  SyntheticScene scene;
  scene.camera = OverheadCamera();
  MotionPipeline pipeline{MotionPipelineConfig{}};
  Rng rng(4);
  std::vector<double> ious;
  std::set<int> ids;
  for (int f = 0; f < 45; ++f) {
    // a box slides across the table at 0.25 m/s, starting at frame 10
    const double x = 0.45 + 0.25 * std::max(0, f - 10) / 30.0;
    scene.bodies = {Cube({x, 0.05, 0.035}, 0.035, 1)};
    SyntheticFrame sf = RenderSynthetic(scene, KinectNoise(), &rng);
    sf.frame.index = f;
    sf.frame.time_s = f / 30.0;
    const SceneEntities out = pipeline.Process(sf.frame);
    if (f < 18) continue;
    double iou = 0;
    const SceneEntity* e = Match(out, sf.labels == 1, &iou);
    ASSERT_TRUE(e) << "frame " << f;
    EXPECT_TRUE(e->moving) << "frame " << f;
    ids.insert(e->id);
    ious.push_back(iou);
    EXPECT_GT(e->image_velocity_px_s.norm(), 20);
  }
  std::sort(ious.begin(), ious.end());
  std::printf("[moving box] median mask IoU %.3f, worst %.3f\n", ious[ious.size() / 2], ious.front());
  EXPECT_GE(ious[ious.size() / 2], 0.75);
  EXPECT_EQ(ids.size(), 1u);
}

TEST(MotionPipelineTest, ObjectKeepsItsIdWhenAHandPassesOverIt) {
  SyntheticScene scene;
  scene.camera = OverheadCamera();
  MotionPipeline pipeline{MotionPipelineConfig{}};
  Rng rng(5);
  int object_id = 0, full_area = 0;
  bool hidden = false;
  for (int f = 0; f < 96; ++f) {
    scene.bodies = {Cube({0.6, 0.0, 0.03}, 0.03, 1)};
    // a hand sweeps between the camera and the object between frames 20 and 60
    if (f >= 20 && f < 60) {
      SyntheticBody hand;
      hand.ellipsoid = true;
      hand.half_size = Vec3(0.06, 0.05, 0.025);
      hand.pose.translation() = Vec3(0.55, 0.35 - 0.7 * (f - 20) / 40.0, 0.14);
      hand.label = 2;
      scene.bodies.push_back(hand);
    }
    SyntheticFrame sf = RenderSynthetic(scene, KinectNoise(), &rng);
    sf.frame.index = f;
    sf.frame.time_s = f / 30.0;
    const SceneEntities out = pipeline.Process(sf.frame);
    const cv::Mat object_px = sf.labels == 1;
    if (f == 15) full_area = cv::countNonZero(object_px);
    if (f > 15 && cv::countNonZero(object_px) < 0.3 * full_area) hidden = true;
    if (f == 15) {
      const SceneEntity* e = Match(out, object_px);
      ASSERT_TRUE(e);
      object_id = e->id;
    }
    // the object entity is remembered throughout, visible or not
    if (f > 15) {
      ASSERT_TRUE(out.Find(object_id)) << "frame " << f;
    }
    if (f >= 90) {
      const SceneEntity* e = Match(out, object_px);
      ASSERT_TRUE(e) << "frame " << f;
      EXPECT_EQ(e->id, object_id) << "frame " << f;
    }
  }
  EXPECT_TRUE(hidden) << "the hand should hide the object for a while";
}

// An appearance model that recognises entity `id` anywhere.
class RecognisesOne : public AppearanceReidentifier {
 public:
  explicit RecognisesOne(int* id) : id_(id) {}
  std::optional<double> Similarity(const RgbdFrame&, const cv::Mat&, int entity_id) const override {
    ++calls;
    if (entity_id == *id_) return 0.9;
    return 0.1;
  }
  mutable int calls = 0;

 private:
  int* id_;
};

TEST(MotionPipelineTest, AppearanceHookReidentifiesAnObjectThatCameBackElsewhere) {
  for (bool with_hook : {false, true}) {
    int object_id = 0;
    RecognisesOne hook(&object_id);
    MotionPipeline pipeline(MotionPipelineConfig{}, with_hook ? &hook : nullptr);
    SyntheticScene scene;
    scene.camera = OverheadCamera();
    Rng rng(6);
    int final_id = 0;
    for (int f = 0; f < 64; ++f) {
      // the object stands at one place, is taken away (frames 16-31), comes back 30 cm further
      scene.bodies.clear();
      if (f < 16) scene.bodies.push_back(Cube({0.55, -0.15, 0.03}, 0.03, 1));
      if (f >= 32) scene.bodies.push_back(Cube({0.7, 0.15, 0.03}, 0.03, 1));
      SyntheticFrame sf = RenderSynthetic(scene, KinectNoise(), &rng);
      sf.frame.index = f;
      sf.frame.time_s = f / 30.0;
      const SceneEntities out = pipeline.Process(sf.frame);
      const SceneEntity* e = Match(out, sf.labels == 1);
      if (f == 10) {
        ASSERT_TRUE(e);
        object_id = e->id;
      }
      if (f == 63) {
        ASSERT_TRUE(e);
        final_id = e->id;
      }
    }
    if (with_hook) {
      EXPECT_EQ(final_id, object_id) << "re-identified by appearance";
      EXPECT_GT(hook.calls, 0);
    } else {
      EXPECT_NE(final_id, object_id) << "30 cm away: position alone does not re-identify it";
    }
  }
}

// opencv-doc's vtest.avi: people walking in a square, filmed from above. No depth: the whole view
// is workspace and proto-objects come from motion alone.
TEST(MotionPipelineTest, VtestPeopleAreTrackedWithStableIds) {
  const std::filesystem::path video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!std::filesystem::exists(video)) GTEST_SKIP() << "opencv-doc is not installed (apt install opencv-doc)";
  int count = 0;
  const std::vector<Person> people = ReadPeople(testing::TestdataDir() / "vtest_people.txt", &count);
  ASSERT_EQ(static_cast<int>(people.size()), count);

  FrameSourceOptions opt;
  opt.first_frame = 100;
  opt.last_frame = 200;
  VideoFileSource source(video, opt);
  MotionPipeline pipeline{MotionPipelineConfig{}};
  // per person: frame -> ids of visible entities whose box holds the person
  std::map<std::string, std::map<int, std::set<int>>> hits;
  const char* dump = std::getenv("MACSI_TEST_DUMP_DIR");
  while (auto frame = source.Next()) {
    const SceneEntities scene = pipeline.Process(*frame);
    const int index = static_cast<int>(frame->index);
    for (const Person& p : people) {
      const auto pos = p.At(index);
      if (!pos) continue;
      for (const SceneEntity& e : scene.entities) {
        if (!e.visible) continue;
        const cv::Rect grown(e.box.x - 10, e.box.y - 10, e.box.width + 20, e.box.height + 20);
        if (grown.contains(cv::Point(cvRound(pos->x), cvRound(pos->y)))) hits[p.name][index].insert(e.id);
      }
    }
    if (dump && index % 10 == 0)
      cv::imwrite(std::string(dump) + "/vtest_" + std::to_string(index) + ".png", DrawSceneEntities(frame->bgr, scene));
  }
  int tracked = 0;
  for (const Person& p : people) {
    // the longest run of consecutive frames through which one id holds the person
    int best = 0, best_id = 0;
    std::map<int, int> run;  // id -> current run length
    for (int f = p.keys.begin()->first; f <= p.keys.rbegin()->first; ++f) {
      std::map<int, int> next;
      for (int id : hits[p.name][f]) next[id] = (run.count(id) ? run[id] : 0) + 1;
      run = std::move(next);
      for (const auto& [id, n] : run)
        if (n > best) {
          best = n;
          best_id = id;
        }
    }
    std::printf("[vtest] %-2s longest id run %3d frames (id %d)\n", p.name.c_str(), best, best_id);
    tracked += best >= 20;
  }
  std::printf("[vtest] %d of %d people tracked with one id for >= 20 frames (%.0f%%)\n", tracked, count,
              100.0 * tracked / count);
  EXPECT_GE(tracked, 0.8 * count);
}

}  // namespace
}  // namespace macsi::perception
