// The action executor on the simulated humanoid: the paper's actions, reflexes and chains as
// data. Ground truth is read only to check the results.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/action/executor.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/sim/ground_truth.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/world.h"

namespace macsi::action {
namespace {

using sim::internal::MujocoAccess;

const sim::ObjectCatalogue& Toys() {
  static const sim::ObjectCatalogue* cat = new sim::ObjectCatalogue(sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir()));
  return *cat;
}

sim::SceneSpec OneObject(const std::string& id, double x, double y, double yaw = 0, uint64_t seed = 1) {
  sim::SceneSpec s;
  s.seed = seed;
  s.camera.noise = false;
  sim::ObjectPlacement p;
  p.id = id;
  p.position = Vec2(x, y);
  p.yaw_rad = yaw;
  s.objects = {p};
  return s;
}

// A world with the robot's body and executor, and a watch on how deep any robot geom gets into
// the table (MuJoCo contact distance, negative = penetration).
struct Rig {
  std::unique_ptr<sim::World> world;
  std::unique_ptr<body::MujocoBody> body;
  std::unique_ptr<ActionExecutor> executor;
  double deepest_table_contact_m = 0;

  explicit Rig(const sim::SceneSpec& scene, ChainLibrary chains = ChainLibrary::Builtin(), ExecutorConfig config = {}) {
    world = sim::World::Create(scene, Toys());
    body = std::make_unique<body::MujocoBody>(*world);
    executor = std::make_unique<ActionExecutor>(*body, config, std::move(chains));
    const mjModel* m = MujocoAccess::model(*world);
    const int table = mj_name2id(m, mjOBJ_GEOM, "table");
    MujocoAccess::AddPreStepHook(*world, [this, table](const mjModel* m, mjData* d) {
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        if (con.geom1 != table && con.geom2 != table) continue;
        const int other = con.geom1 == table ? con.geom2 : con.geom1;
        if (MujocoAccess::ObjectOfBody(*world, m->geom_bodyid[other]) >= 0) continue;  // an object on the table
        deepest_table_contact_m = std::min(deepest_table_contact_m, static_cast<double>(con.dist));
      }
    });
  }
  Vec3 ObjectPosition(const std::string& id) const {
    return sim::ground_truth::ObjectStateOf(*world, id).pose.translation();
  }
  // A perceived target: the centroid of the object's visible surface in the overhead camera.
  Vec3 Target(const std::string& id) {
    const RgbdFrame frame = world->Render(sim::kOverheadCamera, false);
    const cv::Mat seg = sim::ground_truth::Segmentation(*world, sim::kOverheadCamera);
    const auto c = sim::ground_truth::VisibleSurfaceCentroid(frame, seg, sim::ground_truth::ObjectIndex(*world, id));
    return c ? *c : ObjectPosition(id);
  }
};

ActionRequest Request(const std::string& type, const Vec3& target) {
  ActionRequest r;
  r.type = type;
  r.target = target;
  r.label = "green box";
  return r;
}

TEST(ExecutorTest, PushLeftMovesTheGreenBoxAlongPlusY) {
  Rig rig(OneObject("green_box", 0.34, -0.08));
  const Vec3 before = rig.ObjectPosition("green_box");
  const ActionOutcome o = rig.executor->Execute(Request("push_left", rig.Target("green_box")));
  rig.world->StepFor(1.0);
  const Vec3 d = rig.ObjectPosition("green_box") - before;
  EXPECT_TRUE(o.success) << o.message;
  EXPECT_EQ(o.reflex, Reflex::kNone);
  EXPECT_EQ(o.arm, Arm::kRight);
  EXPECT_TRUE(o.push.contact);
  // the stroke: a fixed travel after first contact at a fixed speed
  EXPECT_NEAR(o.push.travel_after_contact_m, 0.08, 0.01);
  EXPECT_DOUBLE_EQ(o.push.speed_m_s, 0.25);
  EXPECT_GE(d.y(), 0.05) << d.transpose();
  EXPECT_LT(d.y(), 0.15) << "a box must not fly: " << d.transpose();
  EXPECT_GT(d.y(), 3 * std::hypot(d.x(), d.z())) << d.transpose();
  EXPECT_LT(std::fabs(d.z()), 0.01);
  EXPECT_GT(rig.deepest_table_contact_m, -0.005);
  ASSERT_FALSE(o.speech.empty());
  EXPECT_EQ(o.speech[0], "Now I push the green box");
  // the robot's senses at start and end: the hand came back to rest
  EXPECT_LT((o.end.hand(Arm::kRight).pose.translation() - o.start.hand(Arm::kRight).pose.translation()).norm(), 0.02);
}

