#pragma once
/// Geometry on depth images (CV_32F metres, 0 = no measurement): hole filling, point maps,
/// depth discontinuities, surface normals and concave creases between surfaces.

#include <optional>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/rgbd_frame.h"

namespace macsi::perception {

/// Fills holes no wider than about 2 * max_radius_px + 1 (Kinect-like dropouts) with the mean
/// of the measurements within max_radius_px, leaving larger holes invalid. Returns a new image.
cv::Mat FillDepthHoles(const cv::Mat& depth, int max_radius_px);

/// Per-pixel 3-D points in the camera optical frame (CV_32FC3, metres); invalid depth -> (0,0,0).
cv::Mat PointMap(const cv::Mat& depth, const CameraIntrinsics& intrinsics);

/// Mean 3-D point (camera optical frame, m) of the pixels of `mask` (CV_8U of box.size(), placed
/// at `box` in `depth`) that have depth, visiting every `step_px`-th row and column; nullopt when
/// none has. `median_depth` (optional) receives the median depth of those pixels, 0 without.
std::optional<Vec3> MeanSurfacePoint(const cv::Mat& mask, const cv::Rect& box, const cv::Mat& depth,
                                     const CameraIntrinsics& intrinsics, int step_px = 1,
                                     float* median_depth = nullptr);

/// Depth discontinuities: 255 where the pixel `span_px` away (right or down) differs by more than
/// abs_m + rel * z (both pixels marked), or where a pixel with depth borders one without. A span
/// of 2 also catches steps seen at a grazing angle, spread over two pixels. CV_8U.
cv::Mat DepthDiscontinuities(const cv::Mat& depth, double abs_m, double rel, int span_px = 1);

/// Unit surface normals from a point map (CV_32FC3), by central differences over `step_px`
/// pixels, oriented towards the camera; (0,0,0) where undefined (missing or discontinuous
/// neighbours, per `depth_jump_rel`).
cv::Mat SurfaceNormals(const cv::Mat& points, int step_px, double depth_jump_rel);

/// Concave creases: 255 at pixels where the surface folds inwards by more than `min_angle_deg`
/// between this pixel and the one `step_px` away (right or down), i.e. where two convex surfaces
/// meet (an object on a table, two boxes side by side). Uses the convexity criterion
/// (p_i - p_j) . (n_i - n_j) < 0 for a concave connection. CV_8U.
cv::Mat ConcaveCreases(const cv::Mat& points, const cv::Mat& normals, int step_px,
                       double min_angle_deg);

}  // namespace macsi::perception
