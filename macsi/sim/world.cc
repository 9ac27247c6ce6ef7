#include "macsi/sim/world.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>
#include <tinyxml2.h>

#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/internal/offscreen_renderer.h"
#include "macsi/sim/robot_description.h"

namespace macsi::sim {

namespace fs = std::filesystem;

struct World::Impl {
  SceneSpec scene;
  WorldConfig config;
  std::map<std::string, ObjectSpec> specs;  // this scene's objects
  std::string mjcf;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<CompiledObject> objects;
  std::vector<int> body_object;  // body id -> object index or -1
  std::unique_ptr<internal::OffscreenRenderer> renderer;
  int overhead_cam = -1, head_cam = -1;
  uint64_t frame_counter = 0;
  double time_origin = 0;
  std::vector<uint8_t> rgb_buffer;
  std::vector<float> depth_buffer;
  std::vector<std::pair<int, internal::PreStepHook>> hooks;
  int next_hook = 0;

  ~Impl() {
    renderer.reset();
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  int CameraId(const std::string& name) const {
    if (name == kOverheadCamera) return overhead_cam;
    if (name == kHeadCamera) return head_cam;
    Fail("unknown camera '", name, "' (cameras: overhead, head)");
  }
  const CameraSettings& Settings(const std::string& name) const {
    CameraId(name);
    return name == kHeadCamera ? config.head_camera : scene.camera;
  }
  internal::OffscreenRenderer& Renderer() {
    if (!renderer) renderer = std::make_unique<internal::OffscreenRenderer>(m, m->vis.global.offwidth, m->vis.global.offheight);
    return *renderer;
  }
  CameraModel Camera(const std::string& name) const {
    const int id = CameraId(name);
    const CameraSettings& s = Settings(name);
    CameraModel cam;
    const double fy = 0.5 * s.height / std::tan(0.5 * m->cam_fovy[id] * M_PI / 180.0);
    cam.intrinsics = {fy, fy, (s.width - 1) / 2.0, (s.height - 1) / 2.0, s.width, s.height};
    // MuJoCo cameras look along -z with y up; the optical frame has y down, z forward
    Mat3 R_mj;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_mj(r, c) = d->cam_xmat[9 * id + 3 * r + c];
    Pose T = Pose::Identity();
    T.linear() = R_mj * Eigen::Vector3d(1, -1, -1).asDiagonal();
    T.translation() = Vec3(d->cam_xpos[3 * id], d->cam_xpos[3 * id + 1], d->cam_xpos[3 * id + 2]);
    cam.T_robot_camera = T;
    return cam;
  }
};

namespace {

// ---- scene assembly: world.xml + one body per scene object + attachment welds ----
std::string AssembleMjcf(const SceneSpec& scene, const ObjectCatalogue& catalogue, const WorldConfig& config) {
  const fs::path world_file = DefaultAssetDir() / "world.xml";
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(world_file.c_str()) != tinyxml2::XML_SUCCESS)
    Fail(world_file.string(), ": cannot parse MJCF: ", doc.ErrorStr());
  tinyxml2::XMLElement* root = doc.RootElement();
  tinyxml2::XMLElement* asset = root->FirstChildElement("asset");
  tinyxml2::XMLElement* worldbody = root->FirstChildElement("worldbody");
  tinyxml2::XMLElement* equality = root->FirstChildElement("equality");
  MACSI_CHECK(asset && worldbody && equality, "world.xml lacks asset, worldbody or equality");

  const int n = static_cast<int>(scene.objects.size());
  tinyxml2::XMLElement* size = root->FirstChildElement("size");
  size->SetAttribute("njmax", 800 + 220 * n);
  size->SetAttribute("nconmax", 150 + 45 * n);
  tinyxml2::XMLElement* global = root->FirstChildElement("visual")->FirstChildElement("global");
  global->SetAttribute("offwidth", std::max(scene.camera.width, config.head_camera.width));
  global->SetAttribute("offheight", std::max(scene.camera.height, config.head_camera.height));