TEST(ExecutorTest, PushRightMovesTheBoxAlongMinusY) {
  Rig rig(OneObject("green_box", 0.36, 0.08));
  const Vec3 before = rig.ObjectPosition("green_box");
  const ActionOutcome o = rig.executor->Execute(Request("push_right", rig.Target("green_box")));
  rig.world->StepFor(1.0);
  const Vec3 d = rig.ObjectPosition("green_box") - before;
  EXPECT_TRUE(o.success) << o.message;
  EXPECT_EQ(o.arm, Arm::kLeft);
  EXPECT_LE(d.y(), -0.05) << d.transpose();
}

TEST(ExecutorTest, PushIntoTheTableFiresTheContactReflexInstead) {
  // a push commanded 2 cm below the table top: the hand stops on the table
  Rig rig(OneObject("green_box", 0.34, -0.05));
  ActionRequest r = Request("push_left", rig.Target("green_box"));
  r.params["push_height"] = -0.02;
  const auto t0 = std::chrono::steady_clock::now();
  const ActionOutcome o = rig.executor->Execute(r);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.reflex, Reflex::kContact) << o.message;
  EXPECT_GT(o.reflex_time_s, 0.3);
  EXPECT_NE(o.reflex_step.find("reach"), std::string::npos);
  EXPECT_GT(rig.deepest_table_contact_m, -0.005) << "the hand went into the table";
  EXPECT_LT(rig.deepest_table_contact_m, 0.0) << "the hand never touched the table: the test tests nothing";
  // and the reflex backed off: the hand ends at rest, up
  EXPECT_GT(o.end.hand(o.arm).pose.translation().z(), 0.15);
}

TEST(ExecutorTest, TakeAndLiftRaiseTheGreenBox) {
  Rig rig(OneObject("green_box", 0.34, -0.06));
  const Vec3 before = rig.ObjectPosition("green_box");
  const ActionOutcome take = rig.executor->Execute(Request("take", rig.Target("green_box")));
  EXPECT_TRUE(take.success) << take.message;
  EXPECT_TRUE(take.grasp.holding);
  EXPECT_TRUE(take.holding_at_end);
  EXPECT_TRUE(rig.executor->holding(take.arm));
  // the grasp was judged by touch and aperture: the box is 9 cm wide between the pads
  EXPECT_GT(take.grasp.touch_left_n, 1.0);
  EXPECT_GT(take.grasp.touch_right_n, 1.0);
  EXPECT_NEAR(take.grasp.aperture, (0.045 - 0.004) / 0.06, 0.08);
  const ActionOutcome lift = rig.executor->Execute(Request("lift", Vec3::Zero()));
  EXPECT_TRUE(lift.success) << lift.message;
  EXPECT_EQ(lift.arm, take.arm) << "lift continues with the holding hand";
  const Vec3 after = rig.ObjectPosition("green_box");
  EXPECT_GE(after.z() - before.z(), 0.10) << after.transpose();
  // the held box weighs on the wrist (0.2 kg)
  EXPECT_LT(lift.end.hand(lift.arm).wrist_force.z(), -1.0);
}

