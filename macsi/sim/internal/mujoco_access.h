#pragma once
/// Raw MuJoCo access to a World, for the sim-side implementations only: the robot body
/// (macsi/body/mujoco_body), the caregiver's hand, ground truth and the caregiver's world query.
/// Perception, curiosity, action and the experiment loop must not include this header
/// (test/boundary_test.cc enforces it).

#include <functional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "macsi/sim/world.h"

namespace macsi::sim {

/// One object of the scene as compiled.
struct CompiledObject {
  std::string id;
  int body = -1;       ///< root body id
  int qpos_adr = -1;   ///< free joint qpos address (7 numbers: position, quaternion w x y z)
  int dof_adr = -1;    ///< free joint dof address (6 numbers)
  int first_body = -1, last_body = -1;  ///< body id range [first, last] of the object's subtree
  int weld_caregiver = -1;  ///< equality ids of the (inactive) attachment welds
  int weld_left = -1;
  int weld_right = -1;
};

namespace internal {

/// A low-level controller run before every physics step, whoever steps the world (the robot's
/// joint and Cartesian controllers, the caregiver's hand trajectory). It writes controls
/// (ctrl, qfrc_applied, mocap poses, attachments), never object poses.
using PreStepHook = std::function<void(const mjModel*, mjData*)>;

struct MujocoAccess {
  static mjModel* model(const World& w);
  static mjData* data(const World& w);
  static const std::vector<CompiledObject>& objects(const World& w);
  /// Object index owning a body id, or -1.
  static int ObjectOfBody(const World& w, int body);
  /// Registers a pre-step controller; returns an id for RemovePreStepHook. Hooks run in the
  /// order they were added.
  static int AddPreStepHook(World& w, PreStepHook hook);
  static void RemovePreStepHook(World& w, int id);
  /// Renders the segmentation of a camera: per pixel (CV_32S) the object index, -1 elsewhere.
  static cv::Mat RenderObjectSegmentation(const World& w, const std::string& camera);
  /// Renders the segmentation of a camera: per pixel (CV_32S) the model geom id, -1 where
  /// nothing is drawn.
  static cv::Mat RenderGeomSegmentation(const World& w, const std::string& camera);
};

}  // namespace internal
}  // namespace macsi::sim
