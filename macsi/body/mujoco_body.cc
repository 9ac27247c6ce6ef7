#include "macsi/body/mujoco_body.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/robot_description.h"

namespace macsi::body {

void MujocoBodyConfig::Read(YamlReader& r) {
  r.Read("use_torso_for_reaching", &use_torso_for_reaching);
  r.Read("torso_weight", &torso_weight);
  r.Read("orientation_weight_m_per_rad", &orientation_weight_m_per_rad);
  r.Read("free_axis_weight", &free_axis_weight);
  r.Read("damping", &damping);
  r.Read("null_space_gain", &null_space_gain);
  std::vector<double> comfort;
  if (r.Read("arm_comfort", &comfort)) {
    if (comfort.size() != arm_comfort.size()) Fail(r.context(), ": arm_comfort needs 7 angles (rad)");
    std::copy(comfort.begin(), comfort.end(), arm_comfort.begin());
  }
  r.Read("limit_avoidance_rad", &limit_avoidance_rad);
  r.Read("joint_limit_margin_rad", &joint_limit_margin_rad);
  r.Read("max_joint_speed_rad_s", &max_joint_speed_rad_s);
  r.Read("reach_position_tolerance_m", &reach_position_tolerance_m);
  r.Read("reach_orientation_tolerance_rad", &reach_orientation_tolerance_rad);
  r.Read("reach_iterations", &reach_iterations);
  r.Read("force_filter_s", &force_filter_s);
  r.Read("grip_overdrive_m", &grip_overdrive_m);
  r.Finish();
  if (torso_weight < 0 || damping <= 0 || orientation_weight_m_per_rad < 0 || max_joint_speed_rad_s <= 0 ||
      reach_iterations < 1 || force_filter_s < 0 || grip_overdrive_m < 0)
    Fail(r.context(), ": body config values must be positive (damping, speeds, iterations)");
}

namespace {

using sim::internal::MujocoAccess;

constexpr int kNumJoints = static_cast<int>(sim::kRobotJoints.size());
constexpr int kTorsoYaw = 0, kTorsoPitch = 1, kNeckPan = 2, kNeckTilt = 3;
constexpr int kFinger[2] = {11, 19};

// The hand frame expressed in the grasp site's (= hand body's) frame: hand x along the fingers
// (site -z), hand y the pads' closing axis (site y), hand z = x × y (site x).
Mat3 SiteToHand() {
  Mat3 R;
  R << 0, 0, 1,  //
      0, 1, 0,   //
      -1, 0, 0;
  return R;
}

Mat3 FromMj(const mjtNum* m9) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m9[3 * r + c];
  return R;
}

// Rotation vector (axis * angle, world frame) taking R to R_target.
Vec3 RotationError(const Mat3& R_target, const Mat3& R) {
  const Eigen::AngleAxisd aa(R_target * R.transpose());
  return aa.angle() * aa.axis();
}

struct JointSegment {
  bool active = false;
  double t0 = 0, duration = 0, q0 = 0, q1 = 0;
};

struct ArmMotion {
  enum class Mode { kNone, kPose, kVelocity };
  Mode mode = Mode::kNone;
  // pose mode: straight line with minimum-jerk timing, orientation slerped
  Pose start = Pose::Identity(), goal = Pose::Identity();
  double t0 = 0, duration = 0;
  // velocity mode: integrated position, held orientation, velocity blended over a ramp
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 v_from = Vec3::Zero(), v_to = Vec3::Zero(), v_now = Vec3::Zero();
  double ramp_t0 = 0, ramp = 0;
  HandConstraint constraint = HandConstraint::kPose;
  bool uses_torso = false;
  double tracking_error = 0;
};

// The orientation a closing-axis target stands for, seen from the orientation R: R turned by
// the smallest rotation that aligns its closing axis (hand y) with the target's, either sign.
Mat3 ClosingAxisGoal(const Mat3& R_target, const Mat3& R) {
  const Vec3 y = R.col(1);
  Vec3 y_target = R_target.col(1);
  if (y_target.dot(y) < 0) y_target = -y_target;
  const Vec3 axis = y.cross(y_target);
  const double s = axis.norm();
  if (s < 1e-12) return R;
  return Eigen::AngleAxisd(std::atan2(s, y.dot(y_target)), axis / s).toRotationMatrix() * R;
}

}  // namespace

