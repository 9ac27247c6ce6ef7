// rosbag2 bags: write/read, recording live topics, replay as RgbdFrames, and an independent
// reader (Foxglove's rosbag2 reader on Node.js) decoding what we wrote.
#include <cstdlib>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "macsi/middleware/bag.h"
#include "macsi/middleware/process.h"
#include "macsi/middleware/stream_bench.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::PeerPath;
using testing::ReadText;
using testing::ScratchDir;
using testing::UseOwnDomain;

constexpr int kFrames = 4;
constexpr int64_t kT0 = 1700000000000000000;  // ns since the epoch

RgbdFrame SmallFrame(int i) {
  RgbdFrame f = MakeTestFrame(i, 64, 48);
  f.time_s = 100.0 + 0.5 * i;
  f.camera.T_robot_camera.linear() = YawQuat(0.3).toRotationMatrix();
  return f;
}

uint64_t ByteSum(const cv::Mat& m) {
  uint64_t sum = 0;
  for (int y = 0; y < m.rows; ++y) {
    const auto* p = m.ptr<uint8_t>(y);
    for (size_t x = 0; x < m.cols * m.elemSize(); ++x) sum = (sum + p[x]) % 1000000007;
  }
  return sum;
}

// Writes frames as the RGB-D topics plus proprioception and some of our messages.
void WriteTestBag(const std::filesystem::path& dir, bool with_depth_and_info = true) {
  BagWriter w(dir);
  const RgbdTopics t;
  for (int i = 0; i < kFrames; ++i) {
    const RgbdFrame f = SmallFrame(i);
    const int64_t ts = kT0 + i * 1000000;
    msg::Header h;
    h.stamp = msg::TimeFromSeconds(f.time_s);
    h.frame_id = t.frame_id;
    w.WriteMessage(t.color, ts, ToImage(f.bgr, h));
    w.WriteMessage(t.camera_info, ts + 1, ToCameraInfo(f.camera.intrinsics, h));
    if (with_depth_and_info) {
      w.WriteMessage(t.depth, ts + 2, ToImage(f.depth, h));
      w.WriteMessage(t.frame_info, ts + 3, msg::FrameInfo{h, f.index, ToPose(f.camera.T_robot_camera)});
    }
    Proprioception p;
    p.time_s = f.time_s;
    p.joint_names = {"torso_yaw", "r_elbow"};
    p.q = {0.1 * i, -0.2};
    p.qd = {0, 0};
    p.hands[0].finger_aperture = 0.25 * i;
    w.WriteMessage("robot/joint_states", ts + 4, ToJointState(p, h));
    w.WriteMessage("robot/hands", ts + 5, ToHands(p, h));
    w.WriteMessage("camera/pose", ts + 6, msg::PoseStamped{h, ToPose(f.camera.T_robot_camera)});
  }
  msg::SceneEntities scene;
  scene.frame_index = 3;
  msg::SceneEntity e;
  e.id = 5;
  e.category = msg::kCategoryObject;
  e.label = "red_bear";
  e.centroid = {0.4, 0.1, 0.05};
  e.view_ids = {11, 12};
  scene.entities = {e};
  w.WriteMessage("perception/entities", kT0 + 10000000, scene);
  w.WriteMessage("curiosity/choice", kT0 + 10000001,
                 msg::CuriosityChoice{.step = 7, .task = "cubes", .strategy = "push", .actor = "robot"});
  w.Close();
}

