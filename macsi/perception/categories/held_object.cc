#include "macsi/perception/categories/held_object.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <opencv2/imgproc.hpp>

#include "macsi/perception/categories/hand_projection.h"
#include "macsi/perception/motion/depth_geometry.h"

namespace macsi::perception {

namespace {

// Mask, box, area and visible-surface centroid of entity e from the label image, searched in
// `within`.
void Refresh(SceneEntity* e, const cv::Mat& labels, const cv::Rect& within, const CameraModel& camera,
             const cv::Mat& depth) {
  const cv::Rect r = within & cv::Rect(0, 0, labels.cols, labels.rows);
  const cv::Mat m = r.area() ? cv::Mat(labels(r) == e->id) : cv::Mat();
  const cv::Rect b = m.empty() ? cv::Rect() : cv::boundingRect(m);
  if (b.area() == 0) {
    e->area_px = 0;
    e->visible = false;
    return;
  }
  e->box = b + r.tl();
  e->mask = m(b).clone();
  e->area_px = cv::countNonZero(e->mask);
  const cv::Moments mo = cv::moments(e->mask, true);
  e->image_centroid_px = Vec2(e->box.x + mo.m10 / mo.m00, e->box.y + mo.m01 / mo.m00);
  const std::optional<Vec3> c = MeanSurfacePoint(e->mask, e->box, depth, camera.intrinsics);
  if (!c) return;
  e->centroid_camera = c;
  e->centroid_robot = camera.T_robot_camera * *c;
}

}  // namespace

void HeldObjects::Update(SceneEntities* scene, const Proprioception* proprioception, const CameraModel& camera,
                         const cv::Mat& depth) {
  if (!config_.enabled || !proprioception || scene->labels.empty()) {
    held_[0] = held_[1] = 0;
    return;
  }
  const auto hands = ProjectHands(*proprioception, camera);
  const Pose T_camera_robot = camera.T_robot_camera.inverse();
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    const int a = static_cast<int>(arm);
    const HandState& h = proprioception->hand(arm);
    const bool holding = std::min(h.finger_touch_left, h.finger_touch_right) >= config_.min_touch_n;
    if (!holding || !hands[a] || !hands[a]->in_image) {
      held_[a] = 0;
      continue;
    }
    const Vec3 grasp = T_camera_robot * h.pose.translation();
    // the entity held: chosen when the grip closes, kept while it holds
    if (held_[a] && !scene->Find(held_[a])) held_[a] = 0;
    if (!held_[a]) {
      double best = config_.pick_radius_m;
      for (const SceneEntity& e : scene->entities) {
        if (e.category != EntityCategory::kObject || !e.centroid_camera) continue;
        const double d = (*e.centroid_camera - grasp).norm();
        if (d < best) {
          best = d;
          held_[a] = e.id;
        }
      }
    }
    if (!held_[a]) continue;
    SceneEntity* held = scene->Find(held_[a]);

    // around the grasp point, at its depth: the held object's, not the robot's
    const ProjectedHand& ph = *hands[a];
    const double r = camera.intrinsics.fx * config_.radius_m / std::max(ph.depth_m, 0.05);
    const cv::Rect disk = cv::Rect(cv::Point(static_cast<int>(std::floor(ph.pixel.x() - r)),
                                             static_cast<int>(std::floor(ph.pixel.y() - r))),
                                   cv::Point(static_cast<int>(std::ceil(ph.pixel.x() + r)) + 1,
                                             static_cast<int>(std::ceil(ph.pixel.y() + r)) + 1)) &
                          cv::Rect(0, 0, scene->labels.cols, scene->labels.rows);
    std::set<int> robot;
    for (const SceneEntity& e : scene->entities)
      if (e.category == EntityCategory::kRobotPart) robot.insert(e.id);
    cv::Mat& labels = scene->labels;
    // the pixels it remembered elsewhere are no longer it
    const cv::Rect old_box = held->box;
    if (held->visible) {
      const cv::Rect ob = old_box & cv::Rect(0, 0, labels.cols, labels.rows);
      for (int v = ob.y; v < ob.br().y; ++v)
        for (int u = ob.x; u < ob.br().x; ++u) {
          uint16_t& l = labels.at<uint16_t>(v, u);
          const double du = u - ph.pixel.x(), dv = v - ph.pixel.y();
          if (l == held->id && du * du + dv * dv > r * r) l = 0;
        }
    }
    std::map<int, int> taken;  // robot entity -> pixels it gave
    for (int v = disk.y; v < disk.br().y; ++v)
      for (int u = disk.x; u < disk.br().x; ++u) {
        const double du = u - ph.pixel.x(), dv = v - ph.pixel.y();
        if (du * du + dv * dv > r * r) continue;
        uint16_t& l = labels.at<uint16_t>(v, u);
        if (!robot.count(l)) continue;
        if (!depth.empty()) {
          const float z = depth.at<float>(v, u);
          if (!(z > 0) || std::abs(z - ph.depth_m) > config_.depth_window_m) continue;
        }
        ++taken[l];
        l = static_cast<uint16_t>(held->id);
      }
    Refresh(held, labels, old_box | disk, camera, depth);
    held->visible = held->area_px > 0;
    int partner = 0, most = 0;
    for (const auto& [id, n] : taken) {
      SceneEntity* e = scene->Find(id);
      Refresh(e, labels, e->box, camera, depth);
      if (n > most) {
        most = n;
        partner = id;
      }
    }
    if (partner) {
      if (std::find(held->connected_to.begin(), held->connected_to.end(), partner) == held->connected_to.end())
        held->connected_to.push_back(partner);
      SceneEntity* p = scene->Find(partner);
      if (std::find(p->connected_to.begin(), p->connected_to.end(), held->id) == p->connected_to.end())
        p->connected_to.push_back(held->id);
    }
  }
}

}  // namespace macsi::perception
