#include "macsi/middleware/cdr.h"

#include <gtest/gtest.h>

#include "macsi/common/random.h"
#include "macsi/middleware/messages.h"

namespace macsi::middleware {
namespace {

msg::Image SmallImage() {
  msg::Image im;
  im.header.stamp = {12, 345};
  im.header.frame_id = "camera";
  im.height = 2;
  im.width = 3;
  im.encoding = "bgr8";
  im.step = 9;
  for (int i = 0; i < 18; ++i) im.data.push_back(static_cast<uint8_t>(i));
  return im;
}

TEST(Cdr, HeaderAndAlignmentFollowPlainCdrLittleEndian) {
  msg::Header h;
  h.stamp = {1, 2};
  h.frame_id = "ab";
  const std::vector<uint8_t> b = EncodeCdr(h);
  const std::vector<uint8_t> expected = {0, 1, 0, 0,  1, 0, 0, 0,  2, 0, 0, 0,  3, 0, 0, 0, 'a', 'b', 0};
  EXPECT_EQ(b, expected);
  // a double after a 1-byte field is aligned to 8 from the end of the encapsulation header
  msg::EntityRecord e;
  e.id = 7;
  e.category = 1;
  e.label = "";
  const std::vector<uint8_t> r = EncodeCdr(e);
  // id (8) + category (1) + pad (3) + label length (4) + NUL (1) + pad (7) -> position.x at 24
  ASSERT_GE(r.size(), 4u + 24 + 8);
  EXPECT_EQ(r[4 + 8], 1);
  EXPECT_EQ(r[4 + 12], 1);  // label length 1 (the NUL)
}

template <typename T>
void RoundTrip(const T& m) {
  const std::vector<uint8_t> b = EncodeCdr(m);
  T back;
  std::string error;
  ASSERT_TRUE(DecodeCdr(b, &back, &error)) << error;
  EXPECT_TRUE(back == m);
}

TEST(Cdr, EveryMessageRoundTrips) {
  RoundTrip(SmallImage());
  msg::CameraInfo ci;
  ci.header.frame_id = "cam";
  ci.width = 640;
  ci.height = 480;
  ci.d = {0.1, 0.2, 0, 0, 0};
  ci.k = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  ci.roi.do_rectify = true;
  RoundTrip(ci);
  msg::JointState js;
  js.name = {"a", "bb"};
  js.position = {1, 2};
  js.velocity = {3, 4};
  RoundTrip(js);
  msg::PoseStamped ps;
  ps.pose.position = {1, 2, 3};
  ps.pose.orientation = {0, 0, 0.7071, 0.7071};
  RoundTrip(ps);
  msg::Hands hands;
  hands.left.finger_aperture = 0.5;
  hands.right.wrist_force = {1, 2, 3};
  RoundTrip(hands);
  msg::SceneEntities se;
  se.frame_index = 4;
  msg::SceneEntity ent;
  ent.id = 3;
  ent.label = "bear";
  ent.connected_to = {1};
  ent.view_ids = {5, 6};
  ent.mask = SmallImage();
  se.entities = {ent, ent};
  RoundTrip(se);
  msg::ActionRequest ar;
  ar.action = "push";
  ar.parameters = {0.1};
  RoundTrip(ar);
  msg::ActionOutcome ao;
  ao.success = true;
  ao.interrupted_by = "contact";
  ao.end_joints = js;
  RoundTrip(ao);
  RoundTrip(msg::CuriosityChoice{.step = 3, .task = "cubes", .strategy = "push", .actor = "robot"});
  RoundTrip(msg::Competence{.step = 3, .task = "cubes", .competence = -1});
  RoundTrip(msg::StepClock{.step = 9, .phase = "post", .sim_time = {3, 4}});
  msg::MemoryRequest mr;
  mr.client = "c";
  mr.op = msg::kMemorySetPeople;
  mr.people = {"caregiver", "x"};
  RoundTrip(mr);
  msg::MemoryReply rep;
  rep.ok = true;
  rep.entities = {msg::EntityRecord{.id = 1, .label = "x", .view_ids = {1, 2}}};
  rep.people_present = {"caregiver"};
  RoundTrip(rep);
}

TEST(Cdr, TruncatedMessagesAreRejectedAtEveryLength) {
  const std::vector<uint8_t> b = EncodeCdr(SmallImage());
  for (size_t n = 0; n < b.size(); ++n) {
    msg::Image im;
    std::string error;
    EXPECT_FALSE(DecodeCdr(b.data(), n, &im, &error)) << n;
    EXPECT_FALSE(error.empty());
  }
}

TEST(Cdr, HugeLengthsAreRejectedWithoutAllocating) {
  msg::MemoryReply rep;
  rep.entities.resize(1);
  std::vector<uint8_t> b = EncodeCdr(rep);
  // corrupt every 4-byte aligned word with 0xffffffff: must never crash nor allocate gigabytes
  for (size_t i = 4; i + 4 <= b.size(); i += 4) {
    std::vector<uint8_t> c = b;
    std::memset(&c[i], 0xff, 4);
    msg::MemoryReply out;
    std::string error;
    DecodeCdr(c, &out, &error);
  }
  // an image whose data length says 4 GB
  std::vector<uint8_t> im = EncodeCdr(SmallImage());
  const size_t data_len_at = im.size() - 18 - 4;
  std::memset(&im[data_len_at], 0xff, 4);
  msg::Image out;
  std::string error;
  EXPECT_FALSE(DecodeCdr(im, &out, &error));
  EXPECT_NE(error.find("image.data"), std::string::npos) << error;
}

TEST(Cdr, RandomCorruptionNeverCrashes) {
  Rng rng(42);
  msg::ActionOutcome ao;
  ao.end_joints.name = {"a", "b", "c"};
  ao.end_joints.position = {1, 2, 3};
  const std::vector<uint8_t> b = EncodeCdr(ao);
  int rejected = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<uint8_t> c = b;
    for (int j = 0; j < 3; ++j) c[4 + rng.UniformInt(static_cast<int>(c.size()) - 4)] = static_cast<uint8_t>(rng.NextU64());
    msg::ActionOutcome out;
    std::string error;
    if (!DecodeCdr(c, &out, &error)) ++rejected;
  }
  EXPECT_GT(rejected, 0);
}

TEST(Cdr, InconsistentImagesAreRejected) {
  msg::Image im = SmallImage();
  im.step = 5;  // < width * 3
  im.data.resize(10);
  msg::Image out;
  std::string error;
  EXPECT_FALSE(DecodeCdr(EncodeCdr(im), &out, &error));
  EXPECT_NE(error.find("step"), std::string::npos);
  im = SmallImage();
  im.height = 3;  // data holds 2 rows
  EXPECT_FALSE(DecodeCdr(EncodeCdr(im), &out, &error));
}

TEST(Cdr, ImageViewWritesTheSameBytesAsImage) {
  const msg::Image im = SmallImage();
  // rows in a buffer with padding between them
  std::vector<uint8_t> padded(2 * 16, 0xee);
  for (int y = 0; y < 2; ++y) std::memcpy(&padded[y * 16], &im.data[y * 9], 9);
  msg::ImageView v{&im.header, 2, 3, "bgr8", 9, padded.data(), 16};
  EXPECT_EQ(EncodeCdr(v), EncodeCdr(im));
}

TEST(Names, RosAndDdsConventions) {
  EXPECT_EQ(DdsTypeName("sensor_msgs/msg/Image"), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(RosTypeName("sensor_msgs::msg::dds_::Image_"), "sensor_msgs/msg/Image");
  EXPECT_EQ(RosTypeName("macsi_msgs::msg::dds_::FrameInfo_"), "macsi_msgs/msg/FrameInfo");
  EXPECT_EQ(msg::Seconds(msg::TimeFromSeconds(12.25)), 12.25);
}

}  // namespace
}  // namespace macsi::middleware
