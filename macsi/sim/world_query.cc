#include "macsi/sim/world_query.h"

#include <cmath>

#include "macsi/common/error.h"
#include "macsi/sim/internal/mujoco_access.h"

namespace macsi::sim {

using internal::MujocoAccess;

namespace {
const CompiledObject& Find(const World& w, const std::string& id) {
  for (const CompiledObject& o : MujocoAccess::objects(w))
    if (o.id == id) return o;
  Fail("object '", id, "' is not in this scene");
}
}  // namespace

Pose WorldQuery::ObjectPose(const std::string& id) const {
  const CompiledObject& o = Find(world_, id);
  const mjData* d = MujocoAccess::data(world_);
  Pose T = Pose::Identity();
  T.translation() = Vec3(d->xpos[3 * o.body], d->xpos[3 * o.body + 1], d->xpos[3 * o.body + 2]);
  const mjtNum* q = d->xquat + 4 * o.body;
  T.linear() = Quat(q[0], q[1], q[2], q[3]).toRotationMatrix();
  return T;
}

double WorldQuery::ObjectSpeed(const std::string& id) const {
  const CompiledObject& o = Find(world_, id);
  const mjtNum* v = MujocoAccess::data(world_)->qvel + o.dof_adr;
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

bool WorldQuery::IsOnTable(const std::string& id) const {
  const Vec3 p = ObjectPose(id).translation();
  const TableGeometry& t = world_.config().table;
  return p.x() > t.x_min && p.x() < t.x_max && p.y() > t.y_min && p.y() < t.y_max && p.z() > -0.05 &&
         p.z() < 0.3;
}

double WorldQuery::ObjectTopHeight(const std::string& id) const {
  const CompiledObject& o = Find(world_, id);
  const mjModel* m = MujocoAccess::model(world_);
  const mjData* d = MujocoAccess::data(world_);
  double hi = -1e9;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b < o.first_body || b > o.last_body || (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) continue;
    hi = std::max(hi, d->geom_xpos[3 * g + 2] + m->geom_rbound[g]);
  }
  return hi;
}

}  // namespace macsi::sim
