// Smoke runs of experiment III-A (the push-left study): two runs agree, a resumed run equals an
// uninterrupted one, the results hold what the figures and the report read, and the sensor sees
// an object that rolled 0.5 m from anywhere the caregiver puts it.
#include "macsi/experiments/push_experiment.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/evaluation/push_validation.h"
#include "macsi/sim/catalogue.h"
#include "macsi/sim/ground_truth.h"

namespace macsi::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class PushExperimentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("macsi_push_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static PushExperimentConfig Config() {
    PushExperimentConfig c;
    c.objects = {"green_box", "blue_ball"};
    c.trials = 2;
    c.seed = 3;
    return c;
  }

  static PushRunOptions Options(const std::string& name) {
    PushRunOptions o;
    o.out = *root_ / name;
    o.truth = TrueLookOf;
    o.progress = false;
    o.plots = false;
    o.jobs = 1;
    return o;
  }

  // An object's trials without the wall times.
  static json Trials(const fs::path& dir, const std::string& id) {
    json t = json::parse(ReadFile(dir / "objects" / id / "trials.json")).at("trials");
    for (json& trial : t) trial.erase("wall_s");
    return t;
  }

  static fs::path* root_;
};
fs::path* PushExperimentTest::root_ = nullptr;

TEST_F(PushExperimentTest, TwoRunsAgreeAndTheResultsHoldWhatTheFiguresRead) {
  const PushExperimentConfig c = Config();
  const json a = RunPushExperiment(c, Options("a"));
  RunPushExperiment(c, Options("b"));
  for (const std::string& id : c.objects) EXPECT_EQ(Trials(*root_ / "a", id), Trials(*root_ / "b", id)) << id;

  // result.json: the per-object keys the plots and the report read
  ASSERT_EQ(a.at("objects").size(), 2u);
  for (const std::string& id : c.objects) {
    const json& o = a["objects"][id];
    for (const char* k : {"median_dx", "q1_dx", "q3_dx", "median_dy", "q1_dy", "q3_dy", "median_dz", "q1_dz", "q3_dz",
                          "view_change_rate", "n_views", "rolling_class", "perceived_vs_true_error_m"})
      EXPECT_TRUE(o.contains(k)) << id << " " << k;
    EXPECT_EQ(o["trials"], 2) << id;
    EXPECT_EQ(o["measured"], 2) << id;
    EXPECT_GE(o["n_views"].get<int>(), 1) << id;
    // the share of strokes the contact reflex ended early, of the pushes made: the per-push
    // outcomes counted
    int pushes = 0, reflexes = 0;
    for (const json& t : Trials(*root_ / "a", id)) {
      if (!t.contains("push")) continue;
      ++pushes;
      reflexes += t["push"]["reflex"] == "contact";
    }
    ASSERT_GT(pushes, 0) << id;
    EXPECT_DOUBLE_EQ(o.at("contact_reflex_rate").get<double>(), static_cast<double>(reflexes) / pushes) << id;
    // the push moved the object left, and the robot measured it as the ground truth does
    EXPECT_GT(o["median_dy"].get<double>(), 0.03) << id;
    EXPECT_LT(o["perceived_vs_true_error_m"]["x"].get<double>(), 0.01) << id;
    EXPECT_LT(o["perceived_vs_true_error_m"]["y"].get<double>(), 0.01) << id;
    // perception's masks at pre and post against the object's true pixels
    ASSERT_TRUE(o.contains("true_mask")) << id;
    EXPECT_EQ(o["true_mask"]["looks"], 4) << id;
    EXPECT_GT(o["true_mask"]["recall_q1"].get<double>(), 0.9) << id;
    EXPECT_GT(o["true_mask"]["precision_median"].get<double>(), 0.9) << id;
  }
  // a box moves less than 0.15 m under the study's stroke; the ball rolls on off the backs of
  // the fingers when the hand stops, and stays in view
  EXPECT_LT(a["objects"]["green_box"]["median_dy"].get<double>(), 0.15);
  EXPECT_EQ(a["objects"]["blue_ball"]["rolling_class"], "rolls_freely");
  EXPECT_LT(a["objects"]["blue_ball"]["median_dy"].get<double>(), 0.5);
  // the validation records what the object truly did: the box slid on the face it lay on
  EXPECT_EQ(a["objects"]["green_box"]["true_rotation"]["tilt_rate"], 0.0);
  EXPECT_LT(a["objects"]["green_box"]["true_rotation"]["median_deg"].get<double>(), 30.0);
  EXPECT_TRUE(a["objects"]["green_box"]["true_rotation"].contains("unexplained_view_change_rate"));
  // the long axis the robot perceives before a push is the true visible surface's
  const json& box = a["objects"]["green_box"];
  EXPECT_EQ(box["perceived_vs_true_axis_deg"]["n"], 2);
  EXPECT_LT(box["perceived_vs_true_axis_deg"]["median"].get<double>(), 5.0);
  for (const char* k : {"by_direction", "rolling_class_by_direction", "rolls_when_pushed", "rolls_on_side"})
    EXPECT_TRUE(box.contains(k)) << k;
  EXPECT_EQ(box["rolling_class_by_direction"], "does_not_roll");
  EXPECT_EQ(a["objects"]["blue_ball"]["rolling_class_by_direction"], "rolls_freely");
  EXPECT_TRUE(a.contains("wall_s"));
  EXPECT_EQ(a["config"]["stroke_m"], c.stroke_m);

  // trials.csv: a header and one row per push; objects.csv: one row per object
  auto lines = [](const fs::path& f) {
    std::ifstream in(f);
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  EXPECT_EQ(lines(*root_ / "a" / "trials.csv"), 1 + 4);
  EXPECT_EQ(lines(*root_ / "a" / "objects.csv"), 1 + 2);
  // each measured push records both rules of the main view after it: the view the post image is
  // learned as (the default) and the most probable of the views known before, and how well the
  // post image still matches the pre image's view (at most as well as its most probable view)
  for (const std::string& id : c.objects) {
    for (const json& t : Trials(*root_ / "a", id)) {
      if (!t.value("measured", false)) continue;
      const json& post = t["post"];
      const double pre_view = post["pre_view_likelihood"].get<double>();
      EXPECT_GE(pre_view, 0.0) << id;
      EXPECT_EQ(t["view_changed"], t["learned_view_changed"]) << id;
      EXPECT_EQ(post["main_view"], post["view"]["view"]) << id;
      // a post image that starts a new view changed the main view
      if (post["view"]["new_view"].get<bool>()) {
        EXPECT_TRUE(t["view_changed"].get<bool>()) << id;
      }
      // the learned rule counts every change the other does
      if (t["best_known_view_changed"].get<bool>()) {
        EXPECT_TRUE(t["view_changed"].get<bool>()) << id;
      }
      if (post["best_known_view"].is_null()) continue;  // unknown: no best known view
      EXPECT_LE(pre_view, post["best_known_likelihood"].get<double>()) << id;
      if (!t["view_changed"].get<bool>()) {
        EXPECT_EQ(post["best_known_view"], t["pre"]["view"]["view"]) << id;
        EXPECT_EQ(pre_view, post["best_known_likelihood"].get<double>()) << id;
      }
    }
  }
  for (const std::string& id : c.objects) {
    const json& rates = a["objects"][id]["view_change_rate_by_rule"];
    EXPECT_EQ(rates["learned"], a["objects"][id]["view_change_rate"]) << id;
    EXPECT_LE(rates["best_known"].get<double>(), rates["learned"].get<double>()) << id;
  }
  EXPECT_NE(ReadFile(*root_ / "a" / "trials.csv")
                .find("post_best_known_view,post_best_known_likelihood,post_pre_view_likelihood,view_changed,"
                      "best_known_view_changed"),
            std::string::npos);
  const std::string report = ReadFile(*root_ / "a" / "report.md");
  EXPECT_NE(report.find("paper"), std::string::npos);
  EXPECT_NE(report.find("blue ball"), std::string::npos);

  // a folder holding a study is not overwritten without --resume
  EXPECT_THROW(RunPushExperiment(c, Options("a")), Error);
  // resuming a finished study only rewrites its results
  PushRunOptions again = Options("a");
  again.resume = true;
  RunPushExperiment(c, again);
  EXPECT_EQ(Trials(*root_ / "a", "green_box"), Trials(*root_ / "b", "green_box"));
}

TEST_F(PushExperimentTest, ResumedRunEqualsUninterrupted) {
  PushExperimentConfig c = Config();
  c.objects = {"green_box"};
  const fs::path whole = *root_ / "whole" / "objects" / "green_box";
  const fs::path cut = *root_ / "cut" / "objects" / "green_box";
  RunPushObject(c, "green_box", whole, TrueLookOf, false);
  // interrupted after the first trial (its state saved), then resumed
  EXPECT_THROW(RunPushObject(c, "green_box", cut, TrueLookOf, false,
                             [](int done) {
                               if (done == 1) throw std::runtime_error("interrupted");
                             }),
               std::runtime_error);
  EXPECT_EQ(json::parse(ReadFile(cut / "trials.json"))["done"], 1);
  RunPushObject(c, "green_box", cut, TrueLookOf, true);
  EXPECT_EQ(Trials(*root_ / "cut", "green_box"), Trials(*root_ / "whole", "green_box"));
  // another configuration cannot resume the run
  PushExperimentConfig other = c;
  other.stroke_m = 0.05;
  try {
    RunPushObject(other, "green_box", cut, TrueLookOf, true);
    ADD_FAILURE() << "resumed with another configuration";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("first difference: stroke_m"), std::string::npos) << e.what();
  }
}

