#pragma once
/// RgbdSource implementations for recorded data: a folder of images (optionally with depth and a
/// camera.json) and a video file. The simulated camera is another implementation, elsewhere.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "macsi/common/rgbd_frame.h"
#include "macsi/common/rgbd_source.h"

namespace macsi::perception {

struct FrameSourceOptions {
  /// Folder of depth images (16-bit PNG, millimetres) named like the colour frames (image
  /// folders: same file stem; videos: the 0-based frame index on 6 digits, "000042.png").
  std::optional<std::filesystem::path> depth_dir;
  /// camera.json (fx, fy, cx, cy[, width, height, T_robot_camera]); else a default camera.
  std::optional<std::filesystem::path> camera_json;
  double fps = 0;          ///< frame rate for time stamps; 0 = the video's own, else 30
  int64_t first_frame = 0; ///< frames before this index are skipped
  int64_t last_frame = -1; ///< frames after this index are not read (-1 = to the end)
};

/// A Kinect-like default when no camera.json is given: f = 525 px scaled to the image width,
/// principal point at the centre, pose unknown (identity).
CameraIntrinsics DefaultIntrinsics(int width, int height);

/// A folder holding `rgb/` (or the colour images directly: png, jpg, jpeg, bmp, ppm, pgm, tif),
/// optionally `depth/` with 16-bit millimetre PNGs of the same file names and `camera.json`.
/// Frames come in file-name order; frame i is stamped i / fps seconds.
class ImageFolderSource : public RgbdSource {
 public:
  explicit ImageFolderSource(const std::filesystem::path& dir, const FrameSourceOptions& options = {});
  std::optional<RgbdFrame> Next() override;
  std::string Describe() const override;

  /// File stem of frame `index` ("" when out of range).
  std::string FrameName(int64_t index) const;
  int64_t size() const { return static_cast<int64_t>(files_.size()); }

 private:
  std::filesystem::path dir_;
  FrameSourceOptions options_;
  std::vector<std::filesystem::path> files_;
  std::optional<std::filesystem::path> depth_dir_;
  std::optional<CameraModel> camera_;
  int64_t next_ = 0;
};

/// A video file read with OpenCV (FFmpeg). Frames have no depth unless depth_dir is given.
class VideoFileSource : public RgbdSource {
 public:
  explicit VideoFileSource(const std::filesystem::path& path, const FrameSourceOptions& options = {});
  std::optional<RgbdFrame> Next() override;
  std::string Describe() const override;

  /// "frame_000042" for frame index 42.
  static std::string FrameName(int64_t index);

 private:
  std::filesystem::path path_;
  FrameSourceOptions options_;
  cv::VideoCapture capture_;
  std::optional<CameraModel> camera_;
  double fps_ = 30;
  int64_t next_ = 0;
};

}  // namespace macsi::perception
