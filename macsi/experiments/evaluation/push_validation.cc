#include "macsi/experiments/evaluation/push_validation.h"

#include "macsi/sim/ground_truth.h"

namespace macsi::experiments {

std::optional<Vec3> TrueVisibleCentroid(const sim::World& world, const RgbdFrame& frame, const std::string& id) {
  namespace gt = sim::ground_truth;
  const cv::Mat segmentation = gt::Segmentation(world, sim::kOverheadCamera);
  return gt::VisibleSurfaceCentroid(frame, segmentation, gt::ObjectIndex(world, id));
}

TrueObjectLook TrueLookOf(const sim::World& world, const RgbdFrame& frame, const std::string& id) {
  return {TrueVisibleCentroid(world, frame, id), sim::ground_truth::ObjectStateOf(world, id).pose};
}

}  // namespace macsi::experiments
