#include "macsi/caregiver/caregiver.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/sim/caregiver_hand.h"
#include "macsi/sim/robot_description.h"
#include "macsi/sim/world_query.h"

namespace macsi::caregiver {

namespace {

constexpr double kPi = 3.14159265358979323846;

Pose MakePose(const Mat3& R, const Vec3& p) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  Pose out = Pose::Identity();
  out.translation() = a.translation() + s * (b.translation() - a.translation());
  out.linear() = Quat(a.linear()).slerp(s, Quat(b.linear())).toRotationMatrix();
  return out;
}

double AngleBetween(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Uniform on SO(3) (Shoemake 1992).
Mat3 RandomRotation(Rng& rng) {
  const double u1 = rng.Uniform(), u2 = rng.Uniform() * 2 * kPi, u3 = rng.Uniform() * 2 * kPi;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized().toRotationMatrix();
}

Vec3 RandomUnitVector(Rng& rng) {
  const double z = rng.Uniform(-1, 1), phi = rng.Uniform(0, 2 * kPi), r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

bool HasRandomOrientation(const sim::ObjectSpec& spec) {
  return std::any_of(spec.sides.begin(), spec.sides.end(), [](const sim::RestingSide& s) { return s.random_orientation; });
}

}  // namespace

const char* TeacherProfileName(TeacherProfile profile) {
  return profile == TeacherProfile::kBiased ? "biased" : "unbiased";
}

TeacherProfile ParseTeacherProfile(const std::string& name) {
  if (name == "unbiased") return TeacherProfile::kUnbiased;
  if (name == "biased") return TeacherProfile::kBiased;
  Fail("unknown teacher profile '", name, "' (expected unbiased or biased)");
}

namespace {

// A point written [x, y, z]; keeps *v when the key is absent.
void ReadVec3(YamlReader& r, const std::string& key, Vec3* v) {
  std::vector<double> xyz = {v->x(), v->y(), v->z()};
  r.Read(key, &xyz);
  if (xyz.size() != 3) Fail(r.context(), ": ", key, " needs 3 numbers [x, y, z], got ", xyz.size());
  *v = Vec3(xyz[0], xyz[1], xyz[2]);
}

}  // namespace

void CaregiverConfig::Read(YamlReader& r) {
  std::string teacher_name = TeacherProfileName(teacher);
  r.Read("teacher", &teacher_name);
  teacher = ParseTeacherProfile(teacher_name);
  r.Read("place_x_min", &place_x_min);
  r.Read("place_x_max", &place_x_max);
  r.Read("place_y_min", &place_y_min);
  r.Read("place_y_max", &place_y_max);
  r.Read("obstacle_clearance_m", &obstacle_clearance_m);
  ReadVec3(r, "hand_rest_position", &hand_rest_position);
  r.Read("hand_rest_yaw_rad", &hand_rest_yaw_rad);
  r.Read("reach_speed_m_s", &reach_speed_m_s);
  r.Read("turn_speed_rad_s", &turn_speed_rad_s);
  r.Read("min_segment_s", &min_segment_s);
  r.Read("travel_height_m", &travel_height_m);
  r.Read("carry_clearance_m", &carry_clearance_m);
  r.Read("lift_m", &lift_m);
  r.Read("release_height_m", &release_height_m);
  r.Read("approach_clearance_m", &approach_clearance_m);
  r.Read("descent_s", &descent_s);
  r.Read("grasp_pause_s", &grasp_pause_s);
  r.Read("release_pause_s", &release_pause_s);
  ReadVec3(r, "show_point", &show_point);
  r.Read("show_roll_rad", &show_roll_rad);
  r.Read("show_turn_rad", &show_turn_rad);
  r.Read("show_hold_s", &show_hold_s);
  r.Read("show_views", &show_views);
  r.Read("flip_probability", &flip_probability);
  r.Read("min_turn_rad", &min_turn_rad);
  r.Read("min_move_m", &min_move_m);
  r.Read("small_move_max_m", &small_move_max_m);
  r.Read("biased_yaw_rad", &biased_yaw_rad);
  r.Read("biased_yaw_noise_rad", &biased_yaw_noise_rad);
  r.Read("biased_place_noise_m", &biased_place_noise_m);
  r.Read("settle_speed_m_s", &settle_speed_m_s);
  r.Read("settle_hold_s", &settle_hold_s);
  r.Read("settle_timeout_s", &settle_timeout_s);
  r.Read("chunk_s", &chunk_s);
  r.Finish();
  Validate();
}

void CaregiverConfig::Validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v)) Fail("caregiver config: ", key, " = ", v, " (expected > 0)");
  };
  if (!(place_x_min < place_x_max) || !(place_y_min < place_y_max))
    Fail("caregiver config: empty placement rectangle x [", place_x_min, ", ", place_x_max, "], y [", place_y_min,
         ", ", place_y_max, "]");
  positive(reach_speed_m_s, "reach_speed_m_s");
  positive(turn_speed_rad_s, "turn_speed_rad_s");
  positive(min_segment_s, "min_segment_s");
  positive(travel_height_m, "travel_height_m");
  positive(descent_s, "descent_s");
  positive(chunk_s, "chunk_s");
  positive(settle_timeout_s, "settle_timeout_s");
  if (release_height_m < 0 || release_height_m > 0.03)
    Fail("caregiver config: release_height_m = ", release_height_m, " (expected 0 to 0.03 m)");
  if (flip_probability < 0 || flip_probability > 1)
    Fail("caregiver config: flip_probability = ", flip_probability, " (expected a number in [0, 1])");
  if (show_views < 1) Fail("caregiver config: show_views = ", show_views, " (expected >= 1)");
}

