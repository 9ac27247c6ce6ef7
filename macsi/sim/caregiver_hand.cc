#include "macsi/sim/caregiver_hand.h"

#include <algorithm>
#include <cmath>

#include "macsi/common/error.h"
#include "macsi/sim/internal/mujoco_access.h"

namespace macsi::sim {

using internal::MujocoAccess;

double MinimumJerk(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

struct CaregiverHand::Segment {
  Pose target = Pose::Identity();   // where the control point goes (robot frame)
  Pose control = Pose::Identity();  // the control point in the hand frame
  double duration = 0;
  bool turning = false;                 // also turn the held object in the hand
  Pose relative_target = Pose::Identity();
  int guarded_object = -1;              // stop on contact with this object index
  // set when the segment starts
  bool started = false;
  double t0 = 0;
  Pose start = Pose::Identity();
  Pose relative_start = Pose::Identity();
};

namespace {

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  Pose out = Pose::Identity();
  out.translation() = a.translation() + s * (b.translation() - a.translation());
  const Quat qa(a.linear()), qb(b.linear());
  out.linear() = qa.slerp(s, qb).toRotationMatrix();
  return out;
}

// A weld's eq_data holding the relative pose rel of the object in the hand (anchor at the
// object's origin, torque scale 1).
void SetWeldData(const Pose& rel, mjtNum* e) {
  const Quat q(rel.linear());
  e[0] = e[1] = e[2] = 0;
  e[3] = rel.translation().x();
  e[4] = rel.translation().y();
  e[5] = rel.translation().z();
  e[6] = q.w();
  e[7] = q.x();
  e[8] = q.y();
  e[9] = q.z();
  e[10] = 1;
}

Pose MakePose(const mjtNum* pos, const mjtNum* quat_wxyz) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(pos[0], pos[1], pos[2]);
  T.linear() = Quat(quat_wxyz[0], quat_wxyz[1], quat_wxyz[2], quat_wxyz[3]).normalized().toRotationMatrix();
  return T;
}

Pose GeomPose(const mjData* d, int g) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = d->geom_xmat[9 * g + 3 * r + c];
  return T;
}

Pose BodyPose(const mjData* d, int b) { return MakePose(d->xpos + 3 * b, d->xquat + 4 * b); }

bool Collides(const mjModel* m, int g) { return m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0; }

// Axis-aligned bounds of geom g at world pose T (exact for the primitive shapes).
Aabb GeomAabb(const mjModel* m, int g, const Pose& T) {
  const Vec3 p = T.translation();
  const Mat3& R = T.linear();
  const mjtNum* s = m->geom_size + 3 * g;
  Vec3 e = Vec3::Zero();
  Aabb box;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: e.setConstant(s[0]); break;
    case mjGEOM_CAPSULE:
      for (int i = 0; i < 3; ++i) e[i] = std::fabs(R(i, 2)) * s[1] + s[0];
      break;
    case mjGEOM_CYLINDER:
      for (int i = 0; i < 3; ++i)
        e[i] = std::fabs(R(i, 2)) * s[1] + s[0] * std::sqrt(std::max(0.0, 1.0 - R(i, 2) * R(i, 2)));
      break;
    case mjGEOM_BOX:
      for (int i = 0; i < 3; ++i) e[i] = std::fabs(R(i, 0)) * s[0] + std::fabs(R(i, 1)) * s[1] + std::fabs(R(i, 2)) * s[2];
      break;
    case mjGEOM_ELLIPSOID:
      for (int i = 0; i < 3; ++i)
        e[i] = std::sqrt(R(i, 0) * R(i, 0) * s[0] * s[0] + R(i, 1) * R(i, 1) * s[1] * s[1] + R(i, 2) * R(i, 2) * s[2] * s[2]);
      break;
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      for (int k = 0; k < m->mesh_vertnum[mesh]; ++k) {
        const Vec3 w = p + R * Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
        box.Extend(w, w);
      }
      return box;
    }
    default: e.setConstant(m->geom_rbound[g]); break;
  }
  box.Extend(p - e, p + e);
  return box;
}

}  // namespace

