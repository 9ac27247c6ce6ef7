#include "macsi/perception/motion/static_segmenter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/perception/motion/depth_geometry.h"

namespace macsi::perception {

namespace {

// The table's footprint on its plane, rasterised in plane coordinates (1 cm cells).
class Footprint {
 public:
  Footprint(const cv::Mat& points, const cv::Mat& table_px, const Plane& plane, double margin_m) {
    // an orthonormal basis of the plane
    const Vec3 n = plane.normal;
    e1_ = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    e2_ = n.cross(e1_);
    std::vector<cv::Point2f> pts;
    for (int v = 0; v < points.rows; v += 4)
      for (int u = 0; u < points.cols; u += 4)
        if (table_px.at<uint8_t>(v, u)) pts.push_back(Coords(points.at<cv::Vec3f>(v, u)));
    if (pts.size() < 3) return;
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    cv::Rect2f r = cv::boundingRect(hull);
    const float m = static_cast<float>(margin_m);
    origin_ = cv::Point2f(r.x - m, r.y - m);
    const int w = static_cast<int>(std::ceil((r.width + 2 * m) / kCell)) + 1;
    const int h = static_cast<int>(std::ceil((r.height + 2 * m) / kCell)) + 1;
    if (w <= 0 || h <= 0 || w > 4000 || h > 4000) return;
    grid_ = cv::Mat::zeros(h, w, CV_8U);
    std::vector<cv::Point> poly;
    for (const cv::Point2f& p : hull) poly.emplace_back(cvRound((p.x - origin_.x) / kCell), cvRound((p.y - origin_.y) / kCell));
    cv::fillConvexPoly(grid_, poly, cv::Scalar(255));
    const int k = 2 * static_cast<int>(std::ceil(m / kCell)) + 1;
    if (k > 1) cv::dilate(grid_, grid_, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }

  bool valid() const { return !grid_.empty(); }
  bool Contains(const cv::Vec3f& p) const {
    const cv::Point2f c = Coords(p);
    const int x = static_cast<int>((c.x - origin_.x) / kCell), y = static_cast<int>((c.y - origin_.y) / kCell);
    return x >= 0 && y >= 0 && x < grid_.cols && y < grid_.rows && grid_.at<uint8_t>(y, x);
  }

 private:
  static constexpr float kCell = 0.01f;
  cv::Point2f Coords(const cv::Vec3f& p) const {
    const Vec3 q(p[0], p[1], p[2]);
    return {static_cast<float>(q.dot(e1_)), static_cast<float>(q.dot(e2_))};
  }
  Vec3 e1_, e2_;
  cv::Point2f origin_;
  cv::Mat grid_;
};

// Gives unlabelled foreground pixels the label of the 4-neighbour with the closest depth.
void GrowLabels(cv::Mat* labels, const cv::Mat& foreground, const cv::Mat& depth, double jump_m,
                double jump_rel, int iterations) {
  const int w = labels->cols, h = labels->rows;
  for (int it = 0; it < iterations; ++it) {
    cv::Mat next = labels->clone();
    int changed = 0;
    for (int v = 0; v < h; ++v) {
      const int* l = labels->ptr<int>(v);
      const uint8_t* f = foreground.ptr<uint8_t>(v);
      const float* z = depth.ptr<float>(v);
      int* o = next.ptr<int>(v);
      for (int u = 0; u < w; ++u) {
        if (l[u] != 0 || !f[u]) continue;
        int best = 0;
        float best_dz = std::numeric_limits<float>::infinity();
        auto consider = [&](int uu, int vv) {
          const int lab = labels->at<int>(vv, uu);
          if (lab <= 0) return;
          const float zn = depth.at<float>(vv, uu);
          const float dz = (z[u] > 0 && zn > 0) ? std::abs(z[u] - zn) : 0.5f * float(jump_m);
          if (z[u] > 0 && zn > 0 && dz > jump_m + jump_rel * std::min(z[u], zn)) return;
          if (dz < best_dz) {
            best_dz = dz;
            best = lab;
          }
        };
        if (u > 0) consider(u - 1, v);
        if (u + 1 < w) consider(u + 1, v);
        if (v > 0) consider(u, v - 1);
        if (v + 1 < h) consider(u, v + 1);
        if (best > 0) {
          o[u] = best;
          ++changed;
        }
      }
    }
    *labels = next;
    if (changed == 0) break;
  }
}

// Breadth-first growth of the labels into pixels without depth, while the colour changes little
// from pixel to pixel and stays close to where the growth started, no farther than max_px. Two
// segments whose growths meet inside a hole, coming from similar depths on both sides, are one
// surface broken by the hole (a dark or shiny face the sensor missed): they are merged.
void GrowIntoHoles(cv::Mat* labels, const cv::Mat& depth, const cv::Mat& bgr, const cv::Mat& region,
                   int max_px, double colour_step, double colour_range,
                   double jump_m, double jump_rel) {
  if (max_px <= 0) return;
  const int w = labels->cols, h = labels->rows;

  // only hole pixels enclosed by segments are candidates: looking left, right, up and down, at
  // least three directions meet a segment within 2 * max_px (a hole open onto the far background or
  // the image border is left alone)
  const cv::Mat missing = depth <= 0;
  cv::Mat votes_enclosed = cv::Mat::zeros(h, w, CV_8U);
  auto sweep = [&](int outer_n, int inner_n, auto at) {
    for (int o = 0; o < outer_n; ++o) {
      int last_label = 0, dist = 1 << 20;
      for (int i = 0; i < inner_n; ++i) {
        const cv::Point p = at(o, i);
        if (!missing.at<uint8_t>(p)) {
          last_label = labels->at<int>(p);
          dist = 0;
          continue;
        }
        ++dist;
        if (last_label > 0 && dist <= 2 * max_px) votes_enclosed.at<uint8_t>(p)++;
      }
    }
  };
  sweep(h, w, [](int o, int i) { return cv::Point(i, o); });
  sweep(h, w, [w](int o, int i) { return cv::Point(w - 1 - i, o); });
  sweep(w, h, [](int o, int i) { return cv::Point(o, i); });
  sweep(w, h, [h](int o, int i) { return cv::Point(o, h - 1 - i); });
  struct Item {
    cv::Point p;
    int dist;
    cv::Vec3b origin;
    float origin_z;
  };
  std::vector<Item> queue;
  auto hole = [&](int u, int v) {
    return missing.at<uint8_t>(v, u) && votes_enclosed.at<uint8_t>(v, u) >= 3 && labels->at<int>(v, u) == 0 &&
           (region.empty() || region.at<uint8_t>(v, u));
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (labels->at<int>(v, u) > 0) {
        const bool border = (u > 0 && hole(u - 1, v)) || (u + 1 < w && hole(u + 1, v)) ||
                            (v > 0 && hole(u, v - 1)) || (v + 1 < h && hole(u, v + 1));
        if (border) queue.push_back({{u, v}, 0, bgr.at<cv::Vec3b>(v, u), depth.at<float>(v, u)});
      }
  auto diff = [](const cv::Vec3b& a, const cv::Vec3b& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
  };
  cv::Mat origin_z = depth.clone();  // measured depth, or the depth the growth came from
  const int step = static_cast<int>(colour_step), range = static_cast<int>(colour_range);
  for (size_t head = 0; head < queue.size(); ++head) {
    const Item it = queue[head];
    if (it.dist >= max_px) continue;
    const cv::Vec3b c = bgr.at<cv::Vec3b>(it.p);
    const int lab = labels->at<int>(it.p);
    const cv::Point nbrs[4] = {{it.p.x - 1, it.p.y}, {it.p.x + 1, it.p.y}, {it.p.x, it.p.y - 1}, {it.p.x, it.p.y + 1}};
    for (const cv::Point& q : nbrs) {
      if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h || !hole(q.x, q.y)) continue;
      const cv::Vec3b cq = bgr.at<cv::Vec3b>(q);
      if (diff(c, cq) > step || diff(it.origin, cq) > range) continue;
      labels->at<int>(q) = lab;
      origin_z.at<float>(q) = it.origin_z;
      queue.push_back({q, it.dist + 1, it.origin, it.origin_z});
    }
  }

  // where growths of two segments meet in a hole, compare the depths they came from
  std::map<std::pair<int, int>, std::pair<int, int>> votes;  // (a, b) -> (agree, disagree)
  auto meet = [&](int u0, int v0, int u1, int v1) {
    const int a = labels->at<int>(v0, u0), b = labels->at<int>(v1, u1);
    if (a <= 0 || b <= 0 || a == b) return;
    if (depth.at<float>(v0, u0) > 0 && depth.at<float>(v1, u1) > 0) return;  // not in a hole
    const float za = origin_z.at<float>(v0, u0), zb = origin_z.at<float>(v1, u1);
    auto& vote = votes[{std::min(a, b), std::max(a, b)}];
    const bool close = std::abs(za - zb) <= 2 * (jump_m + jump_rel * std::min(za, zb));
    (close ? vote.first : vote.second)++;
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (u + 1 < w) meet(u, v, u + 1, v);
      if (v + 1 < h) meet(u, v, u, v + 1);
    }
  int max_label = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) max_label = std::max(max_label, labels->at<int>(v, u));
  std::vector<int> parent(max_label + 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  bool merged = false;
  for (const auto& [pair, vote] : votes)
    if (vote.first >= 5 && vote.first > 2 * vote.second) {
      const int a = find(pair.first), b = find(pair.second);
      if (a != b) {
        parent[std::max(a, b)] = std::min(a, b);
        merged = true;
      }
    }
  if (!merged) return;
  for (int v = 0; v < h; ++v) {
    int* l = labels->ptr<int>(v);
    for (int u = 0; u < w; ++u)
      if (l[u] > 0) l[u] = find(l[u]);
  }
}

}  // namespace

std::vector<StaticSegment> SegmentStaticScene(const cv::Mat& bgr, const cv::Mat& depth,
                                              const CameraIntrinsics& intrinsics, const Plane& table,
                                              const StaticSegmenterConfig& config,
                                              const cv::Mat& region) {
  MACSI_CHECK(depth.type() == CV_32F && bgr.type() == CV_8UC3 && depth.size() == bgr.size(),
              "SegmentStaticScene needs CV_8UC3 colour and CV_32F depth of the same size");
  const int w = depth.cols, h = depth.rows;

  // depth: small holes filled, then a median against speckle for the normals
  const cv::Mat filled = FillDepthHoles(depth, 3);
  cv::Mat smooth = filled;
  if (config.smooth_px >= 3) {
    cv::medianBlur(filled, smooth, std::min(5, config.smooth_px | 1));
    smooth.setTo(0, filled <= 0);
  }
  const cv::Mat points = PointMap(filled, intrinsics);
  const cv::Mat spoints = PointMap(smooth, intrinsics);

  // height above the table; table pixels; what rises above it over the table's footprint
  cv::Mat height(h, w, CV_32F), above = cv::Mat::zeros(h, w, CV_8U), table_px = cv::Mat::zeros(h, w, CV_8U);
  for (int v = 0; v < h; ++v) {
    const cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
    float* hh = height.ptr<float>(v);
    uint8_t* a = above.ptr<uint8_t>(v);
    uint8_t* t = table_px.ptr<uint8_t>(v);
    const uint8_t* r = region.empty() ? nullptr : region.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      const float z = p[u][2];
      if (!(z > 0)) {
        hh[u] = 0;
        continue;
      }
      const float x = static_cast<float>(table.SignedDistance(Vec3(p[u][0], p[u][1], z)));
      hh[u] = x;
      const float band = static_cast<float>(config.min_height_m + config.min_height_per_m2 * z * z);
      if (std::abs(x) < band) t[u] = 255;
      if (x > band && x < config.max_height_m && (!r || r[u])) a[u] = 255;
    }
  }
  if (config.footprint_margin_m >= 0) {
    const Footprint footprint(points, table_px, table, config.footprint_margin_m);
    if (footprint.valid()) {
      for (int v = 0; v < h; ++v) {
        uint8_t* a = above.ptr<uint8_t>(v);
        const cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
        for (int u = 0; u < w; ++u)
          if (a[u] && !footprint.Contains(p[u])) a[u] = 0;
      }
    }
  }