  int index = 0;
  for (const ObjectPlacement& p : scene.objects) {
    const ObjectSpec& spec = catalogue.Get(p.id);
    tinyxml2::XMLDocument obj;
    if (obj.Parse(spec.mjcf.c_str()) != tinyxml2::XML_SUCCESS)
      Fail("object '", p.id, "': cannot parse its MJCF: ", obj.ErrorStr());
    if (const auto* a = obj.RootElement()->FirstChildElement("asset")) {
      for (const auto* e = a->FirstChildElement(); e; e = e->NextSiblingElement())
        asset->InsertEndChild(e->DeepClone(&doc));
    }
    const tinyxml2::XMLElement* body = obj.RootElement()->FirstChildElement("body");
    if (!body || !body->Attribute("name") || p.id != body->Attribute("name"))
      Fail("object '", p.id, "': its MJCF must hold one <body name=\"", p.id, "\">");
    auto* b = body->DeepClone(&doc)->ToElement();
    // placed after compilation; apart from each other meanwhile (the compiler runs collision
    // detection at the initial configuration)
    b->SetAttribute("pos", (std::to_string(10 + index++) + " 0 -3").c_str());
    auto* fj = doc.NewElement("freejoint");
    fj->SetAttribute("name", p.id.c_str());
    b->InsertFirstChild(fj);
    worldbody->InsertEndChild(b);
    for (const char* holder : {"caregiver_hand", "l_hand", "r_hand"}) {
      auto* weld = equality->InsertNewChildElement("weld");
      weld->SetAttribute("name", (std::string("attach_") + holder + "_" + p.id).c_str());
      weld->SetAttribute("body1", holder);
      weld->SetAttribute("body2", p.id.c_str());
      weld->SetAttribute("active", "false");
      weld->SetAttribute("solref", "0.01 1");
    }
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

mjModel* CompileMjcf(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "macsi_scene.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0)
    Fail("cannot allocate the scene in MuJoCo's virtual file system");
  const int i = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[i], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name, &vfs, err, sizeof(err));
  mj_deleteVFS(&vfs);
  if (!m) Fail("MuJoCo cannot compile the scene: ", err);
  if (err[0]) spdlog::warn("MuJoCo: {}", err);
  return m;
}

// Lowest z of a geom given its world pose.
double LowestPoint(const mjModel* m, const mjData* d, int g) {
  const mjtNum* p = d->geom_xpos + 3 * g;
  const mjtNum* R = d->geom_xmat + 9 * g;  // row-major; row 2 maps local to world z
  const mjtNum* s = m->geom_size + 3 * g;
  const double rz0 = R[6], rz1 = R[7], rz2 = R[8];
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: return p[2] - s[0];
    case mjGEOM_CAPSULE: return p[2] - std::fabs(rz2) * s[1] - s[0];
    case mjGEOM_CYLINDER:
      return p[2] - std::fabs(rz2) * s[1] - s[0] * std::sqrt(std::max(0.0, 1.0 - rz2 * rz2));
    case mjGEOM_BOX: return p[2] - std::fabs(rz0) * s[0] - std::fabs(rz1) * s[1] - std::fabs(rz2) * s[2];
    case mjGEOM_ELLIPSOID:
      return p[2] - std::sqrt(rz0 * rz0 * s[0] * s[0] + rz1 * rz1 * s[1] * s[1] + rz2 * rz2 * s[2] * s[2]);
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      double lo = 1e9;
      for (int k = 0; k < m->mesh_vertnum[mesh]; ++k)
        lo = std::min(lo, p[2] + rz0 * v[3 * k] + rz1 * v[3 * k + 1] + rz2 * v[3 * k + 2]);
      return lo;
    }
    default: return p[2];
  }
}

Quat RandomRotation(Rng& rng) {
  // uniform on SO(3) (Shoemake 1992)
  const double u1 = rng.Uniform(), u2 = rng.Uniform() * 2 * M_PI, u3 = rng.Uniform() * 2 * M_PI;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}

}  // namespace

