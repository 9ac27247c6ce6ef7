#include "macsi/middleware/sensor_topics.h"

#include <chrono>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::middleware {

namespace {

using StampKey = std::pair<int32_t, uint32_t>;
StampKey Key(const msg::Header& h) { return {h.stamp.sec, h.stamp.nanosec}; }

msg::Header MakeHeader(double time_s, const std::string& frame_id) {
  msg::Header h;
  h.stamp = msg::TimeFromSeconds(time_s);
  h.frame_id = frame_id;
  return h;
}

const char* EncodingOf(const cv::Mat& m) {
  switch (m.type()) {
    case CV_8UC3: return "bgr8";
    case CV_32FC1: return "32FC1";
    case CV_8UC1: return "mono8";
    case CV_16UC1: return "16UC1";
    default: Fail("middleware: cannot publish a cv::Mat of type ", m.type(), " (CV_8UC3, CV_32F, CV_8U, CV_16U)");
  }
}

msg::ImageView ViewOf(const cv::Mat& m, const msg::Header* header) {
  msg::ImageView v;
  v.header = header;
  v.height = static_cast<uint32_t>(m.rows);
  v.width = static_cast<uint32_t>(m.cols);
  v.encoding = EncodingOf(m);
  v.step = static_cast<uint32_t>(m.cols * m.elemSize());
  v.rows = m.data;
  v.row_stride = m.step[0];
  return v;
}

}  // namespace

// An image decoded straight into a cv::Mat (one copy from the payload), same wire type as Image.
struct MatImage {
  static constexpr std::string_view kRosType = msg::Image::kRosType;
  msg::Header header;
  cv::Mat mat;
};

namespace {
// Checks an image's geometry and wraps (no copy) or converts its pixels; empty Mat + *error
// when the image is inconsistent or of an unsupported encoding.
cv::Mat WrapPixels(const msg::Image& head, const uint8_t* data, size_t n, std::string* error) {
  const int bpp = msg::BytesPerPixel(head.encoding);
  if (bpp == 0) {
    *error = "image: unsupported encoding '" + head.encoding + "'";
    return {};
  }
  if (head.is_bigendian && (head.encoding == "32FC1" || head.encoding == "16UC1" || head.encoding == "mono16")) {
    *error = "image: big-endian multi-byte pixels are not supported";
    return {};
  }
  if (static_cast<uint64_t>(head.step) < static_cast<uint64_t>(head.width) * bpp ||
      static_cast<uint64_t>(head.step) * head.height != n) {
    *error = "image: " + std::to_string(n) + " data bytes do not match " + std::to_string(head.height) +
             " rows of " + std::to_string(head.step) + " bytes (" + std::to_string(head.width) + " px of " +
             head.encoding + ")";
    return {};
  }
  if (head.height > 16384 || head.width > 16384) {
    *error = "image: " + std::to_string(head.width) + " x " + std::to_string(head.height) + " is too large";
    return {};
  }
  int type = CV_8UC3;
  if (head.encoding == "32FC1") type = CV_32FC1;
  else if (head.encoding == "mono8" || head.encoding == "8UC1") type = CV_8UC1;
  else if (head.encoding == "16UC1" || head.encoding == "mono16") type = CV_16UC1;
  else if (bpp == 4) type = CV_8UC4;
  return cv::Mat(static_cast<int>(head.height), static_cast<int>(head.width), type, const_cast<uint8_t*>(data),
                 head.step);
}

// the wrapped pixels as macsi keeps them: BGR colour, metric float depth
cv::Mat Own(const cv::Mat& wrapped, const std::string& encoding) {
  cv::Mat out;
  if (encoding == "rgb8") cv::cvtColor(wrapped, out, cv::COLOR_RGB2BGR);
  else if (encoding == "rgba8") cv::cvtColor(wrapped, out, cv::COLOR_RGBA2BGR);
  else if (encoding == "bgra8") cv::cvtColor(wrapped, out, cv::COLOR_BGRA2BGR);
  else if (encoding == "16UC1") out = DepthFromMillimetres(wrapped);
  else out = wrapped.clone();
  return out;
}
}  // namespace