// The experiment's own new-view likelihood survives an appearance map that does not set it, and
// a map that sets it wins.
TEST_F(PushExperimentTest, AppearanceMapStartsFromTheExperimentsDefaults) {
  const double own = PushExperimentConfig::DefaultAppearance().recognition.new_view_likelihood;
  EXPECT_NE(own, appearance::AppearanceConfig{}.recognition.new_view_likelihood);
  fs::create_directories(*root_);
  const fs::path a = *root_ / "appearance_a.yaml";
  WriteFileAtomic(a, "trials: 3\nappearance:\n  crop:\n    size_px: 96\n");
  const PushExperimentConfig ca = ReadPushExperimentConfig(a);
  EXPECT_EQ(ca.trials, 3);
  EXPECT_EQ(ca.appearance.crop.size_px, 96);
  EXPECT_EQ(ca.appearance.recognition.new_view_likelihood, own);
  // the study's views hold their other samplings unless the map turns them off
  EXPECT_EQ(ca.appearance.crop.learn_phase_shifts, 3);
  EXPECT_EQ(ca.appearance.crop.learn_turns_deg, 15);
  EXPECT_EQ(ca.appearance.crop.learn_turn_steps, 6);
  EXPECT_EQ(appearance::AppearanceConfig{}.crop.learn_phase_shifts, 0);
  const fs::path b = *root_ / "appearance_b.yaml";
  WriteFileAtomic(b, "appearance:\n  recognition:\n    new_view_likelihood: 0.3\n  crop:\n    learn_turns_deg: 0\n");
  const PushExperimentConfig cb = ReadPushExperimentConfig(b);
  EXPECT_EQ(cb.appearance.recognition.new_view_likelihood, 0.3);
  EXPECT_EQ(cb.appearance.crop.learn_turns_deg, 0);
  EXPECT_EQ(cb.appearance.crop.learn_phase_shifts, 3);
}

