#include "macsi/experiments/distributed/curiosity_nodes.h"

#include <unistd.h>

#include <algorithm>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/experiments/distributed/module_wire.h"
#include "macsi/middleware/memory_service.h"
#include "macsi/middleware/module_service.h"
#include "macsi/middleware/sensor_topics.h"

namespace macsi::experiments {

using nlohmann::json;
namespace mw = middleware;
namespace msg = middleware::msg;

// ---- the config ---------------------------------------------------------------------------------

CuriosityExperimentConfig BuildCuriosityConfig(const CuriosityConfigSource& source) {
  CuriosityExperimentConfig c;
  c.curiosity.strategies = CuriosityExperimentConfig::DefaultStrategies();
  if (!source.yaml.empty()) c = ReadCuriosityExperimentConfigText(source.yaml, source.context);
  const json& o = source.overrides;
  for (const auto& [key, value] : o.items()) {
    if (key == "strategy") c.strategy = value.get<std::string>();
    else if (key == "teacher") c.teacher = value.get<std::string>();
    else if (key == "seed") c.seed = value.get<uint64_t>();
    else if (key == "steps") c.steps = value.get<int>();
    else if (key == "objects") c.objects = value.get<std::vector<std::string>>();
    else if (key == "evaldb") c.evaldb = value.get<std::string>();
    else if (key == "eval_every") c.eval_every = value.get<int>();
    else Fail("experiment config override: unknown key '", key, "'");
  }
  return c;
}

json ToJson(const CuriosityConfigSource& s) {
  return {{"yaml", s.yaml}, {"context", s.context}, {"overrides", s.overrides}};
}

CuriosityConfigSource CuriosityConfigSourceFromJson(const json& j) {
  CuriosityConfigSource s;
  s.yaml = j.at("yaml").get<std::string>();
  s.context = j.at("context").get<std::string>();
  s.overrides = j.at("overrides");
  return s;
}

namespace {

// What both sides compare after init: the resolved config, without the evaluation database
// (the conductor's business; its path may differ between processes).
json ConfigDigest(const CuriosityExperimentConfig& c) {
  json j = ToJson(c);
  j.erase("evaldb");
  return j;
}

mw::ModuleServiceTopics Service(const std::string& module) { return {"macsi/" + module}; }

// The node's loop: serve calls until a signal (or a required peer's death) stops it.
int Serve(mw::NodeContext& ctx, const std::string& module, mw::ModuleHandler handler) {
  mw::ModuleServer server(ctx.participant(), Service(module), std::move(handler));
  spdlog::info("{}: serving {}", ctx.name(), Service(module).service);
  while (ctx.Sleep(0)) server.Serve(0.2);
  spdlog::info("{}: handled {} calls", ctx.name(), server.handled());
  return 0;
}

// Runs an init call: builds and resolves the config, answers with its digest.
CuriosityExperimentConfig Init(const wire::Payload& in, wire::Payload* out) {
  const CuriosityExperimentConfig c =
      ResolveCuriosityConfig(BuildCuriosityConfig(CuriosityConfigSourceFromJson(in.json.at("config"))));
  out->json["config"] = ConfigDigest(c);
  return c;
}

// ---- clients --------------------------------------------------------------------------------------

// One module process behind a ModuleClient: calls with Payloads.
class Remote {
 public:
  Remote(mw::Participant& p, const std::string& module, const std::string& peer, std::function<void()> check)
      : client_(p, Service(module), peer, peer + "-client-" + std::to_string(::getpid())), check_(std::move(check)) {}
  bool WaitForServer(double timeout_s) const { return client_.WaitForServer(timeout_s); }
  wire::Payload Call(const std::string& op, wire::Payload in = {}) {
    if (check_) check_();
    return wire::FromReply(client_.Call(wire::ToRequest(op, step_, std::move(in))));
  }
  void set_step(int64_t step) { step_ = step; }
  const std::string& peer() const { return client_.peer(); }

