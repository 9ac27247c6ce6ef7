#include "macsi/perception/motion/depth_geometry.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

std::optional<Vec3> MeanSurfacePoint(const cv::Mat& mask, const cv::Rect& box, const cv::Mat& depth,
                                     const CameraIntrinsics& intrinsics, int step_px, float* median_depth) {
  if (median_depth) *median_depth = 0;
  if (depth.empty()) return std::nullopt;
  Vec3 sum = Vec3::Zero();
  std::vector<float> zs;
  for (int v = 0; v < mask.rows; v += step_px) {
    const uint8_t* m = mask.ptr<uint8_t>(v);
    const float* z = depth.ptr<float>(box.y + v) + box.x;
    for (int u = 0; u < mask.cols; u += step_px) {
      if (!m[u] || !(z[u] > 0)) continue;
      sum += intrinsics.BackProject(box.x + u, box.y + v, z[u]);
      zs.push_back(z[u]);
    }
  }
  if (zs.empty()) return std::nullopt;
  if (median_depth) {
    std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
    *median_depth = zs[zs.size() / 2];
  }
  return sum / static_cast<double>(zs.size());
}

cv::Mat FillDepthHoles(const cv::Mat& depth, int max_radius_px) {
  MACSI_CHECK(depth.type() == CV_32F);
  cv::Mat out = depth.clone();
  if (max_radius_px <= 0) return out;
  const cv::Mat invalid = depth <= 0;
  if (cv::countNonZero(invalid) == 0) return out;
  // holes that survive an opening by a (2r+1) square are large: left alone
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * max_radius_px + 1, 2 * max_radius_px + 1));
  cv::Mat large;
  cv::morphologyEx(invalid, large, cv::MORPH_OPEN, square);
  const cv::Mat small = invalid & ~large;
  // small holes are filled from their rim inwards, one ring per pass, each pixel with the mean
  // of its measured (or already filled) 3x3 neighbours
  cv::Mat todo = small.clone();
  for (int pass = 0; pass <= max_radius_px && cv::countNonZero(todo) > 0; ++pass) {
    cv::Mat valid, sum, count;
    cv::Mat(out > 0).convertTo(valid, CV_32F, 1.0 / 255.0);
    cv::boxFilter(out, sum, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    cv::boxFilter(valid, count, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    for (int v = 0; v < out.rows; ++v) {
      float* o = out.ptr<float>(v);
      const float* su = sum.ptr<float>(v);
      const float* c = count.ptr<float>(v);
      uint8_t* t = todo.ptr<uint8_t>(v);
      for (int u = 0; u < out.cols; ++u)
        if (t[u] && c[u] > 0.5f) {
          o[u] = su[u] / c[u];
          t[u] = 0;
        }
    }
  }
  return out;
}

cv::Mat PointMap(const cv::Mat& depth, const CameraIntrinsics& k) {
  MACSI_CHECK(depth.type() == CV_32F);
  cv::Mat pts(depth.size(), CV_32FC3);
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    cv::Vec3f* p = pts.ptr<cv::Vec3f>(v);
    const float yv = (v - cy) * ify;
    for (int u = 0; u < depth.cols; ++u) {
      const float d = z[u] > 0 ? z[u] : 0.f;
      p[u] = cv::Vec3f((u - cx) * ifx * d, yv * d, d);
    }
  }
  return pts;
}

cv::Mat DepthDiscontinuities(const cv::Mat& depth, double abs_m, double rel, int span_px) {
  MACSI_CHECK(depth.type() == CV_32F);
  const int s = std::max(1, span_px);
  const int w = depth.cols, h = depth.rows;
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8U);
  const cv::Mat valid = depth > 0;
  // a measured pixel next to a missing one
  cv::Mat missing_near;
  cv::dilate(~valid, missing_near, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  edges = valid & missing_near;
  // jumps between pixels s apart, horizontally then vertically: both ends and the pixels between
  auto jumps = [&](cv::Rect ra, cv::Rect rb, cv::Point step) {
    const cv::Mat a = depth(ra), b = depth(rb);
    cv::Mat diff, lo, thr;
    cv::absdiff(a, b, diff);
    cv::min(a, b, lo);
    lo.convertTo(thr, CV_32F, rel, abs_m);
    const cv::Mat jump = (diff > thr) & valid(ra) & valid(rb);
    for (int k = 0; k <= s; ++k) edges(ra + step * k) |= jump;
  };
  if (w > s) jumps(cv::Rect(0, 0, w - s, h), cv::Rect(s, 0, w - s, h), cv::Point(1, 0));
  if (h > s) jumps(cv::Rect(0, 0, w, h - s), cv::Rect(0, s, w, h - s), cv::Point(0, 1));
  return edges;
}

