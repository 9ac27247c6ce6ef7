#include "macsi/experiments/distributed/module_wire.h"

#include "macsi/common/error.h"
#include "macsi/curiosity/parameter_space.h"
#include "macsi/middleware/sensor_topics.h"

namespace macsi::experiments::wire {

using nlohmann::json;
namespace msg = middleware::msg;

namespace {

json Vec3ToJson(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 Vec3FromJson(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

const msg::Image& ImageAt(const Payload& p, size_t i, const char* what) {
  if (i >= p.images.size()) Fail("module call: ", what, ": image ", i, " missing (", p.images.size(), " images)");
  return p.images[i];
}

size_t PutImage(const cv::Mat& m, Payload* p) {
  p->images.push_back(m.empty() ? msg::Image{} : middleware::ToImage(m, msg::Header{}));
  return p->images.size() - 1;
}

cv::Mat GetImage(const Payload& p, size_t i, const char* what) {
  const msg::Image& im = ImageAt(p, i, what);
  if (im.width == 0 || im.height == 0) return cv::Mat();
  return middleware::FromImage(im);
}

curiosity::ChoiceMode ChoiceModeFromName(const std::string& name) {
  for (auto m : {curiosity::ChoiceMode::kWarmup, curiosity::ChoiceMode::kGreedy, curiosity::ChoiceMode::kProportional,
                 curiosity::ChoiceMode::kUniform, curiosity::ChoiceMode::kRandom})
    if (name == curiosity::ChoiceModeName(m)) return m;
  Fail("module call: unknown choice mode '", name, "'");
}

}  // namespace

json PoseToJson(const Pose& T) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(T.matrix()(r, c));
  return a;
}

Pose PoseFromJson(const json& j) {
  if (!j.is_array() || j.size() != 16) Fail("module call: a pose is 16 numbers (4x4 row-major)");
  Pose T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = j[r * 4 + c].get<double>();
  return T;
}

void PutFrame(const RgbdFrame& f, const std::string& key, Payload* p) {
  const CameraIntrinsics& k = f.camera.intrinsics;
  const size_t bgr = PutImage(f.bgr, p);
  const size_t depth = PutImage(f.depth, p);
  p->json[key] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height},
                  {"T_robot_camera", PoseToJson(f.camera.T_robot_camera)}, {"time_s", f.time_s}, {"index", f.index},
                  {"bgr", bgr}, {"depth", depth}};
}

RgbdFrame GetFrame(const Payload& p, const std::string& key) {
  const json& j = p.json.at(key);
  RgbdFrame f;
  CameraIntrinsics& k = f.camera.intrinsics;
  k.fx = j.at("fx").get<double>();
  k.fy = j.at("fy").get<double>();
  k.cx = j.at("cx").get<double>();
  k.cy = j.at("cy").get<double>();
  k.width = j.at("width").get<int>();
  k.height = j.at("height").get<int>();
  f.camera.T_robot_camera = PoseFromJson(j.at("T_robot_camera"));
  f.time_s = j.at("time_s").get<double>();
  f.index = j.at("index").get<int64_t>();
  f.bgr = GetImage(p, j.at("bgr").get<size_t>(), "frame colour");
  f.depth = GetImage(p, j.at("depth").get<size_t>(), "frame depth");
  return f;
}

json ProprioceptionToJson(const Proprioception& p) {
  json hands = json::array();
  for (const HandState& h : p.hands)
    hands.push_back({{"pose", PoseToJson(h.pose)}, {"linear_velocity", Vec3ToJson(h.linear_velocity)},
                     {"angular_velocity", Vec3ToJson(h.angular_velocity)}, {"wrist_force", Vec3ToJson(h.wrist_force)},
                     {"finger_aperture", h.finger_aperture}, {"finger_touch_left", h.finger_touch_left},
                     {"finger_touch_right", h.finger_touch_right}});
  return {{"time_s", p.time_s}, {"joint_names", p.joint_names}, {"q", p.q}, {"qd", p.qd}, {"hands", hands}};
}