struct MujocoBody::Impl {
  sim::World& world;
  MujocoBodyConfig config;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* kin = nullptr;  // scratch data for kinematics (IK, sensing); robot joints only matter
  int hook_id = -1;

  std::vector<JointInfo> joints;
  std::array<int, kNumJoints> qadr{}, dadr{}, act{};
  std::array<double, kNumJoints> damping{};
  int finger_b_qadr[2] = {-1, -1}, finger_b_dadr[2] = {-1, -1};
  int grasp_site[2] = {-1, -1}, wrist_site[2] = {-1, -1};
  int force_adr[2] = {-1, -1}, touch_adr[2][2] = {{-1, -1}, {-1, -1}};
  std::vector<int> hand_bodies[2];
  std::vector<int> arm_joints[2];
  std::vector<int> robot_dofs;
  double finger_open_m = 0.06;

  std::vector<double> q_ref, qd_ref, q_comfort;
  std::vector<JointSegment> segments;
  ArmMotion arms[2];
  int torso_owner = -1;
  Vec3 force_filtered[2] = {Vec3::Zero(), Vec3::Zero()};
  std::vector<mjtNum> jacp, jacr;

  Impl(sim::World& w, const MujocoBodyConfig& c) : world(w), config(c) {}

  ~Impl() {
    if (hook_id >= 0) MujocoAccess::RemovePreStepHook(world, hook_id);
    if (kin) mj_deleteData(kin);
  }

  int Id(mjtObj type, const std::string& name) const {
    const int id = mj_name2id(m, type, name.c_str());
    MACSI_CHECK(id >= 0, "robot model lacks ", name);
    return id;
  }