void Read(CdrReader& r, MatImage* m) {
  msg::Image head;  // everything but the pixels
  Read(r, &head.header);
  r.Primitive(&head.height, "image.height");
  r.Primitive(&head.width, "image.width");
  r.String(&head.encoding, "image.encoding", 64);
  r.Primitive(&head.is_bigendian, "image.is_bigendian");
  r.Primitive(&head.step, "image.step");
  const uint8_t* data = nullptr;
  size_t n = 0;
  r.BytesView(&data, &n, "image.data", UINT32_MAX);
  if (!r.ok()) return;
  std::string error;
  const cv::Mat wrapped = WrapPixels(head, data, n, &error);
  if (!error.empty()) {
    r.Reject(error);
    return;
  }
  m->mat = Own(wrapped, head.encoding);
  m->header = head.header;
}

msg::Image ToImage(const cv::Mat& mat, const msg::Header& header) {
  const msg::ImageView v = ViewOf(mat, &header);
  msg::Image im;
  im.header = header;
  im.height = v.height;
  im.width = v.width;
  im.encoding = std::string(v.encoding);
  im.step = v.step;
  im.data.resize(static_cast<size_t>(v.step) * v.height);
  for (uint32_t y = 0; y < v.height; ++y) std::memcpy(&im.data[y * v.step], mat.ptr(static_cast<int>(y)), v.step);
  return im;
}

cv::Mat FromImage(const msg::Image& image) {
  std::string error;
  const cv::Mat wrapped = WrapPixels(image, image.data.data(), image.data.size(), &error);
  if (wrapped.empty() && !error.empty()) Fail("middleware: ", error);
  return Own(wrapped, image.encoding);
}

msg::CameraInfo ToCameraInfo(const CameraIntrinsics& k, const msg::Header& header) {
  msg::CameraInfo ci;
  ci.header = header;
  ci.width = static_cast<uint32_t>(k.width);
  ci.height = static_cast<uint32_t>(k.height);
  ci.distortion_model = "plumb_bob";
  ci.d = {0, 0, 0, 0, 0};
  ci.k = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  ci.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.p = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return ci;
}

CameraIntrinsics FromCameraInfo(const msg::CameraInfo& ci) {
  CameraIntrinsics k;
  k.fx = ci.k[0];
  k.fy = ci.k[4];
  k.cx = ci.k[2];
  k.cy = ci.k[5];
  k.width = static_cast<int>(ci.width);
  k.height = static_cast<int>(ci.height);
  return k;
}