std::string BehaviourOutcome::Describe() const {
  std::ostringstream os;
  os.precision(3);
  os << behaviour << "(" << object << "): " << (success ? "ok" : "FAILED");
  if (!message.empty()) os << " [" << message << "]";
  if (!change.empty()) os << ", " << change;
  for (const std::string& r : removed) os << ", removed " << r;
  if (!side_before.empty())
    os << ", from " << side_before << " yaw " << yaw_before_rad << " at (" << place_before.x() << ", "
       << place_before.y() << ")";
  os << ", to " << side << " yaw " << yaw_rad << " at (" << place.x() << ", " << place.y() << ")";
  if (views_shown) os << ", " << views_shown << " views shown";
  os << ", " << duration_s << " s";
  return os.str();
}

nlohmann::json ToJson(const BehaviourOutcome& o) {
  return {{"behaviour", o.behaviour},
          {"object", o.object},
          {"change", o.change},
          {"success", o.success},
          {"message", o.message},
          {"removed", o.removed},
          {"intended_side", o.intended_side},
          {"side_before", o.side_before},
          {"yaw_before_rad", o.yaw_before_rad},
          {"place_before", {o.place_before.x(), o.place_before.y()}},
          {"side", o.side},
          {"yaw_rad", o.yaw_rad},
          {"place", {o.place.x(), o.place.y()}},
          {"views_shown", o.views_shown},
          {"start_s", o.start_s},
          {"end_s", o.end_s},
          {"duration_s", o.duration_s}};
}

// ---- the caregiver ----

struct Caregiver::Impl {
  sim::World& world;
  CaregiverConfig config;
  sim::WorldQuery query;
  sim::CaregiverHand hand;
  int chunk_steps = 5;
  std::map<std::string, std::string> last_presented_side;

  // What she sees of an object.
  struct Observation {
    bool on_table = false;
    int side = -1;  // resting side index, -1 when it rests on none
    std::string side_name;
    double yaw = 0;
    Vec2 place = Vec2::Zero();
    Pose pose = Pose::Identity();
  };

  // A planned set-down: the object's pose once released, the hand's pose at release and the
  // object's pose in the hand then.
  struct Placement {
    Pose object = Pose::Identity();
    Pose hand = Pose::Identity();
    Pose relative = Pose::Identity();
  };

  static sim::CaregiverHandConfig HandConfig(const CaregiverConfig& c) {
    sim::CaregiverHandConfig h;
    h.rest_position = c.hand_rest_position;
    h.rest_yaw_rad = c.hand_rest_yaw_rad;
    return h;
  }

  Impl(sim::World& w, const CaregiverConfig& c) : world(w), config(c), query(w), hand(w, HandConfig(c)) {
    config.Validate();
    chunk_steps = std::max(1, static_cast<int>(std::lround(config.chunk_s / world.timestep())));
  }

  // ---- time ----
  void Advance(TimeObserver& observer) {
    world.Step(chunk_steps);
    observer.Tick(world.time());
  }
  void Run(TimeObserver& observer) {
    while (hand.busy()) Advance(observer);
  }
  void Wait(double seconds, TimeObserver& observer) {
    const int chunks = static_cast<int>(std::ceil(seconds / (chunk_steps * world.timestep()) - 1e-9));
    for (int k = 0; k < chunks; ++k) Advance(observer);
  }
  bool WaitAtRest(const std::string& id, TimeObserver& observer) {
    const double dt = chunk_steps * world.timestep();
    double still = 0, waited = 0;
    while (waited < config.settle_timeout_s) {
      still = query.ObjectSpeed(id) < config.settle_speed_m_s ? still + dt : 0;
      if (still >= config.settle_hold_s) return true;
      Advance(observer);
      waited += dt;
    }
    return false;
  }

