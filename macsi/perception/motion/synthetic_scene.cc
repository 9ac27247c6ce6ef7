#include "macsi/perception/motion/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace macsi::perception {

namespace {

// Smooth value noise in [0, 1] on a 3-D lattice (deterministic hash, trilinear).
float Hash(int x, int y, int z) {
  uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^
               static_cast<uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffu) / 65535.f;
}

float ValueNoise(const Vec3& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  const float tx = static_cast<float>(p.x() - fx), ty = static_cast<float>(p.y() - fy),
              tz = static_cast<float>(p.z() - fz);
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float c00 = lerp(Hash(x, y, z), Hash(x + 1, y, z), tx);
  const float c10 = lerp(Hash(x, y + 1, z), Hash(x + 1, y + 1, z), tx);
  const float c01 = lerp(Hash(x, y, z + 1), Hash(x + 1, y, z + 1), tx);
  const float c11 = lerp(Hash(x, y + 1, z + 1), Hash(x + 1, y + 1, z + 1), tx);
  return lerp(lerp(c00, c10, ty), lerp(c01, c11, ty), tz);
}

cv::Vec3f Shade(const cv::Vec3b& base, double contrast, float noise, double lambert) {
  const float k = static_cast<float>((1.0 - contrast / 2 + contrast * noise) * lambert);
  return cv::Vec3f(base[0] * k, base[1] * k, base[2] * k);
}

// Ray-body intersection in the body frame; returns the distance along the ray and the normal.
bool Intersect(const SyntheticBody& b, const Vec3& o, const Vec3& d, double* t, Vec3* n_body) {
  if (b.ellipsoid) {
    const Vec3 os = o.cwiseQuotient(b.half_size), ds = d.cwiseQuotient(b.half_size);
    const double A = ds.squaredNorm(), B = 2 * os.dot(ds), C = os.squaredNorm() - 1;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return false;
    const double tt = (-B - std::sqrt(disc)) / (2 * A);
    if (tt <= 0) return false;
    *t = tt;
    const Vec3 p = o + tt * d;
    *n_body = p.cwiseQuotient(b.half_size.cwiseProduct(b.half_size)).normalized();
    return true;
  }
  double tmin = -std::numeric_limits<double>::infinity(), tmax = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (std::abs(o[i]) > b.half_size[i]) return false;
      continue;
    }
    double t1 = (-b.half_size[i] - o[i]) / d[i], t2 = (b.half_size[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > tmin) {
      // entering through the face the ray points into: its outward normal opposes the ray
      tmin = t1;
      axis = i;
      sign = d[i] > 0 ? -1 : 1;
    }
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return false;
  }
  if (tmin <= 0 || axis < 0) return false;
  *t = tmin;
  *n_body = Vec3::Zero();
  (*n_body)[axis] = sign;
  return true;
}

}  // namespace

CameraModel OverheadCamera(double x, double z, double target_x, int width, int height) {
  CameraModel cam;
  CameraIntrinsics& k = cam.intrinsics;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 525.0 * width / 640.0;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  // optical z towards the target, optical x along -y of the robot (image right = robot's right)
  const Vec3 eye(x, 0, z), target(target_x, 0, 0);
  const Vec3 zc = (target - eye).normalized();
  const Vec3 xc = zc.cross(Vec3::UnitZ()).normalized();
  const Vec3 yc = zc.cross(xc);
  Pose T = Pose::Identity();
  T.linear().col(0) = xc;
  T.linear().col(1) = yc;
  T.linear().col(2) = zc;
  T.translation() = eye;
  cam.T_robot_camera = T;
  return cam;
}

