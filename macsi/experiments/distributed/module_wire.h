#pragma once
/// The values the curiosity modules exchange, as the arguments and results of module calls
/// (macsi/middleware/module_service.h): JSON for the small fields, sensor_msgs/Image for
/// frames and masks. Doubles survive JSON exactly (shortest round-trip form), images byte for
/// byte, poses as their 4x4 matrices: a value decoded here equals the value encoded, so the
/// distributed run computes what the in-process run computes.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "macsi/action/action.h"
#include "macsi/experiments/curiosity_modules.h"
#include "macsi/middleware/messages.h"

namespace macsi::experiments::wire {

/// A call's JSON, images and state bytes.
struct Payload {
  nlohmann::json json = nlohmann::json::object();
  std::vector<middleware::msg::Image> images;
  std::string state;
};

nlohmann::json PoseToJson(const Pose& T);
Pose PoseFromJson(const nlohmann::json& j);

/// frame -> json[key] and two images appended (bgr8, 32FC1 or an empty depth).
void PutFrame(const RgbdFrame& frame, const std::string& key, Payload* p);
RgbdFrame GetFrame(const Payload& p, const std::string& key);

nlohmann::json ProprioceptionToJson(const Proprioception& p);
Proprioception ProprioceptionFromJson(const nlohmann::json& j);

void PutLook(const StillLook& look, Payload* p);
StillLook GetLook(const Payload& p);

/// Masks go as mono8 images appended to p.
void PutScene(const StillScene& scene, Payload* p);
StillScene GetScene(const Payload& p);

nlohmann::json RecognitionToJson(const appearance::Recognition& r);
appearance::Recognition RecognitionFromJson(const nlohmann::json& j);
nlohmann::json LearnOutcomeToJson(const appearance::LearnOutcome& o);
appearance::LearnOutcome LearnOutcomeFromJson(const nlohmann::json& j);

nlohmann::json ActionRequestToJson(const action::ActionRequest& r);
action::ActionRequest ActionRequestFromJson(const nlohmann::json& j);

nlohmann::json DecisionToJson(const Decision& d);
Decision DecisionFromJson(const nlohmann::json& j);

/// Payload <-> request / reply messages.
middleware::msg::ModuleRequest ToRequest(const std::string& op, int64_t step, Payload p);
Payload FromRequest(const middleware::msg::ModuleRequest& r);
void ToReply(Payload p, middleware::msg::ModuleReply* reply);
Payload FromReply(const middleware::msg::ModuleReply& r);

}  // namespace macsi::experiments::wire