 private:
  mw::ModuleClient client_;
  std::function<void()> check_;
  int64_t step_ = 0;
};

wire::Payload WithJson(json j) {
  wire::Payload p;
  p.json = std::move(j);
  return p;
}

class RemoteRobot final : public RobotInterface {
 public:
  RemoteRobot(Remote& r, mw::Participant& p) : r_(r), clock_(p, "experiment/step_clock") {}
  std::vector<Vec3> HomeHands() override {
    std::vector<Vec3> out;
    for (const json& h : r_.Call("home_hands").json.at("hands"))
      out.emplace_back(h.at(0).get<double>(), h.at(1).get<double>(), h.at(2).get<double>());
    return out;
  }
  std::string ObjectName(const std::string& label) override {
    return r_.Call("object_name", WithJson({{"label", label}})).json.at("name").get<std::string>();
  }
  void BeginStep(int step) override {
    r_.set_step(step);
    Tick(step, "begin", r_.Call("begin_step", WithJson({{"step", step}})));
  }
  StillLook Look() override { return wire::GetLook(r_.Call("look")); }
  void Say(const std::string& text) override { r_.Call("say", WithJson({{"text", text}})); }
  json Present(const std::string& label) override { return Behaviour("present", label); }
  json Show(const std::string& label) override { return Behaviour("show", label); }
  json Manipulate(const std::string& label) override { return Behaviour("manipulate", label); }
  json Execute(const action::ActionRequest& request) override {
    return r_.Call("execute", WithJson({{"request", wire::ActionRequestToJson(request)}})).json.at("outcome");
  }
  void Settle(double s) override { r_.Call("settle", WithJson({{"seconds", s}})); }
  double Time() override { return r_.Call("time").json.at("time_s").get<double>(); }
  RobotState EndStep() override {
    const wire::Payload p = r_.Call("end_step");
    Tick(step_, "end", p);
    return {p.state, p.json.at("caregiver").get<std::string>(), p.json.at("caregiver_rng").get<std::string>()};
  }
  void Restore(const RobotState& s) override {
    wire::Payload p = WithJson({{"caregiver", s.caregiver}, {"caregiver_rng", s.caregiver_rng}});
    p.state = s.world;
    r_.Call("restore", std::move(p));
  }

 private:
  json Behaviour(const char* op, const std::string& label) {
    return r_.Call(op, WithJson({{"label", label}})).json.at("outcome");
  }
  // the step clock, for observers and recordings (the calls carry the step themselves)
  void Tick(int step, const char* phase, const wire::Payload& reply) {
    step_ = step;
    msg::StepClock m;
    m.step = step;
    m.phase = phase;
    m.sim_time = msg::TimeFromSeconds(reply.json.at("time_s").get<double>());
    clock_.Publish(m);
  }
  Remote& r_;
  mw::Publisher<msg::StepClock> clock_;
  int step_ = 0;
};

class RemotePerception final : public PerceptionService {
 public:
  explicit RemotePerception(Remote& r) : r_(r) {}
  StillScene Observe(const StillLook& look) override {
    wire::Payload p;
    wire::PutLook(look, &p);
    return wire::GetScene(r_.Call("observe", std::move(p)));
  }
  appearance::Recognition Recognize(size_t object) override {
    return wire::RecognitionFromJson(r_.Call("recognize", WithJson({{"object", object}})).json.at("recognition"));
  }
  appearance::LearnOutcome Learn(size_t object, const std::string& label) override {
    return wire::LearnOutcomeFromJson(
        r_.Call("learn", WithJson({{"object", object}, {"label", label}})).json.at("outcome"));
  }
  std::string SaveModel() override { return r_.Call("save_model").state; }
  void RestoreModel(const std::string& bytes) override {
    wire::Payload p;
    p.state = bytes;
    r_.Call("restore_model", std::move(p));
  }
  // the evaluation (held-out data, owned by the conductor) scores a copy of the perception
  // process's model: the same bytes a resumed run would load
  json Evaluate(const ModelEvaluator& evaluator) override {
    const appearance::AppearanceModel model =
        appearance::AppearanceModel::Deserialize(SaveModel(), "the perception node's appearance model");
    return evaluator(model);
  }

