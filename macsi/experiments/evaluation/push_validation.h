#pragma once
/// Validation of the push-left study's perception against simulator ground truth: the true
/// visible-surface centroid of an object, measured the way perception measures its own (the mean
/// 3-D point of the object's pixels with depth in the frame), with the pixels taken from the
/// segmentation render instead of the perceived mask, and the object's true pose. Evaluation
/// only: the loop receives them as a TruthProbe and records them beside its perceived values.

#include <optional>
#include <string>

#include "macsi/common/geometry.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/experiments/push_experiment.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

/// The push-left study's TruthProbe, for object id in frame, a frame of the overhead camera
/// rendered from the world's current state (no simulated time between the two): the true
/// visible-surface centroid (robot frame, m; nullopt when none of the object's pixels has depth),
/// the true pose of the object's root body in the robot frame, and the long axis of the true
/// visible surface (TableAxisOf its points).
TrueObjectLook TrueLookOf(const sim::World& world, const RgbdFrame& frame, const std::string& id);

}  // namespace macsi::experiments