SyntheticFrame RenderSynthetic(const SyntheticScene& scene, const SyntheticNoise& noise, Rng* rng) {
  const CameraIntrinsics& k = scene.camera.intrinsics;
  const Pose& T = scene.camera.T_robot_camera;
  const Mat3 R = T.linear();
  const Vec3 eye = T.translation();
  const Vec3 light = Vec3(0.3, 0.2, 1.0).normalized();
  SyntheticFrame out;
  cv::Mat colour(k.height, k.width, CV_32FC3, cv::Scalar(0, 0, 0));
  cv::Mat depth(k.height, k.width, CV_32F, cv::Scalar(0));
  out.labels = cv::Mat::zeros(k.height, k.width, CV_16U);

  // per body: the image rectangle its projection can cover, to skip the others' pixels
  std::vector<cv::Rect> rects;
  const cv::Rect image(0, 0, k.width, k.height);
  const Pose T_camera_robot = T.inverse();
  for (const SyntheticBody& b : scene.bodies) {
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      const Vec3 pc = T_camera_robot * (b.pose * corner.cwiseProduct(b.half_size));
      if (pc.z() <= 1e-3) {
        behind = true;
        break;
      }
      const Vec2 px = k.Project(pc);
      u0 = std::min(u0, px.x());
      v0 = std::min(v0, px.y());
      u1 = std::max(u1, px.x());
      v1 = std::max(v1, px.y());
    }
    rects.push_back(behind ? image
                           : (cv::Rect(cv::Point(int(std::floor(u0)) - 1, int(std::floor(v0)) - 1),
                                       cv::Point(int(std::ceil(u1)) + 2, int(std::ceil(v1)) + 2)) & image));
  }

  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 dc((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);  // depth = t along dc
      const Vec3 d = R * dc;
      double best = std::numeric_limits<double>::infinity();
      cv::Vec3f c(0, 0, 0);
      uint16_t label = 0;
      // table top and floor
      if (d.z() < -1e-9) {
        const double t = (scene.table_z_m - eye.z()) / d.z();
        const Vec3 p = eye + t * d;
        if (t > 0 && p.x() >= scene.table_min.x() && p.x() <= scene.table_max.x() &&
            p.y() >= scene.table_min.y() && p.y() <= scene.table_max.y()) {
          best = t;
          c = Shade(scene.table_bgr, scene.table_texture_contrast,
                    ValueNoise(Vec3(p.x(), p.y(), 0) / scene.table_texture_m), 0.6 + 0.4 * light.z());
        } else {
          const double tf = (scene.table_z_m - scene.floor_drop_m - eye.z()) / d.z();
          if (tf > 0) {
            best = tf;
            const Vec3 q = eye + tf * d;
            c = Shade(cv::Vec3b(70, 80, 90), 0.5, ValueNoise(Vec3(q.x(), q.y(), 0) / 0.03), 0.8);
          }
        }
      }
      for (size_t i = 0; i < scene.bodies.size(); ++i) {
        if (!rects[i].contains(cv::Point(u, v))) continue;
        const SyntheticBody& b = scene.bodies[i];
        const Mat3 Rb = b.pose.linear();
        const Vec3 ob = Rb.transpose() * (eye - b.pose.translation());
        const Vec3 db = Rb.transpose() * d;
        double t;
        Vec3 nb;
        if (!Intersect(b, ob, db, &t, &nb) || t >= best) continue;
        best = t;
        label = b.label;
        const Vec3 pb = ob + t * db;
        const double lambert = 0.55 + 0.45 * std::max(0.0, (Rb * nb).dot(light));
        c = Shade(b.bgr, b.texture_contrast, ValueNoise(pb / b.texture_m), lambert);
      }
      if (std::isfinite(best)) {
        depth.at<float>(v, u) = static_cast<float>(best);
        colour.at<cv::Vec3f>(v, u) = c;
        out.labels.at<uint16_t>(v, u) = label;
      }
    }
  }

  if (rng) {
    // OpenCV's generator seeded from ours: vectorised, and deterministic for a seed
    cv::RNG cv_rng(rng->NextU64());
    if (noise.colour_sigma > 0) {
      cv::Mat n(k.height, k.width, CV_32F);
      cv_rng.fill(n, cv::RNG::NORMAL, 0, noise.colour_sigma);
      cv::Mat n3;
      cv::merge(std::vector<cv::Mat>{n, n, n}, n3);
      colour += n3;
    }
    const cv::Mat valid = depth > 0;
    cv::Mat z2 = depth.mul(depth);
    if (noise.depth_sigma_per_m2 > 0) {
      cv::Mat n(k.height, k.width, CV_32F);
      cv_rng.fill(n, cv::RNG::NORMAL, 0, noise.depth_sigma_per_m2);
      depth += n.mul(z2);
    }
    if (noise.depth_step_per_m2 > 0) {
      for (int v = 0; v < k.height; ++v) {
        float* z = depth.ptr<float>(v);
        const float* q = z2.ptr<float>(v);
        for (int u = 0; u < k.width; ++u) {
          const float step = static_cast<float>(noise.depth_step_per_m2) * q[u];
          if (step > 0) z[u] = std::round(z[u] / step) * step;
        }
      }
    }
    depth.setTo(0, ~valid);
    if (noise.edge_dropout > 0) {
      // pixels next to a depth jump of more than 2 cm drop out with this probability
      cv::Mat dx, dy;
      cv::Mat clean_depth = depth.clone();
      cv::Mat edge = cv::Mat::zeros(k.height, k.width, CV_8U);
      cv::absdiff(clean_depth(cv::Rect(1, 0, k.width - 1, k.height)), clean_depth(cv::Rect(0, 0, k.width - 1, k.height)), dx);
      cv::absdiff(clean_depth(cv::Rect(0, 1, k.width, k.height - 1)), clean_depth(cv::Rect(0, 0, k.width, k.height - 1)), dy);
      edge(cv::Rect(0, 0, k.width - 1, k.height)) |= dx > 0.02f;
      edge(cv::Rect(0, 0, k.width, k.height - 1)) |= dy > 0.02f;
      cv::dilate(edge, edge, cv::Mat());
      cv::Mat u(k.height, k.width, CV_32F);
      cv_rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
      depth.setTo(0, edge & (u < static_cast<float>(noise.edge_dropout)));
    }
    if (noise.hole_rate > 0) {
      const int holes = static_cast<int>(noise.hole_rate * k.width * k.height / 1e4);
      for (int i = 0; i < holes; ++i) {
        const cv::Point p(rng->UniformInt(k.width), rng->UniformInt(k.height));
        cv::circle(depth, p, 1 + rng->UniformInt(std::max(1, noise.hole_radius_px)), cv::Scalar(0), cv::FILLED);
      }
    }
  }
  colour.convertTo(out.frame.bgr, CV_8UC3);
  out.frame.depth = depth;
  out.frame.camera = scene.camera;
  return out;
}

}  // namespace macsi::perception
