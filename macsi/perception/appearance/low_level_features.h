#pragma once
/// Low-level features of one object view: keypoints with descriptors (SIFT by default, ORB as an
/// option) and superpixels with their mean CIELab colour. The object is cut out of the input
/// image by its mask and rescaled to a normalised crop, so the features of an object are
/// comparable whatever its size in the image.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/perception/appearance/appearance_config.h"

namespace macsi::appearance {

/// What the appearance module looks at: one image and the mask of the entity in it (a crop or a
/// whole 640×480 frame; the module crops it).
struct AppearanceInput {
  cv::Mat bgr;    ///< CV_8UC3 BGR image (CV_8UC1 grey accepted)
  cv::Mat mask;   ///< CV_8UC1, nonzero on the entity; empty means the whole image
  cv::Mat depth;  ///< optional CV_32F depth along the optical axis, metres (0 = none), size of bgr
};

/// A keypoint. Positions are given both in the input image and in the normalised crop.
struct Keypoint {
  float x = 0, y = 0;    ///< position in the input image, pixels
  float cx = 0, cy = 0;  ///< position in the normalised crop, pixels
  float scale = 0;       ///< diameter of the keypoint's region, crop pixels
  float angle = 0;       ///< orientation, radians, image axes (x right, y down)
};

/// A superpixel inside the mask.
struct Superpixel {
  float x = 0, y = 0;           ///< centroid of its in-mask pixels in the input image, pixels
  float cx = 0, cy = 0;         ///< the same centroid in the normalised crop, pixels
  float area = 0;               ///< in-mask pixels, crop pixels²
  cv::Vec3f lab;                ///< mean CIELab colour (L in 0..100, a and b about -128..127)
  std::vector<int32_t> neighbours;  ///< indices of adjacent kept superpixels
};

struct LowLevelFeatures {
  KeypointType keypoint_type = KeypointType::kSift;
  std::vector<Keypoint> keypoints;
  cv::Mat descriptors;  ///< CV_32F, one row per keypoint (RootSIFT or ORB bits as 0/1)
  std::vector<Superpixel> superpixels;
  std::vector<int32_t> keypoint_superpixel;  ///< superpixel under each keypoint, -1 if none

  int num_features() const {
    return static_cast<int>(keypoints.size() + superpixels.size());
  }
};

/// Descriptor length of a keypoint type (128 for SIFT, 256 for ORB).
int DescriptorDim(KeypointType type);

/// Another sampling of the same crop, for learning: its pixel centres phase input pixels off,
/// and turned by turn_deg about the crop's centre.
struct CropResampling {
  cv::Point2d phase{0, 0};
  double turn_deg = 0;
  bool identity() const { return phase == cv::Point2d(0, 0) && turn_deg == 0; }
};

/// Extracts the features of the entity under input.mask. Throws macsi::Error on malformed
/// input (wrong types or sizes). An empty mask region gives no features.
/// resampling samples the crop otherwise (crop.learn_*); it applies to an enlarged crop off the
/// pixel lattice only and is ignored otherwise.
LowLevelFeatures ExtractLowLevelFeatures(const AppearanceInput& input, const AppearanceConfig& config,
                                         const CropResampling& resampling = {});

/// The features whose position in the input image falls on a nonzero pixel of mask (inside =
/// true) or on a zero pixel (inside = false); adjacency and keypoint-superpixel links are
/// remapped, links to dropped features removed.
LowLevelFeatures SelectByMask(const LowLevelFeatures& features, const cv::Mat& mask, bool inside);

/// The features flagged true (one flag per keypoint, one per superpixel).
LowLevelFeatures SelectFeatures(const LowLevelFeatures& features, const std::vector<bool>& keep_keypoints,
                                const std::vector<bool>& keep_superpixels);

}  // namespace macsi::appearance
