#pragma once
/// Experiment III-A of Ivaldi et al. (2014): the push-left study. Every object is pushed
/// `trials` times by the robot; each time the caregiver first puts it on the table (a reachable
/// place, a random heading, another resting side than the last time), and the robot measures
/// with its own perception what the push did: the displacement of the object's visible-surface
/// centroid in the robot frame between the still scenes before (pre) and after (post), whether
/// its main view changed (the appearance module's view of the object at pre and at post), and
/// how many views it has collected of the object. From the median displacement along the push
/// the objects fall into the paper's rolling classes (Fig. 13).
///
/// The push is the push_left primitive at one fixed stroke for every object: the right hand, a
/// vertical paddle, starts beside the object's perceived right edge and moves along +y at 0.35
/// m/s until it has travelled `stroke_m` beyond the point where it first felt the object.
///
/// Each object is its own run (a world holding that object alone, a fresh appearance model, seeded
/// streams derived from the seed and the object id), so an object's trials do not depend on
/// which other objects are studied, in which order, or in which process. Runs are resumable at
/// every trial boundary; a resumed run gives the same trials as an uninterrupted one.
///
/// The loop sees only pixels, proprioception and action outcomes. The true displacement is
/// recorded beside the perceived one for validation only, through a probe the composition root
/// supplies from the evaluation code.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "macsi/action/executor.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/caregiver/caregiver.h"
#include "macsi/experiments/push_statistics.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

struct PushExperimentConfig {
  /// Object ids; empty: the whole catalogue, in catalogue order.
  std::vector<std::string> objects;
  int trials = 30;  ///< pushes per object (the paper: 30)
  uint64_t seed = 1;
  /// The push: hand travel after first contact (m), speed (m/s) and acceleration/braking ramp
  /// (s) of the push_left stroke, the same for every object. The closed hand pushes with the
  /// hard backs of its fingers, which do not hold a ball or a lying can from rolling: at 0.35 m/s
  /// the balls roll on about 0.3 m after the hand stops (0.38–0.41 m in all, within the 0.5 m the
  /// view holds), a can lying across the push 0.2 m, and a box moves about 0.08 m (< 0.15 m). At
  /// 0.5 m/s the balls roll out of view.
  double stroke_m = 0.08;
  double speed_m_s = 0.35;
  double ramp_s = 0.08;
  /// The hand starts this far (m) to the right (−y) of the object's perceived right edge (the
  /// paddle is 4 cm thick: its face is half of that closer).
  double start_clearance_m = 0.06;
  /// Waiting for the scene to be still: the overhead frame is compared with the one
  /// `still_period_s` earlier; the scene is still when at most `still_max_pixels` pixels changed
  /// by more than `still_grey_levels` for `still_checks` comparisons in a row, or after
  /// `still_timeout_s`.
  double still_period_s = 0.2;
  int still_grey_levels = 12;
  int still_max_pixels = 30;
  int still_checks = 2;
  double still_timeout_s = 10.0;
  /// Presentations asked of the caregiver at most per trial (when the robot does not see the
  /// object alone on the table after one).
  int max_presents = 3;
  /// Which view counts as the main view after the push, compared with the view the pre image is
  /// learned as: "learned" (the default), the view the post image is learned as by the same
  /// rule (the most probable of the object's views when it reaches the new-view likelihood, else
  /// the new view it starts: the paper's Fig. 7b counts a new view as a change); "best_known",
  /// the most probable of the views known before the post image is learned, however weakly it
  /// matches (a post image that starts a new view counts as unchanged when the pre image's view
  /// is still its best). Every push records both in trials.json.
  std::string main_view = "learned";
  RollingThresholds rolling;
  /// The appearance module's defaults but for recognition.new_view_likelihood, 0.10 instead of
  /// 0.25: an image of the same side of a toy slid or turned on the table matches the view
  /// learned from it a moment before with a likelihood of about 0.1–0.2 (slid 80 mm: median
  /// 0.12, quartiles 0.09–0.15; `macsi bench appearance-stability`), so that at 0.25 every
  /// pre and post image would start a view of its own (2 views a push) and the main view would
  /// change at random among near-identical views. And crop.learn_phase_shifts 3,
  /// learn_turns_deg 15, learn_turn_steps 6: a learned view also holds the crop sampled half a
  /// pixel off and turned by ±15° … ±90°, which raises the same side's slid-80-mm match to
  /// 0.15 (0.87 of the images at 0.10 or more) and leaves another side's at 0.05.
  appearance::AppearanceConfig appearance = DefaultAppearance();
  StillSceneConfig still;
  /// Where the caregiver puts the objects: x in [0.37, 0.45] m, y in [-0.13, -0.03] m (robot
  /// frame), within the right hand's reach, so that an object rolling 0.5 m along +y stays on
  /// the table and in the sensor's view, clear of the robot's resting left hand.
  caregiver::CaregiverConfig caregiver = DefaultCaregiver();
  action::ExecutorConfig action;
  body::MujocoBodyConfig body;

  static caregiver::CaregiverConfig DefaultCaregiver();
  static appearance::AppearanceConfig DefaultAppearance();
  void Validate() const;
};