 private:
  Remote& r_;
};

class RemoteCuriosity final : public CuriosityService {
 public:
  explicit RemoteCuriosity(Remote& r) : r_(r) {}
  Decision Choose() override { return wire::DecisionFromJson(r_.Call("choose").json.at("decision")); }
  void Report(int task, int strategy, double competence) override {
    r_.Call("report", WithJson({{"task", task}, {"strategy", strategy}, {"competence", competence}}));
  }
  json SaveState() override { return r_.Call("save_state").json.at("state"); }
  void RestoreState(const json& state) override { r_.Call("restore_state", WithJson({{"state", state}})); }

 private:
  Remote& r_;
};

// Memory calls are short: a memory process that does not answer within 5 s is gone or stuck.
mw::MemoryClientConfig MemoryCalls() {
  mw::MemoryClientConfig c;
  c.timeout_s = 5;
  return c;
}

class RemoteMemory final : public MemoryService {
 public:
  RemoteMemory(mw::Participant& p, const std::string& peer, std::function<void()> check)
      : participant_(p), peer_(peer), client_(p, peer + "-client-" + std::to_string(::getpid()), MemoryCalls()),
        check_(std::move(check)) {}
  bool WaitForServer(double timeout_s) const {
    return participant_.WaitForPeer(peer_, timeout_s) && client_.WaitForServer(timeout_s);
  }
  void Upsert(const memory::EntityRecord& e) override { Acknowledged(client_.Upsert(e), "upsert"); }
  std::optional<memory::EntityRecord> EntityLabelled(const std::string& label) override {
    Check();
    auto r = client_.EntityLabelled(label);
    if (!r) Unanswered("entity_labelled");
    return *r;
  }
  void SetTask(const std::string& task) override { Acknowledged(client_.SetTask(task), "set_task"); }
  void SetPeoplePresent(const std::vector<std::string>& people) override {
    Acknowledged(client_.SetPeoplePresent(people), "set_people");
  }
  void SetStep(int64_t step) override { Acknowledged(client_.SetStep(step), "set_step"); }
  memory::Snapshot Snapshot() override {
    Check();
    auto s = client_.Snapshot();
    if (!s) Unanswered("snapshot");
    return *s;
  }

