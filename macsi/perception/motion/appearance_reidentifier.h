#pragma once
/// The hook through which an appearance model helps the entity tracker re-identify an entity
/// that comes back after being lost (occluded, carried out of view, moved while unseen). Motion
/// perception does not depend on any appearance implementation: the appearance module (or a
/// test) implements this interface and hands it to the tracker at construction.

#include <optional>

#include <opencv2/core.hpp>

#include "macsi/common/rgbd_frame.h"

namespace macsi::perception {

class AppearanceReidentifier {
 public:
  virtual ~AppearanceReidentifier() = default;

  /// Similarity in [0, 1] between the pixels of `frame` under `mask` (CV_8U, image size, 255 =
  /// candidate) and what is known of entity `entity_id`'s appearance; nullopt when nothing is
  /// known about that entity. Called only for candidates that position alone cannot resolve.
  virtual std::optional<double> Similarity(const RgbdFrame& frame, const cv::Mat& mask,
                                           int entity_id) const = 0;
};

}  // namespace macsi::perception