TEST(ExecutorTest, ReleasingOverTheTableDropsTheObject) {
  Rig rig(OneObject("green_box", 0.34, -0.06));
  ASSERT_TRUE(rig.executor->Execute(Request("take", rig.Target("green_box"))).success);
  ASSERT_TRUE(rig.executor->Execute(Request("lift", Vec3::Zero())).success);
  const ActionOutcome rel = rig.executor->Execute(Request("release", Vec3::Zero()));
  EXPECT_TRUE(rel.success);
  EXPECT_FALSE(rel.holding_at_end);
  rig.world->StepFor(1.0);
  EXPECT_LT(rig.ObjectPosition("green_box").z(), 0.05);
}

TEST(ExecutorTest, ThrowLeavesTheObjectOnTheTable) {
  // 50 seeded trials over the catalogue's toys at varied places and yaws
  const std::vector<std::string>& ids = Toys().ids();
  int on_table = 0, thrown = 0;
  const int n = 50;
  for (int seed = 0; seed < n; ++seed) {
    Rng rng = Rng::Stream(seed, "throw_test");
    const std::string id = ids[rng.UniformInt(static_cast<int>(ids.size()))];
    Rig rig(OneObject(id, rng.Uniform(0.30, 0.42), rng.Uniform(-0.2, 0.2), rng.Uniform(-0.6, 0.6), seed));
    ActionRequest r = Request("throw", rig.Target(id));
    r.params["yaw"] = YawOf(sim::ground_truth::ObjectStateOf(*rig.world, id).pose.linear());
    const ActionOutcome o = rig.executor->Execute(r);
    rig.world->StepFor(2.0);
    const Vec3 p = rig.ObjectPosition(id);
    const sim::TableGeometry t;
    const bool on = p.x() > t.x_min && p.x() < t.x_max && std::fabs(p.y()) < t.y_max && p.z() > -0.02 && p.z() < 0.2;
    on_table += on;
    thrown += o.success && o.grasp.holding;
    EXPECT_GT(rig.deepest_table_contact_m, -0.005) << id << " seed " << seed;
  }
  EXPECT_GE(on_table, 45) << "objects on the table after a throw: " << on_table << "/" << n;
  EXPECT_GE(thrown, 35) << "throws completed (grasp held, released): " << thrown << "/" << n;
}

// The side an object rests on, as the direction of the table's normal in the object's frame.
Vec3 UpInObject(const sim::World& world, const std::string& id) {
  return sim::ground_truth::ObjectStateOf(world, id).pose.linear().transpose() * Vec3::UnitZ();
}

TEST(ExecutorTest, ThrowWithAReleaseTiltLandsTheObjectOnAnotherSide) {
  // the same throws of the cubes and the box with the hand turned before letting go and
  // without: the tilt turns the held object, which then rests on another side (the car, its
  // weight low between its wheels, rights itself, so it is not among them)
  const int n = 10;
  int changed[2] = {0, 0}, thrown[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (int seed = 0; seed < n; ++seed) {
      Rng rng = Rng::Stream(seed, "tilt_test");
      const std::string id = seed % 2 == 0 ? "cubes" : "green_box";
      Rig rig(OneObject(id, rng.Uniform(0.30, 0.40), rng.Uniform(-0.15, 0.15), rng.Uniform(-0.6, 0.6), seed));
      rig.world->StepFor(0.5);
      const Vec3 up_before = UpInObject(*rig.world, id);
      ActionRequest r = Request("throw", rig.Target(id));
      r.params["release_tilt"] = k == 0 ? 0.0 : 1.3;
      const ActionOutcome o = rig.executor->Execute(r);
      rig.world->StepFor(2.0);
      if (!(o.success && o.grasp.holding)) continue;
      ++thrown[k];
      const double turned = std::acos(std::clamp(up_before.dot(UpInObject(*rig.world, id)), -1.0, 1.0));
      changed[k] += turned > 0.8;
    }
  }
  EXPECT_GE(thrown[0], n / 2);
  EXPECT_GE(thrown[1], n / 2);
  EXPECT_LE(changed[0], thrown[0] / 4) << "throws without a tilt that changed the side";
  EXPECT_GE(changed[1], 3 * thrown[1] / 4) << "throws with a tilt that changed the side";
}