 private:
  void Check() {
    if (check_) check_();
    const std::vector<std::string> alive = participant_.AlivePeers();
    if (std::find(alive.begin(), alive.end(), peer_) == alive.end())
      Fail("module '", peer_, "' is gone (its process died or stopped)");
  }
  void Acknowledged(bool ok, const char* op) {
    if (!ok) Unanswered(op);
  }
  [[noreturn]] void Unanswered(const char* op) {
    Check();
    Fail("module '", peer_, "' did not acknowledge ", op);
  }
  mw::Participant& participant_;
  std::string peer_;
  mw::MemoryClient client_;
  std::function<void()> check_;
};

}  // namespace

// ---- the conductor's modules ----------------------------------------------------------------------

struct DistributedModules::Impl {
  Impl(mw::Participant& p, const CuriosityNodeNames& n, std::function<void()> check)
      : sim(p, "sim", n.sim, check),
        perception(p, "perception", n.perception, check),
        curiosity(p, "curiosity", n.curiosity, check),
        memory(p, n.memory, check),
        robot_client(sim, p),
        perception_client(perception),
        curiosity_client(curiosity) {}
  Remote sim, perception, curiosity;
  RemoteMemory memory;
  RemoteRobot robot_client;
  RemotePerception perception_client;
  RemoteCuriosity curiosity_client;
};

DistributedModules::DistributedModules(mw::Participant& participant, const CuriosityConfigSource& source,
                                       const CuriosityNodeNames& names, double wait_s, std::function<void()> check)
    : impl_(std::make_unique<Impl>(participant, names, check)) {
  const json expected = ConfigDigest(ResolveCuriosityConfig(BuildCuriosityConfig(source)));
  for (Remote* r : {&impl_->sim, &impl_->perception, &impl_->curiosity}) {
    spdlog::info("conductor: waiting for module '{}'", r->peer());
    if (!r->WaitForServer(wait_s)) Fail("module '", r->peer(), "' did not come up within ", wait_s, " s");
  }
  spdlog::info("conductor: waiting for module '{}'", names.memory);
  if (!impl_->memory.WaitForServer(wait_s)) Fail("module '", names.memory, "' did not come up within ", wait_s, " s");
  for (Remote* r : {&impl_->sim, &impl_->perception, &impl_->curiosity}) {
    const json got = r->Call("init", WithJson({{"config", ToJson(source)}})).json.at("config");
    if (got != expected)
      Fail("module '", r->peer(), "' resolved another config than the conductor's: ", got.dump(), " vs ", expected.dump());
  }
  spdlog::info("conductor: modules {}, {}, {}, {} ready", names.sim, names.perception, names.curiosity, names.memory);
}

DistributedModules::~DistributedModules() = default;

CuriosityModules DistributedModules::modules() {
  return {&impl_->robot_client, &impl_->perception_client, &impl_->curiosity_client, &impl_->memory};
}

// ---- module processes -----------------------------------------------------------------------------

int SimNodeMain(mw::NodeContext& ctx) {
  YamlReader r = ctx.Section("sim");
  bool publish = true;
  r.Read("publish_frames", &publish);
  r.Finish();
  std::unique_ptr<LocalRobot> robot;
  std::unique_ptr<mw::RgbdPublisher> frames;
  std::unique_ptr<mw::ProprioceptionPublisher> senses;
  if (publish) {
    frames = std::make_unique<mw::RgbdPublisher>(ctx.participant());
    senses = std::make_unique<mw::ProprioceptionPublisher>(ctx.participant());
  }
  return Serve(ctx, "sim", [&](const msg::ModuleRequest& req, msg::ModuleReply* reply) {
    const wire::Payload in = wire::FromRequest(req);
    wire::Payload out;
    const std::string& op = req.op;
    if (op == "init") {
      const CuriosityExperimentConfig c = Init(in, &out);
      robot.reset();
      robot = std::make_unique<LocalRobot>(c);
      spdlog::info("sim: world of {} objects, seed {}", c.objects.size(), c.seed);
    } else if (!robot) {
      Fail("sim: '", op, "' before init");
    } else if (op == "home_hands") {
      json hands = json::array();
      for (const Vec3& h : robot->HomeHands()) hands.push_back({h.x(), h.y(), h.z()});
      out.json["hands"] = hands;
    } else if (op == "object_name") {
      out.json["name"] = robot->ObjectName(in.json.at("label").get<std::string>());
    } else if (op == "begin_step") {
      robot->BeginStep(in.json.at("step").get<int>());
      out.json["time_s"] = robot->Time();
    } else if (op == "look") {
      const StillLook look = robot->Look();
      if (frames) frames->Publish(look.frame);
      if (senses) senses->Publish(look.proprioception);
      wire::PutLook(look, &out);
    } else if (op == "say") {
      robot->Say(in.json.at("text").get<std::string>());
    } else if (op == "present" || op == "show" || op == "manipulate") {
      const std::string label = in.json.at("label").get<std::string>();
      out.json["outcome"] = op == "present" ? robot->Present(label)
                            : op == "show"  ? robot->Show(label)
                                            : robot->Manipulate(label);
    } else if (op == "execute") {
      out.json["outcome"] = robot->Execute(wire::ActionRequestFromJson(in.json.at("request")));
    } else if (op == "settle") {
      robot->Settle(in.json.at("seconds").get<double>());
    } else if (op == "time") {
      out.json["time_s"] = robot->Time();
    } else if (op == "end_step") {
      const RobotState s = robot->EndStep();
      out.state = s.world;
      out.json["caregiver"] = s.caregiver;
      out.json["caregiver_rng"] = s.caregiver_rng;
      out.json["time_s"] = robot->Time();
    } else if (op == "restore") {
      robot->Restore({in.state, in.json.at("caregiver").get<std::string>(), in.json.at("caregiver_rng").get<std::string>()});
    } else {
      Fail("sim: unknown call '", op, "'");
    }
    wire::ToReply(std::move(out), reply);
  });
}

int PerceptionNodeMain(mw::NodeContext& ctx) {
  YamlReader r = ctx.Section("perception");
  r.Finish();
  std::unique_ptr<LocalPerception> perception;
  return Serve(ctx, "perception", [&](const msg::ModuleRequest& req, msg::ModuleReply* reply) {
    const wire::Payload in = wire::FromRequest(req);
    wire::Payload out;
    const std::string& op = req.op;
    if (op == "init") {
      perception = std::make_unique<LocalPerception>(Init(in, &out));
    } else if (!perception) {
      Fail("perception: '", op, "' before init");
    } else if (op == "observe") {
      wire::PutScene(perception->Observe(wire::GetLook(in)), &out);
    } else if (op == "recognize") {
      out.json["recognition"] = wire::RecognitionToJson(perception->Recognize(in.json.at("object").get<size_t>()));
    } else if (op == "learn") {
      out.json["outcome"] = wire::LearnOutcomeToJson(
          perception->Learn(in.json.at("object").get<size_t>(), in.json.at("label").get<std::string>()));
    } else if (op == "save_model") {
      out.state = perception->SaveModel();
    } else if (op == "restore_model") {
      perception->RestoreModel(in.state);
    } else {
      Fail("perception: unknown call '", op, "'");
    }
    wire::ToReply(std::move(out), reply);
  });
}

int CuriosityNodeMain(mw::NodeContext& ctx) {
  YamlReader r = ctx.Section("curiosity");
  r.Finish();
  std::unique_ptr<LocalCuriosity> learner;
  mw::Publisher<msg::CuriosityChoice> choices(ctx.participant(), "curiosity/choice");
  mw::Publisher<msg::Competence> competences(ctx.participant(), "curiosity/competence");
  Decision last;
  return Serve(ctx, "curiosity", [&](const msg::ModuleRequest& req, msg::ModuleReply* reply) {
    const wire::Payload in = wire::FromRequest(req);
    wire::Payload out;
    const std::string& op = req.op;
    if (op == "init") {
      learner = std::make_unique<LocalCuriosity>(Init(in, &out));
    } else if (!learner) {
      Fail("curiosity: '", op, "' before init");
    } else if (op == "choose") {
      last = learner->Choose();
      out.json["decision"] = wire::DecisionToJson(last);
      msg::CuriosityChoice m;
      m.step = req.step;
      m.task = last.task;
      m.strategy = last.strategy;
      m.actor = last.strategy == "ask_human" ? "human" : "robot";
      for (const auto& [k, v] : last.choice.parameters.continuous) m.parameters.push_back(v);
      m.exploration = last.choice.mode == curiosity::ChoiceMode::kUniform ||
                      last.choice.mode == curiosity::ChoiceMode::kRandom;
      choices.Publish(m);
    } else if (op == "report") {
      const double competence = in.json.at("competence").get<double>();
      learner->Report(in.json.at("task").get<int>(), in.json.at("strategy").get<int>(), competence);
      msg::Competence m;
      m.step = req.step;
      m.task = last.task;
      m.strategy = last.strategy;
      m.competence = competence;
      competences.Publish(m);
    } else if (op == "save_state") {
      out.json["state"] = learner->SaveState();
    } else if (op == "restore_state") {
      learner->RestoreState(in.json.at("state"));
    } else {
      Fail("curiosity: unknown call '", op, "'");
    }
    wire::ToReply(std::move(out), reply);
  });
}

void AddCuriosityNodes(mw::NodeRegistry& registry) {
  registry.Add("sim",
               "the simulated world with the robot body, its action executor and the caregiver "
               "(serves the action and caregiver modules)",
               SimNodeMain);
  registry.Add("perception", "still-scene segmentation and the appearance model", PerceptionNodeMain);
  registry.Add("curiosity", "SGIM-ACTS choice of object and strategy", CuriosityNodeMain);
  const auto in_sim = [](const std::string& module) {
    return [module](mw::NodeContext& ctx) {
      spdlog::error("{}: the {} module acts in the simulated world and is served by the sim node: run `macsi node sim`",
                    ctx.name(), module);
      return 2;
    };
  };
  registry.Add("action", "served by the sim node (the robot acts in its world)", in_sim("action"));
  registry.Add("caregiver", "served by the sim node (the caregiver acts in its world)", in_sim("caregiver"));
}

}  // namespace macsi::experiments