  // ---- perception of a person ----
  Observation Observe(const std::string& id) const {
    Observation o;
    o.pose = query.ObjectPose(id);
    o.on_table = query.IsOnTable(id);
    const sim::Aabb b = hand.ObjectBounds(id);
    o.place = b.centre().head<2>();
    const sim::ObjectSpec& spec = world.object_spec(id);
    const Mat3 R = o.pose.linear();
    const Vec3 up = R.transpose() * Vec3::UnitZ();  // the world's up in the object frame
    double best = -2;
    for (size_t s = 0; s < spec.sides.size(); ++s) {
      if (spec.sides[s].random_orientation) {
        o.side = static_cast<int>(s);
        best = 1;
        break;
      }
      const double dot = up.dot(spec.sides[s].rotation.inverse() * Vec3::UnitZ());
      if (dot > best) {
        best = dot;
        o.side = static_cast<int>(s);
      }
    }
    if (best < std::cos(30 * kPi / 180)) o.side = -1;
    o.side_name = o.side >= 0 ? spec.sides[o.side].name : "none";
    const Mat3 side_rot = o.side >= 0 ? spec.sides[o.side].rotation.toRotationMatrix() : Mat3::Identity();
    o.yaw = YawOf(R * side_rot.transpose());
    return o;
  }

  bool InWorkspace(const Vec2& p) const {
    const sim::TableGeometry& t = world.config().table;
    return p.x() >= t.work_x_min && p.x() <= t.work_x_max && p.y() >= t.work_y_min && p.y() <= t.work_y_max;
  }

  // How many obstacles (the robot's and other objects' geoms) a box touches.
  int Overlaps(const sim::Aabb& box, const std::vector<sim::Aabb>& obstacles) const {
    int n = 0;
    for (const sim::Aabb& o : obstacles)
      if (box.Overlaps(o, 0.5 * config.obstacle_clearance_m)) ++n;
    return n;
  }

  // ---- motion helpers ----
  // Human duration of a motion of the hand from one pose to another.
  double Duration(const Pose& from, const Pose& to) const {
    const double d = (to.translation() - from.translation()).norm();
    const double a = AngleBetween(from.linear(), to.linear());
    return std::max({config.min_segment_s, d / config.reach_speed_m_s, a / config.turn_speed_rad_s});
  }
  void MoveTo(const Pose& target) {
    hand.MoveTo(target, Duration(QueuedEnd(), target));
    queued_end = target;
  }
  // The pose the hand will have when the queue is done.
  Pose QueuedEnd() const { return hand.busy() ? queued_end : hand.pose(); }
  Pose queued_end = Pose::Identity();

  Pose HandPoseFor(const Vec3& grasp_point_world, double yaw) const {
    const Mat3 R = YawQuat(yaw).toRotationMatrix();
    return MakePose(R, grasp_point_world - R * hand.grasp_point());
  }

  // Hand yaws a person would use, most natural first: straight towards the robot with a little
  // spread, then turned further to avoid the robot's arms.
  std::vector<double> HandYaws(Rng& rng) const {
    const double base = rng.Uniform(-0.25, 0.25);
    return {base, base + 0.5, base - 0.5, base + 1.0, base - 1.0, base + 1.5, base - 1.5};
  }

  // Goes to `target` from wherever the hand is: up to the travel height first when it is low,
  // across at that height, then down.
  void ReachFromAbove(const Pose& target) {
    const double z_travel = config.travel_height_m;
    Pose now = QueuedEnd();
    if (now.translation().z() < z_travel - 0.02) {
      Pose up = now;
      up.translation().z() = z_travel;
      MoveTo(up);
      now = up;
    }
    Pose across = target;
    across.translation().z() = std::max(z_travel, target.translation().z());
    MoveTo(across);
    if (across.translation().z() > target.translation().z() + 1e-6) MoveTo(target);
  }

