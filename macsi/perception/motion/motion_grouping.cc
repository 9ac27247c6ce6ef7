#include "macsi/perception/motion/motion_grouping.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

DenseMotion::DenseMotion(const MotionConfig& config) : config_(config) {
  MACSI_CHECK(config_.flow_downscale >= 1, "flow_downscale must be >= 1");
  const int preset = std::clamp(config_.dis_preset, 0, 2);
  dis_ = cv::DISOpticalFlow::create(preset == 0   ? cv::DISOpticalFlow::PRESET_ULTRAFAST
                                    : preset == 1 ? cv::DISOpticalFlow::PRESET_FAST
                                                  : cv::DISOpticalFlow::PRESET_MEDIUM);
}

void DenseMotion::Update(const cv::Mat& gray, const cv::Mat& workspace) {
  const int ds = config_.flow_downscale;
  cv::Mat small;
  if (ds > 1)
    cv::resize(gray, small, cv::Size(gray.cols / ds, gray.rows / ds), 0, 0, cv::INTER_AREA);
  else
    small = gray.clone();
  moving_ = cv::Mat::zeros(gray.size(), CV_8U);
  moving_share_ = 0;
  if (prev_small_.empty() || prev_small_.size() != small.size()) {
    prev_small_ = small;
    flow_ = cv::Mat::zeros(small.size(), CV_32FC2);
    return;
  }
  dis_->calc(prev_small_, small, flow_);
  cv::Mat changed;
  if (config_.diff_threshold > 0) {
    cv::absdiff(prev_small_, small, changed);
    changed = changed > config_.diff_threshold;
    const int g = 2 * std::max(1, config_.diff_grow_px / ds) + 1;
    cv::dilate(changed, changed, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(g, g)));
  }
  prev_small_ = small;

  // moving pixels at reduced resolution
  const float thr = static_cast<float>(config_.moving_flow_px / ds);
  cv::Mat m(small.size(), CV_8U);
  for (int v = 0; v < m.rows; ++v) {
    const cv::Vec2f* f = flow_.ptr<cv::Vec2f>(v);
    uint8_t* o = m.ptr<uint8_t>(v);
    for (int u = 0; u < m.cols; ++u) o[u] = (f[u][0] * f[u][0] + f[u][1] * f[u][1] > thr * thr) ? 255 : 0;
  }
  if (!changed.empty()) m &= changed;
  cv::Mat ws_small;
  if (!workspace.empty()) {
    cv::resize(workspace, ws_small, small.size(), 0, 0, cv::INTER_NEAREST);
    m &= ws_small;
  }
  const int close = std::max(1, config_.mask_close_px / ds);
  if (close > 1)
    cv::morphologyEx(m, m, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(close | 1, close | 1)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  const int min_area = std::max(1, config_.min_region_px / (ds * ds));
  std::vector<uint8_t> keep(n, 0);
  for (int i = 1; i < n; ++i) keep[i] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_area ? 255 : 0;
  for (int v = 0; v < m.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    uint8_t* o = m.ptr<uint8_t>(v);
    for (int u = 0; u < m.cols; ++u) o[u] = keep[l[u]];
  }
  const int ws_count = ws_small.empty() ? m.rows * m.cols : cv::countNonZero(ws_small);
  moving_share_ = ws_count > 0 ? double(cv::countNonZero(m)) / ws_count : 0;
  cv::resize(m, moving_, gray.size(), 0, 0, cv::INTER_NEAREST);
}

namespace {

struct UnionFind {
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<int> parent;
};

float Tolerance(const MotionConfig& config, float speed) {
  return static_cast<float>(config.velocity_tolerance_px + config.velocity_tolerance_rel * speed);
}

// Single linkage chains through features of mixed motion (at occlusion boundaries, where two
// movers cross); a group whose velocities form two distinct modes is split by 2-means on the
// velocities, each half re-linked by distance alone, recursively.
void SplitByVelocity(const std::vector<FeatureTrack>& ts, std::vector<int> members, const MotionConfig& config,
                     int depth, std::vector<std::vector<int>>* out) {
  if (depth > 3 || static_cast<int>(members.size()) < 2 * config.min_cluster_tracks) {
    out->push_back(std::move(members));
    return;
  }
  cv::Point2f mean(0, 0);
  for (int i : members) mean += ts[i].velocity;
  mean *= 1.f / members.size();
  auto far_from = [&](const cv::Point2f& p) {
    int best = members[0];
    float bd = -1;
    for (int i : members) {
      const cv::Point2f d = ts[i].velocity - p;
      if (d.dot(d) > bd) {
        bd = d.dot(d);
        best = i;
      }
    }
    return ts[best].velocity;
  };
  cv::Point2f a = far_from(mean), b = far_from(a);
  std::vector<uint8_t> side(members.size(), 0);
  for (int it = 0; it < 5; ++it) {
    cv::Point2f sa(0, 0), sb(0, 0);
    int na = 0, nb = 0;
    for (size_t k = 0; k < members.size(); ++k) {
      const cv::Point2f v = ts[members[k]].velocity;
      const cv::Point2f da = v - a, db = v - b;
      side[k] = db.dot(db) < da.dot(da);
      if (side[k]) {
        sb += v;
        ++nb;
      } else {
        sa += v;
        ++na;
      }
    }
    if (na == 0 || nb == 0) break;
    a = sa * (1.f / na);
    b = sb * (1.f / nb);
  }
  const cv::Point2f dab = a - b;
  const float speed = std::max(std::sqrt(a.dot(a)), std::sqrt(b.dot(b)));
  const float tol = 2 * Tolerance(config, speed);
  int na = 0;
  for (uint8_t s : side) na += s == 0;
  const int nb = static_cast<int>(members.size()) - na;
  if (dab.dot(dab) <= tol * tol || na < config.min_cluster_tracks || nb < config.min_cluster_tracks) {
    out->push_back(std::move(members));
    return;
  }
  for (uint8_t which : {uint8_t(0), uint8_t(1)}) {
    std::vector<int> half;
    for (size_t k = 0; k < members.size(); ++k)
      if (side[k] == which) half.push_back(members[k]);
    // re-link the half by distance: it may fall apart into several groups
    UnionFind uf(static_cast<int>(half.size()));
    const float d2 = static_cast<float>(config.group_distance_px * config.group_distance_px);
    for (size_t x = 0; x < half.size(); ++x)
      for (size_t y = x + 1; y < half.size(); ++y) {
        const cv::Point2f d = ts[half[x]].position - ts[half[y]].position;
        if (d.dot(d) <= d2) uf.Unite(static_cast<int>(x), static_cast<int>(y));
      }
    std::map<int, std::vector<int>> parts;
    for (size_t x = 0; x < half.size(); ++x) parts[uf.Find(static_cast<int>(x))].push_back(half[x]);
    for (auto& [root, part] : parts) SplitByVelocity(ts, std::move(part), config, depth + 1, out);
  }
}

}  // namespace

