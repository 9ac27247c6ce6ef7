#pragma once
// Helpers shared by the caregiver tests: scenes, a ground-truth motion monitor, checks of what
// the overhead sensor sees.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "macsi/sim/catalogue.h"
#include "macsi/sim/ground_truth.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/world.h"

namespace macsi::caregiver::testing {

inline const sim::ObjectCatalogue& Toys() {
  static const sim::ObjectCatalogue* cat = new sim::ObjectCatalogue(sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir()));
  return *cat;
}

/// A world with the given objects on the storage shelf (none on the table), small noiseless camera.
inline std::unique_ptr<sim::World> ShelfWorld(const std::vector<std::string>& ids, uint64_t seed = 1) {
  sim::SceneSpec s;
  s.seed = seed;
  for (const std::string& id : ids) {
    sim::ObjectPlacement p;
    p.id = id;
    s.objects.push_back(p);
  }
  s.camera.width = 320;
  s.camera.height = 240;
  s.camera.noise = false;
  return sim::World::Create(s, Toys());
}

/// A world with one object on the table at (x, y) on a side, the others on the shelf.
inline std::unique_ptr<sim::World> TableWorld(const std::string& id, const std::string& side, double yaw_rad,
                                              const std::vector<std::string>& others = {}, uint64_t seed = 1) {
  sim::SceneSpec s;
  s.seed = seed;
  sim::ObjectPlacement p;
  p.id = id;
  p.position = Vec2(0.36, 0.0);
  p.yaw_rad = yaw_rad;
  p.side = side;
  s.objects.push_back(p);
  for (const std::string& o : others) {
    sim::ObjectPlacement q;
    q.id = o;
    s.objects.push_back(q);
  }
  s.camera.width = 320;
  s.camera.height = 240;
  s.camera.noise = false;
  return sim::World::Create(s, Toys());
}

inline Pose TruePose(const sim::World& w, const std::string& id) { return sim::ground_truth::ObjectStateOf(w, id).pose; }

/// Rotation angle between two orientations, rad.
inline double Angle(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }
/// Angle between the world's up axis seen in the object frame at two poses, rad: 0 when the same
/// side is up (whatever the heading).
inline double UpChange(const Mat3& a, const Mat3& b) {
  const Vec3 ua = a.transpose() * Vec3::UnitZ(), ub = b.transpose() * Vec3::UnitZ();
  return std::acos(std::clamp(ua.dot(ub), -1.0, 1.0));
}

/// True when nothing of the caregiver's hand is in the overhead frame: the noiseless frame
/// equals the frame rendered with the hand moved far away.
inline bool NoHandPixels(sim::World& w) {
  using sim::internal::MujocoAccess;
  mjModel* m = MujocoAccess::model(w);
  mjData* d = MujocoAccess::data(w);
  // both frames from the same kinematics (the last step's differs by the integration step)
  const std::string state = w.SaveState();
  mj_kinematics(m, d);
  const cv::Mat with_hand = w.Render(sim::kOverheadCamera, false).bgr.clone();
  const int mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "caregiver_hand")];
  d->mocap_pos[3 * mocap] = 20;
  d->mocap_pos[3 * mocap + 1] = 20;
  d->mocap_pos[3 * mocap + 2] = 20;
  mj_kinematics(m, d);
  const cv::Mat without = w.Render(sim::kOverheadCamera, false).bgr.clone();
  w.RestoreState(state);
  return cv::countNonZero(cv::Mat(with_hand != without).reshape(1)) == 0;
}

/// Watches every physics step (a pre-step hook, added after the caregiver's): an object whose
/// fastest body moves faster than speed_m_s is allowed to move only while the caregiver's hand
/// touches it (a contact in the contact list, or her attachment holds it) or within settle_s
/// seconds after the last touch. Records the violations, the hand's trajectory and per-object
/// extremes.
class MotionMonitor {
 public:
  explicit MotionMonitor(sim::World& world, double speed_m_s = 0.01, double settle_s = 2.0)
      : world_(world), speed_(speed_m_s), settle_(settle_s) {
    using sim::internal::MujocoAccess;
    const mjModel* m = MujocoAccess::model(world);
    hand_body_ = mj_name2id(m, mjOBJ_BODY, "caregiver_hand");
    mocap_ = m->body_mocapid[hand_body_];
    const size_t n = MujocoAccess::objects(world).size();
    last_touch_.assign(n, -std::numeric_limits<double>::infinity());
    max_height_.assign(n, -1e9);
    hook_ = MujocoAccess::AddPreStepHook(world, [this](const mjModel* m, mjData* d) { Check(m, d); });
  }
  ~MotionMonitor() { sim::internal::MujocoAccess::RemovePreStepHook(world_, hook_); }

  const std::vector<std::string>& violations() const { return violations_; }
  const std::vector<Vec3>& hand_path() const { return hand_path_; }
  double max_height(int object) const { return max_height_[object]; }
  int steps() const { return steps_; }

 private:
  void Check(const mjModel* m, mjData* d) {
    using sim::internal::MujocoAccess;
    ++steps_;
    const auto& objects = MujocoAccess::objects(world_);
    hand_path_.emplace_back(d->mocap_pos[3 * mocap_], d->mocap_pos[3 * mocap_ + 1], d->mocap_pos[3 * mocap_ + 2]);
    // touches of this step (the contact list of the last step, the attachments)
    for (size_t i = 0; i < objects.size(); ++i)
      if (objects[i].weld_caregiver >= 0 && m->eq_active[objects[i].weld_caregiver]) last_touch_[i] = d->time;
    for (int c = 0; c < d->ncon; ++c) {
      const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
      int obj = -1;
      if (b1 == hand_body_) obj = MujocoAccess::ObjectOfBody(world_, b2);
      if (b2 == hand_body_) obj = MujocoAccess::ObjectOfBody(world_, b1);
      if (obj >= 0) last_touch_[obj] = d->time;
    }
    const auto states = sim::ground_truth::ObjectStates(world_);
    for (size_t i = 0; i < states.size(); ++i) {
      max_height_[i] = std::max(max_height_[i], states[i].pose.translation().z());
      if (states[i].max_body_speed > speed_ && d->time - last_touch_[i] > settle_ && violations_.size() < 20) {
        violations_.push_back(states[i].id + " moves at " + std::to_string(states[i].max_body_speed) + " m/s at t=" +
                              std::to_string(d->time) + " s, " + std::to_string(d->time - last_touch_[i]) +
                              " s after the hand last touched it");
      }
    }
  }

  sim::World& world_;
  double speed_, settle_;
  int hand_body_ = -1, mocap_ = -1, hook_ = -1, steps_ = 0;
  std::vector<double> last_touch_, max_height_;
  std::vector<std::string> violations_;
  std::vector<Vec3> hand_path_;
};

}  // namespace macsi::caregiver::testing