CaregiverHand::CaregiverHand(World& world, const CaregiverHandConfig& config) : world_(world), config_(config) {
  mjModel* m = MujocoAccess::model(world_);
  mjData* d = MujocoAccess::data(world_);
  hand_body_ = mj_name2id(m, mjOBJ_BODY, "caregiver_hand");
  MACSI_CHECK(hand_body_ >= 0, "world.xml has no body caregiver_hand");
  mocap_id_ = m->body_mocapid[hand_body_];
  MACSI_CHECK(mocap_id_ >= 0, "caregiver_hand must be a mocap body");
  double lowest = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != hand_body_) continue;
    hand_geoms_.push_back(g);
    saved_contype_.push_back(m->geom_contype[g]);
    saved_conaffinity_.push_back(m->geom_conaffinity[g]);
    Pose local = MakePose(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    lowest = std::min(lowest, GeomAabb(m, g, local).lo.z());
  }
  MACSI_CHECK(!hand_geoms_.empty());
  finger_depth_ = -lowest;
  const int site = mj_name2id(m, mjOBJ_SITE, "caregiver_grasp");
  MACSI_CHECK(site >= 0 && m->site_bodyid[site] == hand_body_, "world.xml lacks the caregiver_grasp site");
  grasp_point_ = Vec3(m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2]);
  commanded_ = MakePose(d->mocap_pos + 3 * mocap_id_, d->mocap_quat + 4 * mocap_id_);
  // adopt an attachment a restored world may carry
  const auto& objects = MujocoAccess::objects(world_);
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].weld_caregiver >= 0 && m->eq_active[objects[i].weld_caregiver]) {
      held_ = objects[i].id;
      held_index_ = static_cast<int>(i);
      SetCollisions(false);
      break;
    }
  }
  hook_id_ = MujocoAccess::AddPreStepHook(world_, [this](const mjModel*, mjData*) { Control(); });
}

CaregiverHand::~CaregiverHand() {
  MujocoAccess::RemovePreStepHook(world_, hook_id_);
  Release();
  SetCollisions(true);
}

int CaregiverHand::ObjectIndex(const std::string& id) const {
  const auto& objects = MujocoAccess::objects(world_);
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].id == id) return static_cast<int>(i);
  Fail("caregiver hand: object '", id, "' is not in this scene");
}

// ---- motion ----

void CaregiverHand::MoveTo(const Pose& target, double duration_s, const Pose& control) {
  Segment s;
  s.target = target;
  s.control = control;
  s.duration = std::max(0.0, duration_s);
  queue_.push_back(s);
}

void CaregiverHand::MoveToTurning(const Pose& target, double duration_s, const Pose& T_hand_object) {
  Segment s;
  s.target = target;
  s.duration = std::max(0.0, duration_s);
  s.turning = true;
  s.relative_target = T_hand_object;
  queue_.push_back(s);
}

void CaregiverHand::MoveUntilTouch(const std::string& id, const Pose& target, double duration_s) {
  Segment s;
  s.target = target;
  s.duration = std::max(0.0, duration_s);
  s.guarded_object = ObjectIndex(id);
  queue_.push_back(s);
  touched_ = false;
}

void CaregiverHand::Pause(double duration_s) {
  Segment s;
  s.duration = std::max(0.0, duration_s);
  s.target = Pose::Identity();
  s.guarded_object = -2;  // marker: hold the pose the previous segment ends at
  queue_.push_back(s);
}

bool CaregiverHand::busy() const { return next_segment_ < queue_.size(); }

// The pre-step hook: advances the current segment and commands the mocap body.
void CaregiverHand::Control() {
  mjModel* m = MujocoAccess::model(world_);
  mjData* d = MujocoAccess::data(world_);
  if (!collisions_enabled_ && !held_ && !HandOverlapsAnObject()) SetCollisions(true);

  while (next_segment_ < queue_.size()) {
    Segment& s = queue_[next_segment_];
    if (!s.started) {
      s.started = true;
      s.t0 = d->time;
      s.start = commanded_ * s.control;
      if (s.guarded_object == -2) s.target = s.start;  // a pause
      if (s.turning && held_) s.relative_start = held_relative_pose();
    }
    if (s.guarded_object >= 0 && Touching(MujocoAccess::objects(world_)[s.guarded_object].id)) {
      touched_ = true;  // stop where the contact happened
      ++next_segment_;
      continue;
    }
    const double tau = s.duration > 0 ? (d->time + m->opt.timestep - s.t0) / s.duration : 1.0;
    const double sv = MinimumJerk(tau);
    commanded_ = Interpolate(s.start, s.target, sv) * s.control.inverse();
    if (s.turning && held_) {
      const Pose rel = Interpolate(s.relative_start, s.relative_target, sv);
      SetWeldData(rel, m->eq_data + mjNEQDATA * MujocoAccess::objects(world_)[held_index_].weld_caregiver);
    }
    if (tau >= 1.0 - 1e-12) ++next_segment_;
    break;
  }
  if (next_segment_ >= queue_.size()) {
    queue_.clear();
    next_segment_ = 0;
  }
  const Quat q(commanded_.linear());
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap_id_ + k] = commanded_.translation()[k];
  d->mocap_quat[4 * mocap_id_] = q.w();
  d->mocap_quat[4 * mocap_id_ + 1] = q.x();
  d->mocap_quat[4 * mocap_id_ + 2] = q.y();
  d->mocap_quat[4 * mocap_id_ + 3] = q.z();
}

