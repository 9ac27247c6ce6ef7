#include "macsi/action/calibration.h"

#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::action {

void CalibrationConfig::Read(YamlReader& r) {
  std::string arm_name;
  if (r.Read("arm", &arm_name)) {
    if (arm_name != "left" && arm_name != "right") Fail(r.context(), ": arm must be left or right, got '", arm_name, "'");
    arm = arm_name == "left" ? Arm::kLeft : Arm::kRight;
  }
  std::vector<std::vector<double>> positions;
  if (r.Read("hand_positions", &positions)) {
    hand_positions.clear();
    for (const auto& p : positions) {
      if (p.size() != 3) Fail(r.context(), ": hand_positions holds [x, y, z] triples (m)");
      hand_positions.emplace_back(p[0], p[1], p[2]);
    }
  }
  std::vector<double> marker;
  if (r.Read("marker_in_hand", &marker)) {
    if (marker.size() != 3) Fail(r.context(), ": marker_in_hand is [x, y, z] (m, hand frame)");
    marker_in_hand = Vec3(marker[0], marker[1], marker[2]);
  }
  r.Read("move_duration_s", &move_duration_s);
  r.Read("settle_s", &settle_s);
  r.Section("detector", [&](YamlReader& d) {
    d.Read("hue_min", &detector.hue_min);
    d.Read("hue_max", &detector.hue_max);
    d.Read("saturation_min", &detector.saturation_min);
    d.Read("value_min", &detector.value_min);
    d.Read("background_difference_min", &detector.background_difference_min);
    d.Read("min_pixels", &detector.min_pixels);
    d.Read("marker_radius_m", &detector.marker_radius_m);
    d.Finish();
  });
  r.Finish();
  if (move_duration_s <= 0 || settle_s < 0) Fail(r.context(), ": durations must be positive");
}

std::optional<MarkerDetection> DetectMarker(const RgbdFrame& frame, const cv::Mat& background_bgr,
                                            const MarkerDetectorConfig& config) {
  MACSI_CHECK(frame.bgr.type() == CV_8UC3 && frame.depth.type() == CV_32F);
  // colour: the marker's hue, saturated and lit
  cv::Mat hsv, mask;
  cv::cvtColor(frame.bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(config.hue_min, config.saturation_min, config.value_min),
              cv::Scalar(config.hue_max, 255, 255), mask);
  // and changed since the background frame (the hand moved there)
  if (!background_bgr.empty()) {
    MACSI_CHECK(background_bgr.size() == frame.bgr.size() && background_bgr.type() == CV_8UC3);
    cv::Mat diff, channels[3], sum;
    cv::absdiff(frame.bgr, background_bgr, diff);
    cv::split(diff, channels);
    channels[0].convertTo(sum, CV_16U);
    cv::add(sum, channels[1], sum, cv::noArray(), CV_16U);
    cv::add(sum, channels[2], sum, cv::noArray(), CV_16U);
    mask &= sum > config.background_difference_min;
  }
  // the largest blob
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > best_area) {
      best_area = area;
      best = i;
    }
  }
  if (best < 0) return std::nullopt;
  // its visible surface in 3-D, then its centre: behind the surface along the line of sight
  // (the mean depth of a sphere's visible cap lies 2/3 of the radius before the centre)
  const CameraIntrinsics& k = frame.camera.intrinsics;
  Vec3 sum = Vec3::Zero();
  Vec2 pix = Vec2::Zero();
  int count = 0;
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const float* z = frame.depth.ptr<float>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (l[c] != best || !(z[c] > 0)) continue;
      sum += k.BackProject(c, r, z[c]);
      pix += Vec2(c, r);
      ++count;
    }
  }
  if (count < config.min_pixels) return std::nullopt;
  MarkerDetection d;
  const Vec3 surface = sum / count;
  d.position_camera = surface + (2.0 / 3.0) * config.marker_radius_m * surface.normalized();
  d.pixel = pix / count;
  d.pixels = count;
  return d;
}

Pose FitRigidTransform(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size() || a.size() < 3) Fail("rigid fit needs at least 3 point pairs, got ", a.size());
  Eigen::Matrix3Xd A(3, a.size()), B(3, b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    A.col(i) = a[i];
    B.col(i) = b[i];
  }
  Pose T = Pose::Identity();
  T.matrix() = Eigen::umeyama(A, B, false);
  return T;
}

