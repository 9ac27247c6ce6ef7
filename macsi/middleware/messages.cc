#include "macsi/middleware/messages.h"

#include <cmath>

namespace macsi::middleware {

std::string DdsTypeName(std::string_view ros_type) {
  // pkg/msg/Name -> pkg::msg::dds_::Name_
  const size_t a = ros_type.find('/');
  const size_t b = ros_type.rfind('/');
  if (a == std::string_view::npos || a == b) return std::string(ros_type);
  return std::string(ros_type.substr(0, a)) + "::" + std::string(ros_type.substr(a + 1, b - a - 1)) +
         "::dds_::" + std::string(ros_type.substr(b + 1)) + "_";
}

std::string RosTypeName(std::string_view dds_type) {
  const size_t d = dds_type.find("::dds_::");
  if (d == std::string_view::npos || dds_type.empty() || dds_type.back() != '_') return std::string(dds_type);
  std::string head(dds_type.substr(0, d));
  std::string name(dds_type.substr(d + 8, dds_type.size() - d - 9));
  for (size_t p; (p = head.find("::")) != std::string::npos;) head.replace(p, 2, "/");
  return head + "/" + name;
}

namespace msg {

Time TimeFromSeconds(double s) {
  if (!(s > 0)) return {};
  const double whole = std::floor(s);
  auto ns = static_cast<int64_t>(std::llround((s - whole) * 1e9));
  auto sec = static_cast<int64_t>(whole);
  if (ns >= 1000000000) {
    ns -= 1000000000;
    ++sec;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(ns)};
}

double Seconds(const Time& t) { return t.sec + t.nanosec * 1e-9; }

int BytesPerPixel(std::string_view e) {
  if (e == "mono8" || e == "8UC1") return 1;
  if (e == "bgr8" || e == "rgb8" || e == "8UC3") return 3;
  if (e == "bgra8" || e == "rgba8" || e == "8UC4") return 4;
  if (e == "mono16" || e == "16UC1") return 2;
  if (e == "32FC1") return 4;
  return 0;
}

namespace {
template <typename T>
void ReadSeq(CdrReader& r, std::vector<T>* v, const char* field, size_t min_bytes, size_t max_count = 1 << 16) {
  uint32_t n = 0;
  if (!r.SequenceLength(&n, min_bytes, field, max_count)) return;
  v->assign(n, T{});
  for (auto& e : *v) {
    Read(r, &e);
    if (!r.ok()) return;
  }
}
template <typename T>
void WriteSeq(CdrWriter& w, const std::vector<T>& v) {
  w.Primitive<uint32_t>(static_cast<uint32_t>(v.size()));
  for (const auto& e : v) Write(w, e);
}
}  // namespace

void Write(CdrWriter& w, const Time& m) {
  w.Primitive(m.sec);
  w.Primitive(m.nanosec);
}
void Read(CdrReader& r, Time* m) {
  r.Primitive(&m->sec, "stamp.sec");
  r.Primitive(&m->nanosec, "stamp.nanosec");
  if (r.ok() && m->nanosec >= 1000000000u) r.Reject("stamp.nanosec >= 1e9");
}

void Write(CdrWriter& w, const Header& m) {
  Write(w, m.stamp);
  w.String(m.frame_id);
}
void Read(CdrReader& r, Header* m) {
  Read(r, &m->stamp);
  r.String(&m->frame_id, "header.frame_id", 4096);
}

void Write(CdrWriter& w, const Point& m) {
  w.Primitive(m.x), w.Primitive(m.y), w.Primitive(m.z);
}
void Read(CdrReader& r, Point* m) {
  r.Primitive(&m->x, "point.x"), r.Primitive(&m->y, "point.y"), r.Primitive(&m->z, "point.z");
}
void Write(CdrWriter& w, const Vector3& m) {
  w.Primitive(m.x), w.Primitive(m.y), w.Primitive(m.z);
}
void Read(CdrReader& r, Vector3* m) {
  r.Primitive(&m->x, "vector3.x"), r.Primitive(&m->y, "vector3.y"), r.Primitive(&m->z, "vector3.z");
}
void Write(CdrWriter& w, const Quaternion& m) {
  w.Primitive(m.x), w.Primitive(m.y), w.Primitive(m.z), w.Primitive(m.w);
}
void Read(CdrReader& r, Quaternion* m) {
  r.Primitive(&m->x, "quaternion.x"), r.Primitive(&m->y, "quaternion.y");
  r.Primitive(&m->z, "quaternion.z"), r.Primitive(&m->w, "quaternion.w");
}
void Write(CdrWriter& w, const Pose& m) {
  Write(w, m.position);
  Write(w, m.orientation);
}
void Read(CdrReader& r, Pose* m) {
  Read(r, &m->position);
  Read(r, &m->orientation);
}
void Write(CdrWriter& w, const PoseStamped& m) {
  Write(w, m.header);
  Write(w, m.pose);
}
void Read(CdrReader& r, PoseStamped* m) {
  Read(r, &m->header);
  Read(r, &m->pose);
}

void Write(CdrWriter& w, const Image& m) {
  Write(w, m.header);
  w.Primitive(m.height);
  w.Primitive(m.width);
  w.String(m.encoding);
  w.Primitive(m.is_bigendian);
  w.Primitive(m.step);
  w.Bytes(m.data.data(), m.data.size());
}
void Read(CdrReader& r, Image* m) {
  Read(r, &m->header);
  r.Primitive(&m->height, "image.height");
  r.Primitive(&m->width, "image.width");
  r.String(&m->encoding, "image.encoding", 64);
  r.Primitive(&m->is_bigendian, "image.is_bigendian");
  r.Primitive(&m->step, "image.step");
  r.Bytes(&m->data, "image.data", UINT32_MAX);
  if (!r.ok()) return;
  const int bpp = BytesPerPixel(m->encoding);
  if (bpp > 0 && static_cast<uint64_t>(m->step) < static_cast<uint64_t>(m->width) * bpp)
    r.Reject("image: step " + std::to_string(m->step) + " < width " + std::to_string(m->width) + " * " +
             std::to_string(bpp) + " bytes for " + m->encoding);
  else if (static_cast<uint64_t>(m->step) * m->height != m->data.size())
    r.Reject("image: " + std::to_string(m->data.size()) + " data bytes, expected height * step = " +
             std::to_string(static_cast<uint64_t>(m->step) * m->height));
}

void Write(CdrWriter& w, const ImageView& m) {
  if (m.header) Write(w, *m.header);
  else Write(w, Header{});
  w.Primitive(m.height);
  w.Primitive(m.width);
  w.String(m.encoding);
  w.Primitive<uint8_t>(0);
  w.Primitive(m.step);
  const size_t n = static_cast<size_t>(m.step) * m.height;
  w.Primitive<uint32_t>(static_cast<uint32_t>(n));
  if (m.row_stride == m.step) {
    w.PrimitiveArray(m.rows, n);
  } else {
    for (uint32_t y = 0; y < m.height; ++y) w.PrimitiveArray(m.rows + y * m.row_stride, m.step);
  }
}

void Write(CdrWriter& w, const RegionOfInterest& m) {
  w.Primitive(m.x_offset), w.Primitive(m.y_offset), w.Primitive(m.height), w.Primitive(m.width);
  w.Bool(m.do_rectify);
}
void Read(CdrReader& r, RegionOfInterest* m) {
  r.Primitive(&m->x_offset, "roi.x_offset"), r.Primitive(&m->y_offset, "roi.y_offset");
  r.Primitive(&m->height, "roi.height"), r.Primitive(&m->width, "roi.width");
  r.Bool(&m->do_rectify, "roi.do_rectify");
}

void Write(CdrWriter& w, const CameraInfo& m) {
  Write(w, m.header);
  w.Primitive(m.height);
  w.Primitive(m.width);
  w.String(m.distortion_model);
  w.PrimitiveSequence(m.d);
  w.PrimitiveArray(m.k.data(), 9);
  w.PrimitiveArray(m.r.data(), 9);
  w.PrimitiveArray(m.p.data(), 12);
  w.Primitive(m.binning_x);
  w.Primitive(m.binning_y);
  Write(w, m.roi);
}
void Read(CdrReader& r, CameraInfo* m) {
  Read(r, &m->header);
  r.Primitive(&m->height, "camera_info.height");
  r.Primitive(&m->width, "camera_info.width");
  r.String(&m->distortion_model, "camera_info.distortion_model", 256);
  r.PrimitiveSequence(&m->d, "camera_info.d", 64);
  r.PrimitiveArray(m->k.data(), 9, "camera_info.k");
  r.PrimitiveArray(m->r.data(), 9, "camera_info.r");
  r.PrimitiveArray(m->p.data(), 12, "camera_info.p");
  r.Primitive(&m->binning_x, "camera_info.binning_x");
  r.Primitive(&m->binning_y, "camera_info.binning_y");
  Read(r, &m->roi);
}

void Write(CdrWriter& w, const JointState& m) {
  Write(w, m.header);
  w.StringSequence(m.name);
  w.PrimitiveSequence(m.position);
  w.PrimitiveSequence(m.velocity);
  w.PrimitiveSequence(m.effort);
}
void Read(CdrReader& r, JointState* m) {
  Read(r, &m->header);
  r.StringSequence(&m->name, "joint_state.name", 4096);
  r.PrimitiveSequence(&m->position, "joint_state.position", 4096);
  r.PrimitiveSequence(&m->velocity, "joint_state.velocity", 4096);
  r.PrimitiveSequence(&m->effort, "joint_state.effort", 4096);
  if (!r.ok()) return;
  const size_t n = m->name.size();
  auto bad = [n](const std::vector<double>& v) { return !v.empty() && v.size() != n; };
  if (bad(m->position) || bad(m->velocity) || bad(m->effort))
    r.Reject("joint_state: position/velocity/effort sizes differ from the " + std::to_string(n) + " names");
}

void Write(CdrWriter& w, const FrameInfo& m) {
  Write(w, m.header);
  w.Primitive(m.index);
  Write(w, m.camera_pose);
}
void Read(CdrReader& r, FrameInfo* m) {
  Read(r, &m->header);
  r.Primitive(&m->index, "frame_info.index");
  Read(r, &m->camera_pose);
}

void Write(CdrWriter& w, const HandState& m) {
  Write(w, m.pose);
  Write(w, m.linear_velocity);
  Write(w, m.angular_velocity);
  Write(w, m.wrist_force);
  w.Primitive(m.finger_aperture);
  w.Primitive(m.finger_touch_left);
  w.Primitive(m.finger_touch_right);
}
void Read(CdrReader& r, HandState* m) {
  Read(r, &m->pose);
  Read(r, &m->linear_velocity);
  Read(r, &m->angular_velocity);
  Read(r, &m->wrist_force);
  r.Primitive(&m->finger_aperture, "hand.finger_aperture");
  r.Primitive(&m->finger_touch_left, "hand.finger_touch_left");
  r.Primitive(&m->finger_touch_right, "hand.finger_touch_right");
}

void Write(CdrWriter& w, const Hands& m) {
  Write(w, m.header);
  Write(w, m.left);
  Write(w, m.right);
}
void Read(CdrReader& r, Hands* m) {
  Read(r, &m->header);
  Read(r, &m->left);
  Read(r, &m->right);
}

void Write(CdrWriter& w, const SceneEntity& m) {
  w.Primitive(m.id);
  w.Primitive(m.category);
  w.String(m.label);
  Write(w, m.centroid);
  Write(w, m.box);
  w.Bool(m.moving);
  w.PrimitiveSequence(m.connected_to);
  w.PrimitiveSequence(m.view_ids);
  Write(w, m.mask);
}
void Read(CdrReader& r, SceneEntity* m) {
  r.Primitive(&m->id, "entity.id");
  r.Primitive(&m->category, "entity.category");
  r.String(&m->label, "entity.label", 4096);
  Read(r, &m->centroid);
  Read(r, &m->box);
  r.Bool(&m->moving, "entity.moving");
  r.PrimitiveSequence(&m->connected_to, "entity.connected_to", 4096);
  r.PrimitiveSequence(&m->view_ids, "entity.view_ids", 1 << 20);
  Read(r, &m->mask);
}

void Write(CdrWriter& w, const SceneEntities& m) {
  Write(w, m.header);
  w.Primitive(m.frame_index);
  WriteSeq(w, m.entities);
}
void Read(CdrReader& r, SceneEntities* m) {
  Read(r, &m->header);
  r.Primitive(&m->frame_index, "scene.frame_index");
  ReadSeq(r, &m->entities, "scene.entities", 64, 4096);
}

void Write(CdrWriter& w, const ActionRequest& m) {
  Write(w, m.header);
  w.Primitive(m.request_id);
  w.Primitive(m.step);
  w.String(m.action);
  w.String(m.actor);
  w.Primitive(m.entity_id);
  Write(w, m.target);
  w.PrimitiveSequence(m.parameters);
  w.String(m.text);
}
void Read(CdrReader& r, ActionRequest* m) {
  Read(r, &m->header);
  r.Primitive(&m->request_id, "action_request.request_id");
  r.Primitive(&m->step, "action_request.step");
  r.String(&m->action, "action_request.action", 256);
  r.String(&m->actor, "action_request.actor", 256);
  r.Primitive(&m->entity_id, "action_request.entity_id");
  Read(r, &m->target);
  r.PrimitiveSequence(&m->parameters, "action_request.parameters", 4096);
  r.String(&m->text, "action_request.text", 65536);
}

void Write(CdrWriter& w, const ActionOutcome& m) {
  Write(w, m.header);
  w.Primitive(m.request_id);
  w.Primitive(m.step);
  w.Bool(m.success);
  w.String(m.interrupted_by);
  w.Primitive(m.duration_s);
  Write(w, m.start_joints);
  Write(w, m.start_hands);
  Write(w, m.end_joints);
  Write(w, m.end_hands);
}
void Read(CdrReader& r, ActionOutcome* m) {
  Read(r, &m->header);
  r.Primitive(&m->request_id, "action_outcome.request_id");
  r.Primitive(&m->step, "action_outcome.step");
  r.Bool(&m->success, "action_outcome.success");
  r.String(&m->interrupted_by, "action_outcome.interrupted_by", 256);
  r.Primitive(&m->duration_s, "action_outcome.duration_s");
  Read(r, &m->start_joints);
  Read(r, &m->start_hands);
  Read(r, &m->end_joints);
  Read(r, &m->end_hands);
}

void Write(CdrWriter& w, const CuriosityChoice& m) {
  Write(w, m.header);
  w.Primitive(m.step);
  w.String(m.task);
  w.String(m.strategy);
  w.String(m.actor);
  w.PrimitiveSequence(m.parameters);
  w.Bool(m.exploration);
}
void Read(CdrReader& r, CuriosityChoice* m) {
  Read(r, &m->header);
  r.Primitive(&m->step, "choice.step");
  r.String(&m->task, "choice.task", 4096);
  r.String(&m->strategy, "choice.strategy", 256);
  r.String(&m->actor, "choice.actor", 256);
  r.PrimitiveSequence(&m->parameters, "choice.parameters", 4096);
  r.Bool(&m->exploration, "choice.exploration");
}

void Write(CdrWriter& w, const Competence& m) {
  Write(w, m.header);
  w.Primitive(m.step);
  w.String(m.task);
  w.String(m.strategy);
  w.Primitive(m.competence);
  w.Primitive(m.interest);
}
void Read(CdrReader& r, Competence* m) {
  Read(r, &m->header);
  r.Primitive(&m->step, "competence.step");
  r.String(&m->task, "competence.task", 4096);
  r.String(&m->strategy, "competence.strategy", 256);
  r.Primitive(&m->competence, "competence.competence");
  r.Primitive(&m->interest, "competence.interest");
}

void Write(CdrWriter& w, const StepClock& m) {
  w.Primitive(m.step);
  w.String(m.phase);
  Write(w, m.sim_time);
}
void Read(CdrReader& r, StepClock* m) {
  r.Primitive(&m->step, "clock.step");
  r.String(&m->phase, "clock.phase", 256);
  Read(r, &m->sim_time);
}

void Write(CdrWriter& w, const EntityRecord& m) {
  w.Primitive(m.id);
  w.Primitive(m.category);
  w.String(m.label);
  Write(w, m.position);
  w.Primitive(m.last_seen_s);
  w.Bool(m.on_table);
  w.PrimitiveSequence(m.view_ids);
}
void Read(CdrReader& r, EntityRecord* m) {
  r.Primitive(&m->id, "record.id");
  r.Primitive(&m->category, "record.category");
  r.String(&m->label, "record.label", 4096);
  Read(r, &m->position);
  r.Primitive(&m->last_seen_s, "record.last_seen_s");
  r.Bool(&m->on_table, "record.on_table");
  r.PrimitiveSequence(&m->view_ids, "record.view_ids", 1 << 20);
  if (r.ok() && m->category > kCategoryHumanPart) r.Reject("record.category " + std::to_string(m->category));
}

void Write(CdrWriter& w, const MemoryRequest& m) {
  w.String(m.client);
  w.Primitive(m.sequence_number);
  w.Primitive(m.op);
  Write(w, m.entity);
  w.Primitive(m.id);
  w.String(m.text);
  w.StringSequence(m.people);
  w.Primitive(m.step);
}
void Read(CdrReader& r, MemoryRequest* m) {
  r.String(&m->client, "memory_request.client", 256);
  r.Primitive(&m->sequence_number, "memory_request.sequence_number");
  r.Primitive(&m->op, "memory_request.op");
  Read(r, &m->entity);
  r.Primitive(&m->id, "memory_request.id");
  r.String(&m->text, "memory_request.text", 65536);
  r.StringSequence(&m->people, "memory_request.people", 4096);
  r.Primitive(&m->step, "memory_request.step");
  if (r.ok() && (m->op < kMemoryUpsert || m->op > kMemorySnapshot))
    r.Reject("memory_request.op " + std::to_string(m->op) + " unknown");
}

void Write(CdrWriter& w, const MemoryReply& m) {
  w.String(m.client);
  w.Primitive(m.sequence_number);
  w.Bool(m.ok);
  w.String(m.error);
  w.Bool(m.found);
  Write(w, m.entity);
  WriteSeq(w, m.entities);
  w.String(m.current_task);
  w.StringSequence(m.people_present);
  w.Primitive(m.step);
}
void Read(CdrReader& r, MemoryReply* m) {
  r.String(&m->client, "memory_reply.client", 256);
  r.Primitive(&m->sequence_number, "memory_reply.sequence_number");
  r.Bool(&m->ok, "memory_reply.ok");
  r.String(&m->error, "memory_reply.error", 65536);
  r.Bool(&m->found, "memory_reply.found");
  Read(r, &m->entity);
  ReadSeq(r, &m->entities, "memory_reply.entities", 40, 1 << 20);
  r.String(&m->current_task, "memory_reply.current_task", 65536);
  r.StringSequence(&m->people_present, "memory_reply.people_present", 4096);
  r.Primitive(&m->step, "memory_reply.step");
}

void Write(CdrWriter& w, const ModuleRequest& m) {
  w.String(m.client);
  w.Primitive(m.sequence_number);
  w.Primitive(m.step);
  w.String(m.op);
  w.String(m.arguments);
  WriteSeq(w, m.images);
  w.Bytes(m.state.data(), m.state.size());
}
void Read(CdrReader& r, ModuleRequest* m) {
  r.String(&m->client, "module_request.client", 256);
  r.Primitive(&m->sequence_number, "module_request.sequence_number");
  r.Primitive(&m->step, "module_request.step");
  r.String(&m->op, "module_request.op", 256);
  r.String(&m->arguments, "module_request.arguments", 64u << 20);
  ReadSeq(r, &m->images, "module_request.images", 32, 64);
  r.Bytes(&m->state, "module_request.state", UINT32_MAX);
}

void Write(CdrWriter& w, const ModuleReply& m) {
  w.String(m.client);
  w.Primitive(m.sequence_number);
  w.Bool(m.ok);
  w.String(m.error);
  w.String(m.results);
  WriteSeq(w, m.images);
  w.Bytes(m.state.data(), m.state.size());
}
void Read(CdrReader& r, ModuleReply* m) {
  r.String(&m->client, "module_reply.client", 256);
  r.Primitive(&m->sequence_number, "module_reply.sequence_number");
  r.Bool(&m->ok, "module_reply.ok");
  r.String(&m->error, "module_reply.error", 65536);
  r.String(&m->results, "module_reply.results", 64u << 20);
  ReadSeq(r, &m->images, "module_reply.images", 32, 64);
  r.Bytes(&m->state, "module_reply.state", UINT32_MAX);
}

}  // namespace msg
}  // namespace macsi::middleware
