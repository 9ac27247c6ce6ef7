#pragma once
/// Statistics of the push-left study (experiment III-A of Ivaldi et al. 2014, Fig. 9 and 13):
/// quartiles of the displacements an object underwent, the share of pushes that changed its main
/// view, and the "rolling" class read from the median displacement along the push (y), over all
/// pushes (the paper's rule) and split by the object's perceived long axis.
///
/// Displacements are in the robot frame (x forward, y left, z up), metres.

#include <optional>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"
#include "macsi/experiments/table_axis.h"

namespace macsi::experiments {

/// The classes of the paper's Fig. 13, from the most mobile to the least (the order is relied on).
enum class RollingClass {
  kRollsFreely,     ///< median Δy above the free threshold: no preferred direction (spherical)
  kRollsAlongAxis,  ///< between the two thresholds: one favourable axis (cylinder, wheels)
  kDoesNotRoll,     ///< below the axis threshold
};
/// "rolls_freely", "rolls_along_axis", "does_not_roll".
const char* RollingClassName(RollingClass c);

/// The thresholds on the median y displacement, m (the paper's 0.30 and 0.15).
struct RollingThresholds {
  double free_m = 0.30;
  double axis_m = 0.15;
};

/// The class of a median y displacement (m, positive = moved the way it was pushed). A value
/// exactly on a threshold belongs to the lower class (the paper: "more than 0.3 m").
RollingClass ClassifyRolling(double median_dy_m, const RollingThresholds& thresholds = {});

/// First quartile, median and third quartile by linear interpolation between order statistics
/// (the "type 7" definition of R and numpy's default). n = 0 gives zeros.
struct Quartiles {
  double q1 = 0, median = 0, q3 = 0;
  int n = 0;
};
Quartiles QuartilesOf(std::vector<double> values);

/// Pushes within this angle (degrees) of the object's long axis push it end-on ("along"); the
/// others push its long side ("across").
inline constexpr double kAlongAxisDeg = 45;

/// What one push measured, as the summary needs it.
struct PushMeasure {
  /// The object was perceived, alone, both before and after the push: the rest is meaningful.
  bool measured = false;
  Vec3 displacement = Vec3::Zero();  ///< perceived post − pre visible-surface centroid, m
  bool view_changed = false;         ///< the main view after differs from the one before
  /// The true visible-surface centroid displacement, when the evaluation measured it.
  std::optional<Vec3> true_displacement;
  /// The object's true rotation over the push (RotationBetween), when the evaluation measured it.
  std::optional<double> true_rotation_deg, true_tilt_deg;
  /// The perceived long axis before the push, when one was measured.
  std::optional<TableAxis> axis;
  /// The same measured on the true visible surface (segmentation render), when the evaluation did.
  std::optional<TableAxis> true_axis;
};

/// The y displacement of the pushes that hit an elongated object end-on and of those that hit its
/// long side (pushes that toppled it left out). The paper classes an object by the median over
/// all its pushes (Fig. 13); with the caregiver's random yaw, an object that rolls along one axis
/// only (a lying can rolls when its side is pushed, a toy car when its end is) rolls in only part
/// of them, and that median tells little. Split by the direction perception sees, the favourable
/// axis shows.
struct DirectionalRolling {
  Quartiles along, across;  ///< dy (m) of the measured pushes of an elongated footprint
  int round = 0;            ///< measured pushes whose footprint was not elongated (or not measured)
  /// Measured pushes left out because they toppled the object (|Δz| > kToppleDz): a toy knocked
  /// over lands farther than it was pushed without having rolled.
  int toppled = 0;
  /// Over the pushes that did not topple it: rolls_freely when their median is above the free
  /// threshold (no preferred direction needed); rolls_along_axis when it lies between the
  /// thresholds, or when the median of one direction (≥ kMinPushesPerDirection pushes) exceeds
  /// the axis threshold while the other's does not; does_not_roll otherwise.
  RollingClass rolling = RollingClass::kDoesNotRoll;
  /// "along" or "across": the direction in which it rolls, for rolls_along_axis from the split;
  /// empty otherwise.
  std::string rolls_when_pushed;
};
/// A direction needs this many measured pushes for its median to count.
inline constexpr int kMinPushesPerDirection = 2;

struct PushSummary {
  int trials = 0;    ///< pushes attempted
  int measured = 0;  ///< pushes with both pre and post perceived
  Quartiles dx, dy, dz;
  double view_change_rate = 0;  ///< share of measured pushes that changed the main view
  /// Share of measured pushes with |Δz| above the toppling threshold (the object fell over or
  /// was stood up).
  double topple_rate = 0;
  RollingClass rolling = RollingClass::kDoesNotRoll;
  /// Median absolute difference between perceived and true displacement, per axis, m, and the
  /// number of pushes it is over (0: no ground truth recorded).
  Vec3 perceived_vs_true_error = Vec3::Zero();
  int validated = 0;
  /// For validating the view changes against what the object did (0 without ground truth): the
  /// median true rotation over the pushes, degrees, the share of pushes that turned it by more
  /// than kTurnDeg, and the share that tilted it by more than kTiltDeg (onto another side,
  /// or rolling: a rolled can's up direction moves too).
  double true_rotation_median_deg = 0;
  double true_turn_rate = 0;
  double true_tilt_rate = 0;
  /// The share of pushes whose main view changed although the object neither turned by more
  /// than kTurnDeg nor tilted by more than kTiltDeg: the appearance model's own noise.
  double unexplained_view_change_rate = 0;
  /// The pushes split by the direction of the perceived long axis.
  DirectionalRolling by_direction;
  /// Median |perceived − true| angle of the long axis to the push, degrees, over the pushes whose
  /// true footprint is elongated (kElongated), and their number (0: no ground truth recorded).
  double axis_error_deg = 0;
  int axis_validated = 0;
};

/// The rotation an object underwent between two orientations (its body frame in a fixed frame
/// whose z is up): the angle of the whole rotation, and the tilt, the angle between the body's up
/// direction before and after (0 for a turn about the vertical; about 90° when a box tips from
/// one face onto the next).
struct RotationChange {
  double angle_deg = 0;
  double tilt_deg = 0;
};
RotationChange RotationBetween(const Mat3& before, const Mat3& after);

/// A rotation above this (degrees) counts as a turn; a tilt above this (onto another side, or rolled).
inline constexpr double kTurnDeg = 30;
inline constexpr double kTiltDeg = 45;

/// |Δz| above this (m) counts as a topple.
inline constexpr double kToppleDz = 0.02;

PushSummary SummarisePushes(const std::vector<PushMeasure>& pushes, const RollingThresholds& thresholds = {});

}  // namespace macsi::experiments
