#include "macsi/experiments/evaluation/push_validation.h"

#include "macsi/sim/ground_truth.h"

namespace macsi::experiments {

TrueObjectLook TrueLookOf(const sim::World& world, const RgbdFrame& frame, const std::string& id) {
  namespace gt = sim::ground_truth;
  const cv::Mat segmentation = gt::Segmentation(world, sim::kOverheadCamera);
  const int index = gt::ObjectIndex(world, id);
  TrueObjectLook look;
  look.visible_centroid = gt::VisibleSurfaceCentroid(frame, segmentation, index);
  look.pose = gt::ObjectStateOf(world, id).pose;
  look.axis = TableAxisOf(gt::VisibleSurfacePoints(frame, segmentation, index));
  look.mask = segmentation == index;
  return look;
}

}  // namespace macsi::experiments