  void Init() {
    m = MujocoAccess::model(world);
    d = MujocoAccess::data(world);
    kin = mj_makeData(m);
    mju_copy(kin->qpos, d->qpos, m->nq);
    jacp.resize(3 * m->nv);
    jacr.resize(3 * m->nv);
    for (int i = 0; i < kNumJoints; ++i) {
      const std::string name(sim::kRobotJoints[i]);
      const int j = Id(mjOBJ_JOINT, name);
      qadr[i] = m->jnt_qposadr[j];
      dadr[i] = m->jnt_dofadr[j];
      damping[i] = m->dof_damping[dadr[i]];
      act[i] = -1;
      for (int a = 0; a < m->nu; ++a)
        if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) act[i] = a;
      MACSI_CHECK(act[i] >= 0, "joint ", name, " has no actuator");
      joints.push_back({name, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]});
      robot_dofs.push_back(dadr[i]);
    }
    const char* prefix[2] = {"l_", "r_"};
    for (int a = 0; a < 2; ++a) {
      const std::string p = prefix[a];
      const int fb = Id(mjOBJ_JOINT, p + "finger_b");
      finger_b_qadr[a] = m->jnt_qposadr[fb];
      finger_b_dadr[a] = m->jnt_dofadr[fb];
      robot_dofs.push_back(finger_b_dadr[a]);
      grasp_site[a] = Id(mjOBJ_SITE, p + "grasp");
      wrist_site[a] = Id(mjOBJ_SITE, p + "wrist_ft");
      force_adr[a] = m->sensor_adr[Id(mjOBJ_SENSOR, p + "wrist_force")];
      touch_adr[a][0] = m->sensor_adr[Id(mjOBJ_SENSOR, p + "touch_a")];
      touch_adr[a][1] = m->sensor_adr[Id(mjOBJ_SENSOR, p + "touch_b")];
      const int hand = Id(mjOBJ_BODY, p + "hand");
      for (int b = 0; b < m->nbody; ++b) {
        for (int x = b; x > 0; x = m->body_parentid[x])
          if (x == hand) {
            hand_bodies[a].push_back(b);
            break;
          }
      }
      for (int k = 0; k < 7; ++k) arm_joints[a].push_back(4 + 8 * a + k);
    }
    finger_open_m = joints[kFinger[0]].upper;
    q_comfort.assign(sim::kHomePosture.begin(), sim::kHomePosture.end());
    for (int a = 0; a < 2; ++a)
      for (int k = 0; k < 7; ++k) q_comfort[arm_joints[a][k]] = config.arm_comfort[k];
    q_comfort[kTorsoPitch] = 0.2;
    Resync();
    hook_id = MujocoAccess::AddPreStepHook(world, [this](const mjModel*, mjData*) { Control(); });
  }

  void Resync() {
    q_ref.assign(kNumJoints, 0);
    qd_ref.assign(kNumJoints, 0);
    segments.assign(kNumJoints, {});
    for (int i = 0; i < kNumJoints; ++i) q_ref[i] = d->ctrl[act[i]];
    for (auto& a : arms) a = ArmMotion{};
    torso_owner = -1;
    for (auto& f : force_filtered) f.setZero();
  }

  double Clip(int i, double q) const {
    const double margin = i == kFinger[0] || i == kFinger[1] ? 0.0 : config.joint_limit_margin_rad;
    return std::clamp(q, joints[i].lower + margin, joints[i].upper - margin);
  }

  // ---- kinematics on the scratch data ----
  void SetKinematics(const std::vector<double>& q) {
    for (int i = 0; i < kNumJoints; ++i) kin->qpos[qadr[i]] = q[i];
    for (int a = 0; a < 2; ++a) kin->qpos[finger_b_qadr[a]] = q[kFinger[a]];
    mj_kinematics(m, kin);
    mj_comPos(m, kin);
    mj_camlight(m, kin);  // the cameras' poses are not part of mj_kinematics
  }
  void SetKinematicsMeasured() {
    for (int i = 0; i < kNumJoints; ++i) kin->qpos[qadr[i]] = d->qpos[qadr[i]];
    for (int a = 0; a < 2; ++a) kin->qpos[finger_b_qadr[a]] = d->qpos[finger_b_qadr[a]];
    mj_kinematics(m, kin);
    mj_comPos(m, kin);
    mj_camlight(m, kin);  // the cameras' poses are not part of mj_kinematics
  }
  Pose HandPose(int a) const {
    Pose T = Pose::Identity();
    T.linear() = FromMj(kin->site_xmat + 9 * grasp_site[a]) * SiteToHand();
    const mjtNum* p = kin->site_xpos + 3 * grasp_site[a];
    T.translation() = Vec3(p[0], p[1], p[2]);
    return T;
  }

  std::vector<int> Chain(int a, bool with_torso) const {
    std::vector<int> chain = arm_joints[a];
    if (with_torso) {
      chain.push_back(kTorsoYaw);
      chain.push_back(kTorsoPitch);
    }
    return chain;
  }

  struct IkError {
    double position = 0, orientation = 0;
  };

  // One damped least-squares step moving the hand of arm a towards target from q (updated in
  // place, joints of chain only). Returns the error before the step.
  IkError IkStep(int a, const Pose& target, HandConstraint constraint, std::vector<double>& q,
                 const std::vector<int>& chain, double max_step) {
    SetKinematics(q);
    const Pose T = HandPose(a);
    const Vec3 e_p = target.translation() - T.translation();
    mj_jacSite(m, kin, jacp.data(), jacr.data(), grasp_site[a]);
    // the closing-axis constraint only weakly holds the rotation about hand y: the arm turns
    // the hand about it where that keeps the position in reach
    Mat3 P = Mat3::Identity();
    if (constraint == HandConstraint::kClosingAxis) {
      const Vec3 y = T.linear().col(1);
      P -= (1 - config.free_axis_weight) * y * y.transpose();
    }
    const Vec3 e_r = P * RotationError(target.linear(), T.linear());
    const int n = static_cast<int>(chain.size());
    const double w = config.orientation_weight_m_per_rad;
    Eigen::MatrixXd J(6, n);
    Eigen::VectorXd winv(n);
    for (int k = 0; k < n; ++k) {
      const int dof = dadr[chain[k]];
      const Vec3 jr(jacr[dof], jacr[m->nv + dof], jacr[2 * m->nv + dof]);
      const Vec3 jr_p = w * (P * jr);  // rows weighted like the error
      for (int r = 0; r < 3; ++r) {
        J(r, k) = jacp[r * m->nv + dof];
        J(3 + r, k) = jr_p[r];
      }
      winv(k) = chain[k] == kTorsoYaw || chain[k] == kTorsoPitch ? config.torso_weight : 1.0;
    }
    Eigen::Matrix<double, 6, 1> e;
    e << e_p, w * e_r;
    // null space: towards the comfortable posture and away from nearby limits
    Eigen::VectorXd z(n);
    for (int k = 0; k < n; ++k) {
      const int i = chain[k];
      z(k) = config.null_space_gain * (q_comfort[i] - q[i]);
      const double lo = joints[i].lower + config.limit_avoidance_rad, hi = joints[i].upper - config.limit_avoidance_rad;
      if (q[i] < lo) z(k) += 4 * config.null_space_gain * (lo - q[i]);
      if (q[i] > hi) z(k) += 4 * config.null_space_gain * (hi - q[i]);
    }
    // weighted damped least squares; a joint the step would push through its limit is frozen
    // (its column removed) and the step solved again by the others
    Eigen::VectorXd dq(n);
    std::vector<bool> frozen(n, false);
    for (int pass = 0; pass < 4; ++pass) {
      Eigen::VectorXd wk = winv;
      for (int k = 0; k < n; ++k)
        if (frozen[k]) wk(k) = 0;
      const Eigen::MatrixXd JW = J * wk.asDiagonal();
      Eigen::Matrix<double, 6, 6> A = JW * J.transpose();
      A.diagonal().array() += config.damping * config.damping;
      const Eigen::MatrixXd J_sharp = JW.transpose() * A.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
      Eigen::VectorXd zk = z;
      for (int k = 0; k < n; ++k)
        if (frozen[k]) zk(k) = 0;
      dq = J_sharp * e + (Eigen::MatrixXd::Identity(n, n) - J_sharp * J) * zk;
      for (int k = 0; k < n; ++k)
        if (frozen[k]) dq(k) = 0;
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > max_step) dq *= max_step / largest;
      bool again = false;
      for (int k = 0; k < n; ++k) {
        const int i = chain[k];
        const double next = q[i] + dq(k);
        if (!frozen[k] && next != Clip(i, next)) {
          frozen[k] = true;
          again = true;
        }
      }
      if (!again) break;
    }
    for (int k = 0; k < n; ++k) q[chain[k]] = Clip(chain[k], q[chain[k]] + dq(k));
    return {e_p.norm(), e_r.norm()};
  }

  bool UsesTorso(int a) const { return config.use_torso_for_reaching && torso_owner == a; }

  // ---- the low-level controller, before every physics step ----
  void Control() {
    const double dt = m->opt.timestep;
    const double t = world.time() + dt;  // references for the end of this step
    for (int i = 0; i < kNumJoints; ++i) {
      JointSegment& s = segments[i];
      if (!s.active) continue;
      const double tau = s.duration > 0 ? (t - s.t0) / s.duration : 1.0;
      q_ref[i] = s.q0 + (s.q1 - s.q0) * MinimumJerk(tau);
      qd_ref[i] = s.duration > 0 ? (s.q1 - s.q0) * MinimumJerkRate(tau) / s.duration : 0.0;
      if (tau >= 1) {
        s.active = false;
        qd_ref[i] = 0;
      }
    }
    for (int a = 0; a < 2; ++a) ControlArm(a, t, dt);
    for (int i = 0; i < kNumJoints; ++i) d->ctrl[act[i]] = q_ref[i];
    // gravity, Coriolis (from the last step) and joint damping at the reference velocity
    for (int i = 0; i < kNumJoints; ++i) d->qfrc_applied[dadr[i]] = d->qfrc_bias[dadr[i]] + damping[i] * qd_ref[i];
    for (int a = 0; a < 2; ++a) d->qfrc_applied[finger_b_dadr[a]] = d->qfrc_bias[finger_b_dadr[a]];
    EstimateWristForces(dt);
  }

  Pose DesiredPose(ArmMotion& am, double t, double dt) {
    if (am.mode == ArmMotion::Mode::kPose) {
      const double s = MinimumJerk(am.duration > 0 ? (t - am.t0) / am.duration : 1.0);
      Pose T = Pose::Identity();
      T.translation() = am.start.translation() + s * (am.goal.translation() - am.start.translation());
      T.linear() = Quat(am.start.linear()).slerp(s, Quat(am.goal.linear())).toRotationMatrix();
      return T;
    }
    const double tau = am.ramp > 0 ? (t - am.ramp_t0) / am.ramp : 1.0;
    am.v_now = am.v_from + MinimumJerk(tau) * (am.v_to - am.v_from);
    am.position += am.v_now * dt;
    Pose T = Pose::Identity();
    T.translation() = am.position;
    T.linear() = am.orientation.toRotationMatrix();
    return T;
  }

  void ControlArm(int a, double t, double dt) {
    ArmMotion& am = arms[a];
    if (am.mode == ArmMotion::Mode::kNone) return;
    const Pose desired = DesiredPose(am, t, dt);
    const std::vector<int> chain = Chain(a, UsesTorso(a));
    std::vector<double> q_prev = q_ref;
    IkStep(a, desired, am.constraint, q_ref, chain, config.max_joint_speed_rad_s * dt);
    for (int i : chain) qd_ref[i] = (q_ref[i] - q_prev[i]) / dt;
    SetKinematics(q_ref);
    am.tracking_error = (HandPose(a).translation() - desired.translation()).norm();
    const bool done = am.mode == ArmMotion::Mode::kPose
                          ? t >= am.t0 + am.duration
                          : am.v_to.isZero() && t >= am.ramp_t0 + am.ramp;
    if (done) {
      for (int i : chain) qd_ref[i] = 0;
      am.mode = ArmMotion::Mode::kNone;
      if (torso_owner == a) torso_owner = -1;
    }
  }

  // External force on each hand, robot frame: what the wrist sensor measures minus what the
  // hand's own weight and motion need (Newton's law over the hand's bodies, from the model's
  // inertias and the accelerations of the last step, gravity included as in MuJoCo's RNE).
  void EstimateWristForces(double dt) {
    const double alpha = dt / (config.force_filter_s + dt);
    for (int a = 0; a < 2; ++a) {
      Vec3 needed = Vec3::Zero();
      for (int b : hand_bodies[a]) {
        const mjtNum* I = d->cinert + 10 * b;
        const mjtNum* acc = d->cacc + 6 * b;
        const mjtNum* vel = d->cvel + 6 * b;
        const Vec3 mh(I[6], I[7], I[8]);
        const double mass = I[9];
        const Vec3 alpha_b(acc[0], acc[1], acc[2]), a_lin(acc[3], acc[4], acc[5]);
        const Vec3 w(vel[0], vel[1], vel[2]), v(vel[3], vel[4], vel[5]);
        needed += mass * a_lin + alpha_b.cross(mh) + w.cross(mass * v + w.cross(mh));
      }
      const mjtNum* f = d->sensordata + force_adr[a];
      const Vec3 measured = FromMj(d->site_xmat + 9 * wrist_site[a]) * Vec3(f[0], f[1], f[2]);
      force_filtered[a] += alpha * (needed - measured - force_filtered[a]);
    }
  }
};