  // Reaches for object id, touches it from above and grasps it. Returns an empty string on
  // success, else why it failed.
  std::string PickUp(const std::string& id, TimeObserver& observer, Rng& rng) {
    const sim::Aabb b = hand.ObjectBounds(id);
    const Vec3 top(b.centre().x(), b.centre().y(), b.hi.z());
    // the most natural hand yaw that reaches it without bumping into the robot or another object
    const std::vector<sim::Aabb> obstacles = hand.ObstacleBounds({id});
    const std::vector<double> yaws = HandYaws(rng);
    double yaw = yaws.front();
    int fewest = 1 << 30;
    const double above_z = top.z() + hand.finger_depth() + config.approach_clearance_m;
    for (double y : yaws) {
      Pose low = HandPoseFor(top, y), high = low;
      low.translation().z() -= 0.012;
      high.translation().z() = above_z;
      const int n = hand.CountOverlaps(low, obstacles, config.obstacle_clearance_m) +
                    hand.CountOverlaps(high, obstacles, config.obstacle_clearance_m);
      if (n < fewest) {
        fewest = n;
        yaw = y;
      }
      if (n == 0) break;
    }
    const Pose at_top = HandPoseFor(top, yaw);
    Pose above = at_top;
    above.translation().z() = above_z;
    Pose deepest = at_top;
    deepest.translation().z() -= 0.012;
    ReachFromAbove(above);
    Run(observer);
    hand.MoveUntilTouch(id, deepest, config.descent_s);
    Run(observer);
    if (!hand.touched()) {
      // nothing of the toy under the middle of its box (a standing dog's back lies lower than
      // its ears, an L of cubes has a notch): up again, and down onto its bulkiest part
      const std::vector<sim::Aabb> parts = hand.ObjectGeomBounds(id);
      const auto volume = [](const sim::Aabb& a) { return a.size().prod(); };
      const auto bulkiest = std::max_element(parts.begin(), parts.end(), [&](const sim::Aabb& a, const sim::Aabb& c) {
        return volume(a) < volume(c);
      });
      if (bulkiest != parts.end()) {
        const Vec3 part_top(bulkiest->centre().x(), bulkiest->centre().y(), bulkiest->hi.z());
        Pose over = HandPoseFor(part_top, yaw);
        over.translation().z() = above_z;
        const Pose onto = HandPoseFor(Vec3(part_top.x(), part_top.y(), bulkiest->centre().z()), yaw);
        MoveTo(above);
        MoveTo(over);
        Run(observer);
        hand.MoveUntilTouch(id, onto, config.descent_s);
        Run(observer);
      }
    }
    if (!hand.touched()) return "the hand did not touch " + id;
    if (!hand.Grasp(id)) return "the grasp of " + id + " did not hold";
    hand.Pause(config.grasp_pause_s);
    Run(observer);
    return "";
  }

  // Plans where the hand must be to set object id down with orientation R and its centre at
  // place (keeping the object as it is held when keep_relative). Tries the natural hand yaws
  // and returns the first where neither the object nor the hand would touch the robot or
  // another object, or nullopt (with check false: the first yaw, whatever it touches).
  std::optional<Placement> Plan(const std::string& id, const Mat3& R, const Vec2& place, bool keep_relative,
                                Rng& rng, bool check = true) const {
    const sim::Aabb shape = hand.ObjectBoundsAt(id, MakePose(R, Vec3::Zero()));
    Placement p;
    p.object = MakePose(R, Vec3(place.x() - shape.centre().x(), place.y() - shape.centre().y(),
                                -shape.lo.z() + config.release_height_m));
    const sim::Aabb placed = hand.ObjectBoundsAt(id, p.object);
    const std::vector<sim::Aabb> obstacles = check ? hand.ObstacleBounds({id}) : std::vector<sim::Aabb>{};
    if (Overlaps(placed, obstacles) > 0) return std::nullopt;
    if (keep_relative) {
      p.relative = hand.held_relative_pose();
      p.hand = p.object * p.relative.inverse();
      if (hand.CountOverlaps(p.hand, obstacles, config.obstacle_clearance_m) > 0) return std::nullopt;
      return p;
    }
    // the object's top centre just under the palm, at the grasp point
    const Vec3 top(place.x(), place.y(), placed.hi.z() - 0.004);
    for (double yaw : HandYaws(rng)) {
      p.hand = HandPoseFor(top, yaw);
      p.relative = p.hand.inverse() * p.object;
      if (hand.CountOverlaps(p.hand, obstacles, config.obstacle_clearance_m) == 0) return p;
    }
    return std::nullopt;
  }

  // The lowest point of the held object relative to the hand's height while the hand turns
  // from its current orientation to the placement's and the object from its current relative
  // pose to the placement's (sampled along the way).
  double LowestHeldPointBelowHand(const std::string& id, const Placement& p) const {
    const Pose rel0 = hand.held_relative_pose();
    const Mat3 R0 = QueuedEnd().linear();
    double lowest = 0;
    for (int k = 0; k <= 8; ++k) {
      const double s = k / 8.0;
      Pose hand_s = MakePose(Quat(R0).slerp(s, Quat(p.hand.linear())).toRotationMatrix(), Vec3::Zero());
      const sim::Aabb b = hand.ObjectBoundsAt(id, hand_s * Interpolate(rel0, p.relative, s));
      lowest = std::min(lowest, b.lo.z());
    }
    return lowest;
  }

  // Highest top of the objects other than id, m.
  double OtherObjectsTop(const std::string& id) const {
    double top = 0;
    for (const std::string& o : world.object_ids())
      if (o != id) top = std::max(top, hand.ObjectBounds(o).hi.z());
    return top;
  }