/// Reads a YAML file of the config (every key optional; unknown keys are an error). The keys are
/// the fields above; rolling thresholds as rolling_free_m and rolling_axis_m; `caregiver`,
/// `action`, `body` and `appearance` maps as their modules read them (an `appearance` map
/// overrides the experiment's appearance defaults above: new_view_likelihood and the crop's
/// learn_* samplings stay as above unless the map sets them).
PushExperimentConfig ReadPushExperimentConfig(const std::filesystem::path& path);
nlohmann::json ToJson(const PushExperimentConfig& config);

/// The robot's image of itself at rest (CV_8U, 255 on its body), from a frame of the empty table
/// with the robot at home: every segment the still look finds there that ObservePushScene does
/// not already tell for the robot's by proprioception or height (the hands, the forearms that
/// touch them, the head and the upper torso), so the rest of its body at rest (the lower torso,
/// a forearm whose hand is seen apart from it), grown by merge_gap_px.
cv::Mat ObserveSelf(const RgbdFrame& frame, const Proprioception& proprioception, const StillSceneConfig& config);

/// The push study's look at a still scene (pre and post): the still look's segments kept apart,
/// the robot's own parts set aside (segments whose centroid lies within hand_exclusion_m of a
/// hand or above body_min_z_m, segments mostly within `self`, the image ObserveSelf gives, and
/// the forearms: segments behind x_min that touch a hand), the rest merged into objects across
/// merge_gap_px. Merging after the robot's parts are set aside keeps a toy that rolled against a
/// resting hand apart from it. An object with a part outside the box where the robot looks
/// (x_min ... y_max) is dropped whole: a toy that rolled past x_min towards the robot's body is
/// seen only in part, and a piece of it is no object. `self` may be empty (no image of itself).
StillScene ObservePushScene(const RgbdFrame& frame, const Proprioception& proprioception,
                            const StillSceneConfig& config, const cv::Mat& self = {});

/// For validation only: what the simulator knows of object `id` when a frame has just been
/// rendered from the world's current state. Supplied by the composition root from the evaluation
/// code (it reads simulator ground truth); the loop only records it beside its perceived values.
struct TrueObjectLook {
  /// The true visible-surface centroid (robot frame, m); nullopt when none of the object is visible.
  std::optional<Vec3> visible_centroid;
  Pose pose = Pose::Identity();  ///< the object's root body frame in the robot frame
  /// The long axis of the true visible surface, measured as perception measures its own.
  std::optional<TableAxis> axis;
  /// The object's pixels in the frame (CV_8U, 255 inside; empty when unknown), to score
  /// perception's mask against.
  cv::Mat mask;
};
using TruthProbe = std::function<TrueObjectLook(const sim::World& world, const RgbdFrame& frame, const std::string& id)>;

struct PushRunOptions {
  /// Run folder: result.json, trials.csv, report.md, figures, objects/<id>/ (one run per object).
  std::filesystem::path out;
  TruthProbe truth;  ///< optional
  bool resume = false;    ///< continue the study in `out`, keeping finished trials
  bool progress = true;   ///< progress bar on stderr
  bool plots = true;      ///< write the PNG figures at the end
  /// Write every push's pre and post frames with perception drawn to objects/<id>/frames/.
  bool save_frames = false;
  /// Worker processes (each runs whole objects): 0 = one per core, 1 = everything in this process.
  int jobs = 0;
  /// Arguments a worker process needs besides `--worker --objects ID --out DIR` (e.g. --config
  /// FILE, --trials N, --seed S), to rebuild this config. Workers run `macsi experiment push`.
  std::vector<std::string> worker_args;
};

/// Runs (or resumes, when dir holds a saved run and resume is set) the pushes of one object into
/// run folder dir (trials.json and the resumable state); on_trial (optional) is called with the
/// number of trials done after each one. Returns the trials. Throws macsi::Error on bad input.
nlohmann::json RunPushObject(const PushExperimentConfig& config, const std::string& id,
                             const std::filesystem::path& dir, const TruthProbe& truth,
                             bool resume, const std::function<void(int done)>& on_trial = {},
                             bool save_frames = false);

/// A worker process's share of a study started by RunPushExperiment: runs (or resumes) object id
/// into out/objects/<id>, after checking that config is the study's (out/study.json).
void RunPushWorker(const PushExperimentConfig& config, const std::string& id, const std::filesystem::path& out,
                   const TruthProbe& truth, bool save_frames = false);

/// Runs (or resumes) the study: every object, in worker processes when options.jobs != 1, then
/// the aggregate (result.json, trials.csv, report.md, figures). Returns result.json's content.
nlohmann::json RunPushExperiment(const PushExperimentConfig& config, const PushRunOptions& options);

/// The aggregate of the per-object runs under dir/objects (result.json's content), written with
/// trials.csv and report.md into dir.
nlohmann::json WritePushResults(const PushExperimentConfig& config, const std::filesystem::path& dir,
                                double wall_s);

/// The per-object summary JSON (median_dx, q1_dx, q3_dx, ..., view_change_rate, n_views,
/// rolling_class, perceived_vs_true_error_m) of one object's trials.
nlohmann::json SummariseObjectTrials(const nlohmann::json& trials, const RollingThresholds& thresholds);

}  // namespace macsi::experiments