MujocoBody::MujocoBody(sim::World& world, const MujocoBodyConfig& config)
    : impl_(std::make_unique<Impl>(world, config)) {
  impl_->Init();
}

MujocoBody::~MujocoBody() = default;

Proprioception MujocoBody::Sense() const {
  Impl& s = *impl_;
  Proprioception p;
  p.time_s = s.world.time();
  p.q.resize(kNumJoints);
  p.qd.resize(kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    p.joint_names.push_back(s.joints[i].name);
    p.q[i] = s.d->qpos[s.qadr[i]];
    p.qd[i] = s.d->qvel[s.dadr[i]];
  }
  s.SetKinematicsMeasured();
  for (int a = 0; a < 2; ++a) {
    HandState& h = p.hands[a];
    h.pose = s.HandPose(a);
    mj_jacSite(s.m, s.kin, s.jacp.data(), s.jacr.data(), s.grasp_site[a]);
    Vec3 v = Vec3::Zero(), w = Vec3::Zero();
    for (int dof : s.robot_dofs)
      for (int r = 0; r < 3; ++r) {
        v[r] += s.jacp[r * s.m->nv + dof] * s.d->qvel[dof];
        w[r] += s.jacr[r * s.m->nv + dof] * s.d->qvel[dof];
      }
    h.linear_velocity = v;
    h.angular_velocity = w;
    h.wrist_force = s.force_filtered[a];
    h.finger_aperture = std::clamp(s.d->qpos[s.qadr[kFinger[a]]] / s.finger_open_m, 0.0, 1.0);
    h.finger_touch_left = s.d->sensordata[s.touch_adr[a][0]];
    h.finger_touch_right = s.d->sensordata[s.touch_adr[a][1]];
  }
  return p;
}