TEST(ExecutorTest, APushHighOnTheStandingCubesTipsThemOverAndALowOneSlidesThem) {
  // the patchwork of cubes standing on its long edge (0.10 m tall at its top cube): pushed at
  // the default 0.045 m it slides on that edge; pushed at its full height, from either side, it
  // falls onto a flat face
  struct Case {
    const char* type;
    double y, height;
    bool tips;
  };
  for (const Case& c : {Case{"push_left", -0.08, 0.045, false}, Case{"push_left", -0.08, 0.10, true},
                        Case{"push_right", 0.08, 0.10, true}}) {
    Rig rig(OneObject("cubes", 0.41, c.y, M_PI));
    rig.world->StepFor(0.5);
    const Vec3 up_before = UpInObject(*rig.world, "cubes");
    ActionRequest r = Request(c.type, rig.Target("cubes"));
    r.params["push_height"] = c.height;
    const ActionOutcome o = rig.executor->Execute(r);
    rig.world->StepFor(2.0);
    EXPECT_TRUE(o.push.contact) << c.type << " at " << c.height;
    const double turned = std::acos(std::clamp(up_before.dot(UpInObject(*rig.world, "cubes")), -1.0, 1.0));
    if (c.tips) {
      EXPECT_NEAR(turned, M_PI / 2, 0.3) << c.type << " at " << c.height << " m should tip the cubes onto a face";
    } else {
      EXPECT_LT(turned, 0.3) << c.type << " at " << c.height << " m should slide the cubes on their edge";
    }
  }
}

TEST(ExecutorTest, APushSlidesTheSittingBearWithoutSpinningIt) {
  // the plush grips the hard backs of the fingers (its contacts take its own friction): pushed
  // at eight headings it goes along with the hand and turns little. As a hard toy of its shape
  // it slid along the hand and spun about the contact point: here it then moved 0.049 m along
  // +y and turned 12.8 degrees in the mean, up to 27.3. Facing the hand, its legs jam under it
  // and the contact reflex may end the stroke early, as it does for a hard toy.
  double sum_dy = 0, sum_turn = 0, max_turn = 0;
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    const double yaw = -M_PI + k * 2 * M_PI / n;
    Rig rig(OneObject("red_bear", 0.38, -0.09, yaw, k + 1));
    rig.world->StepFor(0.5);
    const Vec3 before = rig.ObjectPosition("red_bear");
    const double yaw_before = YawOf(sim::ground_truth::ObjectStateOf(*rig.world, "red_bear").pose.linear());
    const ActionOutcome o = rig.executor->Execute(Request("push_left", rig.Target("red_bear")));
    rig.world->StepFor(1.0);
    ASSERT_TRUE(o.push.contact) << "heading " << yaw;
    const Vec3 d = rig.ObjectPosition("red_bear") - before;
    EXPECT_GE(d.y(), 0.015) << "heading " << yaw << ": " << d.transpose();
    EXPECT_GT(UpInObject(*rig.world, "red_bear").z(), 0.9) << "heading " << yaw << ": the bear fell over";
    const double turn_deg =
        std::fabs(std::remainder(YawOf(sim::ground_truth::ObjectStateOf(*rig.world, "red_bear").pose.linear()) - yaw_before,
                                 2 * M_PI)) * 180 / M_PI;
    sum_dy += d.y();
    sum_turn += turn_deg;
    max_turn = std::max(max_turn, turn_deg);
  }
  EXPECT_GE(sum_dy / n, 0.06) << "mean displacement along +y, m";
  EXPECT_LT(sum_turn / n, 10.0) << "mean turn, degrees";
  EXPECT_LT(max_turn, 20.0) << "largest turn, degrees";
}

