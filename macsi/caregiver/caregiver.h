#pragma once
/// The simulated human caregiver of experiment III-B (Ivaldi et al. 2014, §III-B): a person at the
/// far side of the table who names the objects at the start, puts on the table the object the
/// robot asks for, and shows or manipulates it when asked. She acts only through the world: her
/// hand (sim/caregiver_hand.h) reaches, grasps, moves and releases the toys physically; she never
/// writes object poses and never hands anything but the names to the robot.
///
/// Teacher profiles (the paper's good and bad teacher):
///  - unbiased: when asked to manipulate, changes the appearance: flips the object to another
///    resting side, or turns it about the vertical and moves it elsewhere; when presenting, varies
///    the side (never the side the object had when she last presented it); when showing, turns it
///    in front of the sensor to show several sides and puts it back on another side;
///  - biased: when asked to manipulate, does not alter the appearance: at most a small translation
///    with the same side up and the same heading; always presents an object on the same side and
///    heading near the same place; when showing, only turns it about the vertical and puts it
///    back as it was.
///
/// Every behaviour takes a TimeObserver (ticked as simulated time passes, e.g. to render frames
/// and run perception), an Rng (the behaviour is deterministic for a given world state and
/// generator state) and returns what it did. Positions are in the robot frame (x forward towards
/// the caregiver, y left, z up; metres), angles in radians.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/random.h"
#include "macsi/common/time_observer.h"
#include "macsi/sim/world.h"

namespace macsi {
class YamlReader;
}

namespace macsi::caregiver {

enum class TeacherProfile {
  kUnbiased,  ///< the good teacher: changes the object's appearance when asked
  kBiased,    ///< the bad teacher: keeps the appearance, always the same side
};

/// "unbiased" or "biased".
const char* TeacherProfileName(TeacherProfile profile);
/// Parses "unbiased" or "biased"; throws macsi::Error naming the valid values.
TeacherProfile ParseTeacherProfile(const std::string& name);

struct CaregiverConfig {
  TeacherProfile teacher = TeacherProfile::kUnbiased;

  /// Where she puts objects: the object's centre (of its bounding box) lies in this rectangle of
  /// the table (robot frame, m), inside the workspace; places where the object or her hand would
  /// touch the robot's body (or another object) are rejected.
  double place_x_min = 0.29, place_x_max = 0.43;
  double place_y_min = -0.13, place_y_max = 0.13;
  /// Clearance kept between her hand or the object she sets down and the robot's body or other
  /// objects, m.
  double obstacle_clearance_m = 0.015;

  /// Where her hand rests between behaviours: beyond the table's far edge, out of the overhead
  /// sensor's view (robot frame, m; yaw about the vertical, rad).
  Vec3 hand_rest_position{1.2, 0.0, 0.35};
  double hand_rest_yaw_rad = 0.0;
  /// Hand motion: mean Cartesian speed of a reach (the peak is 1.875 times it), m/s, and mean
  /// angular speed of a turn, rad/s; no segment is shorter than min_segment_s.
  double reach_speed_m_s = 0.7;
  double turn_speed_rad_s = 2.0;
  double min_segment_s = 0.35;
  /// Height of the hand when it travels over the table and the shelf, m above the table (the
  /// object held is kept at least carry_clearance_m above the table and the shelf).
  double travel_height_m = 0.30;
  double carry_clearance_m = 0.06;
  /// Lift of the object before carrying it, m.
  double lift_m = 0.06;
  /// The object's lowest point when she lets go of it, m above the table.
  double release_height_m = 0.004;
  /// Guarded approach: the hand's lowest point starts this high above the object's top, m, and
  /// descends for at most descent_s seconds.
  double approach_clearance_m = 0.015;
  double descent_s = 0.9;
  /// Short pauses of a person: closing the fingers, letting go.
  double grasp_pause_s = 0.2;
  double release_pause_s = 0.15;

  /// Show: the object's centre is held at this point in front of the sensor (robot frame, m),
  /// the hand turned palm up under it by show_roll_rad about the forearm (unbiased teacher), and
  /// the object tipped by about show_turn_rad for each view, holding each view show_hold_s
  /// seconds.
  Vec3 show_point{0.37, 0.0, 0.28};
  double show_roll_rad = 2.8;
  double show_turn_rad = 0.9;
  double show_hold_s = 0.5;
  int show_views = 3;

  /// Unbiased manipulate: probability of a flip (another resting side; for objects with a single
  /// side: a new random orientation), else a turn about the vertical by at least min_turn_rad
  /// and a move of at least min_move_m.
  double flip_probability = 0.6;
  double min_turn_rad = 1.0;
  double min_move_m = 0.07;
  /// Biased manipulate: translation of at most this much, m, with the same side up.
  double small_move_max_m = 0.03;
  /// Biased present: the favourite heading (yaw of the object's canonical frame, rad) and the
  /// spread of her gestures around it (yaw, rad; place, m).
  double biased_yaw_rad = 3.14159265358979;
  double biased_yaw_noise_rad = 0.05;
  double biased_place_noise_m = 0.015;