  // Carries the held object to a planned placement: lift, across (turning it in the hand),
  // down, let go, hand up and clear.
  void CarryAndPlace(const std::string& id, const Placement& p, bool over_shelf, TimeObserver& observer) {
    double min_bottom = config.carry_clearance_m;
    if (over_shelf) min_bottom = std::max(min_bottom, OtherObjectsTop(id) + 0.04);
    const Pose start = QueuedEnd();
    const double z_carry = std::max({start.translation().z() + config.lift_m,
                                     p.hand.translation().z() + config.lift_m,
                                     min_bottom - LowestHeldPointBelowHand(id, p)});
    Pose lifted = start;
    lifted.translation().z() = z_carry;
    MoveTo(lifted);
    Pose across = p.hand;
    across.translation().z() = z_carry;
    hand.MoveToTurning(across, Duration(lifted, across), p.relative);
    queued_end = across;
    MoveTo(p.hand);
    hand.Pause(config.release_pause_s);
    Run(observer);
    hand.Release();
    hand.Pause(config.release_pause_s);
    // up until the fingers are above the object
    Pose up = p.hand;
    up.translation().z() = hand.ObjectBounds(id).hi.z() + hand.finger_depth() + 0.02;
    if (up.translation().z() < p.hand.translation().z() + 0.03) up.translation().z() = p.hand.translation().z() + 0.03;
    queued_end = p.hand;
    MoveTo(up);
    Run(observer);
  }

  void Withdraw(TimeObserver& observer) {
    const Pose rest = hand.rest_pose();
    Pose now = QueuedEnd();
    if (now.translation().z() < 0.15) {
      Pose up = now;
      up.translation().z() = 0.15;
      MoveTo(up);
    }
    MoveTo(rest);
    Run(observer);
  }

  // The free storage slots on the shelf (no object but `except` within 0.1 m), nearest first.
  std::vector<Vec2> FreeShelfSlots(const std::string& except) const {
    std::vector<Vec2> out;
    for (int k = 0; k < 2 * static_cast<int>(world.object_ids().size()) + 4; ++k) {
      const Vec2 slot = sim::StorageSlot(k);
      bool free = true;
      for (const std::string& o : world.object_ids()) {
        if (o == except) continue;
        if ((query.ObjectPose(o).translation().head<2>() - slot).norm() < 0.1 ||
            (hand.ObjectBounds(o).centre().head<2>() - slot).norm() < 0.1)
          free = false;
      }
      if (free) out.push_back(slot);
    }
    if (out.empty()) Fail("caregiver: no free slot on the storage shelf");
    return out;
  }

  bool IsOnShelf(const Vec2& p) const { return p.x() > world.config().table.x_max; }

  // Takes an object from the table back to a free shelf slot, as it lies.
  std::string PutAway(const std::string& id, TimeObserver& observer, Rng& rng) {
    const std::string failure = PickUp(id, observer, rng);
    if (!failure.empty()) return failure;
    // as it lies, in the first free slot where it and the hand touch nothing
    const Mat3 R = query.ObjectPose(id).linear();
    const std::vector<Vec2> slots = FreeShelfSlots(id);
    std::optional<Placement> p;
    for (const Vec2& slot : slots)
      if ((p = Plan(id, R, slot, /*keep_relative=*/true, rng))) break;
    if (!p) p = Plan(id, R, slots.front(), /*keep_relative=*/true, rng, /*check=*/false);
    MACSI_CHECK(p.has_value());
    CarryAndPlace(id, *p, /*over_shelf=*/true, observer);
    return "";
  }

  // Samples a place in the placement rectangle (optionally at least min_distance from avoid)
  // where the object, set down with R, and the hand are clear of the robot.
  std::optional<Placement> SamplePlace(const std::string& id, const Mat3& R, bool keep_relative, Rng& rng,
                                       const std::optional<Vec2>& avoid = std::nullopt, double min_distance = 0) {
    const CaregiverConfig& c = config;
    for (int attempt = 0; attempt < 60; ++attempt) {
      const Vec2 place(rng.Uniform(c.place_x_min, c.place_x_max), rng.Uniform(c.place_y_min, c.place_y_max));
      if (avoid && (place - *avoid).norm() < min_distance) continue;
      if (auto p = Plan(id, R, place, keep_relative, rng)) return p;
    }
    return std::nullopt;
  }

  Vec2 ClampToRegion(const Vec2& p) const {
    return {std::clamp(p.x(), config.place_x_min, config.place_x_max),
            std::clamp(p.y(), config.place_y_min, config.place_y_max)};
  }

  // Sets down the held object with R near `near` (trying places further and further away when
  // the robot is in the way); falls back to anywhere in the placement rectangle.
  std::optional<Placement> PlanNear(const std::string& id, const Mat3& R, const Vec2& near, bool keep_relative,
                                    Rng& rng) {
    if (auto p = Plan(id, R, near, keep_relative, rng)) return p;
    for (int attempt = 0; attempt < 40; ++attempt) {
      const double r = 0.01 * (1 + attempt / 4);
      const double a = rng.Uniform(0, 2 * kPi);
      const Vec2 place = ClampToRegion(near + r * Vec2(std::cos(a), std::sin(a)));
      if (auto p = Plan(id, R, place, keep_relative, rng)) return p;
    }
    return SamplePlace(id, R, keep_relative, rng);
  }