TEST(ExecutorTest, UnreachableTargetSaysSoInBoundedTime) {
  Rig rig(OneObject("green_box", 0.34, -0.06));
  for (const Vec3& far : {Vec3(0.9, -0.1, 0.05), Vec3(0.3, -0.7, 0.1), Vec3(0.3, 0.0, 0.9)}) {
    const auto t0 = std::chrono::steady_clock::now();
    ActionOutcome o;
    EXPECT_NO_THROW(o = rig.executor->Execute(Request("reach", far)));
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
    EXPECT_FALSE(o.success);
    EXPECT_EQ(o.reflex, Reflex::kOutOfReach) << far.transpose();
    EXPECT_NE(o.message.find("out of reach"), std::string::npos) << o.message;
    EXPECT_LT(o.duration_s, 3.0);
  }
  // a take of an unreachable object too
  const ActionOutcome o = rig.executor->Execute(Request("take", Vec3(0.75, 0.1, 0.05)));
  EXPECT_EQ(o.reflex, Reflex::kOutOfReach);
  EXPECT_FALSE(o.grasp.attempted);
}

TEST(ExecutorTest, ANewChainDefinedAsDataRuns) {
  // tap: lower the closed hand onto the object until it feels it, then back up; no new code
  ChainLibrary chains = ChainLibrary::Builtin();
  chains.Merge(ChainLibrary::FromYaml(R"yaml(
chains:
  - name: tap
    doc: touch the object from above and come back up
    params: {above: 0.12}
    let:
      - over: "vec(target.x, target.y, target.z + above)"
    steps:
      - {do: speak, text: "I touch the {label}"}
      - {do: open, aperture: 0}
      - {do: reach, at: over, path: joint}
      - {do: reach, at: "vec(target.x, target.y, 0.02)", until: contact, speed: 0.1}
      - {do: reach, at: over, orientation: keep}
      - {chain: withdraw, with: {clearance: 0.05}}
)yaml",
                                      "tap.yaml"));
  Rig rig(OneObject("green_box", 0.34, -0.06), chains);
  const Vec3 before = rig.ObjectPosition("green_box");
  double lowest_hand_z = 1;
  TimeObserver watch(0.01, [&](double) {
    lowest_hand_z = std::min(lowest_hand_z, rig.body->Sense().hand(Arm::kRight).pose.translation().z());
  });
  const ActionOutcome o = rig.executor->Execute(Request("tap", rig.Target("green_box")), watch);
  EXPECT_TRUE(o.success) << o.message;
  ASSERT_GE(o.steps.size(), 6u);
  EXPECT_EQ(o.speech.at(0), "I touch the green box");
  EXPECT_EQ(o.steps[3].name, "tap[3]/reach");
  // the hand stopped on the box's top (7 cm high), well above the commanded 2 cm
  EXPECT_GT(lowest_hand_z, 0.08);
  EXPECT_LT(lowest_hand_z, 0.16);
  EXPECT_LT((rig.ObjectPosition("green_box") - before).norm(), 0.02);
  EXPECT_THROW(rig.executor->Execute([] {
    ActionRequest r = Request("tap", Vec3(0.3, 0, 0.05));
    r.params["bogus"] = 1;
    return r;
  }()),
               Error);
}

TEST(ExecutorTest, BallGraspFailsWhenTheTargetIsOff) {
  // centred: held; 3.5 cm off along the pads' closing axis: the first pad to touch pushes the
  // ball away and the fingers close on nothing
  {
    Rig rig(OneObject("blue_ball", 0.35, -0.1));
    const ActionOutcome o = rig.executor->Execute(Request("take", rig.Target("blue_ball")));
    EXPECT_TRUE(o.grasp.holding) << o.message;
  }
  {
    Rig rig(OneObject("blue_ball", 0.35, -0.1));
    const ActionOutcome o = rig.executor->Execute(Request("take", rig.Target("blue_ball") + Vec3(0, 0.035, 0)));
    EXPECT_TRUE(o.grasp.attempted);
    EXPECT_FALSE(o.grasp.holding);
    EXPECT_EQ(o.reflex, Reflex::kGraspFailed) << o.message;
    EXPECT_FALSE(o.holding_at_end);
  }
}

