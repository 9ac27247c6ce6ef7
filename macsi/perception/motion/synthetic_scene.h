#pragma once
/// Synthetic RGB-D frames of a tabletop for tests and benchmarks: a textured table seen from a
/// camera above it, textured boxes and ellipsoids on or above it (objects, "hands"), rendered by
/// ray casting with Kinect-like depth noise and holes on request. The texture is fixed to each
/// body, so features and flow move with it as on a real surface.

#include <vector>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/random.h"
#include "macsi/common/rgbd_frame.h"

namespace macsi::perception {

/// A rigid textured body.
struct SyntheticBody {
  Pose pose = Pose::Identity();      ///< body centre and axes in the robot frame
  Vec3 half_size{0.03, 0.03, 0.03};  ///< half extents along the body axes, metres
  bool ellipsoid = false;            ///< an ellipsoid with these semi-axes instead of a box
  cv::Vec3b bgr{40, 160, 220};       ///< base colour
  double texture_m = 0.006;          ///< texture grain, metres
  double texture_contrast = 0.6;     ///< 0 = flat colour
  uint16_t label = 1;                ///< id written in the ground-truth label image (> 0)
};

struct SyntheticScene {
  CameraModel camera;
  double table_z_m = 0;               ///< height of the table top in the robot frame
  Vec2 table_min{0.15, -0.55};        ///< table extent in robot x, y, metres
  Vec2 table_max{1.05, 0.55};
  cv::Vec3b table_bgr{150, 150, 150};
  double table_texture_m = 0.01;
  double table_texture_contrast = 0.35;
  double floor_drop_m = 0.75;         ///< the floor lies this far below the table
  std::vector<SyntheticBody> bodies;
};

struct SyntheticNoise {
  double depth_sigma_per_m2 = 0;   ///< depth noise sigma = this * z^2 (Kinect: ~0.0015)
  double depth_step_per_m2 = 0;    ///< depth quantisation step = this * z^2 (Kinect: ~0.003)
  double hole_rate = 0;            ///< random dropout blobs per 10^4 pixels
  int hole_radius_px = 3;
  double edge_dropout = 0;         ///< probability to lose a pixel next to a depth jump
  double colour_sigma = 0;         ///< colour noise, grey levels
};

/// One rendered frame and its ground truth.
struct SyntheticFrame {
  RgbdFrame frame;
  cv::Mat labels;  ///< CV_16U: body label of each pixel, 0 = table, floor or nothing
};

/// A camera above the table looking down at it (like the MACSi overhead RGB-D sensor): optical
/// centre at (x, 0, z) of the robot frame, looking at (target_x, 0, table_z), 640x480, f = 525 px
/// scaled to the image width.
CameraModel OverheadCamera(double x = 0.1, double z = 0.85, double target_x = 0.6,
                           int width = 640, int height = 480);

/// Renders the scene; `rng` (optional) drives the noise.
SyntheticFrame RenderSynthetic(const SyntheticScene& scene, const SyntheticNoise& noise = {},
                               Rng* rng = nullptr);

}  // namespace macsi::perception
