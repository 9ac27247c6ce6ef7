#pragma once
/// Mid-features: pairs and triples of neighbouring low-level features with their quantised local
/// geometry, the units a view is made of (paper §II-D).
///
/// Kinds of mid-feature, each a 64-bit key hashed from its words and geometry bins:
///  - keypoint pair: a keypoint, one of its k nearest keypoints, the neighbour's direction in the
///    keypoint's own frame (rotation invariant), its log distance in keypoint scales, their
///    relative orientation;
///  - keypoint triple: a keypoint and two of its nearest neighbours, ordered by direction, with
///    both directions;
///  - colour pair / colour triple: adjacent superpixels (a triangle of mutually adjacent ones)
///    with the quantised direction between their centroids in the image;
///  - keypoint-colour pair: a keypoint word with the colour word of the superpixel under it.
/// A low-level feature may carry several words (soft assignment at recognition); every
/// combination of words makes a key.

#include <array>
#include <cstdint>
#include <vector>

#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/perception/appearance/low_level_features.h"

namespace macsi::appearance {

enum class MidFeatureKind : uint8_t {
  kKeypointPair = 1,
  kKeypointTriple = 2,
  kColourPair = 3,
  kColourTriple = 4,
  kKeypointColour = 5,
};

/// One mid-feature occurrence.
struct MidFeature {
  uint64_t key = 0;
  float weight = 1;  ///< vote weight (1 for hard word assignment)
  MidFeatureKind kind = MidFeatureKind::kKeypointPair;
  /// Low-level features it is made of: keypoint i is i, superpixel s is num_keypoints + s; -1
  /// when unused.
  std::array<int32_t, 3> members{-1, -1, -1};
};

/// The words of each low-level feature (several with soft assignment).
struct FeatureWords {
  std::vector<std::vector<uint32_t>> keypoint;    ///< per keypoint, nearest first
  std::vector<std::vector<uint32_t>> superpixel;  ///< per superpixel, nearest first
};

/// All mid-features of one view.
std::vector<MidFeature> ComputeMidFeatures(const LowLevelFeatures& features, const FeatureWords& words,
                                           const MidFeatureConfig& config);

}  // namespace macsi::appearance
