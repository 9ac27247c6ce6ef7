#pragma once
/// Adapters between macsi's sensor value types and ROS 2 sensor messages.
///
/// An RgbdFrame travels as four messages with one stamp (its time_s):
///   <color>       sensor_msgs/Image, bgr8
///   <depth>       sensor_msgs/Image, 32FC1, metres along the optical axis (0 = no depth)
///   <camera_info> sensor_msgs/CameraInfo (K, P from the intrinsics; no distortion)
///   <frame_info>  macsi_msgs/FrameInfo (frame index, T_robot_camera)
/// A Proprioception travels as sensor_msgs/JointState plus macsi_msgs/Hands with one stamp.
/// Subscribers reassemble the parts by stamp and queue whole values; incomplete sets are
/// dropped (counted) when newer ones complete.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/middleware/messages.h"
#include "macsi/middleware/topic.h"

namespace macsi::middleware {

/// ROS names of the RGB-D topics (without the rt/ prefix).
struct RgbdTopics {
  std::string color = "camera/color/image_raw";
  std::string depth = "camera/depth/image_raw";
  std::string camera_info = "camera/color/camera_info";
  std::string frame_info = "camera/frame_info";
  std::string frame_id = "camera_color_optical_frame";  ///< header.frame_id of every part
};

/// Conversions (exposed for bags and tests).
msg::Image ToImage(const cv::Mat& mat, const msg::Header& header);  ///< CV_8UC3 -> bgr8, CV_32F -> 32FC1, CV_8U -> mono8
/// Image -> cv::Mat (bgr8/rgb8 -> CV_8UC3 BGR, 32FC1 -> CV_32F, 16UC1 depth in mm -> CV_32F metres,
/// mono8 -> CV_8U). Throws macsi::Error on an unsupported encoding.
cv::Mat FromImage(const msg::Image& image);
msg::CameraInfo ToCameraInfo(const CameraIntrinsics& k, const msg::Header& header);
CameraIntrinsics FromCameraInfo(const msg::CameraInfo& info);
msg::Pose ToPose(const Pose& T);
Pose FromPose(const msg::Pose& p);

class RgbdPublisher {
 public:
  explicit RgbdPublisher(Participant& participant, const RgbdTopics& topics = {}, const TopicQos& qos = {});
  /// Publishes the four parts; false if one was refused.
  bool Publish(const RgbdFrame& frame);
  bool WaitForSubscribers(int n, double timeout_s) const;
  /// Waits until the reliable subscribers acknowledged every part written so far.
  bool WaitForAcknowledgments(double timeout_s);

 private:
  RgbdTopics topics_;
  Publisher<msg::ImageView> color_;
  Publisher<msg::ImageView> depth_;
  Publisher<msg::CameraInfo> info_;
  Publisher<msg::FrameInfo> frame_info_;
};

class RgbdSubscriber {
 public:
  /// queue_capacity: whole frames kept until Next() takes them (the oldest is dropped beyond).
  explicit RgbdSubscriber(Participant& participant, const RgbdTopics& topics = {}, const TopicQos& qos = {},
                          size_t queue_capacity = 8);
  ~RgbdSubscriber();
  /// The next whole frame, waiting up to timeout_s; nullopt on timeout.
  std::optional<RgbdFrame> Next(double timeout_s);
  bool WaitForPublishers(int n, double timeout_s) const;

  int64_t frames() const;             ///< whole frames assembled
  int64_t dropped() const;            ///< incomplete or overflowing frames discarded
  int64_t rejected_messages() const;  ///< malformed/oversized parts rejected by the readers

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// ROS names of the proprioception topics.
struct ProprioceptionTopics {
  std::string joint_states = "robot/joint_states";
  std::string hands = "robot/hands";
  std::string frame_id = "robot";
};

msg::JointState ToJointState(const Proprioception& p, const msg::Header& header);
msg::Hands ToHands(const Proprioception& p, const msg::Header& header);
Proprioception FromMessages(const msg::JointState& joints, const msg::Hands& hands);

class ProprioceptionPublisher {
 public:
  explicit ProprioceptionPublisher(Participant& participant, const ProprioceptionTopics& topics = {},
                                   const TopicQos& qos = {});
  bool Publish(const Proprioception& p);
  bool WaitForSubscribers(int n, double timeout_s) const;

 private:
  ProprioceptionTopics topics_;
  Publisher<msg::JointState> joints_;
  Publisher<msg::Hands> hands_;
};

class ProprioceptionSubscriber {
 public:
  explicit ProprioceptionSubscriber(Participant& participant, const ProprioceptionTopics& topics = {},
                                    const TopicQos& qos = {}, size_t queue_capacity = 64);
  ~ProprioceptionSubscriber();
  std::optional<Proprioception> Next(double timeout_s);
  bool WaitForPublishers(int n, double timeout_s) const;
  int64_t dropped() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace macsi::middleware
