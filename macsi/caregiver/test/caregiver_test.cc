// The caregiver's behaviours, checked against simulator ground truth: present, show and
// manipulate for the unbiased and the biased teacher.
#include "macsi/caregiver/caregiver.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "macsi/caregiver/test/test_util.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/sim/ground_truth.h"

namespace macsi::caregiver {
namespace {

using testing::Angle;
using testing::MotionMonitor;
using testing::NoHandPixels;
using testing::ShelfWorld;
using testing::TableWorld;
using testing::TruePose;
using testing::UpChange;

CaregiverConfig Teacher(TeacherProfile p) {
  CaregiverConfig c;
  c.teacher = p;
  return c;
}

// The centre of what the overhead sensor sees of an object (ground-truth segmentation).
std::optional<Vec3> SeenCentre(sim::World& w, const std::string& id) {
  const RgbdFrame f = w.Render(sim::kOverheadCamera, false);
  const cv::Mat seg = sim::ground_truth::Segmentation(w, sim::kOverheadCamera);
  return sim::ground_truth::VisibleSurfaceCentroid(f, seg, sim::ground_truth::ObjectIndex(w, id));
}

bool InWorkspace(const sim::World& w, const Vec3& p) {
  const sim::TableGeometry& t = w.config().table;
  return p.x() >= t.work_x_min && p.x() <= t.work_x_max && p.y() >= t.work_y_min && p.y() <= t.work_y_max;
}

// The object rests on the table: slow, touching the table plane, within the table top.
void ExpectAtRestOnTable(const sim::World& w, const std::string& id) {
  const auto s = sim::ground_truth::ObjectStateOf(w, id);
  EXPECT_LT(s.max_body_speed, 0.005) << id << " is still moving";
  EXPECT_LT(sim::ground_truth::LowestPointAboveTable(w, id), 0.01) << id << " is not down on the table";
  EXPECT_LT(s.pose.translation().x(), w.config().table.x_max) << id << " is not on the table";
}

// Index of the resting side whose up axis is closest to the object's (ground truth).
std::string TrueSide(const sim::World& w, const std::string& id) {
  const sim::ObjectSpec& spec = w.object_spec(id);
  const Mat3 R = TruePose(w, id).linear();
  const Vec3 up = R.transpose() * Vec3::UnitZ();
  double best = -2;
  std::string name;
  for (const sim::RestingSide& s : spec.sides) {
    if (s.random_orientation) return s.name;
    const double dot = up.dot(s.rotation.inverse() * Vec3::UnitZ());
    if (dot > best) {
      best = dot;
      name = s.name;
    }
  }
  return best > std::cos(20 * M_PI / 180) ? name : "none";
}

TEST(CaregiverTest, PresentPutsTheBearInTheWorkspaceAndWithdrawsTheHand) {
  auto w = ShelfWorld({"red_bear", "cubes"});
  Caregiver cg(*w, Teacher(TeacherProfile::kUnbiased));
  TimeObserver none;
  Rng rng(11);
  const BehaviourOutcome o = cg.Present("red_bear", none, rng);
  EXPECT_TRUE(o.success) << o.Describe();
  ExpectAtRestOnTable(*w, "red_bear");
  const auto seen = SeenCentre(*w, "red_bear");
  ASSERT_TRUE(seen.has_value()) << "the sensor does not see the bear";
  EXPECT_TRUE(InWorkspace(*w, *seen)) << "seen at " << seen->transpose();
  EXPECT_TRUE(InWorkspace(*w, TruePose(*w, "red_bear").translation()));
  EXPECT_TRUE(NoHandPixels(*w)) << "the hand is in the overhead frame";
  EXPECT_TRUE(cg.HandOutOfView(sim::kOverheadCamera));
  EXPECT_EQ(o.side, TrueSide(*w, "red_bear"));
  EXPECT_EQ(cg.ObjectsOnTable(), std::vector<std::string>{"red_bear"});
  EXPECT_GT(o.duration_s, 3.0);
  EXPECT_NEAR(o.end_s, w->time(), 1e-9);
}

TEST(CaregiverTest, PresentRemovesTheCurrentObjectFirstAndHonoursARequest) {
  auto w = ShelfWorld({"red_bear", "cubes", "gray_dog"});
  Caregiver cg(*w);
  TimeObserver none;
  Rng rng(3);
  ASSERT_TRUE(cg.Present("cubes", none, rng).success);
  PresentRequest req;
  req.side = "on_front";
  req.yaw_rad = 0.5;
  req.place = Vec2(0.40, 0.03);
  const BehaviourOutcome o = cg.Present("red_bear", none, rng, req);
  EXPECT_TRUE(o.success) << o.Describe();
  EXPECT_EQ(o.removed, std::vector<std::string>{"cubes"});
  EXPECT_GT(TruePose(*w, "cubes").translation().x(), 1.2) << "the cubes are not back on the shelf";
  EXPECT_LT(sim::ground_truth::ObjectStateOf(*w, "cubes").max_body_speed, 0.005);
  ExpectAtRestOnTable(*w, "red_bear");
  EXPECT_EQ(TrueSide(*w, "red_bear"), "on_front");
  EXPECT_NEAR(o.yaw_rad, 0.5, 0.15);
  EXPECT_LT((o.place - Vec2(0.40, 0.03)).norm(), 0.02) << o.Describe();
  EXPECT_EQ(cg.ObjectsOnTable(), std::vector<std::string>{"red_bear"});
  EXPECT_TRUE(NoHandPixels(*w));
}

// A standing dog's ears rise above its back: turned across the caregiver's reach, nothing of it
// lies under the middle of its bounding box within reach of a hand that stops just under the
// box's top. She takes it by its body instead, from the table and from the shelf.
TEST(CaregiverTest, PicksUpTheStandingDogByItsBody) {
  auto w = ShelfWorld({"gray_dog", "cubes"});
  Caregiver cg(*w);
  TimeObserver none;
  Rng rng(5);
  PresentRequest upright;
  upright.side = "upright";
  upright.yaw_rad = -1.58;
  upright.place = Vec2(0.40, -0.02);
  const BehaviourOutcome first = cg.Present("gray_dog", none, rng, upright);
  ASSERT_TRUE(first.success) << first.Describe();
  ASSERT_EQ(TrueSide(*w, "gray_dog"), "upright");
  PresentRequest moved = upright;
  moved.place = Vec2(0.36, -0.06);
  const BehaviourOutcome again = cg.Present("gray_dog", none, rng, moved);
  EXPECT_TRUE(again.success) << again.Describe();
  EXPECT_LT((again.place - Vec2(0.36, -0.06)).norm(), 0.02) << again.Describe();
  // away to the shelf standing, and back
  ASSERT_TRUE(cg.Present("cubes", none, rng).success);
  EXPECT_GT(TruePose(*w, "gray_dog").translation().x(), 1.2) << "the dog is not on the shelf";
  const BehaviourOutcome back = cg.Present("gray_dog", none, rng);
  EXPECT_TRUE(back.success) << back.Describe();
  EXPECT_EQ(back.removed, std::vector<std::string>{"cubes"});
  ExpectAtRestOnTable(*w, "gray_dog");
}

// Every behaviour, both teachers: objects move only while the hand touches them or while they
// settle after it let go; the others do not move at all; the hand moves smoothly, enters the
// view from the caregiver's side and leaves it.
class EveryBehaviourTest : public ::testing::TestWithParam<TeacherProfile> {};

TEST_P(EveryBehaviourTest, ObjectsMoveOnlyWhenTouchedAndTheHandMovesLikeAPerson) {
  const std::vector<std::string> ids = {"gray_dog", "violet_sphere", "red_bear", "yellow_car", "cubes"};
  auto w = ShelfWorld(ids, 5);
  Caregiver cg(*w, Teacher(GetParam()));
  MotionMonitor monitor(*w);
  TimeObserver none;
  Rng rng(GetParam() == TeacherProfile::kBiased ? 21 : 20);
  struct Step {
    const char* what;
    const char* id;
  };
  const std::vector<Step> plan = {{"present", "yellow_car"}, {"manipulate", "yellow_car"}, {"show", "yellow_car"},
                                  {"present", "violet_sphere"}, {"manipulate", "violet_sphere"},
                                  {"present", "cubes"}, {"show", "cubes"}, {"manipulate", "cubes"},
                                  {"present", "gray_dog"}, {"manipulate", "gray_dog"}, {"present", "red_bear"},
                                  {"show", "red_bear"}};
  for (const Step& s : plan) {
    std::map<std::string, Pose> before;
    for (const std::string& id : ids) before[id] = TruePose(*w, id);
    BehaviourOutcome o;
    const std::string what = s.what;
    if (what == "present") o = cg.Present(s.id, none, rng);
    else if (what == "show") o = cg.Show(s.id, none, rng);
    else o = cg.Manipulate(s.id, none, rng);
    SCOPED_TRACE(o.Describe());
    EXPECT_TRUE(o.success);
    ExpectAtRestOnTable(*w, s.id);
    EXPECT_TRUE(cg.HandOutOfView(sim::kOverheadCamera));
    EXPECT_EQ(cg.ObjectsOnTable(), std::vector<std::string>{s.id});
    for (const std::string& id : ids) {
      if (id == s.id || std::find(o.removed.begin(), o.removed.end(), id) != o.removed.end()) continue;
      const Pose now = TruePose(*w, id);
      EXPECT_LT((now.translation() - before[id].translation()).norm(), 0.002) << id << " moved";
      EXPECT_LT(Angle(now.linear(), before[id].linear()), 0.02) << id << " turned";
    }
  }
  EXPECT_TRUE(monitor.violations().empty()) << ::testing::PrintToString(monitor.violations());
  EXPECT_TRUE(NoHandPixels(*w));

  // smooth: bounded speed and acceleration (a person, not a teleport), along the whole path
  const auto& path = monitor.hand_path();
  ASSERT_GT(path.size(), 1000u);
  const double dt = w->timestep();
  double vmax = 0, amax = 0;
  for (size_t k = 2; k < path.size(); ++k) {
    vmax = std::max(vmax, (path[k] - path[k - 1]).norm() / dt);
    amax = std::max(amax, (path[k] - 2 * path[k - 1] + path[k - 2]).norm() / (dt * dt));
  }
  EXPECT_LT(vmax, 1.6) << "m/s";
  EXPECT_LT(amax, 60.0) << "m/s^2";
  // the hand enters the view from the far side of the table
  const CameraModel cam = w->Camera(sim::kOverheadCamera);
  bool inside = false;
  int entries = 0;
  for (const Vec3& p : path) {
    const Vec3 c = cam.T_robot_camera.inverse() * p;
    const Vec2 uv = cam.intrinsics.Project(c);
    const bool in = c.z() > 0 && uv.x() >= 0 && uv.x() < cam.intrinsics.width && uv.y() >= 0 &&
                    uv.y() < cam.intrinsics.height;
    if (in && !inside) {
      ++entries;
      EXPECT_LT(uv.y(), 0.25 * cam.intrinsics.height) << "the hand entered the view at " << p.transpose();
    }
    inside = in;
  }
  EXPECT_GE(entries, static_cast<int>(plan.size()));
}

INSTANTIATE_TEST_SUITE_P(Teachers, EveryBehaviourTest,
                         ::testing::Values(TeacherProfile::kUnbiased, TeacherProfile::kBiased),
                         [](const auto& info) { return std::string(TeacherProfileName(info.param)); });

// 30 seeded manipulations per teacher, six on each of the five objects of experiment III-B,
// each starting from the pose the previous one left.
struct ManipulationCounts {
  int trials = 0, appearance_changed = 0, same_side_up = 0, small_translation = 0, failures = 0;
};

ManipulationCounts ManipulateTrials(TeacherProfile teacher) {
  ManipulationCounts n;
  const std::vector<std::pair<std::string, std::string>> objects = {
      {"gray_dog", "upright"}, {"violet_sphere", "any"}, {"red_bear", "sitting"}, {"yellow_car", "on_wheels"},
      {"cubes", "standing"}};
  int trial = 0;
  for (const auto& [id, side] : objects) {
    auto w = TableWorld(id, side, 0.3 * trial);
    Caregiver cg(*w, Teacher(teacher));
    TimeObserver none;
    for (int k = 0; k < 6; ++k, ++trial) {
      Rng rng = Rng::Stream(static_cast<uint64_t>(trial), "manipulate_trial");
      const Pose before = TruePose(*w, id);
      const BehaviourOutcome o = cg.Manipulate(id, none, rng);
      const Pose after = TruePose(*w, id);
      ++n.trials;
      if (!o.success) ++n.failures;
      if (Angle(before.linear(), after.linear()) > 30 * M_PI / 180) ++n.appearance_changed;
      if (UpChange(before.linear(), after.linear()) < 15 * M_PI / 180) ++n.same_side_up;
      if ((after.translation() - before.translation()).head<2>().norm() < 0.05 &&
          Angle(before.linear(), after.linear()) < 15 * M_PI / 180)
        ++n.small_translation;
    }
  }
  return n;
}

TEST(CaregiverTest, UnbiasedManipulateChangesTheAppearance) {
  const ManipulationCounts n = ManipulateTrials(TeacherProfile::kUnbiased);
  ASSERT_EQ(n.trials, 30);
  std::printf("unbiased manipulate: %d/30 changed side or turned >= 30 deg, %d/30 same side up, %d failures\n",
              n.appearance_changed, n.same_side_up, n.failures);
  EXPECT_GE(n.appearance_changed, 24) << "fewer than 80 % of the manipulations changed the appearance";
  EXPECT_LE(n.failures, 1);
}

TEST(CaregiverTest, BiasedManipulateKeepsTheSameSideUp) {
  const ManipulationCounts n = ManipulateTrials(TeacherProfile::kBiased);
  ASSERT_EQ(n.trials, 30);
  std::printf("biased manipulate: %d/30 same side up, %d/30 small translation only, %d/30 turned >= 30 deg, "
              "%d failures\n",
              n.same_side_up, n.small_translation, n.appearance_changed, n.failures);
  EXPECT_GE(n.same_side_up, 29) << "fewer than 95 % kept the same side up";
  EXPECT_GE(n.small_translation, 29) << "the biased teacher moved or turned the object more than a little";
  EXPECT_LE(n.failures, 1);
}

TEST(CaregiverTest, ShowLiftsTheObjectInViewTurnsItAndPutsItBack) {
  for (TeacherProfile teacher : {TeacherProfile::kUnbiased, TeacherProfile::kBiased}) {
    SCOPED_TRACE(TeacherProfileName(teacher));
    auto w = TableWorld("yellow_car", "on_wheels", 0.4);
    Caregiver cg(*w, Teacher(teacher));
    const Pose start = TruePose(*w, "yellow_car");
    double max_turn = 0, max_up_change = 0, max_height = 0;
    bool seen_high = false;
    const CameraModel cam = w->Camera(sim::kOverheadCamera);
    TimeObserver watch(0.05, [&](double) {
      const Pose p = TruePose(*w, "yellow_car");
      max_turn = std::max(max_turn, Angle(start.linear(), p.linear()));
      max_up_change = std::max(max_up_change, UpChange(start.linear(), p.linear()));
      max_height = std::max(max_height, p.translation().z());
      const Vec3 c = cam.T_robot_camera.inverse() * p.translation();
      const Vec2 uv = cam.intrinsics.Project(c);
      if (p.translation().z() > 0.15 && uv.x() > 0 && uv.x() < cam.intrinsics.width && uv.y() > 0 &&
          uv.y() < cam.intrinsics.height)
        seen_high = true;
    });
    Rng rng(4);
    const BehaviourOutcome o = cg.Show("yellow_car", watch, rng);
    EXPECT_TRUE(o.success) << o.Describe();
    EXPECT_EQ(o.views_shown, cg.config().show_views);
    EXPECT_GT(max_height, 0.15) << "not lifted in front of the sensor";
    EXPECT_TRUE(seen_high) << "not shown in the sensor's view";
    ExpectAtRestOnTable(*w, "yellow_car");
    EXPECT_TRUE(cg.HandOutOfView(sim::kOverheadCamera));
    const Pose end = TruePose(*w, "yellow_car");
    if (teacher == TeacherProfile::kUnbiased) {
      EXPECT_GT(max_up_change, 40 * M_PI / 180) << "no other side shown";
      EXPECT_GT(UpChange(start.linear(), end.linear()), 45 * M_PI / 180) << "put back on the same side";
    } else {
      EXPECT_LT(max_up_change, 15 * M_PI / 180) << "the biased teacher showed another side";
      EXPECT_LT(Angle(start.linear(), end.linear()), 15 * M_PI / 180) << "not put back as it was";
      EXPECT_LT((end.translation() - start.translation()).head<2>().norm(), 0.03);
      EXPECT_GT(max_turn, 10 * M_PI / 180) << "not turned at all";
    }
  }
}

TEST(CaregiverTest, PresentVariesTheSideUnlessBiased) {
  for (TeacherProfile teacher : {TeacherProfile::kUnbiased, TeacherProfile::kBiased}) {
    SCOPED_TRACE(TeacherProfileName(teacher));
    auto w = ShelfWorld({"cubes", "yellow_car"}, 2);
    Caregiver cg(*w, Teacher(teacher));
    TimeObserver none;
    Rng rng(8);
    std::vector<std::string> sides;
    std::vector<double> yaws;
    for (int k = 0; k < 3; ++k) {
      const BehaviourOutcome o = cg.Present("cubes", none, rng);
      EXPECT_TRUE(o.success) << o.Describe();
      sides.push_back(TrueSide(*w, "cubes"));
      yaws.push_back(o.yaw_rad);
      ASSERT_TRUE(cg.Present("yellow_car", none, rng).success);
    }
    if (teacher == TeacherProfile::kUnbiased) {
      EXPECT_NE(sides[0], sides[1]);
      EXPECT_NE(sides[1], sides[2]);
    } else {
      EXPECT_EQ(sides[0], "standing");
      EXPECT_EQ(sides[1], "standing");
      EXPECT_EQ(sides[2], "standing");
      EXPECT_LT(std::fabs(std::remainder(yaws[0] - yaws[2], 2 * M_PI)), 0.3);
    }
  }
}

TEST(CaregiverTest, BehavioursAreDeterministicAndTickTheObserver) {
  std::string state[2];
  std::string described[2];
  int ticks = 0;
  double duration = 0;
  for (int run = 0; run < 2; ++run) {
    auto w = ShelfWorld({"red_bear", "cubes"}, 4);
    Caregiver cg(*w);
    int n = 0;
    TimeObserver observer(0.1, [&](double) { ++n; });
    Rng rng(99);
    const BehaviourOutcome a = cg.Present("cubes", observer, rng);
    const BehaviourOutcome b = cg.Manipulate("cubes", observer, rng);
    described[run] = a.Describe() + "\n" + b.Describe();
    state[run] = w->SaveState() + cg.SaveState();
    ticks = n;
    duration = a.duration_s + b.duration_s;
  }
  EXPECT_EQ(described[0], described[1]);
  EXPECT_TRUE(state[0] == state[1]) << "two runs from the same seeds ended in different worlds";
  EXPECT_NEAR(ticks, duration / 0.1, 3);
}

TEST(CaregiverTest, UnbiasedManipulateHonoursTheRequestedChange) {
  auto w = TableWorld("cubes", "standing", 0.2);
  Caregiver cg(*w);
  TimeObserver none;
  Rng rng(2);
  ManipulateRequest flip;
  flip.change = "flip";
  const Pose p0 = TruePose(*w, "cubes");
  const BehaviourOutcome a = cg.Manipulate("cubes", none, rng, flip);
  EXPECT_TRUE(a.success) << a.Describe();
  EXPECT_EQ(a.change, "flip");
  EXPECT_GT(UpChange(p0.linear(), TruePose(*w, "cubes").linear()), 45 * M_PI / 180);
  ManipulateRequest turn;
  turn.change = "turn_and_move";
  const Pose p1 = TruePose(*w, "cubes");
  const BehaviourOutcome b = cg.Manipulate("cubes", none, rng, turn);
  EXPECT_TRUE(b.success) << b.Describe();
  EXPECT_EQ(b.change, "turn_and_move");
  EXPECT_LT(UpChange(p1.linear(), TruePose(*w, "cubes").linear()), 15 * M_PI / 180);
  EXPECT_GT((b.place - b.place_before).norm(), cg.config().min_move_m - 0.01);
  ManipulateRequest bad;
  bad.change = "juggle";
  EXPECT_THROW(cg.Manipulate("cubes", none, rng, bad), Error);
}

TEST(CaregiverTest, StatesTheNamesAndNothingElse) {
  auto w = ShelfWorld({"red_bear", "cubes"});
  Caregiver cg(*w);
  const auto labels = cg.StateObjectNames();
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].id, "red_bear");
  EXPECT_EQ(labels[0].name, "red bear");
  EXPECT_EQ(labels[1].id, "cubes");
}

