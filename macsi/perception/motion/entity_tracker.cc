#include "macsi/perception/motion/entity_tracker.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/perception/motion/depth_geometry.h"

namespace macsi::perception {

namespace {

cv::Point Pixel(const cv::Point2f& p, const cv::Size& size) {
  return {std::clamp(cvRound(p.x), 0, size.width - 1), std::clamp(cvRound(p.y), 0, size.height - 1)};
}

double IoU(const cv::Mat& full, const cv::Rect& box, const cv::Mat& crop) {
  const cv::Rect r = box & cv::Rect(0, 0, full.cols, full.rows);
  if (r.area() == 0) return 0;
  const double inter = cv::countNonZero(full(r) & crop(r - box.tl()));
  const double a = cv::countNonZero(full), b = cv::countNonZero(crop);
  return a + b - inter > 0 ? inter / (a + b - inter) : 0;
}

}  // namespace

EntityTracker::EntityTracker(const EntityTrackerConfig& config, const AppearanceReidentifier* appearance)
    : config_(config), appearance_(appearance) {}

EntityTracker::Entity& EntityTracker::NewEntity() {
  Entity e;
  e.id = next_id_++;
  e.first_frame = frame_;
  auto [it, inserted] = entities_.emplace(e.id, std::move(e));
  MACSI_CHECK(inserted);
  return it->second;
}

void EntityTracker::SetMask(Entity* e, const cv::Mat& full_mask, const TrackingContext& ctx) {
  const cv::Rect r = cv::boundingRect(full_mask);
  if (r.area() == 0) return;
  e->box = r;
  e->mask = full_mask(r).clone();
  e->area_px = cv::countNonZero(e->mask);
  e->depth = ctx.depth.empty() ? cv::Mat() : ctx.depth(r).clone();
  const cv::Moments m = cv::moments(e->mask, true);
  if (m.m00 > 0) e->centroid_px = Vec2(r.x + m.m10 / m.m00, r.y + m.m01 / m.m00);
  float median = 0;
  const std::optional<Vec3> c =
      MeanSurfacePoint(e->mask, r, ctx.depth, ctx.frame->camera.intrinsics, r.area() > 4000 ? 2 : 1, &median);
  if (c) {
    e->centroid_camera = c;
    e->surface_depth_m = median;
  }
  e->observed_this_frame = true;
  e->visible = true;
  e->unseen = 0;
}

int EntityTracker::FindByPosition(const TrackingContext& ctx, const Vec2& centroid_px,
                                  const std::optional<Vec3>& centroid_camera, const cv::Mat& full_mask,
                                  bool moving_only) const {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, e] : entities_) {
    if (e.observed_this_frame || e.moving) continue;
    if (moving_only && e.seen_static) continue;
    const double lookahead = std::min(e.unseen + 1, 10);
    const Vec2 predicted = e.centroid_px + e.velocity_px * lookahead;
    double d;
    bool ok;
    if (centroid_camera && e.centroid_camera) {
      d = (*centroid_camera - *e.centroid_camera).norm() / config_.reid_distance_m;
      ok = d < 1.0 || (centroid_px - predicted).norm() < 0.5 * config_.reid_distance_px;
    } else {
      d = (centroid_px - predicted).norm() / (config_.reid_distance_px * (1 + 0.05 * std::min(e.unseen, 20)));
      ok = d < 1.0;
    }
    if (ok && d < best_d) {
      best_d = d;
      best = id;
    }
  }
  if (best != 0 || !appearance_) return best;
  // position does not resolve it: ask the appearance model about the entities not in view
  double best_s = config_.min_appearance_similarity;
  for (const auto& [id, e] : entities_) {
    if (e.observed_this_frame || e.moving) continue;
    const std::optional<double> s = appearance_->Similarity(*ctx.frame, full_mask, id);
    if (s && *s >= best_s) {
      best_s = *s;
      best = id;
    }
  }
  return best;
}