double MujocoBody::time() const { return impl_->world.time(); }
const std::vector<JointInfo>& MujocoBody::joints() const { return impl_->joints; }

int MujocoBody::JointIndex(const std::string& name) const {
  for (int i = 0; i < kNumJoints; ++i)
    if (impl_->joints[i].name == name) return i;
  Fail("unknown robot joint '", name, "'");
}

std::vector<int> MujocoBody::ArmJoints(Arm arm) const { return impl_->arm_joints[static_cast<int>(arm)]; }

Pose MujocoBody::HeadCameraPose() const {
  Impl& s = *impl_;
  s.SetKinematicsMeasured();
  const int cam = s.Id(mjOBJ_CAMERA, "head");
  // MuJoCo cameras look along -z with y up; the optical frame has y down, z forward
  Pose T = Pose::Identity();
  T.linear() = FromMj(s.kin->cam_xmat + 9 * cam) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  const mjtNum* c = s.kin->cam_xpos + 3 * cam;
  T.translation() = Vec3(c[0], c[1], c[2]);
  return T;
}

std::vector<double> MujocoBody::HomePosture() const {
  return {sim::kHomePosture.begin(), sim::kHomePosture.end()};
}

void MujocoBody::MoveJoints(const std::vector<int>& joints, const std::vector<double>& q, double duration_s) {
  Impl& s = *impl_;
  if (joints.size() != q.size()) Fail("MoveJoints: ", joints.size(), " joints but ", q.size(), " targets");
  for (int i : joints)
    if (i < 0 || i >= kNumJoints) Fail("MoveJoints: no joint index ", i);
  // joints taken over from a Cartesian motion end it
  for (int a = 0; a < 2; ++a) {
    if (s.arms[a].mode == ArmMotion::Mode::kNone) continue;
    const std::vector<int> chain = s.Chain(a, s.UsesTorso(a));
    bool overlap = false;
    for (int i : joints) overlap |= std::find(chain.begin(), chain.end(), i) != chain.end();
    if (!overlap) continue;
    s.arms[a].mode = ArmMotion::Mode::kNone;
    for (int i : chain) s.qd_ref[i] = 0;
    if (s.torso_owner == a) s.torso_owner = -1;
  }
  const double t = s.world.time();
  for (size_t k = 0; k < joints.size(); ++k) {
    const int i = joints[k];
    s.segments[i] = {true, t, std::max(duration_s, 0.0), s.q_ref[i], s.Clip(i, q[k])};
  }
}