// The rule of the main view after a push is read from the config and checked.
TEST_F(PushExperimentTest, MainViewRuleIsReadAndChecked) {
  EXPECT_EQ(PushExperimentConfig{}.main_view, "learned");
  fs::create_directories(*root_);
  const fs::path a = *root_ / "main_view_a.yaml";
  WriteFileAtomic(a, "main_view: best_known\n");
  const PushExperimentConfig ca = ReadPushExperimentConfig(a);
  EXPECT_EQ(ca.main_view, "best_known");
  EXPECT_NO_THROW(ca.Validate());
  PushExperimentConfig bad;
  bad.main_view = "argmax";
  try {
    bad.Validate();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("main_view must be learned or best_known"), std::string::npos) << e.what();
  }
}

TEST_F(PushExperimentTest, AnObjectRollingHalfAMetreStaysOnTheTableAndInView) {
  const PushExperimentConfig c;
  auto world = sim::World::Create(sim::SceneSpec{}, sim::LoadDefaultCatalogue());
  const CameraModel cam = world->Camera(sim::kOverheadCamera);
  const double radius = 0.06;  // the largest rolling toy (the sphere) with a margin
  for (double x : {c.caregiver.place_x_min, c.caregiver.place_x_max})
    for (double y : {c.caregiver.place_y_min, c.caregiver.place_y_max}) {
      // the far side of the object, 0.5 m to the left of where it was put, on the table top
      const Vec3 p(x, y + 0.5 + radius, 0.0);
      EXPECT_LT(p.y(), 0.9) << "beyond the table";
      const Vec3 pc = cam.T_robot_camera.inverse() * p;
      ASSERT_GT(pc.z(), 0);
      const Vec2 px = cam.intrinsics.Project(pc);
      EXPECT_GE(px.x(), 0) << x << " " << y;
      EXPECT_LT(px.x(), cam.intrinsics.width) << x << " " << y;
      EXPECT_GE(px.y(), 0) << x << " " << y;
      EXPECT_LT(px.y(), cam.intrinsics.height) << x << " " << y;
    }
}