  /// Waiting for the object to come to rest after release: root speed below settle_speed_m_s for
  /// settle_hold_s seconds, giving up after settle_timeout_s.
  double settle_speed_m_s = 0.003;
  double settle_hold_s = 0.25;
  double settle_timeout_s = 3.0;
  /// The world is stepped in chunks of this much simulated time between observer ticks and
  /// decisions (keeps behaviours deterministic whatever the observer's period).
  double chunk_s = 0.01;

  /// Reads the keys above (teacher: unbiased|biased; show_point: [x, y, z]); unknown keys are an
  /// error.
  void Read(YamlReader& reader);
  /// Throws macsi::Error on inconsistent values.
  void Validate() const;
};

/// A request to present an object; unset fields are chosen by the teacher profile.
struct PresentRequest {
  std::optional<std::string> side;  ///< a resting side name of the object
  std::optional<double> yaw_rad;    ///< heading about the vertical
  std::optional<Vec2> place;        ///< object centre on the table (robot frame, m)
};

/// A request to manipulate an object; the biased teacher ignores it (she always makes a small
/// move that keeps the appearance).
struct ManipulateRequest {
  /// "flip" (another resting side; single-sided objects: a new orientation) or "turn_and_move"
  /// (a turn about the vertical and a move); unset: her choice (flip_probability).
  std::optional<std::string> change;
};

/// What a behaviour did.
struct BehaviourOutcome {
  std::string behaviour;  ///< "present", "show", "manipulate"
  std::string object;     ///< object id
  /// present/manipulate: "present", "flip", "turn_and_move", "small_move"; show: "show".
  std::string change;
  /// The object ended at rest on the table, in the workspace, on the intended side.
  bool success = false;
  std::string message;               ///< why not, when it failed
  std::vector<std::string> removed;  ///< objects put back on the shelf first (present)
  std::string intended_side;
  /// The object's state at the start (empty side when it was not on the table) and at the end.
  std::string side_before, side;
  double yaw_before_rad = 0, yaw_rad = 0;         ///< heading of the resting side
  Vec2 place_before = Vec2::Zero(), place = Vec2::Zero();  ///< object centre on the table, m
  int views_shown = 0;                            ///< show: poses held in front of the sensor
  double start_s = 0, end_s = 0, duration_s = 0;  ///< simulated seconds (world time)

  /// One line for logs.
  std::string Describe() const;
};

/// The outcome as a JSON object (keys as the fields above; place as [x, y]).
nlohmann::json ToJson(const BehaviourOutcome& outcome);

/// A label given at the start: what the caregiver calls an object.
struct ObjectLabel {
  std::string id;    ///< the label the robot learns under
  std::string name;  ///< what she says ("red bear")
};

class Caregiver {
 public:
  /// The caregiver of a world's objects; takes control of its caregiver hand until destroyed.
  /// The world must outlive the caregiver.
  Caregiver(sim::World& world, const CaregiverConfig& config = {});
  ~Caregiver();
  Caregiver(const Caregiver&) = delete;
  Caregiver& operator=(const Caregiver&) = delete;

  /// The names she states at the start: the only supervision the robot gets.
  std::vector<ObjectLabel> StateObjectNames() const;

  /// Puts object id on the table: first takes any other object on the table back to the shelf,
  /// then brings id (from wherever it is), sets it down in the workspace on the requested or
  /// profile-chosen side, heading and place, and withdraws her hand out of the sensor's view.
  BehaviourOutcome Present(const std::string& id, TimeObserver& observer, Rng& rng,
                           const PresentRequest& request = {});
  /// Takes object id from the table, lifts it in front of the sensor, turns it to show several
  /// sides, puts it back (unbiased: on another side; biased: as it was) and withdraws.
  BehaviourOutcome Show(const std::string& id, TimeObserver& observer, Rng& rng);
  /// Manipulates object id on the table as her profile does (see above) and withdraws. Throws
  /// macsi::Error on an unknown requested change.
  BehaviourOutcome Manipulate(const std::string& id, TimeObserver& observer, Rng& rng,
                              const ManipulateRequest& request = {});
  /// Takes every object on the table back to the shelf; returns their ids.
  std::vector<std::string> ClearTable(TimeObserver& observer, Rng& rng);

  /// The objects on the table now (what she sees).
  std::vector<std::string> ObjectsOnTable() const;
  /// True when her hand is outside the view of the world's camera (e.g. "overhead").
  bool HandOutOfView(const std::string& camera) const;

  const CaregiverConfig& config() const;
  /// Her memory between behaviours (the side she last presented each object on), for runs that
  /// are saved and resumed: text written by SaveState(), read back by RestoreState().
  std::string SaveState() const;
  void RestoreState(const std::string& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace macsi::caregiver
