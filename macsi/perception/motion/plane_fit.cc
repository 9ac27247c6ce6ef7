#include "macsi/perception/motion/plane_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <limits>

#include "macsi/common/error.h"

namespace macsi::perception {

Plane Plane::Transformed(const Pose& T_other_camera) const {
  Plane p;
  p.normal = T_other_camera.linear() * normal;
  p.offset = offset - p.normal.dot(T_other_camera.translation());
  return p;
}

Plane FitPlaneLeastSquares(const std::vector<Vec3>& points) {
  MACSI_CHECK(points.size() >= 3, "need at least 3 points, got ", points.size());
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points) c += p;
  c /= static_cast<double>(points.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) {
    const Vec3 d = p - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Plane plane;
  plane.normal = eig.eigenvectors().col(0).normalized();
  plane.offset = -plane.normal.dot(c);
  if (plane.offset < 0) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  return plane;
}

namespace {

struct Samples {
  std::vector<Vec3> points;
  std::vector<double> threshold;  // inlier band per point, metres
  cv::Mat index;                  // CV_32S grid of sample indices (-1 = none), one cell per step
};

Samples SamplePoints(const cv::Mat& depth, const CameraIntrinsics& k, const PlaneFitConfig& cfg,
                     const cv::Mat& mask) {
  Samples s;
  const int step = std::max(1, cfg.sample_step_px);
  s.index = cv::Mat((depth.rows + step - 1) / step, (depth.cols + step - 1) / step, CV_32S, cv::Scalar(-1));
  for (int v = step / 2; v < depth.rows; v += step) {
    const float* row = depth.ptr<float>(v);
    const uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<uint8_t>(v);
    for (int u = step / 2; u < depth.cols; u += step) {
      const float z = row[u];
      if (!(z > 0) || z > cfg.max_depth_m || (mrow && !mrow[u])) continue;
      s.index.at<int>(v / step, u / step) = static_cast<int>(s.points.size());
      s.points.push_back(k.BackProject(u, v, z));
      s.threshold.push_back(cfg.threshold_m + cfg.threshold_per_m2 * double(z) * z);
    }
  }
  return s;
}

// Orients a candidate normal: along the up hint when given, else towards the camera.
void Orient(Plane* p, const std::optional<Vec3>& up) {
  const bool flip = up ? p->normal.dot(*up) < 0 : p->offset < 0;
  if (flip) {
    p->normal = -p->normal;
    p->offset = -p->offset;
  }
}

double TiltDeg(const Plane& p, const std::optional<Vec3>& up) {
  if (!up) return 0;
  return std::acos(std::clamp(p.normal.dot(*up), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

std::optional<PlaneFit> FitPlane(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                                 const PlaneFitConfig& config, const std::optional<Vec3>& up_camera,
                                 Rng& rng, const cv::Mat& mask) {
  MACSI_CHECK(depth.type() == CV_32F, "depth must be CV_32F");
  const Samples s = SamplePoints(depth, intrinsics, config, mask);
  const int n = static_cast<int>(s.points.size());
  if (n < 10) return std::nullopt;
  const double cos_tilt = std::cos(config.max_tilt_deg * M_PI / 180.0);

  // hypotheses are scored on a fixed subset to bound the cost
  std::vector<int> subset;
  const int subset_size = std::min(n, 2500);
  subset.reserve(subset_size);
  for (int i = 0; i < subset_size; ++i) subset.push_back(static_cast<int>(int64_t(i) * n / subset_size));

  Plane best;
  double best_cost = std::numeric_limits<double>::infinity();
  bool found = false;
  std::vector<int> grid_u(n), grid_v(n);
  for (int gv = 0; gv < s.index.rows; ++gv)
    for (int gu = 0; gu < s.index.cols; ++gu)
      if (int i = s.index.at<int>(gv, gu); i >= 0) {
        grid_u[i] = gu;
        grid_v[i] = gv;
      }
  // every other hypothesis takes its three points near each other in the image: neighbours are
  // far more often on the same surface than random pixels
  auto near = [&](int a) {
    const int cells = 8;
    const Vec3& pa = s.points[a];
    for (int tries = 0; tries < 12; ++tries) {
      const int du = rng.UniformInt(2 * cells + 1) - cells, dv = rng.UniformInt(2 * cells + 1) - cells;
      if (std::abs(du) < 2 && std::abs(dv) < 2) continue;
      const int gu = grid_u[a] + du, gv = grid_v[a] + dv;
      if (gu < 0 || gv < 0 || gu >= s.index.cols || gv >= s.index.rows) continue;
      const int b = s.index.at<int>(gv, gu);
      if (b >= 0 && (s.points[b] - pa).norm() > 1e-3) return b;
    }
    return rng.UniformInt(n);
  };
  for (int it = 0; it < config.ransac_iterations; ++it) {
    const int a = rng.UniformInt(n);
    const bool local = it % 2 == 0;
    const int b = local ? near(a) : rng.UniformInt(n), c = local ? near(a) : rng.UniformInt(n);
    if (a == b || b == c || a == c) continue;
    Vec3 normal = (s.points[b] - s.points[a]).cross(s.points[c] - s.points[a]);
    const double len = normal.norm();
    if (len < 1e-9) continue;
    Plane p;
    p.normal = normal / len;
    p.offset = -p.normal.dot(s.points[a]);
    Orient(&p, up_camera);
    if (up_camera && p.normal.dot(*up_camera) < cos_tilt) continue;
    // MSAC: truncated quadratic cost
    double cost = 0;
    for (int i : subset) {
      const double r = p.SignedDistance(s.points[i]);
      const double t = s.threshold[i];
      cost += std::min(r * r, t * t) / (t * t);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = p;
      found = true;
    }
  }
  if (!found) return std::nullopt;

  // refinement: least squares on the inliers, repeated as the inlier set settles
  std::vector<Vec3> inliers;
  for (int pass = 0; pass <= config.refine_iterations; ++pass) {
    inliers.clear();
    for (int i = 0; i < n; ++i)
      if (std::abs(best.SignedDistance(s.points[i])) < s.threshold[i]) inliers.push_back(s.points[i]);
    if (static_cast<int>(inliers.size()) < std::max(3, int(config.min_inlier_fraction * n))) return std::nullopt;
    if (pass == config.refine_iterations) break;
    Plane refined = FitPlaneLeastSquares(inliers);
    Orient(&refined, up_camera);
    if (up_camera && refined.normal.dot(*up_camera) < cos_tilt) break;
    best = refined;
  }

  PlaneFit fit;
  fit.plane = best;
  fit.num_samples = n;
  fit.num_inliers = static_cast<int>(inliers.size());
  std::vector<double> abs_res;
  abs_res.reserve(inliers.size());
  double ss = 0;
  for (const Vec3& p : inliers) {
    const double r = best.SignedDistance(p);
    ss += r * r;
    abs_res.push_back(std::abs(r));
  }
  fit.inlier_rms_m = std::sqrt(ss / std::max<size_t>(1, inliers.size()));
  std::nth_element(abs_res.begin(), abs_res.begin() + abs_res.size() / 2, abs_res.end());
  fit.inlier_median_abs_m = abs_res[abs_res.size() / 2];
  fit.tilt_deg = TiltDeg(best, up_camera);
  return fit;
}

}  // namespace macsi::perception