TEST(ExecutorTest, LosingTheObjectDuringTheLiftFiresItsReflex) {
  Rig rig(OneObject("green_box", 0.34, -0.06));
  ASSERT_TRUE(rig.executor->Execute(Request("take", rig.Target("green_box"))).success);
  // once the lift has begun everything turns slippery (MuJoCo takes the larger friction of
  // the two geoms in contact, so pads and box both): the box slides out of the pads under its
  // own weight, a change of force at the wrist far below the contact reflex's threshold
  mjModel* m = MujocoAccess::model(*rig.world);
  const double t_slip = rig.world->time() + 0.6;
  MujocoAccess::AddPreStepHook(*rig.world, [&](const mjModel*, mjData*) {
    if (rig.world->time() < t_slip) return;
    for (int g = 0; g < m->ngeom; ++g) m->geom_friction[3 * g] = 0.001;
  });
  const ActionOutcome o = rig.executor->Execute(Request("lift", Vec3::Zero()));
  EXPECT_EQ(o.reflex, Reflex::kObjectLost) << o.message;
  EXPECT_FALSE(o.holding_at_end);
  EXPECT_GT(o.reflex_time_s, 0.5);
}

TEST(ExecutorTest, SpeechIsLoggedAndSynthesisedWhenEnabled) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "macsi_speech_test";
  std::filesystem::remove_all(dir);
  ExecutorConfig config;
  config.speech.audio_dir = dir;
  Rig rig(OneObject("green_box", 0.34, -0.06), ChainLibrary::Builtin(), config);
  ActionRequest r = Request("speak", Vec3::Zero());
  r.text = "Show me the bear";
  const ActionOutcome o = rig.executor->Execute(r);
  EXPECT_TRUE(o.success);
  ASSERT_EQ(o.speech.size(), 1u);
  EXPECT_EQ(o.speech[0], "Show me the bear");
  ASSERT_EQ(rig.executor->speaker().transcript().size(), 1u);
  const Utterance& u = rig.executor->speaker().transcript()[0];
  if (u.wav_path.empty()) GTEST_SKIP() << "espeak-ng is not installed";
  EXPECT_TRUE(std::filesystem::exists(u.wav_path));
  EXPECT_GT(std::filesystem::file_size(u.wav_path), 1000u);
}

TEST(ExecutorTest, MalformedRequestsThrowBeforeAnythingMoves) {
  Rig rig(OneObject("green_box", 0.34, -0.06));
  const double t0 = rig.body->time();
  EXPECT_THROW(rig.executor->Execute(Request("juggle", Vec3(0.3, 0, 0.05))), Error);
  ActionRequest r = Request("push_left", Vec3(0.3, 0, 0.05));
  r.params["strok"] = 0.1;
  EXPECT_THROW(rig.executor->Execute(r), Error);
  EXPECT_THROW(rig.executor->Execute(Request("put_on", Vec3(0.3, 0, 0.05))), Error) << "put_on needs `place`";
  EXPECT_DOUBLE_EQ(rig.body->time(), t0);
}

TEST(ExecutorTest, GiveRotateAndPutOnComplete) {
  for (const char* type : {"give", "rotate", "put_on"}) {
    Rig rig(OneObject("green_box", 0.34, -0.08));
    ActionRequest r = Request(type, rig.Target("green_box"));
    r.points["place"] = Vec3(0.42, -0.18, 0.0);
    const Vec3 before = rig.ObjectPosition("green_box");
    const ActionOutcome o = rig.executor->Execute(r);
    rig.world->StepFor(1.0);
    EXPECT_TRUE(o.success) << type << ": " << o.message;
    EXPECT_FALSE(o.holding_at_end) << type;
    const Vec3 after = rig.ObjectPosition("green_box");
    if (std::string(type) == "put_on") {
      EXPECT_LT((after.head<2>() - Vec2(0.42, -0.18)).norm(), 0.04) << after.transpose();
    }
    if (std::string(type) == "give") {
      EXPECT_GT(after.x() - before.x(), 0.05) << after.transpose();
    }
  }
}

}  // namespace
}  // namespace macsi::action