Proprioception ProprioceptionFromJson(const json& j) {
  Proprioception p;
  p.time_s = j.at("time_s").get<double>();
  p.joint_names = j.at("joint_names").get<std::vector<std::string>>();
  p.q = j.at("q").get<std::vector<double>>();
  p.qd = j.at("qd").get<std::vector<double>>();
  const json& hands = j.at("hands");
  if (!hands.is_array() || hands.size() != 2) Fail("module call: proprioception has two hands");
  for (int i = 0; i < 2; ++i) {
    const json& h = hands[i];
    HandState& s = p.hands[i];
    s.pose = PoseFromJson(h.at("pose"));
    s.linear_velocity = Vec3FromJson(h.at("linear_velocity"));
    s.angular_velocity = Vec3FromJson(h.at("angular_velocity"));
    s.wrist_force = Vec3FromJson(h.at("wrist_force"));
    s.finger_aperture = h.at("finger_aperture").get<double>();
    s.finger_touch_left = h.at("finger_touch_left").get<double>();
    s.finger_touch_right = h.at("finger_touch_right").get<double>();
  }
  return p;
}

void PutLook(const StillLook& look, Payload* p) {
  PutFrame(look.frame, "frame", p);
  p->json["proprioception"] = ProprioceptionToJson(look.proprioception);
}

StillLook GetLook(const Payload& p) {
  StillLook look;
  look.frame = GetFrame(p, "frame");
  look.proprioception = ProprioceptionFromJson(p.json.at("proprioception"));
  return look;
}

void PutScene(const StillScene& scene, Payload* p) {
  json objects = json::array();
  for (const ObjectCandidate& o : scene.objects) {
    const size_t mask = PutImage(o.mask, p);
    objects.push_back({{"mask", mask}, {"box", {o.box.x, o.box.y, o.box.width, o.box.height}}, {"area_px", o.area_px},
                       {"centroid_robot", Vec3ToJson(o.centroid_robot)}, {"height_m", o.height_m},
                       {"touches_border", o.touches_border}});
  }
  p->json["scene"] = {{"table_found", scene.table_found}, {"objects", objects}};
}

StillScene GetScene(const Payload& p) {
  const json& j = p.json.at("scene");
  StillScene scene;
  scene.table_found = j.at("table_found").get<bool>();
  for (const json& o : j.at("objects")) {
    ObjectCandidate c;
    c.mask = GetImage(p, o.at("mask").get<size_t>(), "object mask");
    const json& b = o.at("box");
    c.box = cv::Rect(b.at(0).get<int>(), b.at(1).get<int>(), b.at(2).get<int>(), b.at(3).get<int>());
    c.area_px = o.at("area_px").get<int>();
    c.centroid_robot = Vec3FromJson(o.at("centroid_robot"));
    c.height_m = o.at("height_m").get<double>();
    c.touches_border = o.at("touches_border").get<bool>();
    scene.objects.push_back(std::move(c));
  }
  return scene;
}

json RecognitionToJson(const appearance::Recognition& r) {
  json views = json::array(), entities = json::array();
  for (const auto& v : r.views)
    views.push_back({{"view", v.view}, {"entity", v.entity}, {"label", v.label}, {"likelihood", v.likelihood},
                     {"probability", v.probability}, {"label_views", v.label_views}});
  for (const auto& e : r.entities)
    entities.push_back({{"entity", e.entity}, {"label", e.label}, {"likelihood", e.likelihood}, {"views", e.views}});
  return {{"views", views}, {"entities", entities}, {"unknown", r.unknown}, {"keypoints", r.keypoints},
          {"superpixels", r.superpixels}, {"mid_features", r.mid_features}, {"known_mid_features", r.known_mid_features}};
}

appearance::Recognition RecognitionFromJson(const json& j) {
  appearance::Recognition r;
  for (const json& v : j.at("views"))
    r.views.push_back({v.at("view").get<uint32_t>(), v.at("entity").get<uint32_t>(), v.at("label").get<std::string>(),
                       v.at("likelihood").get<double>(), v.at("probability").get<double>(), v.at("label_views").get<int>()});
  for (const json& e : j.at("entities"))
    r.entities.push_back({e.at("entity").get<uint32_t>(), e.at("label").get<std::string>(),
                          e.at("likelihood").get<double>(), e.at("views").get<int>()});
  r.unknown = j.at("unknown").get<bool>();
  r.keypoints = j.at("keypoints").get<int>();
  r.superpixels = j.at("superpixels").get<int>();
  r.mid_features = j.at("mid_features").get<int>();
  r.known_mid_features = j.at("known_mid_features").get<int>();
  return r;
}

