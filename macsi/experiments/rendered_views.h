#pragma once
/// Views of simulated objects for the appearance benchmark on rendered data (issue 6's check on
/// the catalogue): each object alone on the table at a random place, heading and resting side,
/// seen by the overhead RGB-D sensor (depth noise on), cut out by the robot's own still-scene
/// perception (no simulator ground truth). The first `train` views of each object are for
/// learning, the next `test` for recognition.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "macsi/common/geometry.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/perception/appearance/appearance_config.h"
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

/// How well a view the appearance model has just learned matches the same object after the
/// small pose changes a push makes, against a change of resting side: the noise under the
/// experiments' new-view thresholds (recognition.new_view_likelihood: 0.10 in III-A, 0.07 in
/// III-B, 0.25 by default). For each base pose (a random place, heading and resting side) the
/// object is rendered and cut out by still-scene perception, learned into a fresh model as its
/// only view, and recognised after each change:
///  - `again`: the same pose rendered again (another depth-noise draw, so another mask);
///  - `moved_<d>mm`: slid by d along a random direction on the table, same heading;
///  - `turned_<a>deg`: turned by a about the vertical, same place;
///  - `other_side`: each other resting side, same place and heading.
struct ViewStabilityConfig {
  int bases = 5;  ///< base poses per object
  uint64_t seed = 1;
  std::vector<double> moves_m = {0.005, 0.02, 0.08};
  std::vector<double> turns_deg = {5, 15, 30, 90};
  /// Where the base poses are drawn (robot frame, m); moves stay inside.
  double x_min = 0.32, x_max = 0.45, y_min = -0.15, y_max = 0.15;
  StillSceneConfig still;
};

/// Runs the measurement; JSON: `changes` (per change, in the order above: the likelihood's
/// quartiles over every object and base, and the share at or above 0.07, 0.10 and 0.25),
/// `per_object` (per object and change, the median likelihood), `per_side` (per object and
/// resting side of the base pose: `bases`, the base poses learned on that side, and per change
/// the median likelihood; "other_side" is every other side seen from that base), `not_seen`
/// (renders perception found no object in, left out). Deterministic for a seed. Throws
/// macsi::Error on an unknown id.
/// on_base (optional) is called with the number of base poses done after each one.
nlohmann::json MeasureViewStability(const sim::ObjectCatalogue& catalogue, const std::vector<std::string>& ids,
                                    const ViewStabilityConfig& config, const std::vector<Vec3>& home_hands,
                                    const appearance::AppearanceConfig& appearance,
                                    const std::function<void(int done)>& on_base = {});

}  // namespace macsi::experiments