// The push study's look at a toy that rolled towards the robot. Past x_min, against the robot's
// body, the train is cut into pieces by the depth jumps there; a piece whose own centroid lies
// inside the box where the robot looks is no object seen whole. Against the resting left hand,
// the train is one object without the hand or the forearm behind it, which lies past x_min; in
// front of the torso, the car is one object without the torso.
TEST(PushLookTest, AToyPastTheRobotsEdgeIsNoObjectAndOneAgainstItsHandOrTorsoIsWhole) {
  const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  const PushExperimentConfig c;
  struct Case {
    std::string id;
    Vec2 at;
    double yaw;
    bool whole;
  };
  for (const Case& k : {Case{"yellow_train", Vec2(0.14, 0.175), -1.0, false},
                        Case{"yellow_train", Vec2(0.26, 0.25), -1.2, true},
                        Case{"yellow_car", Vec2(0.215, 0.0), 1.4, true}}) {
    sim::SceneSpec scene;
    scene.seed = 5;
    scene.objects.push_back({k.id, k.at, k.yaw, ""});
    sim::WorldConfig wc;
    wc.table.x_min = 0.0;  // the table reaching under the robot, so that the toy can be put past x_min
    auto world = sim::World::Create(scene, catalogue, wc);
    body::MujocoBody body(*world, c.body);
    const Proprioception p = body.Sense();
    const RgbdFrame frame = world->Render(sim::kOverheadCamera);
    const cv::Mat truth = sim::ground_truth::Segmentation(*world, sim::kOverheadCamera) ==
                          sim::ground_truth::ObjectIndex(*world, k.id);
    sim::SceneSpec empty;
    empty.seed = 5;
    auto bare = sim::World::Create(empty, catalogue, wc);
    const cv::Mat self = ObserveSelf(bare->Render(sim::kOverheadCamera), body::MujocoBody(*bare, c.body).Sense(), c.still);
    const StillScene seen = ObservePushScene(frame, p, c.still, self);
    StillSceneConfig apart = c.still;
    apart.merge_gap_px = 0;
    const StillScene parts = ObserveStillScene(frame, &p, {}, apart);
    int inside_pieces = 0;
    for (const ObjectCandidate& o : parts.objects) inside_pieces += cv::countNonZero(o.mask & truth) > o.area_px / 2;
    if (k.whole) {
      ASSERT_EQ(seen.objects.size(), 1u);
      EXPECT_GT(cv::countNonZero(seen.objects[0].mask & truth), 0.85 * cv::countNonZero(truth));
      EXPECT_GT(cv::countNonZero(seen.objects[0].mask & truth), 0.9 * seen.objects[0].area_px);
    } else {
      EXPECT_GE(inside_pieces, 1) << "the test needs a piece of the train inside the box";
      EXPECT_TRUE(seen.objects.empty()) << seen.objects.size() << " objects, the first of " << seen.objects[0].area_px << " px";
    }
  }
}

}  // namespace
}  // namespace macsi::experiments
