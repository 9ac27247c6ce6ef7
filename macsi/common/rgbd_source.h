#pragma once
/// Where frames come from: the simulated camera, an image folder, a video file or a recorded
/// session. Perception never knows which.

#include <optional>
#include <string>

#include "macsi/common/rgbd_frame.h"

namespace macsi {

class RgbdSource {
 public:
  virtual ~RgbdSource() = default;
  /// The next frame, or nullopt when the source is exhausted.
  virtual std::optional<RgbdFrame> Next() = 0;
  /// A short human-readable description ("images:/path", "sim:scene.yaml", ...).
  virtual std::string Describe() const = 0;
};

}  // namespace macsi