std::vector<MotionCluster> GroupMovingTracks(std::vector<FeatureTrack>* tracks,
                                             const cv::Mat& moving_mask, const cv::Mat& depth,
                                             const MotionConfig& config) {
  std::vector<FeatureTrack>& ts = *tracks;
  const float thr = static_cast<float>(config.moving_track_px);
  const cv::Size size = moving_mask.empty() ? depth.size() : moving_mask.size();
  std::vector<int> movers;
  for (int i = 0; i < static_cast<int>(ts.size()); ++i) {
    FeatureTrack& t = ts[i];
    t.cluster = -1;
    t.velocity = t.VelocityOver(config.velocity_window_frames);
    const int u = std::clamp(cvRound(t.position.x), 0, std::max(0, size.width - 1));
    const int v = std::clamp(cvRound(t.position.y), 0, std::max(0, size.height - 1));
    t.depth_m = depth.empty() ? 0.f : std::max(0.f, depth.at<float>(v, u));
    const bool in_motion = moving_mask.empty() || moving_mask.at<uint8_t>(v, u) != 0;
    t.moving = in_motion && t.velocity.dot(t.velocity) > thr * thr && t.history.size() >= 2;
    if (t.moving) movers.push_back(i);
  }

  // neighbours through a grid of cells as large as the grouping distance
  const float cell = static_cast<float>(std::max(1.0, config.group_distance_px));
  auto key = [](int cx, int cy) { return (static_cast<int64_t>(cx) << 32) ^ static_cast<uint32_t>(cy); };
  std::unordered_map<int64_t, std::vector<int>> grid;
  grid.reserve(movers.size() * 2);
  for (int k = 0; k < static_cast<int>(movers.size()); ++k) {
    const cv::Point2f& p = ts[movers[k]].position;
    grid[key(int(std::floor(p.x / cell)), int(std::floor(p.y / cell)))].push_back(k);
  }
  UnionFind uf(static_cast<int>(movers.size()));
  const float d2max = cell * cell;
  const float jump = static_cast<float>(config.group_depth_jump_m);
  for (int k = 0; k < static_cast<int>(movers.size()); ++k) {
    const FeatureTrack& a = ts[movers[k]];
    const int cx = int(std::floor(a.position.x / cell)), cy = int(std::floor(a.position.y / cell));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (int j : it->second) {
          if (j <= k) continue;
          const FeatureTrack& b = ts[movers[j]];
          const cv::Point2f d = a.position - b.position;
          if (d.dot(d) > d2max) continue;
          if (a.depth_m > 0 && b.depth_m > 0 && std::abs(a.depth_m - b.depth_m) > jump) continue;
          const cv::Point2f dv = a.velocity - b.velocity;
          const float speed = std::max(std::sqrt(a.velocity.dot(a.velocity)), std::sqrt(b.velocity.dot(b.velocity)));
          const float tol = Tolerance(config, speed);
          if (dv.dot(dv) > tol * tol) continue;
          uf.Unite(k, j);
        }
      }
  }

  std::unordered_map<int, std::vector<int>> groups;
  for (int k = 0; k < static_cast<int>(movers.size()); ++k) groups[uf.Find(k)].push_back(movers[k]);
  std::vector<std::pair<int, std::vector<int>>> ordered(groups.begin(), groups.end());
  std::sort(ordered.begin(), ordered.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::vector<int>> refined;
  for (auto& [root, members] : ordered) SplitByVelocity(ts, std::move(members), config, 0, &refined);
  std::vector<MotionCluster> clusters;
  for (auto& members : refined) {
    if (static_cast<int>(members.size()) < config.min_cluster_tracks) continue;
    MotionCluster c;
    c.tracks = std::move(members);
    std::vector<cv::Point2f> pts;
    for (int i : c.tracks) {
      c.velocity += ts[i].velocity;
      pts.push_back(ts[i].position);
      ts[i].cluster = static_cast<int>(clusters.size());
    }
    c.velocity *= 1.f / c.tracks.size();
    c.box = cv::boundingRect(pts);
    clusters.push_back(std::move(c));
  }
  return clusters;
}

}  // namespace macsi::perception