void MujocoBody::MoveHand(Arm arm, const Pose& target, double duration_s, HandConstraint constraint) {
  Impl& s = *impl_;
  const int a = static_cast<int>(arm);
  if (s.config.use_torso_for_reaching && s.torso_owner < 0 && s.arms[1 - a].mode == ArmMotion::Mode::kNone)
    s.torso_owner = a;
  for (int i : s.Chain(a, s.UsesTorso(a))) s.segments[i].active = false;
  s.SetKinematics(s.q_ref);
  ArmMotion& am = s.arms[a];
  am.mode = ArmMotion::Mode::kPose;
  am.start = s.HandPose(a);
  am.goal = target;
  am.goal.linear() = Quat(target.linear()).normalized().toRotationMatrix();
  if (constraint == HandConstraint::kClosingAxis) am.goal.linear() = ClosingAxisGoal(am.goal.linear(), am.start.linear());
  am.constraint = constraint;
  am.t0 = s.world.time();
  am.duration = std::max(duration_s, s.m->opt.timestep);
  am.uses_torso = s.UsesTorso(a);
}

void MujocoBody::MoveHandVelocity(Arm arm, const Vec3& velocity, double ramp_s, HandConstraint constraint) {
  Impl& s = *impl_;
  const int a = static_cast<int>(arm);
  ArmMotion& am = s.arms[a];
  if (am.mode != ArmMotion::Mode::kVelocity) {
    if (s.config.use_torso_for_reaching && s.torso_owner < 0 && s.arms[1 - a].mode == ArmMotion::Mode::kNone)
      s.torso_owner = a;
    for (int i : s.Chain(a, s.UsesTorso(a))) s.segments[i].active = false;
    s.SetKinematics(s.q_ref);
    const Pose T = am.mode == ArmMotion::Mode::kPose ? s.DesiredPose(am, s.world.time(), 0) : s.HandPose(a);
    am.mode = ArmMotion::Mode::kVelocity;
    am.constraint = constraint;
    am.position = T.translation();
    am.orientation = Quat(T.linear());
    am.v_now.setZero();
  }
  am.v_from = am.v_now;
  am.v_to = velocity;
  am.ramp_t0 = s.world.time();
  am.ramp = std::max(ramp_s, 0.0);
}