// ---- grasp ----

bool CaregiverHand::Touching(const std::string& id) const {
  if (held_ && *held_ == id) return true;
  const int index = ObjectIndex(id);
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1];
    const int b2 = m->geom_bodyid[d->contact[c].geom2];
    if (b1 == hand_body_ && MujocoAccess::ObjectOfBody(world_, b2) == index) return true;
    if (b2 == hand_body_ && MujocoAccess::ObjectOfBody(world_, b1) == index) return true;
  }
  return false;
}

bool CaregiverHand::Grasp(const std::string& id) {
  if (held_ || !Touching(id)) return false;
  mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  const int index = ObjectIndex(id);
  const CompiledObject& o = MujocoAccess::objects(world_)[index];
  MACSI_CHECK(o.weld_caregiver >= 0, "no caregiver weld for ", id);
  // the relative pose they have now (the object's current state, the hand's commanded pose)
  const Pose T_object = MakePose(d->qpos + o.qpos_adr, d->qpos + o.qpos_adr + 3);
  const Pose rel = commanded_.inverse() * T_object;
  SetWeldData(rel, m->eq_data + mjNEQDATA * o.weld_caregiver);
  m->eq_active[o.weld_caregiver] = 1;
  held_ = id;
  held_index_ = index;
  SetCollisions(false);
  return true;
}

void CaregiverHand::Release() {
  if (!held_) return;
  mjModel* m = MujocoAccess::model(world_);
  m->eq_active[MujocoAccess::objects(world_)[held_index_].weld_caregiver] = 0;
  held_.reset();
  held_index_ = -1;
}

Pose CaregiverHand::held_relative_pose() const {
  if (!held_) return Pose::Identity();
  const mjModel* m = MujocoAccess::model(world_);
  const mjtNum* e = m->eq_data + mjNEQDATA * MujocoAccess::objects(world_)[held_index_].weld_caregiver;
  return MakePose(e + 3, e + 6);
}

void CaregiverHand::SetCollisions(bool on) {
  mjModel* m = MujocoAccess::model(world_);
  for (size_t k = 0; k < hand_geoms_.size(); ++k) {
    m->geom_contype[hand_geoms_[k]] = on ? saved_contype_[k] : 0;
    m->geom_conaffinity[hand_geoms_[k]] = on ? saved_conaffinity_[k] : 0;
  }
  collisions_enabled_ = on;
}

bool CaregiverHand::HandOverlapsAnObject() const {
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  std::vector<Aabb> hand;
  for (int g : hand_geoms_) hand.push_back(GeomAabb(m, g, commanded_ * MakePose(m->geom_pos + 3 * g, m->geom_quat + 4 * g)));
  for (int g = 0; g < m->ngeom; ++g) {
    if (MujocoAccess::ObjectOfBody(world_, m->geom_bodyid[g]) < 0 || !Collides(m, g)) continue;
    const Aabb box = GeomAabb(m, g, GeomPose(d, g));
    for (const Aabb& h : hand)
      if (h.Overlaps(box, 0.002)) return true;
  }
  return false;
}

// ---- geometry ----

Pose CaregiverHand::pose() const { return commanded_; }

Pose CaregiverHand::rest_pose() const {
  Pose T = Pose::Identity();
  T.translation() = config_.rest_position;
  T.linear() = YawQuat(config_.rest_yaw_rad).toRotationMatrix();
  return T;
}

Aabb CaregiverHand::BoundsAt(const Pose& hand) const {
  const mjModel* m = MujocoAccess::model(world_);
  Aabb box;
  for (int g : hand_geoms_) {
    const Aabb b = GeomAabb(m, g, hand * MakePose(m->geom_pos + 3 * g, m->geom_quat + 4 * g));
    box.Extend(b.lo, b.hi);
  }
  return box;
}

