#pragma once
/// Views of simulated objects for the appearance benchmark on rendered data (issue 6's check on
/// the catalogue): each object alone on the table at a random place, heading and resting side,
/// seen by the overhead RGB-D sensor (depth noise on), cut out by the robot's own still-scene
/// perception (no simulator ground truth). The first `train` views of each object are for
/// learning, the next `test` for recognition.

#include <string>
#include <vector>

#include "macsi/common/geometry.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/perception/appearance/object_dataset.h"
#include "macsi/sim/catalogue.h"

namespace macsi::experiments {

struct RenderedViewsConfig {
  int train = 10;  ///< views per object to learn from
  int test = 10;   ///< views per object to recognise
  uint64_t seed = 1;
  /// Where the object is put (robot frame, m): inside the arms' reach, as in the experiments.
  double x_min = 0.28, x_max = 0.45, y_min = -0.18, y_max = 0.18;
  StillSceneConfig still;
};

/// Views whose still-scene perception found no object are redrawn (up to 5 tries) and counted.
struct RenderedViews {
  std::vector<appearance::BenchSample> samples;  ///< object by object, train views first
  int redrawn = 0;
};

/// Renders the views of ids (objects of catalogue); home_hands: the robot's hands at rest (robot
/// frame), which perception sets apart. Deterministic for a seed. Throws macsi::Error on an
/// unknown id or when an object is never found in 5 tries.
RenderedViews RenderObjectViews(const sim::ObjectCatalogue& catalogue, const std::vector<std::string>& ids,
                                const RenderedViewsConfig& config, const std::vector<Vec3>& home_hands);

}  // namespace macsi::experiments
