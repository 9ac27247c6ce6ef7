#include "macsi/perception/motion/scene_entities.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

const char* CategoryName(EntityCategory c) {
  switch (c) {
    case EntityCategory::kObject: return "object";
    case EntityCategory::kRobotPart: return "robot";
    case EntityCategory::kHumanPart: return "human";
    case EntityCategory::kUnknown: break;
  }
  return "unknown";
}

const char* CategoryLetter(EntityCategory c) {
  switch (c) {
    case EntityCategory::kObject: return "o";
    case EntityCategory::kRobotPart: return "r";
    case EntityCategory::kHumanPart: return "h";
    case EntityCategory::kUnknown: break;
  }
  return "?";
}

EntityCategory CategoryFromName(std::string_view name) {
  for (EntityCategory c : {EntityCategory::kUnknown, EntityCategory::kObject, EntityCategory::kRobotPart,
                           EntityCategory::kHumanPart})
    if (name == CategoryName(c)) return c;
  Fail("unknown entity category '", name, "' (expected unknown, object, robot or human)");
}

std::string SceneEntity::Label(const std::vector<SceneEntity>& all) const {
  // agents first (r, h, ?), then objects: "r+o", "h+o"
  std::vector<EntityCategory> cats{category};
  for (int other : connected_to)
    for (const SceneEntity& e : all)
      if (e.id == other) cats.push_back(e.category);
  auto rank = [](EntityCategory c) {
    switch (c) {
      case EntityCategory::kRobotPart: return 0;
      case EntityCategory::kHumanPart: return 1;
      case EntityCategory::kUnknown: return 2;
      case EntityCategory::kObject: return 3;
    }
    return 4;
  };
  std::stable_sort(cats.begin(), cats.end(), [&](auto a, auto b) { return rank(a) < rank(b); });
  std::string label;
  for (EntityCategory c : cats) label += (label.empty() ? "" : "+") + std::string(CategoryLetter(c));
  return label;
}

const SceneEntity* SceneEntities::Find(int id) const {
  for (const SceneEntity& e : entities)
    if (e.id == id) return &e;
  return nullptr;
}

SceneEntity* SceneEntities::Find(int id) {
  for (SceneEntity& e : entities)
    if (e.id == id) return &e;
  return nullptr;
}

cv::Mat FullMask(const SceneEntity& e, cv::Size size) {
  cv::Mat full = cv::Mat::zeros(size, CV_8U);
  const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
  if (r.area() > 0 && !e.mask.empty() && e.mask.size() == e.box.size())
    e.mask(r - e.box.tl()).copyTo(full(r));
  return full;
}

nlohmann::json ToJson(const SceneEntities& scene, std::string_view frame_name) {
  nlohmann::json j;
  j["frame"] = std::string(frame_name);
  j["index"] = scene.frame_index;
  j["time_s"] = scene.time_s;
  j["scene_still"] = scene.scene_still;
  nlohmann::json list = nlohmann::json::array();
  for (const SceneEntity& e : scene.entities) {
    nlohmann::json o;
    o["id"] = e.id;
    o["category"] = CategoryName(e.category);
    o["label"] = e.Label(scene.entities);
    o["box"] = {e.box.x, e.box.y, e.box.width, e.box.height};
    if (e.centroid_robot)
      o["centroid"] = {e.centroid_robot->x(), e.centroid_robot->y(), e.centroid_robot->z()};
    else
      o["centroid"] = nullptr;
    o["moving"] = e.moving;
    o["visible"] = e.visible;
    o["connected_to"] = e.connected_to;
    list.push_back(std::move(o));
  }
  j["entities"] = std::move(list);
  return j;
}

cv::Mat DrawSceneEntities(const cv::Mat& bgr, const SceneEntities& scene) {
  cv::Mat out = bgr.clone();
  auto colour = [](EntityCategory c) {
    switch (c) {
      case EntityCategory::kRobotPart: return cv::Scalar(230, 120, 30);
      case EntityCategory::kHumanPart: return cv::Scalar(40, 140, 250);
      case EntityCategory::kObject: return cv::Scalar(60, 200, 60);
      case EntityCategory::kUnknown: break;
    }
    return cv::Scalar(180, 180, 180);
  };
  for (const SceneEntity& e : scene.entities) {
    if (!e.visible || e.area_px == 0) continue;
    const cv::Scalar c = colour(e.category);
    const cv::Rect r = e.box & cv::Rect(0, 0, out.cols, out.rows);
    cv::Mat roi = out(r);
    cv::Mat tint(roi.size(), roi.type(), c);
    cv::Mat blended;
    cv::addWeighted(roi, 0.55, tint, 0.45, 0, blended);
    blended.copyTo(roi, e.mask(r - e.box.tl()));
    cv::rectangle(out, r, c, e.moving ? 2 : 1);
  }
  for (const SceneEntity& e : scene.entities) {
    if (!e.visible || e.area_px == 0) continue;
    const std::string text = std::to_string(e.id) + ":" + e.Label(scene.entities);
    const cv::Point org(std::max(0, e.box.x), std::max(12, e.box.y - 3));
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour(e.category), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace macsi::perception