  void Finish(BehaviourOutcome& out, const std::string& id, const std::string& intended_side, bool at_rest,
              double start) {
    const Observation o = Observe(id);
    out.side = o.side_name;
    out.yaw_rad = o.yaw;
    out.place = o.place;
    out.intended_side = intended_side;
    out.end_s = world.time();
    out.start_s = start;
    out.duration_s = out.end_s - start;
    if (out.message.empty()) {
      if (!o.on_table) out.message = id + " is not on the table";
      else if (!at_rest) out.message = id + " did not come to rest";
      else if (!InWorkspace(o.place)) out.message = id + " rests outside the workspace";
      else if (!intended_side.empty() && o.side_name != intended_side)
        out.message = id + " rests on " + o.side_name + ", not " + intended_side;
    }
    out.success = out.message.empty();
    spdlog::debug("caregiver: {}", out.Describe());
  }

  void Before(BehaviourOutcome& out, const Observation& o) {
    if (!o.on_table) return;
    out.side_before = o.side_name;
    out.yaw_before_rad = o.yaw;
    out.place_before = o.place;
  }

  // The orientation of object id resting on side s with heading yaw (random for spheres unless
  // the teacher is biased).
  Mat3 SideRotation(const sim::ObjectSpec& spec, int s, double yaw, Rng& rng) const {
    if (spec.sides[s].random_orientation) {
      if (config.teacher == TeacherProfile::kBiased) return YawQuat(yaw).toRotationMatrix();
      return RandomRotation(rng);
    }
    return (YawQuat(yaw) * spec.sides[s].rotation).toRotationMatrix();
  }

  int OtherSide(const sim::ObjectSpec& spec, int current, Rng& rng) const {
    const int n = static_cast<int>(spec.sides.size());
    if (n <= 1 || current < 0) return rng.UniformInt(n);
    const int k = rng.UniformInt(n - 1);
    return k >= current ? k + 1 : k;
  }

  // ---- behaviours ----
  BehaviourOutcome Present(const std::string& id, TimeObserver& observer, Rng& rng, const PresentRequest& req) {
    BehaviourOutcome out;
    out.behaviour = "present";
    out.object = id;
    out.change = "present";
    const double start = world.time();
    const sim::ObjectSpec& spec = world.object_spec(id);
    Before(out, Observe(id));

    // the current object(s) go back to the shelf first
    for (const std::string& other : ObjectsOnTable()) {
      if (other == id) continue;
      const std::string failure = PutAway(other, observer, rng);
      if (!failure.empty()) {
        out.message = failure;
        Withdraw(observer);
        Finish(out, id, "", false, start);
        return out;
      }
      out.removed.push_back(other);
    }

    // the side, heading and place
    int side = 0;
    if (req.side) {
      side = spec.SideIndex(*req.side);
    } else if (config.teacher == TeacherProfile::kUnbiased) {
      int last = -1;
      if (auto it = last_presented_side.find(id); it != last_presented_side.end()) last = spec.SideIndex(it->second);
      side = OtherSide(spec, last, rng);
    }
    const bool biased = config.teacher == TeacherProfile::kBiased;
    const double yaw = req.yaw_rad ? *req.yaw_rad
                       : biased    ? config.biased_yaw_rad + rng.Normal(0, config.biased_yaw_noise_rad)
                                   : rng.Uniform(-kPi, kPi);
    const Mat3 R = SideRotation(spec, side, yaw, rng);

    const Vec2 from = query.ObjectPose(id).translation().head<2>();
    std::string failure = PickUp(id, observer, rng);
    if (failure.empty()) {
      std::optional<Placement> p;
      if (req.place) {
        p = PlanNear(id, R, *req.place, false, rng);
      } else if (biased) {
        const Vec2 centre(0.5 * (config.place_x_min + config.place_x_max), 0.5 * (config.place_y_min + config.place_y_max));
        p = PlanNear(id, R, ClampToRegion(centre + Vec2(rng.Normal(0, config.biased_place_noise_m),
                                                         rng.Normal(0, config.biased_place_noise_m))),
                     false, rng);
      } else {
        p = SamplePlace(id, R, false, rng);
      }
      if (!p) {
        failure = "no place clear of the robot for " + id;
      } else {
        CarryAndPlace(id, *p, IsOnShelf(from), observer);
      }
    }
    if (hand.held()) hand.Release();
    out.message = failure;
    Withdraw(observer);
    const bool rest = WaitAtRest(id, observer);
    Finish(out, id, spec.sides[side].name, rest, start);
    if (out.success) last_presented_side[id] = out.side;
    return out;
  }

