#pragma once
/// The evaluation database of experiment III-B (Ivaldi et al. 2014, Appendix B): before any
/// learning, the caregiver puts the objects on the table one at a time in many different poses,
/// sides and places, and the overhead RGB-D sensor takes one whole frame of each. Only the
/// evaluation reads it; the curiosity system never sees it.
///
/// Layout of a database folder DIR:
///   DIR/000/rgb.png        colour image (8-bit, 3 channels)
///   DIR/000/depth.png      depth along the optical axis, 16-bit millimetres, 0 = no depth
///   DIR/000/depth_vis.png  false-colour depth for humans
///   DIR/000/camera.json    intrinsics and camera pose (macsi/common/rgbd_frame.h)
///   ... one folder per image, numbered from 000 in recording order
///   DIR/labels.json        {"images": [{"image": "000", "object": "cubes"}, ...]}: the object id
///                          of each image, nothing else (no masks, no poses)
///   DIR/database.json      how it was made: format, seed, objects, image count, camera settings
/// labels.json is written last: a folder without it is an interrupted recording.
///
/// Each image shows exactly one object at rest on the table, inside the workspace, with the
/// caregiver's hand out of the sensor's view. The recording is deterministic for a seed.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "macsi/caregiver/caregiver.h"
#include "macsi/sim/catalogue.h"
#include "macsi/sim/scene.h"

namespace macsi::caregiver {

struct EvaluationDatabaseConfig {
  std::vector<std::string> objects = sim::ExperimentIIIBObjects();  ///< catalogue ids
  int images = 64;
  uint64_t seed = 1;
  sim::CameraSettings camera;  ///< the overhead sensor (640x480, depth noise on by default)
  /// The caregiver who places the objects (unbiased: she varies sides, headings and places).
  CaregiverConfig caregiver;
  /// Attempts per image before giving up (a placement that fails is redone).
  int attempts = 3;
};

/// One recorded image.
struct EvaluationImage {
  std::string image;   ///< folder name, "000"
  std::string object;  ///< object id (the label)
  BehaviourOutcome placement;  ///< how she placed it (for logs; not written to the database)
};

struct EvaluationDatabaseSummary {
  std::vector<EvaluationImage> images;
  std::map<std::string, int> per_object;  ///< images of each object
  double simulated_s = 0;                 ///< simulated time the recording took
};

/// Progress: called after each image with (images done, total, the image, the world as it was
/// when the frame was taken: for checks by tests).
using EvaluationProgress = std::function<void(int, int, const EvaluationImage&, const sim::World&)>;

/// Records a database into dir (created; existing image folders are overwritten). Throws
/// macsi::Error on bad input (unknown objects, fewer images than objects) or when the caregiver
/// cannot place an object after config.attempts tries.
EvaluationDatabaseSummary RecordEvaluationDatabase(const EvaluationDatabaseConfig& config,
                                                   const sim::ObjectCatalogue& catalogue,
                                                   const std::filesystem::path& dir,
                                                   const EvaluationProgress& progress = {});

/// Reads DIR/labels.json: image folder name -> object id, in recording order.
std::vector<std::pair<std::string, std::string>> ReadEvaluationLabels(const std::filesystem::path& dir);

}  // namespace macsi::caregiver