void MujocoBody::SetAperture(Arm arm, double aperture, double duration_s) {
  Impl& s = *impl_;
  const int i = kFinger[static_cast<int>(arm)];
  const double a = std::clamp(aperture, 0.0, 1.0);
  const double target = a <= 0 ? -s.config.grip_overdrive_m : a * s.finger_open_m;
  s.segments[i] = {true, s.world.time(), std::max(duration_s, 0.0), s.q_ref[i], target};
}

void MujocoBody::LookAt(const Vec3& point, double duration_s) {
  Impl& s = *impl_;
  // pan about the torso's vertical, tilt (positive: down) about the panned horizontal axis;
  // iterated because the camera sits ahead of the neck's axes
  std::vector<double> q = s.q_ref;
  const int cam = s.Id(mjOBJ_CAMERA, "head");
  const int torso = s.Id(mjOBJ_BODY, "torso");
  for (int iter = 0; iter < 3; ++iter) {
    s.SetKinematics(q);
    const Mat3 R_torso = FromMj(s.kin->xmat + 9 * torso);
    const mjtNum* c = s.kin->cam_xpos + 3 * cam;
    const Vec3 dir = R_torso.transpose() * (point - Vec3(c[0], c[1], c[2]));
    const Vec3 gaze_now = R_torso.transpose() * FromMj(s.kin->cam_xmat + 9 * cam) * Vec3(0, 0, -1);
    const double pan_err = std::atan2(dir.y(), dir.x()) - std::atan2(gaze_now.y(), gaze_now.x());
    const double tilt_err = std::atan2(-dir.z(), dir.head<2>().norm()) -
                            std::atan2(-gaze_now.z(), gaze_now.head<2>().norm());
    q[kNeckPan] = s.Clip(kNeckPan, q[kNeckPan] + pan_err);
    q[kNeckTilt] = s.Clip(kNeckTilt, q[kNeckTilt] + tilt_err);
  }
  MoveJoints({kNeckPan, kNeckTilt}, {q[kNeckPan], q[kNeckTilt]}, duration_s);
}

