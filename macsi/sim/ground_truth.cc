#include "macsi/sim/ground_truth.h"

#include <cmath>

#include "macsi/common/error.h"
#include "macsi/sim/internal/mujoco_access.h"

namespace macsi::sim::ground_truth {

using internal::MujocoAccess;

namespace {
ObjectState StateOf(const World& world, const CompiledObject& o) {
  const mjModel* m = MujocoAccess::model(world);
  const mjData* d = MujocoAccess::data(world);
  ObjectState s;
  s.id = o.id;
  const mjtNum* p = d->xpos + 3 * o.body;
  const mjtNum* q = d->xquat + 4 * o.body;
  s.pose = Pose::Identity();
  s.pose.translation() = Vec3(p[0], p[1], p[2]);
  s.pose.linear() = Quat(q[0], q[1], q[2], q[3]).toRotationMatrix();
  const mjtNum* v = d->qvel + o.dof_adr;
  s.linear_velocity = Vec3(v[0], v[1], v[2]);
  s.angular_velocity = s.pose.linear() * Vec3(v[3], v[4], v[5]);  // free joint: local angular velocity
  double vmax = 0;
  for (int b = o.first_body; b <= o.last_body; ++b) {
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);
    vmax = std::max(vmax, std::sqrt(vel[3] * vel[3] + vel[4] * vel[4] + vel[5] * vel[5]));
  }
  s.max_body_speed = vmax;
  return s;
}
}  // namespace

std::vector<ObjectState> ObjectStates(const World& world) {
  std::vector<ObjectState> out;
  for (const CompiledObject& o : MujocoAccess::objects(world)) out.push_back(StateOf(world, o));
  return out;
}

int ObjectIndex(const World& world, const std::string& id) {
  const auto& objs = MujocoAccess::objects(world);
  for (size_t i = 0; i < objs.size(); ++i)
    if (objs[i].id == id) return static_cast<int>(i);
  Fail("object '", id, "' is not in this scene");
}

ObjectState ObjectStateOf(const World& world, const std::string& id) {
  return StateOf(world, MujocoAccess::objects(world)[ObjectIndex(world, id)]);
}

cv::Mat Segmentation(const World& world, const std::string& camera) {
  return MujocoAccess::RenderObjectSegmentation(world, camera);
}

cv::Mat OwnerSegmentation(const World& world, const std::string& camera) {
  const mjModel* m = MujocoAccess::model(world);
  // the owner of every body: its object, else the first named ancestor that tells a robot arm,
  // the robot's body or the caregiver
  std::vector<int> owner(m->nbody, kPixelOther);
  for (int b = 0; b < m->nbody; ++b) {
    const int object = MujocoAccess::ObjectOfBody(world, b);
    if (object >= 0) {
      owner[b] = object;
      continue;
    }
    for (int a = b; a > 0; a = m->body_parentid[a]) {
      const char* name = mj_id2name(m, mjOBJ_BODY, a);
      const std::string n = name ? name : "";
      if (n == "l_upper_arm" || n == "r_upper_arm") {
        owner[b] = n[0] == 'l' ? kPixelRobotLeftArm : kPixelRobotRightArm;
        break;
      }
      if (n == "caregiver_hand") {
        owner[b] = kPixelCaregiver;
        break;
      }
      if (n == "robot_base") {
        owner[b] = kPixelRobotBody;
        break;
      }
    }
  }
  cv::Mat seg = MujocoAccess::RenderGeomSegmentation(world, camera);
  for (int r = 0; r < seg.rows; ++r) {
    int* p = seg.ptr<int>(r);
    for (int c = 0; c < seg.cols; ++c) p[c] = p[c] < 0 ? kPixelOther : owner[m->geom_bodyid[p[c]]];
  }
  return seg;
}

namespace {

// Calls visit(camera-frame point) for each pixel of object index in the segmentation that has
// depth in the frame, in pixel order.
template <typename Visit>
void ForEachVisiblePoint(const RgbdFrame& frame, const cv::Mat& seg, int index, Visit visit) {
  MACSI_CHECK(seg.type() == CV_32S && seg.size() == frame.depth.size());
  const CameraIntrinsics& k = frame.camera.intrinsics;
  for (int r = 0; r < seg.rows; ++r) {
    const int* s = seg.ptr<int>(r);
    const float* z = frame.depth.ptr<float>(r);
    for (int c = 0; c < seg.cols; ++c)
      if (s[c] == index && z[c] > 0) visit(k.BackProject(c, r, z[c]));
  }
}

}  // namespace

std::optional<Vec3> VisibleSurfaceCentroid(const RgbdFrame& frame, const cv::Mat& seg, int index) {
  Vec3 sum = Vec3::Zero();
  long n = 0;
  ForEachVisiblePoint(frame, seg, index, [&](const Vec3& p) {
    sum += p;
    ++n;
  });
  if (n == 0) return std::nullopt;
  return frame.camera.T_robot_camera * (sum / static_cast<double>(n));
}

std::vector<Vec3> VisibleSurfacePoints(const RgbdFrame& frame, const cv::Mat& seg, int index) {
  std::vector<Vec3> points;
  ForEachVisiblePoint(frame, seg, index, [&](const Vec3& p) { points.push_back(frame.camera.T_robot_camera * p); });
  return points;
}

double LowestPointAboveTable(const World& world, const std::string& id) {
  const mjModel* m = MujocoAccess::model(world);
  const mjData* d = MujocoAccess::data(world);
  const CompiledObject& o = MujocoAccess::objects(world)[ObjectIndex(world, id)];
  double lo = 1e9;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b < o.first_body || b > o.last_body || (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) continue;
    // bounding-sphere bound is enough to tell lifted from resting
    lo = std::min(lo, d->geom_xpos[3 * g + 2] - m->geom_rbound[g]);
  }
  return lo;
}

}  // namespace macsi::sim::ground_truth