  BehaviourOutcome Manipulate(const std::string& id, TimeObserver& observer, Rng& rng, const ManipulateRequest& req) {
    if (req.change && *req.change != "flip" && *req.change != "turn_and_move")
      Fail("caregiver: unknown manipulation '", *req.change, "' (expected flip or turn_and_move)");
    BehaviourOutcome out;
    out.behaviour = "manipulate";
    out.object = id;
    const double start = world.time();
    const sim::ObjectSpec& spec = world.object_spec(id);
    const Observation before = Observe(id);
    Before(out, before);
    if (!before.on_table) {
      out.message = id + " is not on the table";
      Finish(out, id, "", false, start);
      return out;
    }
    const bool single_look = HasRandomOrientation(spec);
    const Mat3 R0 = before.pose.linear();
    Mat3 R = R0;
    int side = before.side;
    bool keep = false;
    enum { kFlip, kTurnAndMove, kSmallMove } mode = kSmallMove;
    if (config.teacher == TeacherProfile::kUnbiased) {
      const bool can_flip = spec.sides.size() > 1 || single_look;
      const bool flip = req.change ? *req.change == "flip" : rng.Bernoulli(config.flip_probability);
      mode = can_flip && flip ? kFlip : kTurnAndMove;
      if (mode == kFlip) {
        if (single_look) {
          R = R0 * Eigen::AngleAxisd(rng.Uniform(0.5 * kPi, kPi), RandomUnitVector(rng)).toRotationMatrix();
        } else {
          side = OtherSide(spec, before.side, rng);
          R = SideRotation(spec, side, rng.Uniform(-kPi, kPi), rng);
        }
      } else {
        const double turn = (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(config.min_turn_rad, kPi);
        if (single_look || side < 0) {
          R = YawQuat(turn).toRotationMatrix() * R0;
        } else {
          R = SideRotation(spec, side, WrapAngle(before.yaw + turn), rng);
        }
      }
    } else {
      keep = true;  // the same orientation as it lies
    }
    out.change = mode == kFlip ? "flip" : mode == kTurnAndMove ? "turn_and_move" : "small_move";
    const std::string intended = side >= 0 ? spec.sides[side].name : "";

    std::string failure = PickUp(id, observer, rng);
    if (failure.empty()) {
      std::optional<Placement> p;
      if (mode == kFlip) {
        const double r = rng.Uniform(0, 0.04), a = rng.Uniform(0, 2 * kPi);
        p = PlanNear(id, R, ClampToRegion(before.place + r * Vec2(std::cos(a), std::sin(a))), false, rng);
      } else if (mode == kTurnAndMove) {
        p = SamplePlace(id, R, false, rng, before.place, config.min_move_m);
        if (!p) p = SamplePlace(id, R, false, rng);
      } else {
        const double r = rng.Uniform(0.3, 1.0) * config.small_move_max_m, a = rng.Uniform(0, 2 * kPi);
        Vec2 target = before.place + r * Vec2(std::cos(a), std::sin(a));
        const sim::TableGeometry& t = world.config().table;
        target.x() = std::clamp(target.x(), t.work_x_min + 0.03, t.work_x_max - 0.03);
        target.y() = std::clamp(target.y(), t.work_y_min + 0.03, t.work_y_max - 0.03);
        p = Plan(id, R, target, keep, rng);
        if (!p) p = Plan(id, R, before.place, keep, rng, /*check=*/false);
      }
      if (!p) failure = "no place clear of the robot for " + id;
      else CarryAndPlace(id, *p, false, observer);
    }
    if (hand.held()) hand.Release();
    out.message = failure;
    Withdraw(observer);
    const bool rest = WaitAtRest(id, observer);
    Finish(out, id, intended, rest, start);
    return out;
  }

  BehaviourOutcome Show(const std::string& id, TimeObserver& observer, Rng& rng) {
    BehaviourOutcome out;
    out.behaviour = "show";
    out.object = id;
    out.change = "show";
    const double start = world.time();
    const sim::ObjectSpec& spec = world.object_spec(id);
    const Observation before = Observe(id);
    Before(out, before);
    if (!before.on_table) {
      out.message = id + " is not on the table";
      Finish(out, id, "", false, start);
      return out;
    }
    const bool biased = config.teacher == TeacherProfile::kBiased;
    std::string failure = PickUp(id, observer, rng);
    std::string intended = before.side_name;
    if (failure.empty()) {
      // to the show point, the object's centre leading, turning the hand palm up so that the
      // object sits in front of it as the sensor sees it (unbiased); the biased teacher keeps
      // her palm down
      const Pose hand_now = hand.pose();
      const Pose control = MakePose(Mat3::Identity(), hand_now.inverse() * hand.ObjectBounds(id).centre());
      const Pose centre_now = hand_now * control;
      const Pose palm_down = MakePose(hand_now.linear(), config.show_point);
      const Mat3 roll = Eigen::AngleAxisd(biased ? 0.0 : config.show_roll_rad, Vec3::UnitX()).toRotationMatrix();
      const Pose shown = MakePose(hand_now.linear() * roll, config.show_point);
      hand.MoveTo(shown, Duration(centre_now, shown), control);
      Run(observer);
      // views: tipped towards and away from the robot and sideways (unbiased), turned about the
      // vertical only (biased: the same side up)
      for (int k = 0; k < config.show_views; ++k) {
        Vec3 axis = Vec3::UnitZ();
        double angle = (k % 2 ? -1 : 1) * config.show_turn_rad * rng.Uniform(0.4, 0.6);
        if (!biased) {
          axis = k % 2 == 0 ? Vec3::UnitY() : Vec3::UnitX();
          angle = ((k / 2) % 2 ? -1 : 1) * config.show_turn_rad * rng.Uniform(0.8, 1.1);
        }
        const Pose view = MakePose(Eigen::AngleAxisd(angle, axis).toRotationMatrix() * shown.linear(), config.show_point);
        hand.MoveTo(view, Duration(shown, view), control);
        hand.Pause(config.show_hold_s);
        hand.MoveTo(shown, Duration(view, shown), control);
        Run(observer);
        ++out.views_shown;
      }
      hand.MoveTo(palm_down, Duration(shown, palm_down), control);
      Run(observer);
      queued_end = hand.pose();
      // put it back: unbiased on another side near where it was, biased as it was
      std::optional<Placement> p;
      if (biased) {
        p = PlanNear(id, before.pose.linear(), before.place, false, rng);
      } else {
        const int side = spec.sides.size() > 1 ? OtherSide(spec, before.side, rng) : 0;
        intended = spec.sides[side].name;
        const Mat3 R = SideRotation(spec, side, rng.Uniform(-kPi, kPi), rng);
        p = PlanNear(id, R, ClampToRegion(before.place), false, rng);
      }
      if (!p) failure = "no place clear of the robot for " + id;
      else CarryAndPlace(id, *p, false, observer);
    }
    if (hand.held()) hand.Release();
    out.message = failure;
    Withdraw(observer);
    const bool rest = WaitAtRest(id, observer);
    Finish(out, id, intended == "none" ? "" : intended, rest, start);
    return out;
  }

  std::vector<std::string> ObjectsOnTable() const {
    std::vector<std::string> out;
    for (const std::string& id : world.object_ids())
      if (query.IsOnTable(id)) out.push_back(id);
    return out;
  }
};

Caregiver::Caregiver(sim::World& world, const CaregiverConfig& config)
    : impl_(std::make_unique<Impl>(world, config)) {}
Caregiver::~Caregiver() = default;

std::vector<ObjectLabel> Caregiver::StateObjectNames() const {
  std::vector<ObjectLabel> out;
  for (const std::string& id : impl_->world.object_ids()) out.push_back({id, impl_->world.object_spec(id).name});
  return out;
}

BehaviourOutcome Caregiver::Present(const std::string& id, TimeObserver& observer, Rng& rng,
                                    const PresentRequest& request) {
  return impl_->Present(id, observer, rng, request);
}

BehaviourOutcome Caregiver::Show(const std::string& id, TimeObserver& observer, Rng& rng) {
  return impl_->Show(id, observer, rng);
}

BehaviourOutcome Caregiver::Manipulate(const std::string& id, TimeObserver& observer, Rng& rng,
                                       const ManipulateRequest& request) {
  return impl_->Manipulate(id, observer, rng, request);
}

std::vector<std::string> Caregiver::ClearTable(TimeObserver& observer, Rng& rng) {
  std::vector<std::string> removed;
  for (const std::string& id : impl_->ObjectsOnTable()) {
    if (impl_->PutAway(id, observer, rng).empty()) removed.push_back(id);
    if (impl_->hand.held()) impl_->hand.Release();
  }
  impl_->Withdraw(observer);
  return removed;
}

std::vector<std::string> Caregiver::ObjectsOnTable() const { return impl_->ObjectsOnTable(); }

bool Caregiver::HandOutOfView(const std::string& camera) const {
  return !impl_->hand.InView(impl_->world.Camera(camera));
}

const CaregiverConfig& Caregiver::config() const { return impl_->config; }

std::string Caregiver::SaveState() const {
  std::ostringstream os;
  for (const auto& [id, side] : impl_->last_presented_side) os << id << ' ' << side << '\n';
  return os.str();
}

void Caregiver::RestoreState(const std::string& state) {
  std::map<std::string, std::string> sides;
  std::istringstream is(state);
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string id, side;
    if (!(ls >> id >> side)) Fail("caregiver state: malformed line '", line, "' (expected: object side)");
    impl_->world.object_spec(id).SideIndex(side);  // throws on an unknown object or side
    sides[id] = side;
  }
  impl_->last_presented_side = std::move(sides);
}

}  // namespace macsi::caregiver