  // boundaries between surfaces: depth discontinuities and concave creases
  cv::Mat edges = DepthDiscontinuities(smooth, config.depth_jump_m, config.depth_jump_rel,
                                       config.depth_jump_span_px);
  const cv::Mat normals = SurfaceNormals(spoints, config.normal_step_px, config.depth_jump_rel * 2);
  edges |= ConcaveCreases(spoints, normals, config.normal_step_px, config.concave_angle_deg);

  // surfaces: connected pieces of the foreground between boundaries
  cv::Mat seeds = above & ~edges;
  cv::Mat labels, stats, centroids;
  int n = cv::connectedComponentsWithStats(seeds, labels, stats, centroids, 4, CV_32S);
  std::vector<int> remap(n, 0);
  int next = 1;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= config.min_area_px) remap[i] = next++;
  for (int v = 0; v < h; ++v) {
    int* l = labels.ptr<int>(v);
    for (int u = 0; u < w; ++u) l[u] = remap[l[u]];
  }
  // boundary pixels and small pieces go back to the adjacent surface of closest depth
  GrowLabels(&labels, above, filled, config.depth_jump_m, config.depth_jump_rel, config.grow_iterations);
  GrowIntoHoles(&labels, filled, bgr, region, config.hole_grow_px, config.hole_colour_step,
                config.hole_colour_range, config.depth_jump_m, config.depth_jump_rel);
  int num_labels = next - 1;

