// Two processes over Fast DDS on loopback: the RGB-D stream, malformed input, peer death.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "macsi/common/random.h"
#include "macsi/middleware/process.h"
#include "macsi/middleware/sensor_topics.h"
#include "macsi/middleware/stream_bench.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::PeerPath;
using testing::ReadText;
using testing::ScratchDir;
using testing::UseOwnDomain;

TEST(Transport, RgbdStream640x480At30HzLosesNothing) {
  UseOwnDomain();
  const auto dir = ScratchDir("stream");
  Participant p("receiver", {});
  ChildProcess sender({PeerPath(), "send", "--frames", "90", "--rate", "30"}, dir / "sender.log");
  const StreamReceiveResult r = ReceiveFrames(p, 90, 15);
  EXPECT_EQ(sender.Wait(20), 0) << ReadText(dir / "sender.log");
  EXPECT_EQ(r.received, 90);
  EXPECT_EQ(r.in_order, 90);
  EXPECT_EQ(r.corrupt, 0);
  EXPECT_EQ(r.dropped, 0);
  EXPECT_EQ(r.rejected, 0);
  std::printf("30 Hz stream: p50 %.2f ms, p99 %.2f ms over %lld frames\n", r.Percentile(0.5), r.Percentile(0.99),
              static_cast<long long>(r.received));
}