void EntityTracker::UpdateFromMotion(const TrackingContext& ctx, std::vector<FeatureTrack>* tracks,
                                     const std::vector<MotionCluster>& clusters) {
  ++frame_;
  const cv::Size size = ctx.frame->bgr.size();
  std::vector<FeatureTrack>& ts = *tracks;
  for (auto& [id, e] : entities_) {
    e.moving = false;
    e.observed_this_frame = false;
  }
  co_moving_.clear();
  std::unordered_map<int, int> alive;
  for (FeatureTrack& t : ts) {
    if (t.owner != 0 && !entities_.count(t.owner)) t.owner = 0;
    if (t.owner) ++alive[t.owner];
  }

  // each entity's home cluster: the one holding most of its features
  std::vector<std::map<int, int>> votes(clusters.size());
  std::map<int, std::pair<int, int>> home;  // owner -> (cluster, votes)
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c].tracks)
      if (ts[i].owner) ++votes[c][ts[i].owner];
    for (const auto& [owner, v] : votes[c]) {
      auto it = home.find(owner);
      if (it == home.end() || v > it->second.second) home[owner] = {static_cast<int>(c), v};
    }
  }
  const int g = static_cast<int>(config_.mask_max_distance_px);
  auto adjacent = [&](int a, int b) {
    const cv::Rect ra(clusters[a].box.x - g, clusters[a].box.y - g, clusters[a].box.width + 2 * g,
                      clusters[a].box.height + 2 * g);
    return (ra & clusters[b].box).area() > 0;
  };

  // which entities each cluster is made of: first from the owners of its features
  std::vector<std::vector<int>> parts(clusters.size());
  std::vector<int> split_from(clusters.size(), 0);  // an entity whose features here left the rest
  for (size_t c = 0; c < clusters.size(); ++c) {
    const MotionCluster& cl = clusters[c];
    const double n = static_cast<double>(cl.tracks.size());
    for (const auto& [owner, v] : votes[c]) {
      if (v < config_.min_participant_tracks) continue;
      const bool majority = v >= 0.5 * n;
      const bool share = v >= config_.min_owner_share * n && v >= config_.min_entity_share * alive[owner];
      if (!majority && !share) continue;
      const int h = home[owner].first;
      if (h == static_cast<int>(c) || adjacent(h, static_cast<int>(c)))
        parts[c].push_back(owner);
      else if (majority)
        split_from[c] = owner;
    }
    if (parts[c].empty() && !owner_map_.empty() && owner_map_.size() == size) {
      // features just seeded on a still entity that starts to move
      std::map<int, int> inside;
      for (int i : cl.tracks)
        if (int id = owner_map_.at<int>(Pixel(ts[i].position, size))) ++inside[id];
      for (const auto& [id, v] : inside)
        if (v >= 0.5 * n && entities_.count(id)) parts[c].push_back(id);
    }
  }
  // then the ownerless ones: part of an adjacent cluster moving alike, a lost entity coming
  // back, else a new entity
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (!parts[c].empty()) continue;
    const MotionCluster& cl = clusters[c];
    const double n = static_cast<double>(cl.tracks.size());
    int id = 0;
    if (!split_from[c]) {
      const float speed = std::sqrt(cl.velocity.dot(cl.velocity));
      for (size_t o = 0; o < clusters.size() && !id; ++o) {
        if (o == c || parts[o].empty() || !adjacent(static_cast<int>(o), static_cast<int>(c))) continue;
        const cv::Point2f dv = clusters[o].velocity - cl.velocity;
        const float tol = static_cast<float>(config_.join_velocity_tolerance_px +
                                             config_.join_velocity_tolerance_rel * speed);
        if (dv.dot(dv) <= tol * tol) id = parts[o][0];
      }
    }
    if (id == 0) {
      Vec2 centre = Vec2::Zero();
      std::vector<float> zs;
      for (int i : cl.tracks) {
        centre += Vec2(ts[i].position.x, ts[i].position.y);
        if (ts[i].depth_m > 0) zs.push_back(ts[i].depth_m);
      }
      centre /= n;
      std::optional<Vec3> c3;
      if (!zs.empty()) {
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        c3 = ctx.frame->camera.intrinsics.BackProject(centre.x(), centre.y(), zs[zs.size() / 2]);
      }
      cv::Mat hull_mask;
      if (appearance_) {
        hull_mask = cv::Mat::zeros(size, CV_8U);
        std::vector<cv::Point> pts, hull;
        for (int i : cl.tracks) pts.push_back(Pixel(ts[i].position, size));
        cv::convexHull(pts, hull);
        cv::fillConvexPoly(hull_mask, hull, cv::Scalar(255));
      }
      id = FindByPosition(ctx, centre, c3, hull_mask, false);
    }
    if (id == 0) id = NewEntity().id;
    parts[c].push_back(id);
    if (split_from[c])
      for (int i : cl.tracks)
        if (ts[i].owner == split_from[c]) ts[i].owner = id;
  }
  // a young entity, never seen standing, moving in one group with an older one is a fragment of
  // it (a body entering the view in pieces): merged into the older
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (parts[c].size() < 2) continue;
    std::sort(parts[c].begin(), parts[c].end(), [&](int a, int b) {
      return entities_.at(a).first_frame < entities_.at(b).first_frame;
    });
    const int oldest = parts[c][0];
    for (size_t k = 1; k < parts[c].size();) {
      const int id = parts[c][k];
      const Entity& e = entities_.at(id);
      if (e.seen_static || frame_ - e.first_frame >= config_.fragment_merge_frames) {
        ++k;
        continue;
      }
      for (FeatureTrack& t : ts)
        if (t.owner == id) t.owner = oldest;
      for (auto& p : parts) {
        std::replace(p.begin(), p.end(), id, oldest);
        std::sort(p.begin(), p.end());
        p.erase(std::unique(p.begin(), p.end()), p.end());
      }
      for (auto& [other_id, other] : entities_) other.connected.erase(id);
      entities_.erase(id);
      k = 1;  // parts[c] changed
      std::sort(parts[c].begin(), parts[c].end(), [&](int a, int b) {
        return entities_.at(a).first_frame < entities_.at(b).first_frame;
      });
    }
  }
  for (size_t c = 0; c < clusters.size(); ++c) {
    const MotionCluster& cl = clusters[c];
    // unowned features join the nearest participant
    for (int i : cl.tracks) {
      FeatureTrack& t = ts[i];
      if (t.owner != 0) continue;
      if (parts[c].size() == 1) {
        t.owner = parts[c][0];
        continue;
      }
      float best = std::numeric_limits<float>::infinity();
      for (int j : cl.tracks) {
        if (ts[j].owner == 0 || std::find(parts[c].begin(), parts[c].end(), ts[j].owner) == parts[c].end()) continue;
        const cv::Point2f d = ts[j].position - t.position;
        if (d.dot(d) < best) {
          best = d.dot(d);
          t.owner = ts[j].owner;
        }
      }
    }
    for (int id : parts[c]) {
      Entity& e = entities_.at(id);
      e.moving = true;
      for (int other : parts[c])
        if (other != id) {
          e.connected[other] = config_.connected_hold_frames;
          co_moving_.emplace(std::min(id, other), std::max(id, other));
        }
    }
  }

  // features that disagree with their owner's motion for a while are released
  for (FeatureTrack& t : ts) {
    if (!t.owner) continue;
    const Entity& e = entities_.at(t.owner);
    bool agree;
    if (t.cluster >= 0)
      agree = std::find(parts[t.cluster].begin(), parts[t.cluster].end(), t.owner) != parts[t.cluster].end();
    else
      agree = !e.moving;
    if (agree) {
      t.disagree_frames = 0;
    } else if (++t.disagree_frames >= config_.disown_frames) {
      t.owner = 0;
      t.disagree_frames = 0;
    }
  }

  // masks of the moving entities: the moving region, cut at depth discontinuities and above the
  // table, shared out to the nearest feature of each entity
  std::set<int> moving_ids;
  for (const auto& p : parts) moving_ids.insert(p.begin(), p.end());
  if (moving_ids.empty()) return;
  cv::Mat region;
  const int k = std::max(1, config_.mask_dilate_px) | 1;
  cv::dilate(ctx.moving, region, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  if (!ctx.workspace.empty()) region &= ctx.workspace;
  if (!ctx.height.empty()) {
    // the table under a mover is not the mover (unknown height, i.e. holes, is kept)
    cv::Mat low = ctx.height < static_cast<float>(config_.min_moving_height_m);
    region &= ~low;
  }
  if (!ctx.depth_edges.empty()) region &= ~ctx.depth_edges;
  // the still entities keep the pixels where their surface has not moved
  if (!ctx.depth.empty()) {
    const float tol = static_cast<float>(config_.still_depth_tolerance_m);
    for (const auto& [id, e] : entities_) {
      if (moving_ids.count(id) || e.moving || !e.visible || !e.seen_static || e.mask.empty() || e.depth.empty())
        continue;
      const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
      for (int v = r.y; v < r.br().y; ++v) {
        const uint8_t* m = e.mask.ptr<uint8_t>(v - e.box.y);
        const float* z0 = e.depth.ptr<float>(v - e.box.y);
        const float* z = ctx.depth.ptr<float>(v);
        uint8_t* out = region.ptr<uint8_t>(v);
        for (int u = r.x; u < r.br().x; ++u) {
          const int i = u - e.box.x;
          if (m[i] && z0[i] > 0 && z[u] > 0 && std::abs(z[u] - z0[i]) < tol) out[u] = 0;
        }
      }
    }
  }

  const int ds = 2;
  const cv::Size small(size.width / ds, size.height / ds);
  cv::Mat seeds(small, CV_8U, cv::Scalar(255));
  std::vector<std::pair<cv::Point, int>> seed_owner;
  for (size_t c = 0; c < clusters.size(); ++c)
    for (int i : clusters[c].tracks) {
      const FeatureTrack& t = ts[i];
      if (!t.owner || !moving_ids.count(t.owner)) continue;
      const cv::Point p(std::clamp(cvRound(t.position.x / ds), 0, small.width - 1),
                        std::clamp(cvRound(t.position.y / ds), 0, small.height - 1));
      seeds.at<uint8_t>(p) = 0;
      seed_owner.emplace_back(p, t.owner);
    }
  // each moving entity's image motion since the last frame: its features' mean step
  std::unordered_map<int, cv::Point2f> shifts;
  {
    std::unordered_map<int, int> steps;
    for (const FeatureTrack& t : ts)
      if (moving_ids.count(t.owner) && t.history.size() >= 2) {
        shifts[t.owner] += t.history.back() - t.history[t.history.size() - 2];
        ++steps[t.owner];
      }
    for (auto& [id, shift] : shifts) shift *= 1.f / steps[id];
  }
  // an entity found standing still (an object) keeps seeds over its last mask, carried by that
  // motion: a can held by the hand has few corners of its own, and without them the
  // hand's features would claim its pixels
  for (int id : moving_ids) {
    const Entity& e = entities_.at(id);
    if (!e.seen_static || e.mask.empty()) continue;
    const cv::Point2f shift = shifts[id];
    const int step = 3 * ds;
    for (int v = step / 2; v < e.mask.rows; v += step)
      for (int u = step / 2; u < e.mask.cols; u += step) {
        if (!e.mask.at<uint8_t>(v, u)) continue;
        const cv::Point p(std::clamp(cvRound((e.box.x + u + shift.x) / ds), 0, small.width - 1),
                          std::clamp(cvRound((e.box.y + v + shift.y) / ds), 0, small.height - 1));
        seeds.at<uint8_t>(p) = 0;
        seed_owner.emplace_back(p, id);
      }
  }
  cv::Mat dist, voronoi;
  cv::distanceTransform(seeds, dist, voronoi, cv::DIST_L2, 3, cv::DIST_LABEL_PIXEL);
  std::unordered_map<int, int> label_owner;
  for (const auto& [p, owner] : seed_owner) label_owner.emplace(voronoi.at<int>(p), owner);
  cv::Mat owner_small(small, CV_32S, cv::Scalar(0));
  const float max_d = static_cast<float>(config_.mask_max_distance_px / ds);
  for (int v = 0; v < small.height; ++v) {
    const int* l = voronoi.ptr<int>(v);
    const float* d = dist.ptr<float>(v);
    int* o = owner_small.ptr<int>(v);
    for (int u = 0; u < small.width; ++u) {
      if (d[u] > max_d) continue;
      auto it = label_owner.find(l[u]);
      if (it != label_owner.end()) o[u] = it->second;
    }
  }
  cv::Mat owner_full;
  cv::resize(owner_small, owner_full, size, 0, 0, cv::INTER_NEAREST);
  const int reach = static_cast<int>(config_.mask_max_distance_px) + 2;
  for (int id : moving_ids) {
    // the entity's features, and the window they can claim pixels in
    std::vector<cv::Point> pts;
    for (const FeatureTrack& t : ts)
      if (t.owner == id && t.cluster >= 0) pts.push_back(Pixel(t.position, size));
    if (pts.empty()) continue;
    const cv::Rect roi = cv::Rect(cv::boundingRect(pts).tl() - cv::Point(reach, reach),
                                  cv::boundingRect(pts).br() + cv::Point(reach, reach)) &
                         cv::Rect(0, 0, size.width, size.height);
    cv::Mat m = (owner_full(roi) == id) & region(roi);
    // keep the connected pieces that hold the entity's features
    cv::Mat cc;
    const int n = cv::connectedComponents(m, cc, 8, CV_32S);
    std::vector<uint8_t> keep(n, 0);
    for (const cv::Point& p : pts) keep[cc.at<int>(p - roi.tl())] = 255;
    keep[0] = 0;
    for (int v = 0; v < m.rows; ++v) {
      const int* l = cc.ptr<int>(v);
      uint8_t* o = m.ptr<uint8_t>(v);
      for (int u = 0; u < m.cols; ++u) o[u] = keep[l[u]];
    }
    cv::Mat full = cv::Mat::zeros(size, CV_8U);
    Entity& e = entities_.at(id);
    const int area = cv::countNonZero(m);
    if (area > 0) m.copyTo(full(roi));
    if (area < 0.5 * e.area_px && !e.mask.empty()) {
      // the moving region lost most of the entity (it slows down, another mover claims its
      // pixels): its last mask, carried along by its features' motion, fills in
      const cv::Point2f shift = shifts[id];
      const cv::Rect moved = e.box + cv::Point(cvRound(shift.x), cvRound(shift.y));
      const cv::Rect r = moved & cv::Rect(0, 0, size.width, size.height);
      if (r.area() > 0) full(r) |= e.mask(r - moved.tl());
    } else if (area == 0 && pts.size() >= 3) {
      // no usable region: the features' hull stands in
      std::vector<cv::Point> hull;
      cv::convexHull(pts, hull);
      cv::fillConvexPoly(full, hull, cv::Scalar(255));
      cv::dilate(full(roi), full(roi), cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
    }
    SetMask(&e, full, ctx);
  }
}

void EntityTracker::UpdateFromStatic(const TrackingContext& ctx, std::vector<FeatureTrack>* tracks,
                                     const std::vector<StaticSegment>& segments, const cv::Mat& covered) {
  const cv::Size size = ctx.frame->bgr.size();
  std::vector<FeatureTrack>& ts = *tracks;
  std::unordered_map<int, int> alive;
  for (const FeatureTrack& t : ts)
    if (t.owner) ++alive[t.owner];
  std::set<int> matched;
  for (const StaticSegment& s : segments) {
    // 1. the entity whose features lie on the segment
    std::map<int, int> votes;
    for (const FeatureTrack& t : ts)
      if (t.owner && s.mask.at<uint8_t>(Pixel(t.position, size))) ++votes[t.owner];
    int id = 0, best_votes = 0;
    for (const auto& [owner, v] : votes) {
      const Entity& e = entities_.at(owner);
      if (e.moving || matched.count(owner)) continue;
      if (v >= config_.min_participant_tracks && v >= 0.5 * alive[owner] && v > best_votes) {
        best_votes = v;
        id = owner;
      }
    }
    // 2. the still entity it overlaps
    if (id == 0) {
      double best_iou = config_.static_match_iou;
      for (const auto& [eid, e] : entities_) {
        if (e.moving || matched.count(eid) || e.mask.empty()) continue;
        const double iou = IoU(s.mask, e.box, e.mask);
        if (iou > best_iou) {
          best_iou = iou;
          id = eid;
        }
      }
    }
    // 3. a remembered entity near it (by position, then appearance), else a new one
    if (id == 0) {
      const cv::Moments m = cv::moments(s.mask, true);
      const Vec2 c(m.m10 / std::max(1.0, m.m00), m.m01 / std::max(1.0, m.m00));
      id = FindByPosition(ctx, c, s.centroid_camera, s.mask, false);
      if (id != 0 && matched.count(id)) id = 0;
    }
    if (id == 0) id = NewEntity().id;
    matched.insert(id);
    Entity& e = entities_.at(id);
    SetMask(&e, s.mask, ctx);
    e.seen_static = true;
    for (FeatureTrack& t : ts)
      if (t.owner == 0 && s.mask.at<uint8_t>(Pixel(t.position, size))) t.owner = id;
  }

  // still entities the segmenter looked at but did not find: hidden behind something nearer,
  // or gone (then they fade out of memory)
  for (auto& [id, e] : entities_) {
    if (matched.count(id) || e.moving || e.mask.empty() || !e.seen_static) continue;
    const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
    if (r.area() == 0) continue;
    const cv::Mat m = e.mask(r - e.box.tl());
    const int area = std::max(1, cv::countNonZero(m));
    if (cv::countNonZero(covered(r) & m) < 0.5 * area) continue;
    int nearer = 0;
    if (!ctx.depth.empty() && e.surface_depth_m > 0) {
      const cv::Mat in_front = (ctx.depth(r) < (e.surface_depth_m - 0.03f)) & (ctx.depth(r) > 0);
      nearer = cv::countNonZero(in_front & m);
    }
    if (nearer >= 0.3 * area) continue;  // occluded: remembered as it was
    e.unseen = std::max(e.unseen, 1);
  }
}

std::vector<int> EntityTracker::EntitiesNeedingFeatures(int min_features) const {
  std::vector<int> out;
  for (const auto& [id, e] : entities_)
    if (e.visible && e.num_tracks < min_features && !e.mask.empty()) out.push_back(id);
  return out;
}

SceneEntities EntityTracker::Finish(const TrackingContext& ctx, const std::vector<FeatureTrack>& tracks) {
  const cv::Size size = ctx.frame->bgr.size();
  // features and motion of each entity
  std::unordered_map<int, std::pair<int, cv::Point2f>> feat;
  for (const FeatureTrack& t : tracks)
    if (t.owner) {
      auto& f = feat[t.owner];
      ++f.first;
      f.second += t.velocity;
    }
  for (auto& [id, e] : entities_) {
    auto it = feat.find(id);
    e.num_tracks = it == feat.end() ? 0 : it->second.first;
    const cv::Point2f v = e.num_tracks ? it->second.second * (1.f / e.num_tracks) : cv::Point2f(0, 0);
    e.velocity_px = e.moving ? Vec2(v.x, v.y) : Vec2::Zero();
    e.travel_px += e.velocity_px.norm();
    if (!e.observed_this_frame) {
      // a still entity is seen through its features, or while nothing moves over it
      bool seen = !e.moving && e.num_tracks >= 2;
      if (!seen && e.seen_static && !e.mask.empty() && !ctx.moving.empty()) {
        const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
        const int over = r.area() ? cv::countNonZero(ctx.moving(r) & e.mask(r - e.box.tl())) : 0;
        seen = e.unseen == 0 && over < 0.1 * std::max(1, e.area_px);
      }
      if (seen) {
        e.observed_this_frame = true;
      } else {
        ++e.unseen;
      }
    }
    e.frames_still = e.moving ? 0 : e.frames_still + 1;
  }
  // forget the lost
  for (auto it = entities_.begin(); it != entities_.end();) {
    const Entity& e = it->second;
    const int limit = e.seen_static ? config_.max_unseen_static_frames : config_.max_unseen_frames;
    const bool noise = !e.seen_static && e.travel_px < config_.min_travel_px &&
                       e.frames_still > config_.noise_still_frames;
    if (e.unseen > limit || e.mask.empty() || noise)
      it = entities_.erase(it);
    else
      ++it;
  }
  // connections hold while the two keep touching
  for (auto& [id, e] : entities_) {
    for (auto it = e.connected.begin(); it != e.connected.end();) {
      auto other = entities_.find(it->first);
      bool keep = other != entities_.end();
      if (keep && !co_moving_.count({std::min(id, it->first), std::max(id, it->first)})) {
        const cv::Rect a(e.box.x - 3, e.box.y - 3, e.box.width + 6, e.box.height + 6);
        keep = (a & other->second.box).area() > 0 && --it->second > 0;
      }
      it = keep ? std::next(it) : e.connected.erase(it);
    }
  }

  // visible pixels: still entities first, moving ones in front
  cv::Mat labels(size, CV_16U, cv::Scalar(0));
  auto paint = [&](const Entity& e) {
    const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
    if (r.area() == 0) return;
    labels(r).setTo(cv::Scalar(e.id), e.mask(r - e.box.tl()));
  };
  for (const auto& [id, e] : entities_)
    if (!e.moving && e.observed_this_frame) paint(e);
  for (const auto& [id, e] : entities_)
    if (e.moving) paint(e);

  SceneEntities out;
  out.frame_index = ctx.frame->index;
  out.time_s = ctx.frame->time_s;
  out.image_size = size;
  const Pose& T = ctx.frame->camera.T_robot_camera;
  const double fps = ctx.dt_s > 0 ? 1.0 / ctx.dt_s : 30.0;
  for (auto& [id, e] : entities_) {
    SceneEntity se;
    se.id = id;
    const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
    cv::Mat visible = r.area() ? cv::Mat(labels(r) == id) : cv::Mat();
    const int visible_px = visible.empty() ? 0 : cv::countNonZero(visible);
    e.visible = e.observed_this_frame && visible_px >= config_.occluded_visible_share * std::max(1, e.area_px);
    if (e.visible && visible_px > 0) {
      const cv::Rect vb = cv::boundingRect(visible) + r.tl();
      se.box = vb;
      se.mask = visible(vb - r.tl()).clone();
      se.area_px = visible_px;
    } else {
      se.box = e.box;
      se.mask = e.mask.clone();
      se.area_px = e.area_px;
      if (r.area()) labels(r).setTo(0, visible);
    }
    se.image_centroid_px = e.centroid_px;
    se.image_velocity_px_s = e.velocity_px * fps;
    se.centroid_camera = e.centroid_camera;
    if (e.centroid_camera) se.centroid_robot = T * *e.centroid_camera;
    for (const auto& [other, left] : e.connected) se.connected_to.push_back(other);
    se.moving = e.moving;
    se.visible = e.visible;
    se.age_frames = static_cast<int>(frame_ - e.first_frame);
    se.unseen_frames = e.unseen;
    se.num_features = e.num_tracks;
    se.frames_still = e.frames_still;
    out.entities.push_back(std::move(se));
  }
  out.labels = labels;
  labels.convertTo(owner_map_, CV_32S);
  // a new feature on a still entity belongs to it at once, but not where something nearer now
  // covers its remembered surface (a hand that stopped over it)
  seed_owner_map_ = owner_map_.clone();
  if (!ctx.depth.empty()) {
    const float tol = static_cast<float>(config_.still_depth_tolerance_m);
    for (const auto& [id, e] : entities_) {
      if (e.moving || !e.visible || e.depth.size() != e.mask.size()) continue;
      const cv::Rect r = e.box & cv::Rect(0, 0, size.width, size.height);
      for (int v = r.y; v < r.br().y; ++v) {
        const float* z0 = e.depth.ptr<float>(v - e.box.y);
        const float* z = ctx.depth.ptr<float>(v);
        int* o = seed_owner_map_.ptr<int>(v);
        for (int u = r.x; u < r.br().x; ++u)
          if (o[u] == id && z0[u - e.box.x] > 0 && z[u] > 0 && z[u] < z0[u - e.box.x] - tol) o[u] = 0;
      }
    }
  }
  return out;
}

}  // namespace macsi::perception