json LearnOutcomeToJson(const appearance::LearnOutcome& o) {
  return {{"learned", o.learned}, {"view", o.view}, {"entity", o.entity}, {"label", o.label},
          {"new_view", o.new_view}, {"new_entity", o.new_entity}, {"likelihood", o.likelihood},
          {"new_keypoint_words", o.new_keypoint_words}, {"new_colour_words", o.new_colour_words},
          {"new_mid_words", o.new_mid_words}, {"features", o.features}};
}

appearance::LearnOutcome LearnOutcomeFromJson(const json& j) {
  appearance::LearnOutcome o;
  o.learned = j.at("learned").get<bool>();
  o.view = j.at("view").get<uint32_t>();
  o.entity = j.at("entity").get<uint32_t>();
  o.label = j.at("label").get<std::string>();
  o.new_view = j.at("new_view").get<bool>();
  o.new_entity = j.at("new_entity").get<bool>();
  o.likelihood = j.at("likelihood").get<double>();
  o.new_keypoint_words = j.at("new_keypoint_words").get<int>();
  o.new_colour_words = j.at("new_colour_words").get<int>();
  o.new_mid_words = j.at("new_mid_words").get<int>();
  o.features = j.at("features").get<int>();
  return o;
}

json ActionRequestToJson(const action::ActionRequest& r) {
  json points = json::object();
  for (const auto& [k, v] : r.points) points[k] = Vec3ToJson(v);
  json j = {{"type", r.type}, {"target", Vec3ToJson(r.target)}, {"params", r.params}, {"points", points},
            {"label", r.label}, {"text", r.text}};
  if (r.arm) j["arm"] = static_cast<int>(*r.arm);
  return j;
}

action::ActionRequest ActionRequestFromJson(const json& j) {
  action::ActionRequest r;
  r.type = j.at("type").get<std::string>();
  r.target = Vec3FromJson(j.at("target"));
  r.params = j.at("params").get<std::map<std::string, double>>();
  for (const auto& [k, v] : j.at("points").items()) r.points[k] = Vec3FromJson(v);
  r.label = j.at("label").get<std::string>();
  r.text = j.at("text").get<std::string>();
  if (j.contains("arm")) r.arm = static_cast<Arm>(j.at("arm").get<int>());
  return r;
}

json DecisionToJson(const Decision& d) {
  return {{"task", d.choice.task}, {"strategy", d.choice.strategy}, {"mode", curiosity::ChoiceModeName(d.choice.mode)},
          {"parameters", curiosity::ToJson(d.choice.parameters)}, {"task_name", d.task},
          {"strategy_name", d.strategy}, {"interest", d.interest}};
}

Decision DecisionFromJson(const json& j) {
  Decision d;
  d.choice.task = j.at("task").get<int>();
  d.choice.strategy = j.at("strategy").get<int>();
  d.choice.mode = ChoiceModeFromName(j.at("mode").get<std::string>());
  d.choice.parameters = curiosity::ParameterSampleFromJson(j.at("parameters"), "module call: choice parameters");
  d.task = j.at("task_name").get<std::string>();
  d.strategy = j.at("strategy_name").get<std::string>();
  d.interest = j.at("interest");
  return d;
}

msg::ModuleRequest ToRequest(const std::string& op, int64_t step, Payload p) {
  msg::ModuleRequest r;
  r.op = op;
  r.step = step;
  r.arguments = p.json.dump();
  r.images = std::move(p.images);
  r.state.assign(p.state.begin(), p.state.end());
  return r;
}

Payload FromRequest(const msg::ModuleRequest& r) {
  Payload p;
  p.json = r.arguments.empty() ? json::object() : json::parse(r.arguments);
  p.images = r.images;
  p.state.assign(r.state.begin(), r.state.end());
  return p;
}

void ToReply(Payload p, msg::ModuleReply* reply) {
  reply->results = p.json.dump();
  reply->images = std::move(p.images);
  reply->state.assign(p.state.begin(), p.state.end());
}

Payload FromReply(const msg::ModuleReply& r) {
  Payload p;
  p.json = r.results.empty() ? json::object() : json::parse(r.results);
  p.images = r.images;
  p.state.assign(r.state.begin(), r.state.end());
  return p;
}

}  // namespace macsi::experiments::wire