msg::Pose ToPose(const Pose& T) {
  const Quat q(T.rotation());
  msg::Pose p;
  p.position = {T.translation().x(), T.translation().y(), T.translation().z()};
  p.orientation = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

Pose FromPose(const msg::Pose& p) {
  Pose T = Pose::Identity();
  Quat q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (q.norm() < 1e-9) q = Quat::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return T;
}

// ---- RGB-D ------------------------------------------------------------------------------------

RgbdPublisher::RgbdPublisher(Participant& p, const RgbdTopics& t, const TopicQos& qos)
    : topics_(t),
      color_(p, t.color, qos),
      depth_(p, t.depth, qos),
      info_(p, t.camera_info, qos),
      frame_info_(p, t.frame_info, qos) {}

bool RgbdPublisher::Publish(const RgbdFrame& f) {
  MACSI_CHECK(f.bgr.type() == CV_8UC3, "RgbdFrame.bgr must be CV_8UC3");
  const msg::Header h = MakeHeader(f.time_s, topics_.frame_id);
  msg::FrameInfo fi;
  fi.header = h;
  fi.index = f.index;
  fi.camera_pose = ToPose(f.camera.T_robot_camera);
  CameraIntrinsics k = f.camera.intrinsics;
  if (k.width == 0) k.width = f.bgr.cols, k.height = f.bgr.rows;
  bool ok = frame_info_.Publish(fi) && info_.Publish(ToCameraInfo(k, h));
  ok = color_.Publish(ViewOf(f.bgr, &h)) && ok;
  if (f.has_depth()) {
    MACSI_CHECK(f.depth.type() == CV_32FC1, "RgbdFrame.depth must be CV_32F");
    ok = depth_.Publish(ViewOf(f.depth, &h)) && ok;
  } else {
    cv::Mat none(f.bgr.rows, f.bgr.cols, CV_32FC1, cv::Scalar(0));  // 0 = no depth
    ok = depth_.Publish(ViewOf(none, &h)) && ok;
  }
  return ok;
}

bool RgbdPublisher::WaitForSubscribers(int n, double timeout_s) const {
  return color_.WaitForSubscribers(n, timeout_s) && depth_.WaitForSubscribers(n, timeout_s) &&
         info_.WaitForSubscribers(n, timeout_s) && frame_info_.WaitForSubscribers(n, timeout_s);
}

bool RgbdPublisher::WaitForAcknowledgments(double timeout_s) {
  return frame_info_.WaitForAcknowledgments(timeout_s) && info_.WaitForAcknowledgments(timeout_s) &&
         color_.WaitForAcknowledgments(timeout_s) && depth_.WaitForAcknowledgments(timeout_s);
}

struct RgbdSubscriber::State {
  struct Partial {
    std::optional<cv::Mat> color, depth;
    std::optional<msg::CameraInfo> info;
    std::optional<msg::FrameInfo> frame_info;
  };
  size_t capacity = 8;
  std::mutex mutex;
  std::condition_variable ready;
  std::map<StampKey, Partial> partial;
  std::deque<RgbdFrame> queue;
  int64_t frames = 0, dropped = 0;
  std::unique_ptr<Subscriber<MatImage>> color, depth;
  std::unique_ptr<Subscriber<msg::CameraInfo>> info;
  std::unique_ptr<Subscriber<msg::FrameInfo>> frame_info;

  // called with the mutex held once a part arrived
  void Complete(StampKey key) {
    auto it = partial.find(key);
    Partial& p = it->second;
    if (!p.color || !p.depth || !p.info || !p.frame_info) {
      // a set that newer complete sets overtook will never finish (best effort or lost)
      while (partial.size() > 2 * capacity) {
        partial.erase(partial.begin());
        ++dropped;
      }
      return;
    }
    RgbdFrame f;
    f.bgr = std::move(*p.color);
    f.depth = std::move(*p.depth);
    f.camera.intrinsics = FromCameraInfo(*p.info);
    f.camera.T_robot_camera = FromPose(p.frame_info->camera_pose);
    f.index = p.frame_info->index;
    f.time_s = msg::Seconds(p.frame_info->header.stamp);
    // older incomplete sets are lost for good
    for (auto o = partial.begin(); o != it;) {
      o = partial.erase(o);
      ++dropped;
    }
    partial.erase(it);
    queue.push_back(std::move(f));
    ++frames;
    if (queue.size() > capacity) {
      queue.pop_front();
      ++dropped;
    }
    ready.notify_one();
  }
};

RgbdSubscriber::RgbdSubscriber(Participant& p, const RgbdTopics& t, const TopicQos& qos, size_t capacity)
    : state_(std::make_unique<State>()) {
  State* s = state_.get();
  s->capacity = capacity;
  auto image = [s](bool is_color) {
    return [s, is_color](MatImage&& m, const SampleInfo&) {
      std::lock_guard lock(s->mutex);
      const StampKey key = Key(m.header);
      (is_color ? s->partial[key].color : s->partial[key].depth) = std::move(m.mat);
      s->Complete(key);
    };
  };
  s->color = std::make_unique<Subscriber<MatImage>>(p, t.color, image(true), qos);
  s->depth = std::make_unique<Subscriber<MatImage>>(p, t.depth, image(false), qos);
  s->info = std::make_unique<Subscriber<msg::CameraInfo>>(
      p, t.camera_info,
      [s](msg::CameraInfo&& m, const SampleInfo&) {
        std::lock_guard lock(s->mutex);
        const StampKey key = Key(m.header);
        s->partial[key].info = std::move(m);
        s->Complete(key);
      },
      qos);
  s->frame_info = std::make_unique<Subscriber<msg::FrameInfo>>(
      p, t.frame_info,
      [s](msg::FrameInfo&& m, const SampleInfo&) {
        std::lock_guard lock(s->mutex);
        const StampKey key = Key(m.header);
        s->partial[key].frame_info = std::move(m);
        s->Complete(key);
      },
      qos);
}

RgbdSubscriber::~RgbdSubscriber() {
  // readers first: their threads use the state
  state_->color.reset();
  state_->depth.reset();
  state_->info.reset();
  state_->frame_info.reset();
}

std::optional<RgbdFrame> RgbdSubscriber::Next(double timeout_s) {
  std::unique_lock lock(state_->mutex);
  if (!state_->ready.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !state_->queue.empty(); }))
    return std::nullopt;
  RgbdFrame f = std::move(state_->queue.front());
  state_->queue.pop_front();
  return f;
}