TEST(Transport, MalformedAndOversizedMessagesAreRejectedWithoutCrash) {
  UseOwnDomain();
  const auto dir = ScratchDir("malformed");
  // the receiver accepts parts up to 1.5 MB: a 640x480 depth image (1.2 MB) passes, 2 MB does not
  ChildProcess receiver({PeerPath(), "recv", "--frames", "3", "--idle", "15", "--max-bytes", "1500000"},
                        dir / "receiver.log");
  Participant p("attacker", {});
  const std::string image_type = DdsTypeName(msg::Image::kRosType);
  RawPublisher color(p, DdsTopicName(RgbdTopics{}.color), image_type);
  RawPublisher info(p, DdsTopicName(RgbdTopics{}.camera_info), DdsTypeName(msg::CameraInfo::kRosType));
  ASSERT_TRUE(color.WaitForSubscribers(1, 20));
  ASSERT_TRUE(info.WaitForSubscribers(1, 20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  Rng rng(7);
  std::vector<std::vector<uint8_t>> bad;
  bad.push_back({});                             // empty
  bad.push_back({0x00, 0x01, 0x00});             // shorter than the header
  bad.push_back({0x00, 0x00, 0x00, 0x00, 1, 2}); // big-endian encapsulation
  msg::Image im;
  im.width = 640;
  im.height = 480;
  im.encoding = "bgr8";
  im.step = 640 * 3;
  im.data.assign(640 * 480 * 3, 1);
  std::vector<uint8_t> valid = EncodeCdr(im);
  std::vector<uint8_t> truncated(valid.begin(), valid.begin() + 1000);
  bad.push_back(truncated);
  std::vector<uint8_t> huge_len = valid;
  std::memset(&huge_len[valid.size() - im.data.size() - 4], 0xff, 4);  // data length 4 GB
  bad.push_back(huge_len);
  msg::Image lying = im;
  lying.height = 100000;  // rows that are not there
  bad.push_back(EncodeCdr(lying));
  for (int k = 0; k < 20; ++k) {
    std::vector<uint8_t> noise(4 + rng.UniformInt(4000));
    for (auto& b : noise) b = static_cast<uint8_t>(rng.NextU64());
    noise[0] = 0, noise[1] = 1;
    bad.push_back(noise);
  }
  msg::Image big = im;
  big.height = 700;  // 1.34 MB ... make it 2 MB
  big.width = 1000;
  big.step = 3000;
  big.data.assign(3000 * 700, 2);
  bad.push_back(EncodeCdr(big));  // well-formed but oversized
  for (const auto& b : bad) {
    color.Publish(b);
    info.Publish(b);
  }
  ASSERT_TRUE(color.WaitForAcknowledgments(10));
  // the receiver is alive and still takes valid frames
  EXPECT_TRUE(receiver.running()) << ReadText(dir / "receiver.log");
  ChildProcess sender({PeerPath(), "send", "--frames", "3", "--rate", "10"}, dir / "sender.log");
  EXPECT_EQ(sender.Wait(30), 0);
  EXPECT_EQ(receiver.Wait(30), 0);
  const std::string log = ReadText(dir / "receiver.log");
  EXPECT_NE(log.find("received 3 "), std::string::npos) << log;
  EXPECT_NE(log.find("oversized"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected a"), std::string::npos) << log;
  // every bad message was rejected on both topics (the empty one may be dropped before us)
  const size_t at = log.find("rejected ", log.find("dropped"));
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_GE(std::stoi(log.substr(at + 9)), 2 * static_cast<int>(bad.size()) - 2) << log;
}

TEST(Transport, PeerDeathIsReportedWithinTwoSeconds) {
  UseOwnDomain();
  const auto dir = ScratchDir("liveliness");
  using Clock = std::chrono::steady_clock;
  std::mutex m;
  std::vector<std::pair<PeerEvent, Clock::time_point>> events;
  Participant watcher("watcher", {}, [&](const PeerEvent& e) {
    std::lock_guard lock(m);
    events.push_back({e, Clock::now()});
  });
  auto find = [&](const std::string& name, PeerEvent::Kind kind) -> std::optional<Clock::time_point> {
    std::lock_guard lock(m);
    for (const auto& [e, t] : events)
      if (e.name == name && e.kind == kind) return t;
    return std::nullopt;
  };
  ChildProcess victim({PeerPath(), "idle", "--name", "victim"}, dir / "victim.log");
  ChildProcess polite({PeerPath(), "idle", "--name", "polite"}, dir / "polite.log");
  ASSERT_TRUE(watcher.WaitForPeer("victim", 20));
  ASSERT_TRUE(watcher.WaitForPeer("polite", 20));
  // a killed process cannot say goodbye: its lease (1 s) expires
  const auto killed_at = Clock::now();
  victim.Signal(SIGKILL);
  victim.Wait(5);
  std::optional<Clock::time_point> died;
  while (!(died = find("victim", PeerEvent::Kind::kDied)) && Clock::now() - killed_at < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(died) << "the death of 'victim' was not reported";
  const double s = std::chrono::duration<double>(*died - killed_at).count();
  std::printf("death of a killed peer reported after %.2f s\n", s);
  EXPECT_LE(s, 2.0);
  // a clean stop says goodbye at once
  const auto stopped_at = Clock::now();
  EXPECT_EQ(polite.Stop(5), 0);
  std::optional<Clock::time_point> left;
  while (!(left = find("polite", PeerEvent::Kind::kLeft)) && Clock::now() - stopped_at < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(left);
  EXPECT_LE(std::chrono::duration<double>(*left - stopped_at).count(), 2.0);
  const auto alive = watcher.AlivePeers();
  EXPECT_EQ(std::count(alive.begin(), alive.end(), "victim"), 0);
}

TEST(Transport, ProprioceptionRoundTripsAsJointStateAndHands) {
  UseOwnDomain();
  Participant a("body", {});
  Participant b("perception", {});
  ProprioceptionPublisher pub(a);
  ProprioceptionSubscriber sub(b);
  ASSERT_TRUE(pub.WaitForSubscribers(1, 20));
  ASSERT_TRUE(sub.WaitForPublishers(1, 20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Proprioception p;
  p.time_s = 12.5;
  p.joint_names = {"torso_yaw", "r_shoulder_pitch"};
  p.q = {0.1, -0.2};
  p.qd = {0.01, 0.02};
  p.hands[1].pose.translation() = Vec3(0.3, -0.2, 0.1);
  p.hands[1].wrist_force = Vec3(0, 0, 4);
  p.hands[0].finger_aperture = 0.7;
  ASSERT_TRUE(pub.Publish(p));
  const auto got = sub.Next(10);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->time_s, 12.5);
  EXPECT_EQ(got->joint_names, p.joint_names);
  EXPECT_EQ(got->q, p.q);
  EXPECT_EQ(got->qd, p.qd);
  EXPECT_TRUE(got->hands[1].pose.isApprox(p.hands[1].pose));
  EXPECT_EQ(got->hands[1].wrist_force, p.hands[1].wrist_force);
  EXPECT_EQ(got->hands[0].finger_aperture, 0.7);
}

TEST(Transport, ShmZombiesAreCleanedAndLiveFilesKept) {
  const auto dir = ScratchDir("shm");
  auto touch = [&](const std::string& f) { std::ofstream(dir / f) << "x"; };
  for (const char* f : {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
                        "fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el", "fastrtps_port7413",
                        "fastrtps_port7413_el", "unrelated"})
    touch(f);
  // a live owner holds its lock
  const int fd = ::open((dir / "fastrtps_port7413_el").c_str(), O_RDWR);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  // flock locks are per open file description: the cleaner opens its own and sees the lock
  EXPECT_EQ(CleanZombieSharedMemory(dir.string()), 5);
  EXPECT_TRUE(std::filesystem::exists(dir / "fastrtps_port7413"));
  EXPECT_TRUE(std::filesystem::exists(dir / "unrelated"));
  EXPECT_FALSE(std::filesystem::exists(dir / "fastrtps_port7411"));
  EXPECT_FALSE(std::filesystem::exists(dir / "fastrtps_0123456789abcdef"));
  ::close(fd);
}

}  // namespace
}  // namespace macsi::middleware
