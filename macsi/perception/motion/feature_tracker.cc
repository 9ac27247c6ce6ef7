#include "macsi/perception/motion/feature_tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "macsi/common/error.h"

namespace macsi::perception {

cv::Point2f FeatureTrack::VelocityOver(int frames) const {
  if (history.size() < 2 || frames <= 0) return {0, 0};
  const int k = std::min<int>(frames, static_cast<int>(history.size()) - 1);
  const cv::Point2f d = history.back() - history[history.size() - 1 - k];
  return d * (1.f / k);
}

FeatureTracker::FeatureTracker(const FeatureTrackerConfig& config) : config_(config) {
  MACSI_CHECK(config_.lk_window_px >= 3 && config_.lk_window_px % 2 == 1,
              "lk_window_px must be odd and >= 3, got ", config_.lk_window_px);
}

void FeatureTracker::Track(const cv::Mat& gray) {
  MACSI_CHECK(gray.type() == CV_8U, "Track needs a CV_8U image");
  ++frames_;
  const cv::Size win(config_.lk_window_px, config_.lk_window_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(gray, pyramid, win, config_.lk_levels, true);
  if (!prev_pyramid_.empty() && !tracks_.empty() && prev_pyramid_[0].size() == pyramid[0].size()) {
    std::vector<cv::Point2f> p0, p1, back;
    p0.reserve(tracks_.size());
    for (const FeatureTrack& t : tracks_) p0.push_back(t.position);
    std::vector<uint8_t> st, st_back;
    std::vector<float> err;
    const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                config_.lk_iterations, config_.lk_epsilon);
    cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, p0, p1, st, err, win, config_.lk_levels, term);
    back = p0;
    cv::calcOpticalFlowPyrLK(pyramid, prev_pyramid_, p1, back, st_back, err, win, config_.lk_levels,
                             term, cv::OPTFLOW_USE_INITIAL_FLOW);
    const float b = static_cast<float>(config_.border_px);
    const float max_x = gray.cols - 1 - b, max_y = gray.rows - 1 - b;
    const float fb2 = static_cast<float>(config_.max_fb_error_px * config_.max_fb_error_px);
    std::vector<FeatureTrack> kept;
    kept.reserve(tracks_.size());
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (!st[i] || !st_back[i]) continue;
      const cv::Point2f d = back[i] - p0[i];
      if (d.dot(d) > fb2) continue;
      if (p1[i].x < b || p1[i].y < b || p1[i].x > max_x || p1[i].y > max_y) continue;
      FeatureTrack t = std::move(tracks_[i]);
      t.position = p1[i];
      t.history.push_back(p1[i]);
      while (static_cast<int>(t.history.size()) > config_.history_frames) t.history.pop_front();
      ++t.age;
      kept.push_back(std::move(t));
    }
    tracks_ = std::move(kept);
  } else if (!prev_pyramid_.empty() && prev_pyramid_[0].size() != pyramid[0].size()) {
    tracks_.clear();
  }
  prev_pyramid_ = std::move(pyramid);
  gray_ = gray.clone();
}

int FeatureTracker::Seed(const cv::Mat& mask, const cv::Mat& owners, int max_new) {
  if (gray_.empty() || mask.empty()) return 0;
  MACSI_CHECK(mask.type() == CV_8U && mask.size() == gray_.size(), "seed mask must be CV_8U, image size");
  MACSI_CHECK(owners.empty() || (owners.type() == CV_32S && owners.size() == gray_.size()));
  int room = std::min(max_new, config_.max_tracks - static_cast<int>(tracks_.size()));
  if (room <= 0) return 0;

  // keep new corners away from existing tracks and from the image border
  const int b = config_.border_px + config_.lk_window_px / 2;
  const cv::Rect inner(b, b, gray_.cols - 2 * b, gray_.rows - 2 * b);
  cv::Mat free = cv::Mat::zeros(mask.size(), CV_8U);
  mask(inner).copyTo(free(inner));
  const int r = std::max(1, static_cast<int>(std::lround(config_.min_distance_px)));
  for (const FeatureTrack& t : tracks_) {
    const cv::Point p(cvRound(t.position.x), cvRound(t.position.y));
    if (free.at<uint8_t>(std::clamp(p.y, 0, free.rows - 1), std::clamp(p.x, 0, free.cols - 1)) ||
        mask.at<uint8_t>(std::clamp(p.y, 0, free.rows - 1), std::clamp(p.x, 0, free.cols - 1)))
      cv::circle(free, p, r, cv::Scalar(0), cv::FILLED);
  }

  // corners are searched region by region (a few small regions, not the whole image)
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(free, labels, stats, centroids, 8, CV_32S);
  std::vector<int> order;
  int total_area = 0;
  for (int i = 1; i < n; ++i) {
    order.push_back(i);
    total_area += stats.at<int>(i, cv::CC_STAT_AREA);
  }
  if (total_area == 0) return 0;
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return stats.at<int>(x, cv::CC_STAT_AREA) > stats.at<int>(y, cv::CC_STAT_AREA);
  });
  int added = 0;
  const int budget = room;
  for (int i : order) {
    if (room <= 0) break;
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const int quota = std::min(room, std::max(1, static_cast<int>(std::ceil(double(budget) * area / total_area))));
    const cv::Rect roi(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    if (roi.width < 3 || roi.height < 3) continue;
    cv::Mat region = labels(roi) == i;
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(gray_(roi), corners, quota, config_.quality_level, config_.min_distance_px,
                            region, config_.block_size);
    for (const cv::Point2f& c : corners) {
      FeatureTrack t;
      t.id = next_id_++;
      t.position = c + cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
      t.history.push_back(t.position);
      if (!owners.empty()) t.owner = owners.at<int>(cvRound(t.position.y), cvRound(t.position.x));
      tracks_.push_back(std::move(t));
    }
    room -= static_cast<int>(corners.size());
    added += static_cast<int>(corners.size());
  }
  return added;
}

}  // namespace macsi::perception
