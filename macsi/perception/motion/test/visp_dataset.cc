#include "macsi/perception/motion/test/visp_dataset.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception::testing {

namespace fs = std::filesystem;

std::optional<fs::path> VispMbtDepthDir() {
  if (const char* env = std::getenv("MACSI_VISP_DATA")) {
    if (fs::exists(fs::path(env) / "mbt-depth")) return fs::path(env) / "mbt-depth";
  }
  const fs::path p = "/usr/share/visp-images-data/ViSP-images/mbt-depth";
  if (fs::exists(p / "Castle-simu") && fs::exists(p / "castel")) return p;
  return std::nullopt;
}

cv::Mat ReadVispDepthBin(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) Fail("cannot open ", path.string());
  uint32_t hw[2];
  f.read(reinterpret_cast<char*>(hw), sizeof(hw));
  if (!f || hw[0] == 0 || hw[1] == 0 || hw[0] > 10000 || hw[1] > 10000) Fail(path.string(), ": bad header");
  cv::Mat raw(static_cast<int>(hw[0]), static_cast<int>(hw[1]), CV_16U);
  f.read(reinterpret_cast<char*>(raw.data), static_cast<std::streamsize>(raw.total() * 2));
  if (!f) Fail(path.string(), ": truncated");
  return raw;
}

cv::Mat RegisterDepth(const cv::Mat& depth_m, const CameraIntrinsics& dk,
                      const std::array<double, 5>& dist, const Pose& colour_T_depth,
                      const CameraIntrinsics& ck) {
  cv::Mat out(ck.height, ck.width, CV_32F, cv::Scalar(0));
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (!(z[u] > 0)) continue;
      double x = (u - dk.cx) / dk.fx, y = (v - dk.cy) / dk.fy;
      const double r2 = x * x + y * y;
      const double f = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
      const double xd = x * f + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
      const double yd = y * f + 2 * p2 * x * y + p1 * (r2 + 2 * y * y);
      const Vec3 pc = colour_T_depth * Vec3(xd * z[u], yd * z[u], z[u]);
      if (pc.z() <= 0) continue;
      const double uc = ck.fx * pc.x() / pc.z() + ck.cx, vc = ck.fy * pc.y() / pc.z() + ck.cy;
      const int u0 = static_cast<int>(std::floor(uc)), v0 = static_cast<int>(std::floor(vc));
      for (int dv = 0; dv <= 1; ++dv)
        for (int du = 0; du <= 1; ++du) {
          const int uu = u0 + du, vv = v0 + dv;
          if (uu < 0 || vv < 0 || uu >= ck.width || vv >= ck.height) continue;
          float& o = out.at<float>(vv, uu);
          if (o == 0 || pc.z() < o) o = static_cast<float>(pc.z());
        }
    }
  }
  return out;
}

namespace {

std::string Numbered(const char* pattern, int i) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), pattern, i);
  return buf;
}

Pose ReadPose4x4(const fs::path& path) {
  std::ifstream f(path);
  if (!f) Fail("cannot open ", path.string());
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) f >> m(r, c);
  if (!f) Fail(path.string(), ": expected 16 numbers");
  Pose T;
  T.matrix() = m;
  return T;
}

CameraIntrinsics Intrinsics(double fx, double fy, double cx, double cy) {
  CameraIntrinsics k;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.width = 640;
  k.height = 480;
  return k;
}

cv::Mat GreyAsBgr(const fs::path& path) {
  cv::Mat g = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (g.empty()) Fail("cannot read ", path.string());
  cv::Mat bgr;
  cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace

CastleSimuFrame ReadCastleSimu(const fs::path& dir, int index) {
  const fs::path base = dir / "Castle-simu";
  CastleSimuFrame out;
  out.frame.bgr = GreyAsBgr(base / Numbered("Images/Image_%04d.pgm", index));
  cv::Mat raw = ReadVispDepthBin(base / Numbered("Depth/Depth_%04d.bin", index));
  cv::Mat depth;
  raw.convertTo(depth, CV_32F, 2.0 / 65536.0);  // far clipping 2 m maps to the 16-bit range
  const CameraIntrinsics k = Intrinsics(700, 700, 320, 240);
  Pose colour_T_depth = Pose::Identity();
  colour_T_depth.translation() = Vec3(0.05, 0, 0);  // depth_M_color has x = -0.05 m
  out.frame.depth = RegisterDepth(depth, k, {0, 0, 0, 0, 0}, colour_T_depth, k);
  out.frame.camera.intrinsics = k;
  out.frame.index = index;
  out.frame.time_s = index / 30.0;
  out.cMo = ReadPose4x4(base / Numbered("CameraPose/Camera_%03d.txt", index));
  return out;
}

RgbdFrame ReadCastel(const fs::path& dir, int index) {
  const fs::path base = dir / "castel";
  RgbdFrame f;
  f.bgr = GreyAsBgr(base / "castel" / Numbered("image_%04d.pgm", index));
  cv::Mat raw = ReadVispDepthBin(base / "castel" / Numbered("depth_image_%04d.bin", index));
  cv::Mat depth;
  raw.convertTo(depth, CV_32F, 0.000124986647);
  const CameraIntrinsics dk = Intrinsics(476.0536193848, 476.0534973145, 311.4845581055, 246.2832336426);
  const CameraIntrinsics ck = Intrinsics(615.1674804688, 615.1675415039, 312.1889953613, 243.4373779297);
  const Pose depth_T_colour = ReadPose4x4(base / "depth_M_color.txt");
  f.depth = RegisterDepth(depth, dk, {0.165056542, -0.0508309528, 0.00435937941, 0.00541406544, 0.250085592},
                          depth_T_colour.inverse(), ck);
  f.camera.intrinsics = ck;
  f.index = index;
  f.time_s = index / 30.0;
  return f;
}

Pose ReadCastelInitialPose(const fs::path& dir) {
  std::ifstream f(dir / "castel" / "chateau.0.pos");
  double v[6];
  for (double& x : v) f >> x;
  if (!f) Fail("cannot read chateau.0.pos");
  const Vec3 tu(v[3], v[4], v[5]);
  Pose T = Pose::Identity();
  const double angle = tu.norm();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, tu / angle).toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}

cv::Mat ReadPolygonMask(const fs::path& path, cv::Size size) {
  std::ifstream f(path);
  if (!f) Fail("cannot open ", path.string());
  std::vector<cv::Point> poly;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    int x, y;
    if (is >> x >> y) poly.emplace_back(x, y);
  }
  if (poly.size() < 3) Fail(path.string(), ": a polygon needs at least 3 vertices");
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  cv::fillPoly(m, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
  return m;
}

fs::path TestdataDir() {
  if (const char* env = std::getenv("MACSI_SOURCE_DIR")) return fs::path(env) / "macsi/perception/motion/testdata";
  return fs::path(MACSI_MOTION_TESTDATA_DIR);
}

}  // namespace macsi::perception::testing
