#include "macsi/experiments/table_axis.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace macsi::experiments {

std::optional<TableAxis> TableAxisOf(const std::vector<Vec3>& points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vec3& p : points) mean += p.head<2>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector2d d = p.head<2>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);  // eigenvalues ascending
  const double small = eig.eigenvalues()(0), large = eig.eigenvalues()(1);
  if (!(large > 1e-12)) return std::nullopt;  // all one point (to a micrometre)
  Eigen::Vector2d axis = eig.eigenvectors().col(1);
  // an axis has no front: the heading is taken in (−π/2, π/2]
  if (axis.x() < -1e-12 || (axis.x() <= 1e-12 && axis.y() < 0)) axis = -axis;
  TableAxis a;
  a.heading_rad = std::atan2(axis.y(), axis.x());
  a.to_push_deg = std::atan2(std::abs(axis.x()), std::abs(axis.y())) * 180.0 / M_PI;
  a.elongation = std::sqrt(large / std::max(small, large * 1e-12));  // finite: it goes to JSON
  return a;
}

double GraspYawAcross(const std::optional<TableAxis>& axis) {
  // yaw 0 closes the pads along y, across a footprint whose long axis runs along x: the yaw
  // that closes across the long axis is the axis's heading
  if (!axis || axis->elongation < kElongated) return 0;
  return axis->heading_rad;
}

}  // namespace macsi::experiments
