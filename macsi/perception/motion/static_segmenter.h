#pragma once
/// Segments what stands on the table when the scene is immobile (the pre/post moments of an
/// action), from depth and colour. Objects are what rises above the table plane, cut apart along
/// depth discontinuities and concave creases (where two convex surfaces meet: touching, stacked,
/// partly occluded objects), plus flat objects that barely rise above the table but differ from
/// its colours. Works on real Kinect-like depth (holes, noise): small holes are filled, large ones
/// are decided by colour.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/plane_fit.h"

namespace macsi::perception {

struct StaticSegmenterConfig {
  double min_height_m = 0.005;      ///< above the table plane: object, metres
  double min_height_per_m2 = 0.004; ///< ... plus this times depth^2 (noise grows with depth)
  double max_height_m = 0.6;        ///< higher points are not on the table, metres
  double depth_jump_m = 0.008;      ///< a neighbour deeper by more than this + depth_jump_rel * z
  double depth_jump_rel = 0.01;     ///<   is across a discontinuity
  int depth_jump_span_px = 2;       ///< pixels over which a depth jump is measured
  int normal_step_px = 3;           ///< normals by differences over this many pixels
  double concave_angle_deg = 30;    ///< concave creases sharper than this separate surfaces
  int smooth_px = 5;                ///< median filter of the depth before normals (odd, 0 = off)
  int min_area_px = 120;            ///< smaller segments are merged into a neighbour or dropped
  bool flat_objects = true;         ///< look for flat objects by colour on the table
  double table_colour_coverage = 0.9;  ///< colours covering this share of the table are "table"
  int flat_min_area_px = 300;       ///< flat objects smaller than this are ignored
  int grow_iterations = 6;          ///< boundary pixels given back to their segments
  /// Large depth holes next to a segment are given to it where the colour continues smoothly
  /// (dark or shiny surfaces the sensor misses): up to this many pixels from it, and while the
  /// colour step between neighbours stays below hole_colour_step and the colour within
  /// hole_colour_range of the segment's edge where the growth started (grey levels).
  int hole_grow_px = 60;
  double hole_colour_step = 12;
  double hole_colour_range = 30;
  /// Only what stands over the table's footprint (the convex hull of the table pixels on the
  /// plane, grown by this margin) is segmented; negative disables the footprint test, metres.
  double footprint_margin_m = 0.03;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("min_height_m", &min_height_m);
    a->Visit("min_height_per_m2", &min_height_per_m2);
    a->Visit("max_height_m", &max_height_m);
    a->Visit("depth_jump_m", &depth_jump_m);
    a->Visit("depth_jump_rel", &depth_jump_rel);
    a->Visit("depth_jump_span_px", &depth_jump_span_px);
    a->Visit("normal_step_px", &normal_step_px);
    a->Visit("concave_angle_deg", &concave_angle_deg);
    a->Visit("smooth_px", &smooth_px);
    a->Visit("min_area_px", &min_area_px);
    a->Visit("flat_objects", &flat_objects);
    a->Visit("table_colour_coverage", &table_colour_coverage);
    a->Visit("flat_min_area_px", &flat_min_area_px);
    a->Visit("grow_iterations", &grow_iterations);
    a->Visit("hole_grow_px", &hole_grow_px);
    a->Visit("hole_colour_step", &hole_colour_step);
    a->Visit("hole_colour_range", &hole_colour_range);
    a->Visit("footprint_margin_m", &footprint_margin_m);
  }
};

/// One static proto-object.
struct StaticSegment {
  cv::Mat mask;                    ///< CV_8U, image size, 255 inside
  cv::Rect box;                    ///< bounding box, pixels
  int area_px = 0;
  std::optional<Vec3> centroid_camera;  ///< mean of the visible surface points, camera frame, m
  double max_height_m = 0;         ///< highest point above the table
  bool flat = false;               ///< found by colour only (thin, flat object)
  bool touches_border = false;     ///< the segment reaches the image border (partly out of view)
};

/// Segments the objects standing on `table` (camera frame) in `depth` (CV_32F metres, holes
/// allowed) and `bgr`. `region` (CV_8U, optional) restricts the pixels considered (e.g. to what
/// is not moving). Segments are ordered by decreasing area.
std::vector<StaticSegment> SegmentStaticScene(const cv::Mat& bgr, const cv::Mat& depth,
                                              const CameraIntrinsics& intrinsics, const Plane& table,
                                              const StaticSegmenterConfig& config,
                                              const cv::Mat& region = cv::Mat());

}  // namespace macsi::perception
