#include "macsi/perception/motion/frame_sources.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

namespace fs = std::filesystem;

CameraIntrinsics DefaultIntrinsics(int width, int height) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 525.0 * width / 640.0;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

namespace {

bool IsImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" ||
         ext == ".pgm" || ext == ".tif" || ext == ".tiff";
}

// The camera for a frame: camera.json when given (its size completed from the image), else the
// default intrinsics.
CameraModel CameraFor(const std::optional<CameraModel>& given, cv::Size size) {
  CameraModel cam = given ? *given : CameraModel{DefaultIntrinsics(size.width, size.height), Pose::Identity()};
  if (cam.intrinsics.width == 0) cam.intrinsics.width = size.width;
  if (cam.intrinsics.height == 0) cam.intrinsics.height = size.height;
  if (cam.intrinsics.width != size.width || cam.intrinsics.height != size.height)
    Fail("camera.json is for ", cam.intrinsics.width, "x", cam.intrinsics.height, " images, frames are ",
         size.width, "x", size.height);
  return cam;
}

cv::Mat ReadDepthFor(const fs::path& path, cv::Size size) {
  if (!fs::exists(path)) return cv::Mat();
  cv::Mat d = ReadDepthPng(path);
  if (d.size() != size) Fail(path.string(), ": depth is ", d.cols, "x", d.rows, ", colour is ", size.width, "x", size.height);
  return d;
}

}  // namespace

ImageFolderSource::ImageFolderSource(const fs::path& dir, const FrameSourceOptions& options)
    : dir_(dir), options_(options) {
  if (!fs::is_directory(dir)) Fail("images source: ", dir.string(), " is not a folder");
  const fs::path colour_dir = fs::is_directory(dir / "rgb") ? dir / "rgb" : dir;
  for (const auto& entry : fs::directory_iterator(colour_dir))
    if (entry.is_regular_file() && IsImage(entry.path())) files_.push_back(entry.path());
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) Fail("images source: no colour images in ", colour_dir.string());
  if (options.depth_dir) {
    if (!fs::is_directory(*options.depth_dir)) Fail("depth folder ", options.depth_dir->string(), " does not exist");
    depth_dir_ = options.depth_dir;
  } else if (fs::is_directory(dir / "depth")) {
    depth_dir_ = dir / "depth";
  }
  const std::optional<fs::path> cam = options.camera_json ? options.camera_json
                                      : fs::exists(dir / "camera.json") ? std::optional<fs::path>(dir / "camera.json")
                                                                         : std::nullopt;
  if (cam) camera_ = ReadCameraJson(*cam);
  next_ = std::max<int64_t>(0, options.first_frame);
}

std::string ImageFolderSource::FrameName(int64_t index) const {
  if (index < 0 || index >= size()) return "";
  return files_[index].stem().string();
}

std::optional<RgbdFrame> ImageFolderSource::Next() {
  if (next_ >= size() || (options_.last_frame >= 0 && next_ > options_.last_frame)) return std::nullopt;
  const fs::path& file = files_[next_];
  RgbdFrame f;
  f.bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (f.bgr.empty()) Fail("cannot read image ", file.string());
  if (depth_dir_) f.depth = ReadDepthFor(*depth_dir_ / (file.stem().string() + ".png"), f.bgr.size());
  f.camera = CameraFor(camera_, f.bgr.size());
  f.index = next_;
  f.time_s = next_ / (options_.fps > 0 ? options_.fps : 30.0);
  ++next_;
  return f;
}

std::string ImageFolderSource::Describe() const { return "images:" + dir_.string(); }

VideoFileSource::VideoFileSource(const fs::path& path, const FrameSourceOptions& options)
    : path_(path), options_(options) {
  if (!fs::exists(path)) Fail("video source: ", path.string(), " does not exist");
  if (!capture_.open(path.string())) Fail("video source: cannot open ", path.string());
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = options.fps > 0 ? options.fps : (fps > 0 ? fps : 30.0);
  if (options.depth_dir && !fs::is_directory(*options.depth_dir))
    Fail("depth folder ", options.depth_dir->string(), " does not exist");
  if (options.camera_json) camera_ = ReadCameraJson(*options.camera_json);
  cv::Mat skip;
  while (next_ < options.first_frame && capture_.read(skip)) ++next_;
}

std::string VideoFileSource::FrameName(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "frame_%06lld", static_cast<long long>(index));
  return buf;
}

std::optional<RgbdFrame> VideoFileSource::Next() {
  if (options_.last_frame >= 0 && next_ > options_.last_frame) return std::nullopt;
  RgbdFrame f;
  if (!capture_.read(f.bgr) || f.bgr.empty()) return std::nullopt;
  if (f.bgr.type() != CV_8UC3) {
    cv::Mat c;
    cv::cvtColor(f.bgr, c, f.bgr.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
    f.bgr = c;
  }
  if (options_.depth_dir) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%06lld.png", static_cast<long long>(next_));
    f.depth = ReadDepthFor(*options_.depth_dir / buf, f.bgr.size());
  }
  f.camera = CameraFor(camera_, f.bgr.size());
  f.index = next_;
  f.time_s = next_ / fps_;
  ++next_;
  return f;
}

std::string VideoFileSource::Describe() const { return "video:" + path_.string(); }

}  // namespace macsi::perception