TEST(Bag, WrittenBagsReadBackAsTheSameFrames) {
  const auto dir = ScratchDir("bag_roundtrip") / "session";
  WriteTestBag(dir);
  ASSERT_TRUE(std::filesystem::exists(dir / "metadata.yaml"));
  ASSERT_TRUE(std::filesystem::exists(dir / "session_0.db3"));
  BagReader reader(dir);
  const BagTopic* color = reader.FindTopic("/camera/color/image_raw");
  ASSERT_TRUE(color);
  EXPECT_EQ(color->type, "sensor_msgs/msg/Image");
  EXPECT_EQ(color->message_count, kFrames);
  EXPECT_EQ(reader.topics().size(), 9u);

  BagRgbdSource source(dir);
  EXPECT_EQ(source.Describe(), "bag:" + dir.string());
  for (int i = 0; i < kFrames; ++i) {
    const auto f = source.Next();
    ASSERT_TRUE(f) << i;
    const RgbdFrame want = SmallFrame(i);
    EXPECT_TRUE(FrameMatchesIndex(*f, i));
    EXPECT_EQ(cv::norm(f->bgr, want.bgr, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(f->depth, want.depth, cv::NORM_INF), 0);
    EXPECT_EQ(f->camera.intrinsics, want.camera.intrinsics);
    EXPECT_TRUE(f->camera.T_robot_camera.isApprox(want.camera.T_robot_camera, 1e-12));
    EXPECT_DOUBLE_EQ(f->time_s, want.time_s);
  }
  EXPECT_FALSE(source.Next());
  EXPECT_EQ(source.skipped(), 0);
}

TEST(Bag, BagsWithoutDepthOrFrameInfoStillReplay) {
  const auto dir = ScratchDir("bag_minimal") / "minimal";
  WriteTestBag(dir, false);
  BagRgbdSource source(dir);
  int n = 0;
  while (const auto f = source.Next()) {
    EXPECT_EQ(f->index, n);
    EXPECT_FALSE(f->has_depth());
    ++n;
  }
  EXPECT_EQ(n, kFrames);
}

TEST(Bag, MissingOrForeignBagsAreOneError) {
  const auto dir = ScratchDir("bag_bad");
  EXPECT_THROW(BagReader(dir / "nope"), Error);
  std::ofstream(dir / "x.db3") << "not sqlite";
  EXPECT_THROW(BagReader(dir / "x.db3"), Error);
  const auto other = dir / "other";
  {
    BagWriter w(other);
    w.WriteMessage("chatter", kT0, msg::StepClock{});
  }
  try {
    BagRgbdSource s(other);
    FAIL() << "no colour topic accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/camera/color/image_raw"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BagWriter w(other), Error);  // never overwrites a bag
}

TEST(Bag, RecordsLiveTopicsFromAnotherProcess) {
  UseOwnDomain();
  const auto dir = ScratchDir("bag_record");
  Participant p("recorder", {});
  BagWriter writer(dir / "recorded");
  const RgbdTopics t;
  BagRecorder recorder(p, writer, {t.color, t.depth, t.camera_info, t.frame_info});
  ChildProcess sender({PeerPath(), "send", "--frames", "20", "--rate", "20"}, dir / "sender.log");
  for (int k = 0; k < 400 && recorder.Poll() > 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_EQ(recorder.Poll(), 0) << "topics not discovered";
  EXPECT_EQ(sender.Wait(30), 0) << ReadText(dir / "sender.log");
  EXPECT_EQ(recorder.recorded(), 80);
  writer.Close();
  BagRgbdSource source(dir / "recorded");
  int n = 0;
  while (const auto f = source.Next()) {
    EXPECT_TRUE(FrameMatchesIndex(*f, n)) << n;
    ++n;
  }
  EXPECT_EQ(n, 20);
}

// Runs a command, returning its exit status and stdout.
int Shell(const std::string& cmd, std::string* out) {
  FILE* f = ::popen(cmd.c_str(), "r");
  if (!f) return -1;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->append(buf, n);
  const int st = ::pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(Bag, IndependentReaderDecodesOurBags) {
  std::string ignored;
  if (Shell("command -v node >/dev/null && command -v npm >/dev/null", &ignored) != 0)
    GTEST_SKIP() << "Node.js/npm not installed: the independent bag reader check is skipped";
  const char* src_env = std::getenv("MACSI_SOURCE_DIR");
  const std::filesystem::path src = std::filesystem::path(src_env ? src_env : MACSI_SOURCE_DIR_DEFAULT) / "macsi" /
                                    "middleware";
  // the reader's pinned packages, installed once into the build tree
  const std::filesystem::path project = std::filesystem::path(MACSI_MW_BINARY_DIR) / "bag_reader";
  std::filesystem::create_directories(project);
  for (const char* f : {"package.json", "package-lock.json", "read_bag.js"})
    std::filesystem::copy_file(src / "test" / "bag_reader" / f, project / f,
                               std::filesystem::copy_options::overwrite_existing);
  std::string npm_out;
  if (!std::filesystem::exists(project / "node_modules" / "@foxglove" / "rosbag2-web") &&
      Shell("cd '" + project.string() + "' && npm ci --no-audit --no-fund 2>&1", &npm_out) != 0)
    GTEST_SKIP() << "npm ci failed (no registry?), independent reader not available:\n" << npm_out;

  const auto bag = ScratchDir("bag_foxglove") / "session";
  WriteTestBag(bag);
  std::string out;
  ASSERT_EQ(Shell("cd '" + project.string() + "' && node read_bag.js '" + bag.string() + "' '" +
                    (src / "idl").string() + "'",
                &out),
            0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  const auto& topics = j["topics"];
  EXPECT_EQ(topics.size(), 9u);
  for (const auto& [name, t] : topics.items()) {
    EXPECT_EQ(t["serialization_format"], "cdr") << name;
    EXPECT_TRUE(t["in_metadata"].get<bool>()) << name;
    EXPECT_EQ(t["reliability"][0], 1) << name;  // reliable, as offered
  }
  EXPECT_EQ(topics["/camera/color/image_raw"]["type"], "sensor_msgs/msg/Image");
  EXPECT_EQ(topics["/camera/color/image_raw"]["count"], kFrames);
  EXPECT_EQ(topics["/perception/entities"]["type"], "macsi_msgs/msg/SceneEntities");
  EXPECT_EQ(j["time_range_ns"][0].get<double>(), static_cast<double>(kT0));

  const auto& m = j["messages"];
  ASSERT_EQ(m["/camera/color/image_raw"].size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const RgbdFrame f = SmallFrame(i);
    const auto& color = m["/camera/color/image_raw"][i];
    EXPECT_EQ(color["width"], 64);
    EXPECT_EQ(color["height"], 48);
    EXPECT_EQ(color["encoding"], "bgr8");
    EXPECT_EQ(color["step"], 64 * 3);
    EXPECT_EQ(color["header"]["frame_id"], "camera_color_optical_frame");
    EXPECT_EQ(color["header"]["stamp"]["sec"], static_cast<int>(f.time_s));
    EXPECT_EQ(color["data"]["bytes"], 64 * 48 * 3);
    EXPECT_EQ(color["data"]["sum"].get<uint64_t>(), ByteSum(f.bgr));
    const auto& depth = m["/camera/depth/image_raw"][i];
    EXPECT_EQ(depth["encoding"], "32FC1");
    EXPECT_EQ(depth["data"]["sum"].get<uint64_t>(), ByteSum(f.depth));
    const auto& info = m["/camera/color/camera_info"][i];
    EXPECT_EQ(info["k"][0].get<double>(), 525.0);
    EXPECT_EQ(info["k"][2].get<double>(), 31.5);
    EXPECT_EQ(info["p"].size(), 12u);
    EXPECT_EQ(info["distortion_model"], "plumb_bob");
    const auto& joints = m["/robot/joint_states"][i];
    EXPECT_EQ(joints["name"][1], "r_elbow");
    EXPECT_DOUBLE_EQ(joints["position"][0].get<double>(), 0.1 * i);
    const auto& pose = m["/camera/pose"][i];
    EXPECT_DOUBLE_EQ(pose["pose"]["position"]["z"].get<double>(), 0.8);
    EXPECT_NEAR(pose["pose"]["orientation"]["z"].get<double>(), std::sin(0.15), 1e-12);
    // our own messages, decoded from the IDL files
    const auto& fi = m["/camera/frame_info"][i];
    EXPECT_EQ(fi["index"], i);
    EXPECT_DOUBLE_EQ(fi["camera_pose"]["position"]["x"].get<double>(), 0.1);
    const auto& hands = m["/robot/hands"][i];
    EXPECT_DOUBLE_EQ(hands["left"]["finger_aperture"].get<double>(), 0.25 * i);
    EXPECT_DOUBLE_EQ(hands["right"]["pose"]["orientation"]["w"].get<double>(), 1.0);
  }
  const auto& scene = m["/perception/entities"][0];
  EXPECT_EQ(scene["frame_index"], 3);
  EXPECT_EQ(scene["entities"][0]["label"], "red_bear");
  EXPECT_EQ(scene["entities"][0]["view_ids"][1], 12);
  EXPECT_DOUBLE_EQ(scene["entities"][0]["centroid"]["x"].get<double>(), 0.4);
  EXPECT_EQ(scene["entities"][0]["mask"]["data"]["bytes"], 0);
  const auto& choice = m["/curiosity/choice"][0];
  EXPECT_EQ(choice["step"], 7);
  EXPECT_EQ(choice["task"], "cubes");
  EXPECT_EQ(choice["strategy"], "push");
  EXPECT_EQ(choice["exploration"], false);
}

}  // namespace
}  // namespace macsi::middleware