cv::Mat SurfaceNormals(const cv::Mat& points, int step_px, double depth_jump_rel) {
  MACSI_CHECK(points.type() == CV_32FC3);
  const int s = std::max(1, step_px);
  const float rel = static_cast<float>(depth_jump_rel);
  cv::Mat normals = cv::Mat::zeros(points.size(), CV_32FC3);
  const int w = points.cols, h = points.rows;
  auto ok = [&](const cv::Vec3f& c, const cv::Vec3f& o) {
    return o[2] > 0 && std::abs(o[2] - c[2]) <= rel * c[2] * s;
  };
  for (int v = 0; v < h; ++v) {
    const cv::Vec3f* row = points.ptr<cv::Vec3f>(v);
    const cv::Vec3f* up = v - s >= 0 ? points.ptr<cv::Vec3f>(v - s) : nullptr;
    const cv::Vec3f* dn = v + s < h ? points.ptr<cv::Vec3f>(v + s) : nullptr;
    cv::Vec3f* n = normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < w; ++u) {
      const cv::Vec3f& c = row[u];
      if (!(c[2] > 0)) continue;
      // tangent along u: central difference when both sides are on the surface, else one-sided
      const bool l = u - s >= 0 && ok(c, row[u - s]);
      const bool r = u + s < w && ok(c, row[u + s]);
      const bool t = up && ok(c, up[u]);
      const bool b = dn && ok(c, dn[u]);
      if (!(l || r) || !(t || b)) continue;
      const cv::Vec3f du = (r ? row[u + s] : c) - (l ? row[u - s] : c);
      const cv::Vec3f dv = (b ? dn[u] : c) - (t ? up[u] : c);
      cv::Vec3f nn = dv.cross(du);
      const float len = std::sqrt(nn.dot(nn));
      if (len <= 0) continue;
      nn *= 1.f / len;
      if (nn.dot(c) > 0) nn = -nn;
      n[u] = nn;
    }
  }
  return normals;
}

cv::Mat ConcaveCreases(const cv::Mat& points, const cv::Mat& normals, int step_px,
                       double min_angle_deg) {
  MACSI_CHECK(points.type() == CV_32FC3 && normals.type() == CV_32FC3);
  cv::Mat creases = cv::Mat::zeros(points.size(), CV_8U);
  // pairs 2*step apart, so that neither normal straddles the crease
  const int s = 2 * std::max(1, step_px);
  const float cos_min = static_cast<float>(std::cos(min_angle_deg * M_PI / 180.0));
  const float kappa_min = static_cast<float>(std::sin(min_angle_deg * M_PI / 360.0));
  const int w = points.cols, h = points.rows;
  auto concave = [&](const cv::Vec3f& pi, const cv::Vec3f& ni, const cv::Vec3f& pj,
                     const cv::Vec3f& nj) {
    if (!(pi[2] > 0) || !(pj[2] > 0)) return false;
    if (ni.dot(ni) < 0.5f || nj.dot(nj) < 0.5f) return false;
    if (ni.dot(nj) > cos_min) return false;
    const cv::Vec3f d = pi - pj;
    const float len = std::sqrt(d.dot(d));
    if (len <= 0) return false;
    return d.dot(ni - nj) < -kappa_min * len;
  };
  for (int v = 0; v < h; ++v) {
    const cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
    const cv::Vec3f* n = normals.ptr<cv::Vec3f>(v);
    uint8_t* c = creases.ptr<uint8_t>(v);
    for (int u = 0; u + s < w; ++u) {
      if (concave(p[u], n[u], p[u + s], n[u + s]))
        for (int k = 1; k < s; ++k) c[u + k] = 255;
    }
    if (v + s < h) {
      const cv::Vec3f* pd = points.ptr<cv::Vec3f>(v + s);
      const cv::Vec3f* nd = normals.ptr<cv::Vec3f>(v + s);
      for (int u = 0; u < w; ++u) {
        if (concave(p[u], n[u], pd[u], nd[u]))
          for (int k = 1; k < s; ++k) creases.at<uint8_t>(v + k, u) = 255;
      }
    }
  }
  return creases;
}

}  // namespace macsi::perception