TEST(CaregiverTest, ManipulatingAnObjectOffTheTableFailsAsAnOutcome) {
  auto w = ShelfWorld({"red_bear"});
  Caregiver cg(*w);
  TimeObserver none;
  Rng rng(1);
  const BehaviourOutcome o = cg.Manipulate("red_bear", none, rng);
  EXPECT_FALSE(o.success);
  EXPECT_NE(o.message.find("not on the table"), std::string::npos);
  EXPECT_THROW(cg.Present("blue_ball", none, rng), Error);
}

TEST(CaregiverTest, StateRoundTripsAndBadStateIsAnError) {
  auto w = ShelfWorld({"cubes"});
  Caregiver cg(*w);
  TimeObserver none;
  Rng rng(5);
  ASSERT_TRUE(cg.Present("cubes", none, rng).success);
  const std::string s = cg.SaveState();
  EXPECT_NE(s.find("cubes "), std::string::npos);
  Caregiver other(*w);
  other.RestoreState(s);
  EXPECT_EQ(other.SaveState(), s);
  EXPECT_THROW(other.RestoreState("cubes no_such_side\n"), Error);
  EXPECT_THROW(other.RestoreState("garbage\n"), Error);
}

TEST(CaregiverConfigTest, ReadsYamlAndRejectsUnknownKeys) {
  CaregiverConfig c;
  YamlReader r(LoadYamlString("teacher: biased\nflip_probability: 0.3\nshow_point: [0.4, 0.0, 0.3]\n", "cg.yaml"),
               "cg.yaml");
  c.Read(r);
  EXPECT_EQ(c.teacher, TeacherProfile::kBiased);
  EXPECT_DOUBLE_EQ(c.flip_probability, 0.3);
  EXPECT_DOUBLE_EQ(c.show_point.x(), 0.4);
  CaregiverConfig d;
  YamlReader bad(LoadYamlString("teachr: biased\n", "cg.yaml"), "cg.yaml");
  EXPECT_THROW(d.Read(bad), Error);
  CaregiverConfig e;
  YamlReader bad_profile(LoadYamlString("teacher: lazy\n", "cg.yaml"), "cg.yaml");
  EXPECT_THROW(e.Read(bad_profile), Error);
  CaregiverConfig f;
  f.flip_probability = 2;
  EXPECT_THROW(f.Validate(), Error);
}

}  // namespace
}  // namespace macsi::caregiver
