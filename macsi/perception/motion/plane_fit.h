#pragma once
/// Robust plane fitting on a depth image: RANSAC (MSAC scoring) on back-projected pixels, then
/// least-squares refinement on the inliers. Used to find the table the objects stand on.

#include <optional>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/random.h"
#include "macsi/common/rgbd_frame.h"

namespace macsi::perception {

/// A plane in the camera optical frame: points p with normal.dot(p) + offset = 0. The normal is a
/// unit vector oriented towards the camera (offset > 0), so SignedDistance() is the height above
/// the plane on the camera's side, metres.
struct Plane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0;

  double SignedDistance(const Vec3& p_camera) const { return normal.dot(p_camera) + offset; }
  /// The plane in another frame, given T_other_camera (camera -> other frame).
  Plane Transformed(const Pose& T_other_camera) const;
};

struct PlaneFitConfig {
  int sample_step_px = 4;          ///< back-project every n-th pixel in both directions
  double max_depth_m = 3.0;        ///< ignore pixels farther than this along the optical axis
  int ransac_iterations = 300;
  /// Inlier band half-width at depth z: threshold_m + threshold_per_m2 * z^2 (Kinect-like noise
  /// grows with the square of the distance).
  double threshold_m = 0.004;
  double threshold_per_m2 = 0.004;
  double max_tilt_deg = 30;        ///< max angle between the normal and the up hint, when given
  int refine_iterations = 3;       ///< least-squares passes on the inliers
  double min_inlier_fraction = 0.05;  ///< of the sampled valid pixels; below: no plane
  uint64_t seed = 1;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("sample_step_px", &sample_step_px);
    a->Visit("max_depth_m", &max_depth_m);
    a->Visit("ransac_iterations", &ransac_iterations);
    a->Visit("threshold_m", &threshold_m);
    a->Visit("threshold_per_m2", &threshold_per_m2);
    a->Visit("max_tilt_deg", &max_tilt_deg);
    a->Visit("refine_iterations", &refine_iterations);
    a->Visit("min_inlier_fraction", &min_inlier_fraction);
    a->Visit("seed", &seed);
  }
};

/// The outcome of a fit, with the statistics the checks report.
struct PlaneFit {
  Plane plane;                  ///< camera optical frame
  int num_samples = 0;          ///< valid sampled pixels
  int num_inliers = 0;          ///< sampled pixels within the inlier band after refinement
  double inlier_rms_m = 0;      ///< RMS point-to-plane distance of the inliers, metres
  double inlier_median_abs_m = 0;
  double tilt_deg = 0;          ///< angle between the normal and the up hint (0 without hint)
};

/// Fits the dominant plane of `depth` (CV_32F metres, 0 = invalid). When `up_camera` is given
/// (the robot's up direction in the camera frame, unit), only planes within max_tilt_deg of it
/// are considered and the normal is oriented along it. `mask` (CV_8U, optional) restricts the
/// pixels used. Returns nullopt when no plane gathers enough inliers.
std::optional<PlaneFit> FitPlane(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                                 const PlaneFitConfig& config, const std::optional<Vec3>& up_camera,
                                 Rng& rng, const cv::Mat& mask = cv::Mat());

/// Least-squares plane through points (centroid + smallest principal axis), normal towards the
/// origin (the camera). Needs >= 3 points.
Plane FitPlaneLeastSquares(const std::vector<Vec3>& points);

}  // namespace macsi::perception