namespace {

// Lets time pass in control periods, ticking the observer.
void Pass(body::RobotBody& body, TimeObserver& observer, double seconds) {
  const double end = body.time() + seconds;
  while (body.time() + 1e-9 < end) {
    body.Advance(0.01);
    observer.Tick(body.time());
  }
}

void MoveAndWait(body::RobotBody& body, TimeObserver& observer, Arm arm, const std::vector<int>& joints,
                 const std::vector<double>& q, double duration, double settle) {
  body.MoveJoints(joints, q, duration);
  Pass(body, observer, duration);
  const double limit = body.time() + 2.0;
  while (body.IsMoving(arm) && body.time() < limit) Pass(body, observer, 0.01);
  Pass(body, observer, settle);
}

}  // namespace

CalibrationResult CalibrateCamera(body::RobotBody& body, const std::function<RgbdFrame()>& capture,
                                  const CalibrationConfig& config, TimeObserver& observer) {
  CalibrationResult out;
  const Arm arm = config.arm;
  // only the arm moves (the torso would carry the other hand, and its marker, along)
  const std::vector<int> joints = body.ArmJoints(arm);
  const std::vector<double> home = body.HomePosture();
  std::vector<double> q_home;
  for (int j : joints) q_home.push_back(home[j]);

  // the background: the hand at rest
  MoveAndWait(body, observer, arm, joints, q_home, config.move_duration_s, config.settle_s);
  const cv::Mat background = capture().bgr.clone();

  // fingers forward, the back of the hand (with the marker) up
  Mat3 R;
  R.col(0) = Vec3::UnitX();
  R.col(1) = Vec3::UnitY();
  R.col(2) = Vec3::UnitZ();
  std::vector<Vec3> camera_points, robot_points;
  for (const Vec3& p : config.hand_positions) {
    Pose target = Pose::Identity();
    target.linear() = R;
    target.translation() = p;
    const body::ReachCheck check = body.CheckReach(arm, target);
    CalibrationPoint point;
    if (!check.reachable) {
      out.points.push_back(point);
      continue;
    }
    // the arm's part of the configuration found (the torso stays: the hand lands near the
    // position asked, where it really is comes from the kinematics)
    std::vector<double> q;
    for (int j : joints) q.push_back(check.q[j]);
    MoveAndWait(body, observer, arm, joints, q, config.move_duration_s, config.settle_s);
    const Proprioception sensed = body.Sense();
    point.q = sensed.q;
    point.marker_robot = sensed.hand(arm).pose * config.marker_in_hand;
    const RgbdFrame frame = capture();
    if (const auto d = DetectMarker(frame, background, config.detector)) {
      point.detected = true;
      point.marker_camera = d->position_camera;
      point.pixels = d->pixels;
      camera_points.push_back(d->position_camera);
      robot_points.push_back(point.marker_robot);
    }
    out.points.push_back(point);
  }
  MoveAndWait(body, observer, arm, joints, q_home, config.move_duration_s, 0.0);

  out.detections = static_cast<int>(camera_points.size());
  if (out.detections < 4) {
    out.message = "the marker was found in " + std::to_string(out.detections) + " of " +
                  std::to_string(config.hand_positions.size()) + " configurations (at least 4 needed)";
    return out;
  }
  out.T_robot_camera = FitRigidTransform(camera_points, robot_points);
  double sq = 0;
  for (CalibrationPoint& p : out.points) {
    if (!p.detected) continue;
    p.residual_m = (out.T_robot_camera * p.marker_camera - p.marker_robot).norm();
    sq += p.residual_m * p.residual_m;
    out.max_residual_m = std::max(out.max_residual_m, p.residual_m);
  }
  out.rms_residual_m = std::sqrt(sq / out.detections);
  out.ok = true;
  return out;
}

nlohmann::json ToJson(const CalibrationResult& r) {
  nlohmann::json j;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["T_robot_camera"] = ToRowMajor(r.T_robot_camera);
  j["rms_residual_m"] = r.rms_residual_m;
  j["max_residual_m"] = r.max_residual_m;
  j["detections"] = r.detections;
  nlohmann::json points = nlohmann::json::array();
  for (const CalibrationPoint& p : r.points) {
    nlohmann::json jp;
    jp["detected"] = p.detected;
    jp["marker_robot"] = {p.marker_robot.x(), p.marker_robot.y(), p.marker_robot.z()};
    if (p.detected) {
      jp["marker_camera"] = {p.marker_camera.x(), p.marker_camera.y(), p.marker_camera.z()};
      jp["pixels"] = p.pixels;
      jp["residual_m"] = p.residual_m;
    }
    jp["q"] = p.q;
    points.push_back(jp);
  }
  j["points"] = points;
  return j;
}

}  // namespace macsi::action