void SetHomePosture(const mjModel* m, mjData* d) {
  for (size_t i = 0; i < kRobotJoints.size(); ++i) {
    const std::string name(kRobotJoints[i]);
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    MACSI_CHECK(j >= 0, "robot joint ", name, " missing from the model");
    d->qpos[m->jnt_qposadr[j]] = kHomePosture[i];
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trnid[2 * a] == j) d->ctrl[a] = kHomePosture[i];
  }
  // the coupled second finger of each hand
  for (const char* f : {"l_finger_b", "r_finger_b"}) {
    const int j = mj_name2id(m, mjOBJ_JOINT, f);
    d->qpos[m->jnt_qposadr[j]] = f[0] == 'l' ? kHomePosture[11] : kHomePosture[19];
  }
}

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::~World() = default;

std::unique_ptr<World> World::Create(const SceneSpec& scene, const ObjectCatalogue& catalogue,
                                     const WorldConfig& config) {
  scene.Validate(catalogue, config.table);
  auto impl = std::make_unique<Impl>();
  impl->scene = scene;
  impl->config = config;
  for (const ObjectPlacement& p : scene.objects) impl->specs.emplace(p.id, catalogue.Get(p.id));
  impl->mjcf = AssembleMjcf(scene, catalogue, config);
  impl->m = CompileMjcf(impl->mjcf);
  mjModel* m = impl->m;
  m->opt.timestep = config.timestep_s;
  impl->d = mj_makeData(m);
  mjData* d = impl->d;
  impl->overhead_cam = mj_name2id(m, mjOBJ_CAMERA, kOverheadCamera);
  impl->head_cam = mj_name2id(m, mjOBJ_CAMERA, kHeadCamera);
  MACSI_CHECK(impl->overhead_cam >= 0 && impl->head_cam >= 0);

  // the compiled objects
  impl->body_object.assign(m->nbody, -1);
  for (const ObjectPlacement& p : scene.objects) {
    CompiledObject o;
    o.id = p.id;
    o.body = mj_name2id(m, mjOBJ_BODY, p.id.c_str());
    const int jnt = mj_name2id(m, mjOBJ_JOINT, p.id.c_str());
    MACSI_CHECK(o.body >= 0 && jnt >= 0);
    o.qpos_adr = m->jnt_qposadr[jnt];
    o.dof_adr = m->jnt_dofadr[jnt];
    o.first_body = o.body;
    o.last_body = o.body;
    while (o.last_body + 1 < m->nbody && m->body_rootid[o.last_body + 1] == o.body) ++o.last_body;
    o.weld_caregiver = mj_name2id(m, mjOBJ_EQUALITY, ("attach_caregiver_hand_" + p.id).c_str());
    o.weld_left = mj_name2id(m, mjOBJ_EQUALITY, ("attach_l_hand_" + p.id).c_str());
    o.weld_right = mj_name2id(m, mjOBJ_EQUALITY, ("attach_r_hand_" + p.id).c_str());
    for (int b = o.first_body; b <= o.last_body; ++b)
      impl->body_object[b] = static_cast<int>(impl->objects.size());
    impl->objects.push_back(o);
  }

  // the robot at its home posture, holding it
  SetHomePosture(m, d);

  // place the objects: on the table as the scene says, the others on the storage shelf
  Rng rng = Rng::Stream(scene.seed, "placement");
  int slot = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectPlacement& p = scene.objects[i];
    const ObjectSpec& spec = catalogue.Get(p.id);
    const RestingSide& side = spec.sides[p.side.empty() ? 0 : spec.SideIndex(p.side)];
    Vec2 xy;
    Quat q;
    if (p.position) {
      xy = *p.position;
      q = side.random_orientation ? RandomRotation(rng) : YawQuat(p.yaw_rad) * side.rotation;
    } else {
      xy = StorageSlot(slot++);
      q = spec.sides[0].rotation;
    }
    mjtNum* qp = d->qpos + impl->objects[i].qpos_adr;
    qp[0] = xy.x();
    qp[1] = xy.y();
    qp[2] = 0;
    qp[3] = q.w();
    qp[4] = q.x();
    qp[5] = q.y();
    qp[6] = q.z();
  }
  mj_kinematics(m, d);
  for (const CompiledObject& o : impl->objects) {
    double lo = 1e9;
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b < o.first_body || b > o.last_body) continue;
      if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
      lo = std::min(lo, LowestPoint(m, d, g));
    }
    d->qpos[o.qpos_adr + 2] += -lo + 0.001;  // 1 mm above the table
  }
  mj_forward(m, d);
  spdlog::debug("world: {} contacts, {} constraint rows after placement", d->ncon, d->nefc);

  // let everything settle; the world's clock starts afterwards
  const int settle_steps = static_cast<int>(std::ceil(config.settle_s / m->opt.timestep));
  for (int k = 0; k < settle_steps; ++k) mj_step(m, d);
  impl->time_origin = d->time;
  return std::unique_ptr<World>(new World(std::move(impl)));
}

