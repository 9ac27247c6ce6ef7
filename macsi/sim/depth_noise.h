#pragma once
/// A Kinect-like (structured light, first generation) depth noise model.
///
/// Depth is converted to disparity d = f b / z (f: focal length in pixels, b: baseline), given
/// Gaussian noise whose depth-domain standard deviation follows the axial model of Nguyen, Izadi
/// and Lovell (3DIMPVT 2012): sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2 metres; quantised to
/// 1/8 pixel of disparity as the sensor's correlator does (steps grow with z^2, about 3 mm at 1 m);
/// pixels outside the sensor range are dropped; at depth discontinuities the pixels on the far
/// side of the edge lose their depth (the projector's shadow) with a probability, and a small
/// share of pixels drop out at random.

#include <cstdint>

#include <opencv2/core.hpp>

namespace macsi::sim {

struct DepthNoiseConfig {
  double baseline_m = 0.075;         ///< projector-camera baseline
  double disparity_step_px = 0.125;  ///< disparity quantisation (1/8 px)
  double sigma_offset_m = 0.0012;    ///< sigma_z = offset + quad * (z - z0)^2
  double sigma_quadratic = 0.0019;   ///< per m
  double sigma_z0_m = 0.4;
  double min_range_m = 0.45;  ///< nearer pixels have no depth
  double max_range_m = 4.0;   ///< farther pixels have no depth
  double edge_jump_m = 0.02;  ///< a depth step larger than this between neighbours is an edge
  int edge_width_px = 2;      ///< width of the shadow band on the far side of an edge
  double edge_drop_probability = 0.6;
  double random_drop_probability = 0.002;
};

/// Applies the noise model in place to a CV_32F metric depth image (0 = no depth).
/// Deterministic in (depth, fx, seed).
void ApplyDepthNoise(cv::Mat& depth_m, double fx_px, uint64_t seed, const DepthNoiseConfig& config = {});

}  // namespace macsi::sim