  // flat objects: on the table plane, but not of the table's colours
  std::vector<bool> is_flat(num_labels + 1, false);
  if (config.flat_objects && cv::countNonZero(table_px) > 100) {
    cv::Mat lab;
    cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
    // the table's typical colour and spread, robustly
    std::vector<uint8_t> ch[3];
    for (int v = 0; v < h; v += 2)
      for (int u = 0; u < w; u += 2)
        if (table_px.at<uint8_t>(v, u) && (region.empty() || region.at<uint8_t>(v, u))) {
          const cv::Vec3b c = lab.at<cv::Vec3b>(v, u);
          for (int k = 0; k < 3; ++k) ch[k].push_back(c[k]);
        }
    if (ch[0].size() > 50) {
      float med[3];
      for (int k = 0; k < 3; ++k) {
        std::nth_element(ch[k].begin(), ch[k].begin() + ch[k].size() / 2, ch[k].end());
        med[k] = ch[k][ch[k].size() / 2];
      }
      auto dist = [&](const cv::Vec3b& c) {
        const float dl = 0.5f * (c[0] - med[0]), da = c[1] - med[1], db = c[2] - med[2];
        return std::sqrt(dl * dl + da * da + db * db);
      };
      std::vector<float> d;
      for (int v = 0; v < h; v += 2)
        for (int u = 0; u < w; u += 2)
          if (table_px.at<uint8_t>(v, u)) d.push_back(dist(lab.at<cv::Vec3b>(v, u)));
      const size_t q = std::min(d.size() - 1, static_cast<size_t>(config.table_colour_coverage * d.size()));
      std::nth_element(d.begin(), d.begin() + q, d.end());
      const float thr = std::max(20.f, 2.f * d[q]);
      cv::Mat cand = cv::Mat::zeros(h, w, CV_8U);
      for (int v = 0; v < h; ++v) {
        const cv::Vec3b* c = lab.ptr<cv::Vec3b>(v);
        const uint8_t* t = table_px.ptr<uint8_t>(v);
        const int* l = labels.ptr<int>(v);
        uint8_t* o = cand.ptr<uint8_t>(v);
        const uint8_t* r = region.empty() ? nullptr : region.ptr<uint8_t>(v);
        for (int u = 0; u < w; ++u)
          if (t[u] && l[u] == 0 && (!r || r[u]) && dist(c[u]) > thr) o[u] = 255;
      }
      cv::morphologyEx(cand, cand, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
      cv::Mat fl, fs, fc;
      const int nf = cv::connectedComponentsWithStats(cand, fl, fs, fc, 8, CV_32S);
      std::vector<int> fmap(nf, 0);
      for (int i = 1; i < nf; ++i)
        if (fs.at<int>(i, cv::CC_STAT_AREA) >= config.flat_min_area_px) {
          fmap[i] = ++num_labels;
          is_flat.push_back(true);
        }
      for (int v = 0; v < h; ++v) {
        const int* f = fl.ptr<int>(v);
        int* l = labels.ptr<int>(v);
        for (int u = 0; u < w; ++u)
          if (fmap[f[u]]) l[u] = fmap[f[u]];
      }
    }
  }

  // one segment per label
  std::vector<StaticSegment> segments(num_labels);
  std::vector<Vec3> sum(num_labels, Vec3::Zero());
  std::vector<int> count(num_labels, 0);
  for (int i = 0; i < num_labels; ++i) {
    segments[i].mask = cv::Mat::zeros(h, w, CV_8U);
    segments[i].flat = is_flat[i + 1];
  }
  for (int v = 0; v < h; ++v) {
    const int* l = labels.ptr<int>(v);
    const cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
    const float* hh = height.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      if (l[u] <= 0) continue;
      StaticSegment& s = segments[l[u] - 1];
      s.mask.at<uint8_t>(v, u) = 255;
      ++s.area_px;
      if (p[u][2] > 0) {
        sum[l[u] - 1] += Vec3(p[u][0], p[u][1], p[u][2]);
        ++count[l[u] - 1];
        s.max_height_m = std::max<double>(s.max_height_m, hh[u]);
      }
    }
  }
  std::vector<StaticSegment> out;
  for (int i = 0; i < num_labels; ++i) {
    StaticSegment& s = segments[i];
    if (s.area_px < config.min_area_px) continue;
    s.box = cv::boundingRect(s.mask);
    s.touches_border = s.box.x == 0 || s.box.y == 0 || s.box.br().x == w || s.box.br().y == h;
    if (count[i] > 0) s.centroid_camera = sum[i] / count[i];
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), [](const StaticSegment& a, const StaticSegment& b) { return a.area_px > b.area_px; });
  return out;
}

}  // namespace macsi::perception