void World::Step(int n) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  for (int k = 0; k < n; ++k) {
    for (auto& [id, hook] : impl_->hooks) hook(m, d);
    mj_step(m, d);
  }
}

void World::StepFor(double seconds) {
  Step(static_cast<int>(std::ceil(seconds / impl_->m->opt.timestep - 1e-9)));
}

double World::time() const { return impl_->d->time - impl_->time_origin; }
double World::timestep() const { return impl_->m->opt.timestep; }

RgbdFrame World::Render(const std::string& camera) { return Render(camera, impl_->Settings(camera).noise); }

RgbdFrame World::Render(const std::string& camera, bool noise) {
  Impl& w = *impl_;
  const int id = w.CameraId(camera);
  const CameraSettings& s = w.Settings(camera);
  const size_t npix = static_cast<size_t>(s.width) * s.height;
  w.rgb_buffer.resize(3 * npix);
  w.depth_buffer.resize(npix);
  w.Renderer().Render(w.m, w.d, id, s.width, s.height, false, w.rgb_buffer.data(), w.depth_buffer.data());

  RgbdFrame f;
  f.camera = w.Camera(camera);
  f.time_s = time();
  f.index = static_cast<int64_t>(w.frame_counter);
  // rows come bottom-up from GL, in RGB order: flip and swap to BGR in one pass
  f.bgr.create(s.height, s.width, CV_8UC3);
  for (int r = 0; r < s.height; ++r) {
    const uint8_t* src = w.rgb_buffer.data() + static_cast<size_t>(s.height - 1 - r) * 3 * s.width;
    uint8_t* dst = f.bgr.ptr<uint8_t>(r);
    for (int c = 0; c < 3 * s.width; c += 3) {
      dst[c] = src[c + 2];
      dst[c + 1] = src[c + 1];
      dst[c + 2] = src[c];
    }
  }
  // depth buffer -> metric depth along the optical axis
  const double extent = w.m->stat.extent;
  const float znear = static_cast<float>(w.m->vis.map.znear * extent);
  const float zfar = static_cast<float>(w.m->vis.map.zfar * extent);
  const float k = 1.0f - znear / zfar;
  f.depth.create(s.height, s.width, CV_32F);
  for (int r = 0; r < s.height; ++r) {
    const float* src = w.depth_buffer.data() + static_cast<size_t>(s.height - 1 - r) * s.width;
    float* dst = f.depth.ptr<float>(r);
    for (int c = 0; c < s.width; ++c) {
      const float dv = src[c];
      dst[c] = dv >= 1.0f ? 0.0f : znear / (1.0f - dv * k);
    }
  }
  if (noise) {
    ApplyDepthNoise(f.depth, f.camera.intrinsics.fx,
                    Rng::Stream(w.scene.seed, "depth_noise").NextU64() ^ (w.frame_counter * 0x9E3779B97F4A7C15ull),
                    w.config.depth_noise);
  }
  ++w.frame_counter;
  return f;
}