bool RgbdSubscriber::WaitForPublishers(int n, double timeout_s) const {
  return state_->color->WaitForPublishers(n, timeout_s) && state_->depth->WaitForPublishers(n, timeout_s) &&
         state_->info->WaitForPublishers(n, timeout_s) && state_->frame_info->WaitForPublishers(n, timeout_s);
}

int64_t RgbdSubscriber::frames() const {
  std::lock_guard lock(state_->mutex);
  return state_->frames;
}
int64_t RgbdSubscriber::dropped() const {
  std::lock_guard lock(state_->mutex);
  return state_->dropped;
}
int64_t RgbdSubscriber::rejected_messages() const {
  return state_->color->rejected() + state_->depth->rejected() + state_->info->rejected() +
         state_->frame_info->rejected();
}

// ---- proprioception ---------------------------------------------------------------------------

namespace {
msg::Vector3 ToVector3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 FromVector3(const msg::Vector3& v) { return {v.x, v.y, v.z}; }
msg::HandState ToHand(const HandState& h) {
  msg::HandState m;
  m.pose = ToPose(h.pose);
  m.linear_velocity = ToVector3(h.linear_velocity);
  m.angular_velocity = ToVector3(h.angular_velocity);
  m.wrist_force = ToVector3(h.wrist_force);
  m.finger_aperture = h.finger_aperture;
  m.finger_touch_left = h.finger_touch_left;
  m.finger_touch_right = h.finger_touch_right;
  return m;
}
HandState FromHand(const msg::HandState& m) {
  HandState h;
  h.pose = FromPose(m.pose);
  h.linear_velocity = FromVector3(m.linear_velocity);
  h.angular_velocity = FromVector3(m.angular_velocity);
  h.wrist_force = FromVector3(m.wrist_force);
  h.finger_aperture = m.finger_aperture;
  h.finger_touch_left = m.finger_touch_left;
  h.finger_touch_right = m.finger_touch_right;
  return h;
}
}  // namespace

msg::JointState ToJointState(const Proprioception& p, const msg::Header& header) {
  msg::JointState js;
  js.header = header;
  js.name = p.joint_names;
  js.position = p.q;
  js.velocity = p.qd;
  return js;
}

msg::Hands ToHands(const Proprioception& p, const msg::Header& header) {
  msg::Hands h;
  h.header = header;
  h.left = ToHand(p.hand(Arm::kLeft));
  h.right = ToHand(p.hand(Arm::kRight));
  return h;
}

