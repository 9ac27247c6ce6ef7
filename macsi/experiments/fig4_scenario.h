#pragma once
/// The paper's Fig. 4 as a scripted scenario in the simulated world, perceived frame by frame
/// (`macsi perceive --source sim:SCENE --scenario fig4` and the Fig. 4 check on MuJoCo frames):
///
///   1. hand     the robot moves its right hand, then its left hand, through a few points above
///               the table and back to rest (the paper's footnote 4: the hands are shown first so
///               that their model is learned before objects arrive);
///   2. present  the caregiver puts the object on the table and withdraws her hand
///               (caregiver::Caregiver::Present);
///   3. rest     the scene stands still until perception reports a still object entity on the
///               table (at least rest_s, at most max_rest_s);
///   4. take     the robot takes the object at the 3-D centroid of that entity (perception's,
///               never the simulator's), then lifts it (action::ActionExecutor);
///   5. after    a moment with the object held.
///
/// Frames of the overhead camera are rendered at the camera's rate (its fps, on a fixed schedule
/// of simulated time) from the TimeObserver ticks of these behaviours; every frame goes through
/// ScenePerception with the robot's proprioception at that instant, then to the caller's sink.
/// Deterministic: the same world (scene and seed) and config give the same frames.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/action/action.h"
#include "macsi/action/executor.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/caregiver/caregiver.h"
#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/categories/scene_perception.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

struct Fig4ScenarioConfig {
  /// The object the caregiver presents; empty: the scene's first object.
  std::string object;
  /// The resting side she puts it on; empty: her choice (the teacher profile's).
  std::string side;
  /// Phase 1: the points the right hand visits (robot frame, m), at reach_speed_m_s, pausing
  /// pause_s at each, then back to rest; the left hand then visits their mirror images (y
  /// negated).
  std::vector<Vec3> hand_points = {{0.40, -0.16, 0.12}, {0.46, -0.06, 0.10}, {0.38, -0.10, 0.16}};
  double reach_speed_m_s = 0.3;
  double pause_s = 0.2;
  /// Time given to the robot's servos to take hold of its arms before the first frame, s.
  double body_settle_s = 0.5;
  /// Still frames before the hand moves and between the phases, s.
  double idle_s = 0.3;
  /// Phase 3: the scene stands still at least rest_s; the robot waits at most max_rest_s for a
  /// still object entity (else the scenario ends without the take).
  double rest_s = 0.8;
  double max_rest_s = 4.0;
  /// Phase 4: the object entity is looked for in this box of the robot frame (m), farther than
  /// hand_exclusion_m from the robot's hands (its own arms at rest are not what it takes).
  double reach_x_min = 0.2, reach_x_max = 0.6, reach_y_max = 0.3, reach_max_z = 0.3;
  double hand_exclusion_m = 0.11;
  /// Phase 4: the lift's height, m; phase 5: frames after it, s.
  double lift_height_m = 0.12;
  double after_s = 0.5;
  /// Seeds the caregiver's choices (side, heading, place).
  uint64_t seed = 1;
  caregiver::CaregiverConfig caregiver;
  action::ExecutorConfig action;
  /// The arms reach without the torso: only the arm that acts moves (a torso turn would move the
  /// other arm too, slowly, where perception sees it stand still while its hand moves).
  body::MujocoBodyConfig body = ArmsOnly();
  perception::ScenePerceptionConfig perception;

  static body::MujocoBodyConfig ArmsOnly() {
    body::MujocoBodyConfig c;
    c.use_torso_for_reaching = false;
    return c;
  }
};

/// One perceived frame, as the sink sees it (valid during the call).
struct ScenarioFrame {
  const RgbdFrame& frame;
  const Proprioception& proprioception;
  const perception::SceneEntities& scene;
  const std::string& phase;  ///< "hand", "present", "rest", "take", "lift", "after"
  const perception::ScenePerception& perception;  ///< its state after this frame (evidence, ...)
};
using ScenarioSink = std::function<void(const ScenarioFrame&)>;

struct Fig4Outcome {
  std::string object;
  caregiver::BehaviourOutcome present;
  /// The entity the robot acted on and the target it took from it (robot frame, m).
  std::optional<int> target_entity;
  std::optional<Vec3> target;
  std::optional<action::ActionOutcome> take, lift;
  /// Simulated time at which each phase began, s (world time).
  std::vector<std::pair<std::string, double>> phases;
  int64_t frames = 0;
  /// Every phase ran and the take held the object.
  bool success = false;
  std::string message;  ///< why not
};

/// {"object", "success", "message", "frames", "phases": {name: start_s}, "present", "target_entity",
/// "target", "take", "lift"} (behaviour and action outcomes as caregiver::ToJson, action::ToJson).
nlohmann::json ToJson(const Fig4Outcome& outcome);

/// Runs the scenario in world (not owned; its scene holds the object, on the shelf or on the
/// table). Attaches the robot's body and the caregiver for the run. Throws macsi::Error on an
/// object that is not in the scene.
Fig4Outcome RunFig4Scenario(sim::World& world, const Fig4ScenarioConfig& config, const ScenarioSink& sink);

}  // namespace macsi::experiments