CameraModel World::Camera(const std::string& camera) const { return impl_->Camera(camera); }
const CameraSettings& World::camera_settings(const std::string& camera) const { return impl_->Settings(camera); }
const SceneSpec& World::scene() const { return impl_->scene; }
const WorldConfig& World::config() const { return impl_->config; }
const std::string& World::mjcf() const { return impl_->mjcf; }

std::vector<std::string> World::object_ids() const {
  std::vector<std::string> ids;
  for (const auto& o : impl_->objects) ids.push_back(o.id);
  return ids;
}

const ObjectSpec& World::object_spec(const std::string& id) const {
  auto it = impl_->specs.find(id);
  if (it == impl_->specs.end()) Fail("object '", id, "' is not in this scene");
  return it->second;
}

// ---- state snapshots ----
namespace {
constexpr uint32_t kStateMagic = 0x4d435357;  // "MCSW"
constexpr uint32_t kStateVersion = 1;

template <typename T>
void Put(std::string& out, const T* p, size_t n) {
  const uint64_t count = n;
  out.append(reinterpret_cast<const char*>(&count), sizeof(count));
  out.append(reinterpret_cast<const char*>(p), n * sizeof(T));
}
template <typename T>
void Get(const std::string& in, size_t& pos, T* p, size_t n, const char* what) {
  uint64_t count = 0;
  if (pos + sizeof(count) > in.size()) Fail("world state: truncated before ", what);
  std::memcpy(&count, in.data() + pos, sizeof(count));
  pos += sizeof(count);
  if (count != n) Fail("world state: ", what, " has ", count, " values, this world needs ", n);
  if (pos + n * sizeof(T) > in.size()) Fail("world state: truncated in ", what);
  std::memcpy(p, in.data() + pos, n * sizeof(T));
  pos += n * sizeof(T);
}
}  // namespace

std::string World::SaveState() const {
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  std::string out;
  const uint32_t head[2] = {kStateMagic, kStateVersion};
  out.append(reinterpret_cast<const char*>(head), sizeof(head));
  Put(out, &d->time, 1);
  Put(out, &impl_->time_origin, 1);
  Put(out, &impl_->frame_counter, 1);
  Put(out, d->qpos, m->nq);
  Put(out, d->qvel, m->nv);
  Put(out, d->act, m->na);
  Put(out, d->ctrl, m->nu);
  Put(out, d->qacc_warmstart, m->nv);
  Put(out, d->qfrc_applied, m->nv);
  Put(out, d->xfrc_applied, 6 * m->nbody);
  Put(out, d->mocap_pos, 3 * m->nmocap);
  Put(out, d->mocap_quat, 4 * m->nmocap);
  Put(out, m->eq_active, m->neq);
  Put(out, m->eq_data, mjNEQDATA * m->neq);
  return out;
}