void MujocoBody::Stop(Arm arm) {
  Impl& s = *impl_;
  const int a = static_cast<int>(arm);
  const std::vector<int> chain = s.Chain(a, s.UsesTorso(a));
  s.arms[a].mode = ArmMotion::Mode::kNone;
  if (s.torso_owner == a) s.torso_owner = -1;
  for (int i : chain) {
    s.segments[i].active = false;
    s.q_ref[i] = s.Clip(i, s.d->qpos[s.qadr[i]]);
    s.qd_ref[i] = 0;
  }
}

bool MujocoBody::IsMoving(Arm arm) const {
  const Impl& s = *impl_;
  const int a = static_cast<int>(arm);
  if (s.arms[a].mode != ArmMotion::Mode::kNone) return true;
  for (int i : s.arm_joints[a])
    if (s.segments[i].active) return true;
  return s.segments[kFinger[a]].active;
}

Pose MujocoBody::HandReference(Arm arm) const {
  Impl& s = *impl_;
  s.SetKinematics(s.q_ref);
  return s.HandPose(static_cast<int>(arm));
}

double MujocoBody::HandTrackingError(Arm arm) const {
  const ArmMotion& am = impl_->arms[static_cast<int>(arm)];
  return am.mode == ArmMotion::Mode::kNone ? 0.0 : am.tracking_error;
}

ReachCheck MujocoBody::CheckReach(Arm arm, const Pose& target, HandConstraint constraint) const {
  Impl& s = *impl_;
  const int a = static_cast<int>(arm);
  const bool torso = s.config.use_torso_for_reaching && (s.torso_owner < 0 || s.torso_owner == a);
  const std::vector<int> chain = s.Chain(a, torso);
  std::vector<double> q = s.q_ref;
  ReachCheck out;
  Pose goal = target;
  if (constraint == HandConstraint::kClosingAxis) {
    s.SetKinematics(q);
    goal.linear() = ClosingAxisGoal(target.linear(), s.HandPose(a).linear());
  }
  for (int k = 0; k < s.config.reach_iterations; ++k) {
    const auto e = s.IkStep(a, goal, constraint, q, chain, 0.1);
    if (e.position < 1e-4 && e.orientation < 1e-3) break;
  }
  s.SetKinematics(q);
  out.closest = s.HandPose(a);
  out.position_error_m = (out.closest.translation() - target.translation()).norm();
  const Mat3 R = out.closest.linear();
  out.orientation_error_rad = constraint == HandConstraint::kPose
                                  ? RotationError(target.linear(), R).norm()
                                  : RotationError(ClosingAxisGoal(target.linear(), R), R).norm();
  out.reachable = out.position_error_m <= s.config.reach_position_tolerance_m &&
                  out.orientation_error_rad <= s.config.reach_orientation_tolerance_rad;
  out.q = q;
  return out;
}

void MujocoBody::Advance(double seconds) {
  if (seconds > 0) impl_->world.StepFor(seconds);
}

void MujocoBody::Resync() { impl_->Resync(); }
const MujocoBodyConfig& MujocoBody::config() const { return impl_->config; }
sim::World& MujocoBody::world() { return impl_->world; }

}  // namespace macsi::body
