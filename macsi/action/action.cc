#include "macsi/action/action.h"

#include <nlohmann/json.hpp>

namespace macsi::action {

namespace {
nlohmann::json Vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json HandJson(const HandState& h) {
  const Quat q(h.pose.linear());
  return {{"position", Vec(h.pose.translation())},
          {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"linear_velocity", Vec(h.linear_velocity)},
          {"wrist_force", Vec(h.wrist_force)},
          {"finger_aperture", h.finger_aperture},
          {"finger_touch", {h.finger_touch_left, h.finger_touch_right}}};
}
}  // namespace

nlohmann::json ToJson(const Proprioception& p) {
  nlohmann::json j;
  j["time_s"] = p.time_s;
  nlohmann::json q = nlohmann::json::object();
  for (size_t i = 0; i < p.q.size() && i < p.joint_names.size(); ++i) q[p.joint_names[i]] = p.q[i];
  j["q"] = q;
  j["hands"] = {{"left", HandJson(p.hand(Arm::kLeft))}, {"right", HandJson(p.hand(Arm::kRight))}};
  return j;
}

nlohmann::json ToJson(const ActionRequest& r) {
  nlohmann::json j;
  j["type"] = r.type;
  j["target"] = Vec(r.target);
  if (r.arm) j["arm"] = ArmName(*r.arm);
  j["params"] = r.params;
  nlohmann::json points = nlohmann::json::object();
  for (const auto& [k, v] : r.points) points[k] = Vec(v);
  j["points"] = points;
  if (!r.label.empty()) j["label"] = r.label;
  if (!r.text.empty()) j["text"] = r.text;
  return j;
}

nlohmann::json ToJson(const ActionOutcome& o) {
  nlohmann::json j;
  j["type"] = o.type;
  j["arm"] = ArmName(o.arm);
  j["success"] = o.success;
  j["reflex"] = ReflexName(o.reflex);
  if (o.reflex != Reflex::kNone) {
    j["reflex_time_s"] = o.reflex_time_s;
    j["reflex_step"] = o.reflex_step;
  }
  j["message"] = o.message;
  j["start_time_s"] = o.start_time_s;
  j["duration_s"] = o.duration_s;
  j["holding_at_end"] = o.holding_at_end;
  j["max_wrist_force_n"] = o.max_wrist_force_n;
  if (o.grasp.attempted)
    j["grasp"] = {{"holding", o.grasp.holding},     {"aperture", o.grasp.aperture},
                  {"touch_left_n", o.grasp.touch_left_n}, {"touch_right_n", o.grasp.touch_right_n},
                  {"time_s", o.grasp.time_s}};
  if (o.push.attempted)
    j["push"] = {{"contact", o.push.contact},
                 {"contact_time_s", o.push.contact_time_s},
                 {"travel_before_contact_m", o.push.travel_before_contact_m},
                 {"travel_after_contact_m", o.push.travel_after_contact_m},
                 {"speed_m_s", o.push.speed_m_s}};
  j["speech"] = o.speech;
  nlohmann::json steps = nlohmann::json::array();
  for (const StepRecord& s : o.steps)
    steps.push_back({{"name", s.name}, {"start_s", s.start_s}, {"end_s", s.end_s}, {"status", s.status}});
  j["steps"] = steps;
  j["start"] = ToJson(o.start);
  j["end"] = ToJson(o.end);
  return j;
}

}  // namespace macsi::action