void World::RestoreState(const std::string& in) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  uint32_t head[2] = {0, 0};
  if (in.size() < sizeof(head)) Fail("world state: empty or truncated");
  std::memcpy(head, in.data(), sizeof(head));
  if (head[0] != kStateMagic) Fail("world state: not a macsi world snapshot");
  if (head[1] != kStateVersion) Fail("world state: version ", head[1], ", this build reads ", kStateVersion);
  size_t pos = sizeof(head);
  Get(in, pos, &d->time, 1, "time");
  Get(in, pos, &impl_->time_origin, 1, "time origin");
  Get(in, pos, &impl_->frame_counter, 1, "frame counter");
  Get(in, pos, d->qpos, m->nq, "qpos");
  Get(in, pos, d->qvel, m->nv, "qvel");
  Get(in, pos, d->act, m->na, "act");
  Get(in, pos, d->ctrl, m->nu, "ctrl");
  Get(in, pos, d->qacc_warmstart, m->nv, "warmstart");
  Get(in, pos, d->qfrc_applied, m->nv, "applied forces");
  Get(in, pos, d->xfrc_applied, 6 * m->nbody, "applied body forces");
  Get(in, pos, d->mocap_pos, 3 * m->nmocap, "mocap positions");
  Get(in, pos, d->mocap_quat, 4 * m->nmocap, "mocap orientations");
  Get(in, pos, m->eq_active, m->neq, "attachments");
  Get(in, pos, m->eq_data, mjNEQDATA * m->neq, "attachment poses");
  if (pos != in.size()) Fail("world state: ", in.size() - pos, " trailing bytes");
  // recompute derived quantities; mj_forward overwrites the solver's warm start, which the next
  // step must see exactly as it was saved
  std::vector<mjtNum> warmstart(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  mj_forward(m, d);
  std::copy(warmstart.begin(), warmstart.end(), d->qacc_warmstart);
}

// ---- raw access for sim-side implementations ----
namespace internal {

mjModel* MujocoAccess::model(const World& w) { return w.impl_->m; }
mjData* MujocoAccess::data(const World& w) { return w.impl_->d; }
const std::vector<CompiledObject>& MujocoAccess::objects(const World& w) { return w.impl_->objects; }
int MujocoAccess::ObjectOfBody(const World& w, int body) {
  return body >= 0 && body < static_cast<int>(w.impl_->body_object.size()) ? w.impl_->body_object[body] : -1;
}

int MujocoAccess::AddPreStepHook(World& w, PreStepHook hook) {
  const int id = w.impl_->next_hook++;
  w.impl_->hooks.emplace_back(id, std::move(hook));
  return id;
}

void MujocoAccess::RemovePreStepHook(World& w, int id) {
  auto& hooks = w.impl_->hooks;
  hooks.erase(std::remove_if(hooks.begin(), hooks.end(), [id](const auto& h) { return h.first == id; }), hooks.end());
}

cv::Mat MujocoAccess::RenderGeomSegmentation(const World& world, const std::string& camera) {
  World::Impl& w = *world.impl_;
  const int id = w.CameraId(camera);
  const CameraSettings& s = w.Settings(camera);
  std::vector<uint8_t> rgb(3 * static_cast<size_t>(s.width) * s.height);
  OffscreenRenderer& r = w.Renderer();
  r.Render(w.m, w.d, id, s.width, s.height, true, rgb.data(), nullptr);
  cv::Mat seg(s.height, s.width, CV_32S);
  for (int row = 0; row < s.height; ++row) {
    const uint8_t* src = rgb.data() + 3 * static_cast<size_t>(s.height - 1 - row) * s.width;
    int* dst = seg.ptr<int>(row);
    for (int c = 0; c < s.width; ++c) {
      const int code = src[3 * c] | (src[3 * c + 1] << 8) | (src[3 * c + 2] << 16);
      dst[c] = code == 0 ? -1 : r.GeomOfSegment(code - 1);
    }
  }
  return seg;
}

cv::Mat MujocoAccess::RenderObjectSegmentation(const World& world, const std::string& camera) {
  cv::Mat seg = RenderGeomSegmentation(world, camera);
  const mjModel* m = world.impl_->m;
  for (int row = 0; row < seg.rows; ++row) {
    int* p = seg.ptr<int>(row);
    for (int c = 0; c < seg.cols; ++c) p[c] = p[c] < 0 ? -1 : ObjectOfBody(world, m->geom_bodyid[p[c]]);
  }
  return seg;
}

}  // namespace internal
}  // namespace macsi::sim