Proprioception FromMessages(const msg::JointState& js, const msg::Hands& hands) {
  Proprioception p;
  p.time_s = msg::Seconds(js.header.stamp);
  p.joint_names = js.name;
  p.q = js.position;
  p.qd = js.velocity;
  p.hands[static_cast<int>(Arm::kLeft)] = FromHand(hands.left);
  p.hands[static_cast<int>(Arm::kRight)] = FromHand(hands.right);
  return p;
}

ProprioceptionPublisher::ProprioceptionPublisher(Participant& p, const ProprioceptionTopics& t, const TopicQos& qos)
    : topics_(t), joints_(p, t.joint_states, qos), hands_(p, t.hands, qos) {}

bool ProprioceptionPublisher::Publish(const Proprioception& p) {
  const msg::Header h = MakeHeader(p.time_s, topics_.frame_id);
  const bool a = hands_.Publish(ToHands(p, h));
  return joints_.Publish(ToJointState(p, h)) && a;
}

bool ProprioceptionPublisher::WaitForSubscribers(int n, double timeout_s) const {
  return joints_.WaitForSubscribers(n, timeout_s) && hands_.WaitForSubscribers(n, timeout_s);
}

struct ProprioceptionSubscriber::State {
  size_t capacity = 64;
  std::mutex mutex;
  std::condition_variable ready;
  std::map<StampKey, std::pair<std::optional<msg::JointState>, std::optional<msg::Hands>>> partial;
  std::deque<Proprioception> queue;
  int64_t dropped = 0;
  std::unique_ptr<Subscriber<msg::JointState>> joints;
  std::unique_ptr<Subscriber<msg::Hands>> hands;

  void Complete(StampKey key) {
    auto it = partial.find(key);
    if (!it->second.first || !it->second.second) {
      while (partial.size() > 2 * capacity) {
        partial.erase(partial.begin());
        ++dropped;
      }
      return;
    }
    queue.push_back(FromMessages(*it->second.first, *it->second.second));
    for (auto o = partial.begin(); o != it;) {
      o = partial.erase(o);
      ++dropped;
    }
    partial.erase(it);
    if (queue.size() > capacity) {
      queue.pop_front();
      ++dropped;
    }
    ready.notify_one();
  }
};

ProprioceptionSubscriber::ProprioceptionSubscriber(Participant& p, const ProprioceptionTopics& t,
                                                   const TopicQos& qos, size_t capacity)
    : state_(std::make_unique<State>()) {
  State* s = state_.get();
  s->capacity = capacity;
  s->joints = std::make_unique<Subscriber<msg::JointState>>(
      p, t.joint_states,
      [s](msg::JointState&& m, const SampleInfo&) {
        std::lock_guard lock(s->mutex);
        const StampKey key = Key(m.header);
        s->partial[key].first = std::move(m);
        s->Complete(key);
      },
      qos);
  s->hands = std::make_unique<Subscriber<msg::Hands>>(
      p, t.hands,
      [s](msg::Hands&& m, const SampleInfo&) {
        std::lock_guard lock(s->mutex);
        const StampKey key = Key(m.header);
        s->partial[key].second = std::move(m);
        s->Complete(key);
      },
      qos);
}

ProprioceptionSubscriber::~ProprioceptionSubscriber() {
  state_->joints.reset();
  state_->hands.reset();
}

std::optional<Proprioception> ProprioceptionSubscriber::Next(double timeout_s) {
  std::unique_lock lock(state_->mutex);
  if (!state_->ready.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !state_->queue.empty(); }))
    return std::nullopt;
  Proprioception p = std::move(state_->queue.front());
  state_->queue.pop_front();
  return p;
}

bool ProprioceptionSubscriber::WaitForPublishers(int n, double timeout_s) const {
  return state_->joints->WaitForPublishers(n, timeout_s) && state_->hands->WaitForPublishers(n, timeout_s);
}

int64_t ProprioceptionSubscriber::dropped() const {
  std::lock_guard lock(state_->mutex);
  return state_->dropped;
}

}  // namespace macsi::middleware
