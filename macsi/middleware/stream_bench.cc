#include "macsi/middleware/stream_bench.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "macsi/middleware/sensor_topics.h"

namespace macsi::middleware {

namespace {
constexpr int kPatterns = 16;  // frames differ by index modulo this
}  // namespace

double MonotonicSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

RgbdFrame MakeTestFrame(int64_t index, int width, int height) {
  const int64_t key = index % kPatterns;
  RgbdFrame f;
  f.bgr.create(height, width, CV_8UC3);
  f.depth.create(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y) {
    auto* c = f.bgr.ptr<uint8_t>(y);
    auto* d = f.depth.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      c[3 * x] = static_cast<uint8_t>(key + x);
      c[3 * x + 1] = static_cast<uint8_t>(key + y);
      c[3 * x + 2] = static_cast<uint8_t>(key * 7);
      d[x] = 0.5f + 0.01f * static_cast<float>(key) + 1e-6f * static_cast<float>(x + y);
    }
  }
  f.index = index;
  f.camera.intrinsics = {525, 525, (width - 1) / 2.0, (height - 1) / 2.0, width, height};
  f.camera.T_robot_camera = Pose::Identity();
  f.camera.T_robot_camera.translation() = Vec3(0.1, 0, 0.8);
  return f;
}

bool FrameMatchesIndex(const RgbdFrame& f, int64_t index) {
  const int64_t key = index % kPatterns;
  if (f.index != index || f.bgr.type() != CV_8UC3 || f.depth.type() != CV_32FC1) return false;
  if (f.bgr.size() != f.depth.size()) return false;
  for (int y = 0; y < f.bgr.rows; y += 7) {
    const auto* c = f.bgr.ptr<uint8_t>(y);
    const auto* d = f.depth.ptr<float>(y);
    for (int x = 0; x < f.bgr.cols; x += 5) {
      if (c[3 * x] != static_cast<uint8_t>(key + x) || c[3 * x + 1] != static_cast<uint8_t>(key + y) ||
          c[3 * x + 2] != static_cast<uint8_t>(key * 7))
        return false;
      if (d[x] != 0.5f + 0.01f * static_cast<float>(key) + 1e-6f * static_cast<float>(x + y)) return false;
    }
  }
  return std::abs(f.camera.intrinsics.fx - 525) < 1e-9 && std::abs(f.camera.T_robot_camera.translation().z() - 0.8) < 1e-9;
}

namespace {
TopicQos StreamQos(bool keep_all) {
  TopicQos q = keep_all ? TopicQos::KeepAll() : TopicQos{};
  if (!keep_all) q.depth = 32;  // a second of frames at 30 Hz: a stalled receiver catches up
  q.max_blocking_s = 5;
  return q;
}
}  // namespace

int SendFrames(Participant& p, const StreamSendConfig& c) {
  RgbdPublisher pub(p, {}, StreamQos(c.keep_all));
  if (!pub.WaitForSubscribers(1, c.wait_subscriber_s)) return 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let every part's reader match
  // frames are prepared before the clock starts: only the middleware is timed
  std::vector<RgbdFrame> pool;
  for (int i = 0; i < kPatterns; ++i) pool.push_back(MakeTestFrame(i, c.width, c.height));
  int sent = 0;
  const double t0 = MonotonicSeconds();
  for (int i = 0; i < c.frames; ++i) {
    if (c.rate_hz > 0) {
      const double due = t0 + i / c.rate_hz;
      const double now = MonotonicSeconds();
      if (due > now) std::this_thread::sleep_for(std::chrono::duration<double>(due - now));
    }
    RgbdFrame& f = pool[i % kPatterns];
    f.index = i;
    f.time_s = MonotonicSeconds();
    if (pub.Publish(f)) ++sent;
  }
  pub.WaitForAcknowledgments(10);  // the receiver has everything before we leave
  return sent;
}

double StreamReceiveResult::Percentile(double q) const {
  if (latencies_ms.empty()) return 0;
  std::vector<double> v = latencies_ms;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

StreamReceiveResult ReceiveFrames(Participant& p, int frames, double idle_timeout_s, bool keep_all,
                                  size_t max_message_bytes) {
  TopicQos qos = StreamQos(keep_all);
  qos.max_message_bytes = max_message_bytes;
  RgbdSubscriber sub(p, {}, qos, 64);
  StreamReceiveResult r;
  int64_t expected = 0;
  while (r.received < frames) {
    std::optional<RgbdFrame> f = sub.Next(idle_timeout_s);
    if (!f) break;
    const double now = MonotonicSeconds();
    if (r.received == 0) r.first_s = now;
    r.last_s = now;
    r.latencies_ms.push_back(1000.0 * (now - f->time_s));
    ++r.received;
    if (f->index == expected) ++r.in_order;
    expected = f->index + 1;
    if (!FrameMatchesIndex(*f, f->index)) ++r.corrupt;
  }
  r.dropped = sub.dropped();
  r.rejected = sub.rejected_messages();
  return r;
}

}  // namespace macsi::middleware
