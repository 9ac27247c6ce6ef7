#include "macsi/perception/motion/workspace.h"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "macsi/perception/motion/depth_geometry.h"

namespace macsi::perception {

std::optional<Vec3> UpInCamera(const CameraModel& camera) {
  if (camera.T_robot_camera.matrix().isApprox(Mat4::Identity(), 1e-12)) return std::nullopt;
  return (camera.T_robot_camera.linear().transpose() * Vec3::UnitZ()).normalized();
}

Workspace::Workspace(const WorkspaceConfig& config) : config_(config), rng_(config.plane.seed) {}

std::optional<Plane> Workspace::TableInRobot(const CameraModel& camera) const {
  if (!table_) return std::nullopt;
  return table_->plane.Transformed(camera.T_robot_camera);
}

double Workspace::Support(const RgbdFrame& frame) const {
  if (!table_ || support_pixels_.empty()) return 0;
  const CameraIntrinsics& k = frame.camera.intrinsics;
  int ok = 0, seen = 0;
  for (const cv::Point& px : support_pixels_) {
    const float z = depth_.at<float>(px);
    if (!(z > 0)) continue;
    ++seen;
    const double band = config_.plane.threshold_m + config_.plane.threshold_per_m2 * z * z;
    if (std::abs(table_->plane.SignedDistance(k.BackProject(px.x, px.y, z))) < 2 * band) ++ok;
  }
  // pixels without depth are not evidence either way; an all-invalid view has lost the table
  return seen < 0.2 * support_pixels_.size() ? 0 : double(ok) / seen;
}

bool Workspace::NeedsFit(const RgbdFrame& frame) const {
  if (needs_fit_) return true;
  if (!table_) return frames_ - fit_frame_ >= 10;  // retry now and then when no table was found
  if (config_.refit_period_frames > 0 && frames_ - fit_frame_ >= config_.refit_period_frames) return true;
  const Pose delta = fit_camera_pose_.inverse() * frame.camera.T_robot_camera;
  const double angle_deg = Eigen::AngleAxisd(delta.linear()).angle() * 180.0 / M_PI;
  if (delta.translation().norm() > config_.refit_camera_translation_m ||
      angle_deg > config_.refit_camera_rotation_deg)
    return true;
  return Support(frame) < config_.refit_min_support;
}

void Workspace::Fit(const RgbdFrame& frame) {
  std::optional<Vec3> up = UpInCamera(frame.camera);
  PlaneFitConfig cfg = config_.plane;
  if (!up && config_.unknown_pose_max_tilt_deg < 180) {
    up = Vec3(0, -1, 0);
    cfg.max_tilt_deg = config_.unknown_pose_max_tilt_deg;
  }
  cfg.max_depth_m = std::min(cfg.max_depth_m, config_.max_depth_m);
  table_ = FitPlane(depth_, frame.camera.intrinsics, cfg, up, rng_);
  ++num_fits_;
  fit_frame_ = frames_;
  fit_camera_pose_ = frame.camera.T_robot_camera;
  needs_fit_ = false;
  support_pixels_.clear();
  if (!table_) return;
  const CameraIntrinsics& k = frame.camera.intrinsics;
  for (int v = 4; v < depth_.rows; v += 12)
    for (int u = 4; u < depth_.cols; u += 12) {
      const float z = depth_.at<float>(v, u);
      if (!(z > 0)) continue;
      const double band = cfg.threshold_m + cfg.threshold_per_m2 * z * z;
      if (std::abs(table_->plane.SignedDistance(k.BackProject(u, v, z))) < band)
        support_pixels_.emplace_back(u, v);
    }
}

void Workspace::Update(const RgbdFrame& frame) {
  ++frames_;
  const cv::Size size = frame.bgr.size();
  if (!frame.has_depth()) {
    depth_.release();
    mask_ = cv::Mat(size, CV_8U, cv::Scalar(255));
    height_ = cv::Mat(size, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    table_mask_ = cv::Mat::zeros(size, CV_8U);
    return;
  }
  MACSI_CHECK(frame.depth.size() == size, "depth and colour sizes differ");
  depth_ = FillDepthHoles(frame.depth, config_.fill_holes_radius_px);
  if (NeedsFit(frame)) Fit(frame);

  // height above the plane: h = z * (a[u] + b[v] + n_z) + d, with per-column / per-row terms
  const CameraIntrinsics& k = frame.camera.intrinsics;
  height_.create(size, CV_32F);
  mask_.create(size, CV_8U);
  table_mask_.create(size, CV_8U);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> a(size.width), b(size.height);
  float nz = 0, d = 0;
  if (table_) {
    const Plane& p = table_->plane;
    for (int u = 0; u < size.width; ++u) a[u] = float(p.normal.x() * (u - k.cx) / k.fx);
    for (int v = 0; v < size.height; ++v) b[v] = float(p.normal.y() * (v - k.cy) / k.fy);
    nz = float(p.normal.z());
    d = float(p.offset);
  }
  const float hmin = float(config_.min_height_m), hmax = float(config_.max_height_m);
  const float zmax = float(config_.max_depth_m);
  const float t0 = float(config_.plane.threshold_m), t2 = float(config_.plane.threshold_per_m2);
  for (int v = 0; v < size.height; ++v) {
    const float* z = depth_.ptr<float>(v);
    float* h = height_.ptr<float>(v);
    uint8_t* m = mask_.ptr<uint8_t>(v);
    uint8_t* t = table_mask_.ptr<uint8_t>(v);
    for (int u = 0; u < size.width; ++u) {
      const float zz = z[u];
      if (!(zz > 0)) {
        h[u] = nan;
        m[u] = 0;
        t[u] = 0;
        continue;
      }
      if (table_) {
        const float hh = zz * (a[u] + b[v] + nz) + d;
        h[u] = hh;
        m[u] = (zz <= zmax && hh >= hmin && hh <= hmax) ? 255 : 0;
        t[u] = std::abs(hh) < t0 + t2 * zz * zz ? 255 : 0;
      } else {
        h[u] = nan;
        m[u] = zz <= zmax ? 255 : 0;
        t[u] = 0;
      }
    }
  }
  // holes surrounded by workspace belong to it (dropouts on hands and objects)
  cv::Mat near;
  cv::dilate(mask_, near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
  cv::Mat holes = depth_ <= 0;
  cv::bitwise_or(mask_, near & holes, mask_);
}

}  // namespace macsi::perception
