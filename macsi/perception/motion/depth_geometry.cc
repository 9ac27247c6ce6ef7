#include "macsi/perception/motion/depth_geometry.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

cv::Mat FillDepthHoles(const cv::Mat& depth, int max_radius_px) {
  MACSI_CHECK(depth.type() == CV_32F);
  cv::Mat out = depth.clone();
  if (max_radius_px <= 0) return out;
  cv::Mat invalid = depth <= 0;
  if (cv::countNonZero(invalid) == 0) return out;

  // only holes whose every pixel lies within max_radius_px of a measurement are filled
  cv::Mat dist;
  cv::distanceTransform(invalid, dist, cv::DIST_L2, 3);
  cv::Mat labels;
  const int n = cv::connectedComponents(invalid, labels, 8, CV_32S);
  std::vector<float> max_dist(n, 0.f);
  for (int v = 0; v < depth.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    const float* d = dist.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (l[u] > 0) max_dist[l[u]] = std::max(max_dist[l[u]], d[u]);
  }

  // grow the measurements into the small holes, one ring per pass
  for (int pass = 0; pass < max_radius_px + 1; ++pass) {
    cv::Mat valid;
    cv::Mat(out > 0).convertTo(valid, CV_32F, 1.0 / 255.0);
    cv::Mat sum, cnt;
    cv::boxFilter(out, sum, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    cv::boxFilter(valid, cnt, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    int filled = 0;
    for (int v = 0; v < out.rows; ++v) {
      float* o = out.ptr<float>(v);
      const float* s = sum.ptr<float>(v);
      const float* c = cnt.ptr<float>(v);
      const int* l = labels.ptr<int>(v);
      for (int u = 0; u < out.cols; ++u) {
        if (o[u] > 0 || l[u] == 0 || max_dist[l[u]] > max_radius_px || c[u] < 0.5f) continue;
        o[u] = s[u] / c[u];
        ++filled;
      }
    }
    if (filled == 0) break;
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
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8U);
  const float a = static_cast<float>(abs_m), r = static_cast<float>(rel);
  auto jump = [&](float z1, float z2) {
    if (!(z1 > 0) || !(z2 > 0)) return false;
    return std::abs(z1 - z2) > a + r * std::min(z1, z2);
  };
  const int w = depth.cols, h = depth.rows;
  for (int v = 0; v < h; ++v) {
    const float* z = depth.ptr<float>(v);
    uint8_t* e = edges.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      // a measured pixel next to a missing one
      if (z[u] > 0 && ((u + 1 < w && !(z[u + 1] > 0)) || (u > 0 && !(z[u - 1] > 0)) ||
                       (v + 1 < h && !(depth.at<float>(v + 1, u) > 0)) ||
                       (v > 0 && !(depth.at<float>(v - 1, u) > 0))))
        e[u] = 255;
      if (u + s < w && jump(z[u], z[u + s]))
        for (int k = 0; k <= s; ++k) e[u + k] = 255;
      if (v + s < h && jump(z[u], depth.at<float>(v + s, u)))
        for (int k = 0; k <= s; ++k) edges.at<uint8_t>(v + k, u) = 255;
    }
  }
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
