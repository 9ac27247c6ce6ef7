#include "macsi/common/rgbd_frame.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

namespace macsi {

namespace fs = std::filesystem;
using nlohmann::json;

void WriteCameraJson(const fs::path& path, const CameraModel& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  json j;
  j["fx"] = k.fx;
  j["fy"] = k.fy;
  j["cx"] = k.cx;
  j["cy"] = k.cy;
  j["width"] = k.width;
  j["height"] = k.height;
  j["T_robot_camera"] = ToRowMajor(camera.T_robot_camera);
  WriteFileAtomic(path, j.dump(2) + "\n");
}

CameraModel ReadCameraJson(const fs::path& path) {
  json j;
  try {
    j = json::parse(ReadFile(path));
  } catch (const json::parse_error& e) {
    Fail(path.string(), ": not valid JSON: ", e.what());
  }
  CameraModel cam;
  auto num = [&](const char* key) -> double {
    if (!j.contains(key) || !j[key].is_number()) Fail(path.string(), ": missing number '", key, "'");
    return j[key].get<double>();
  };
  cam.intrinsics.fx = num("fx");
  cam.intrinsics.fy = num("fy");
  cam.intrinsics.cx = num("cx");
  cam.intrinsics.cy = num("cy");
  cam.intrinsics.width = j.value("width", 0);
  cam.intrinsics.height = j.value("height", 0);
  if (cam.intrinsics.fx <= 0 || cam.intrinsics.fy <= 0) Fail(path.string(), ": fx and fy must be > 0");
  if (j.contains("T_robot_camera")) {
    const json& t = j["T_robot_camera"];
    if (!t.is_array() || t.size() != 16) Fail(path.string(), ": T_robot_camera must hold 16 numbers (row-major 4x4)");
    std::array<double, 16> a{};
    for (int i = 0; i < 16; ++i) a[i] = t[i].get<double>();
    cam.T_robot_camera = FromRowMajor(a);
  }
  return cam;
}

cv::Mat DepthToMillimetres(const cv::Mat& depth_m) {
  MACSI_CHECK(depth_m.type() == CV_32F);
  cv::Mat mm(depth_m.size(), CV_16U);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* s = depth_m.ptr<float>(r);
    uint16_t* d = mm.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const float v = s[c] * 1000.0f + 0.5f;
      d[c] = (std::isfinite(v) && v >= 1.0f && v < 65535.5f) ? static_cast<uint16_t>(v) : 0;
    }
  }
  return mm;
}

cv::Mat DepthFromMillimetres(const cv::Mat& depth_mm) {
  MACSI_CHECK(depth_mm.type() == CV_16U);
  cv::Mat m;
  depth_mm.convertTo(m, CV_32F, 1e-3);
  return m;
}

void WriteDepthPng(const fs::path& path, const cv::Mat& depth_m) {
  if (!cv::imwrite(path.string(), DepthToMillimetres(depth_m))) Fail("cannot write ", path.string());
}

namespace {

// cv::imread of a file that is not there logs a warning of its own before returning nothing:
// the missing file is reported here instead, as the one error.
cv::Mat ReadImage(const fs::path& path, int flags, const char* what) {
  if (!fs::exists(path)) Fail("cannot read ", what, " ", path.string(), ": no such file");
  cv::Mat m = cv::imread(path.string(), flags);
  if (m.empty()) Fail("cannot read ", what, " ", path.string(), ": not a readable image");
  return m;
}

}  // namespace

cv::Mat ReadDepthPng(const fs::path& path) {
  cv::Mat mm = ReadImage(path, cv::IMREAD_UNCHANGED, "depth image");
  if (mm.type() != CV_16U) Fail(path.string(), ": depth must be a 16-bit single-channel PNG in millimetres");
  return DepthFromMillimetres(mm);
}

cv::Mat DepthVisualisation(const cv::Mat& depth_m, double near_m, double far_m) {
  cv::Mat valid = depth_m > 0;
  if (near_m <= 0 || far_m <= near_m) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(depth_m, &lo, &hi, nullptr, nullptr, valid);
    near_m = lo;
    far_m = hi > lo ? hi : lo + 1;
  }
  cv::Mat grey;
  depth_m.convertTo(grey, CV_8U, -255.0 / (far_m - near_m), 255.0 * far_m / (far_m - near_m));
  cv::Mat vis;
  cv::applyColorMap(grey, vis, cv::COLORMAP_JET);
  vis.setTo(cv::Scalar(0, 0, 0), ~valid);
  return vis;
}

void WriteRgbdFrame(const fs::path& dir, const RgbdFrame& frame) {
  EnsureDirectory(dir);
  if (!cv::imwrite((dir / "rgb.png").string(), frame.bgr)) Fail("cannot write ", (dir / "rgb.png").string());
  if (frame.has_depth()) {
    WriteDepthPng(dir / "depth.png", frame.depth);
    cv::imwrite((dir / "depth_vis.png").string(), DepthVisualisation(frame.depth));
  }
  WriteCameraJson(dir / "camera.json", frame.camera);
}

RgbdFrame ReadRgbdFrame(const fs::path& dir) {
  RgbdFrame f;
  const fs::path rgb = dir / "rgb.png";
  f.bgr = ReadImage(rgb, cv::IMREAD_COLOR, "colour image");
  if (fs::exists(dir / "depth.png")) f.depth = ReadDepthPng(dir / "depth.png");
  if (fs::exists(dir / "camera.json")) f.camera = ReadCameraJson(dir / "camera.json");
  return f;
}

}  // namespace macsi