int CaregiverHand::CountOverlaps(const Pose& hand, const std::vector<Aabb>& obstacles, double margin) const {
  const mjModel* m = MujocoAccess::model(world_);
  // the hand as small boxes: capsules as chains of spheres, other shapes as their bounds
  std::vector<Aabb> parts;
  for (int g : hand_geoms_) {
    const Pose T = hand * MakePose(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    if (m->geom_type[g] != mjGEOM_CAPSULE) {
      parts.push_back(GeomAabb(m, g, T));
      continue;
    }
    const double r = m->geom_size[3 * g], half = m->geom_size[3 * g + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(2 * half / r)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 c = T * Vec3(0, 0, -half + 2 * half * k / n);
      Aabb b;
      b.Extend(c - Vec3::Constant(r), c + Vec3::Constant(r));
      parts.push_back(b);
    }
  }
  int count = 0;
  for (const Aabb& o : obstacles)
    for (const Aabb& p : parts)
      if (p.Overlaps(o, 0.5 * margin)) {
        ++count;
        break;
      }
  return count;
}

bool SphereInView(const Vec3& centre, double radius, const CameraModel& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  const Vec3 c = camera.T_robot_camera.inverse() * centre;
  const double r = radius;
  if (c.z() <= -r) return false;  // behind the camera
  // the four side planes of the frustum through the optical centre
  const double a_left = (-0.5 - k.cx) / k.fx, a_right = (k.width - 0.5 - k.cx) / k.fx;
  const double b_top = (-0.5 - k.cy) / k.fy, b_bottom = (k.height - 0.5 - k.cy) / k.fy;
  const double d_left = (c.x() - a_left * c.z()) / std::sqrt(1 + a_left * a_left);
  const double d_right = (a_right * c.z() - c.x()) / std::sqrt(1 + a_right * a_right);
  const double d_top = (c.y() - b_top * c.z()) / std::sqrt(1 + b_top * b_top);
  const double d_bottom = (b_bottom * c.z() - c.y()) / std::sqrt(1 + b_bottom * b_bottom);
  return d_left > -r && d_right > -r && d_top > -r && d_bottom > -r;
}

bool CaregiverHand::InView(const CameraModel& camera) const { return InViewAt(commanded_, camera); }

bool CaregiverHand::InViewAt(const Pose& hand, const CameraModel& camera) const {
  const mjModel* m = MujocoAccess::model(world_);
  for (int g : hand_geoms_) {
    const Pose local = MakePose(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    if (SphereInView((hand * local).translation(), m->geom_rbound[g], camera)) return true;
  }
  return false;
}

std::vector<int> CaregiverHand::ObjectCollisionGeoms(const std::string& id) const {
  const mjModel* m = MujocoAccess::model(world_);
  const CompiledObject& o = MujocoAccess::objects(world_)[ObjectIndex(id)];
  std::vector<int> out;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b >= o.first_body && b <= o.last_body && Collides(m, g)) out.push_back(g);
  }
  return out;
}

Aabb CaregiverHand::ObjectBoundsAt(const std::string& id, const Pose& T_robot_object) const {
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  const CompiledObject& o = MujocoAccess::objects(world_)[ObjectIndex(id)];
  const Pose T_root_inv = BodyPose(d, o.body).inverse();
  Aabb box;
  for (int g : ObjectCollisionGeoms(id)) {
    const Aabb gb = GeomAabb(m, g, T_robot_object * (T_root_inv * GeomPose(d, g)));
    box.Extend(gb.lo, gb.hi);
  }
  return box;
}

Aabb CaregiverHand::ObjectBounds(const std::string& id) const {
  const mjData* d = MujocoAccess::data(world_);
  const CompiledObject& o = MujocoAccess::objects(world_)[ObjectIndex(id)];
  return ObjectBoundsAt(id, BodyPose(d, o.body));
}

std::vector<Aabb> CaregiverHand::ObjectGeomBounds(const std::string& id) const {
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  std::vector<Aabb> out;
  for (int g : ObjectCollisionGeoms(id)) out.push_back(GeomAabb(m, g, GeomPose(d, g)));
  return out;
}

std::vector<Aabb> CaregiverHand::ObstacleBounds(const std::vector<std::string>& except) const {
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  std::vector<int> skip;
  for (const std::string& id : except) skip.push_back(ObjectIndex(id));
  std::vector<Aabb> out = RobotBounds();
  for (int g = 0; g < m->ngeom; ++g) {
    const int obj = MujocoAccess::ObjectOfBody(world_, m->geom_bodyid[g]);
    if (obj < 0 || !Collides(m, g) || std::find(skip.begin(), skip.end(), obj) != skip.end()) continue;
    out.push_back(GeomAabb(m, g, GeomPose(d, g)));
  }
  return out;
}

std::vector<Aabb> CaregiverHand::RobotBounds() const {
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  const int base = mj_name2id(m, mjOBJ_BODY, "robot_base");
  std::vector<Aabb> out;
  if (base < 0) return out;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->body_rootid[m->geom_bodyid[g]] == base && Collides(m, g)) out.push_back(GeomAabb(m, g, GeomPose(d, g)));
  return out;
}

}  // namespace macsi::sim
