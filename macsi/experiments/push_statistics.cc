#include "macsi/experiments/push_statistics.h"

#include <algorithm>
#include <cmath>

namespace macsi::experiments {

const char* RollingClassName(RollingClass c) {
  switch (c) {
    case RollingClass::kRollsFreely:
      return "rolls_freely";
    case RollingClass::kRollsAlongAxis:
      return "rolls_along_axis";
    case RollingClass::kDoesNotRoll:
      return "does_not_roll";
  }
  return "does_not_roll";
}

RollingClass ClassifyRolling(double median_dy_m, const RollingThresholds& t) {
  if (median_dy_m > t.free_m) return RollingClass::kRollsFreely;
  if (median_dy_m > t.axis_m) return RollingClass::kRollsAlongAxis;
  return RollingClass::kDoesNotRoll;
}

Quartiles QuartilesOf(std::vector<double> v) {
  Quartiles q;
  q.n = static_cast<int>(v.size());
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  // linear interpolation at rank p (n − 1)
  auto at = [&](double p) {
    const double h = p * (v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
  };
  q.q1 = at(0.25);
  q.median = at(0.5);
  q.q3 = at(0.75);
  return q;
}

namespace {

DirectionalRolling SplitByDirection(const std::vector<PushMeasure>& pushes, const RollingThresholds& thresholds) {
  DirectionalRolling d;
  std::vector<double> kept, along, across;
  for (const PushMeasure& p : pushes) {
    if (!p.measured) continue;
    if (std::abs(p.displacement.z()) > kToppleDz) {
      ++d.toppled;
      continue;
    }
    kept.push_back(p.displacement.y());
    if (!p.axis || p.axis->elongation < kElongated) {
      ++d.round;
      continue;
    }
    (p.axis->to_push_deg < kAlongAxisDeg ? along : across).push_back(p.displacement.y());
  }
  d.along = QuartilesOf(along);
  d.across = QuartilesOf(across);
  d.rolling = ClassifyRolling(QuartilesOf(kept).median, thresholds);
  if (d.rolling != RollingClass::kDoesNotRoll) return d;
  auto rolls = [&](const Quartiles& q) { return q.n >= kMinPushesPerDirection && q.median > thresholds.axis_m; };
  const bool a = rolls(d.along), c = rolls(d.across);
  if (a != c) {
    d.rolling = RollingClass::kRollsAlongAxis;
    d.rolls_when_pushed = a ? "along" : "across";
  }
  return d;
}

}  // namespace

PushSummary SummarisePushes(const std::vector<PushMeasure>& pushes, const RollingThresholds& thresholds) {
  PushSummary s;
  s.trials = static_cast<int>(pushes.size());
  std::vector<double> dx, dy, dz, ex, ey, ez, rotation, axis_error;
  int changed = 0, toppled = 0, turned = 0, tilted = 0, unexplained = 0;
  for (const PushMeasure& p : pushes) {
    if (!p.measured) continue;
    ++s.measured;
    dx.push_back(p.displacement.x());
    dy.push_back(p.displacement.y());
    dz.push_back(p.displacement.z());
    changed += p.view_changed;
    toppled += std::abs(p.displacement.z()) > kToppleDz;
    if (p.true_displacement) {
      const Vec3 e = (p.displacement - *p.true_displacement).cwiseAbs();
      ex.push_back(e.x());
      ey.push_back(e.y());
      ez.push_back(e.z());
    }
    if (p.axis && p.true_axis && p.true_axis->elongation >= kElongated)
      axis_error.push_back(std::abs(p.axis->to_push_deg - p.true_axis->to_push_deg));
    if (p.true_rotation_deg && p.true_tilt_deg) {
      rotation.push_back(*p.true_rotation_deg);
      const bool turn = *p.true_rotation_deg > kTurnDeg, tilt = *p.true_tilt_deg > kTiltDeg;
      turned += turn;
      tilted += tilt;
      unexplained += p.view_changed && !turn && !tilt;
    }
  }
  s.dx = QuartilesOf(dx);
  s.dy = QuartilesOf(dy);
  s.dz = QuartilesOf(dz);
  if (s.measured > 0) {
    s.view_change_rate = static_cast<double>(changed) / s.measured;
    s.topple_rate = static_cast<double>(toppled) / s.measured;
  }
  s.rolling = ClassifyRolling(s.dy.median, thresholds);
  s.by_direction = SplitByDirection(pushes, thresholds);
  s.axis_validated = static_cast<int>(axis_error.size());
  if (!axis_error.empty()) s.axis_error_deg = QuartilesOf(axis_error).median;
  s.validated = static_cast<int>(ex.size());
  if (!ex.empty())
    s.perceived_vs_true_error = Vec3(QuartilesOf(ex).median, QuartilesOf(ey).median, QuartilesOf(ez).median);
  if (!rotation.empty()) {
    s.true_rotation_median_deg = QuartilesOf(rotation).median;
    s.true_turn_rate = static_cast<double>(turned) / rotation.size();
    s.true_tilt_rate = static_cast<double>(tilted) / rotation.size();
    s.unexplained_view_change_rate = static_cast<double>(unexplained) / rotation.size();
  }
  return s;
}

RotationChange RotationBetween(const Mat3& before, const Mat3& after) {
  constexpr double kDeg = 180.0 / M_PI;
  RotationChange r;
  r.angle_deg = Eigen::AngleAxisd(after * before.transpose()).angle() * kDeg;
  // the world's up direction seen from the body, before and after
  const Vec3 up_before = before.transpose() * Vec3::UnitZ(), up_after = after.transpose() * Vec3::UnitZ();
  r.tilt_deg = std::acos(std::clamp(up_before.dot(up_after), -1.0, 1.0)) * kDeg;
  return r;
}

}  // namespace macsi::experiments
