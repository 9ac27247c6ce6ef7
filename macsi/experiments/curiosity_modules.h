#pragma once
/// The modules of experiment III-B as the loop sees them: four small interfaces, each with the
/// in-process implementation (the modules themselves, wired directly) defined here. The
/// distributed run implements the same interfaces with clients of the module processes
/// (macsi/experiments/distributed/), so one loop serves both wirings and their results are
/// the same.
///
///   RobotInterface     the "robot interface" machine: the simulated world, the robot body and
///                      its action executor, the caregiver acting in that world
///   PerceptionService  still-scene segmentation and the appearance model
///   CuriosityService   SGIM-ACTS (or random) choice of object and strategy
///   MemoryService      the episodic memory (ego-sphere)
///
/// Every call is one step of its module; the loop makes them in a fixed order, so no result
/// depends on timing.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "macsi/action/action.h"
#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/curiosity/learner.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/memory/episodic_memory.h"
#include "macsi/perception/appearance/appearance_model.h"

namespace macsi::experiments {

/// What the robot senses at a still moment: the overhead RGB-D frame and its proprioception.
struct StillLook {
  RgbdFrame frame;
  Proprioception proprioception;
};

/// The world side of a step: state saved at step boundaries for resumed runs.
struct RobotState {
  std::string world;          ///< sim::World::SaveState()
  std::string caregiver;      ///< Caregiver::SaveState(), empty before the first step
  std::string caregiver_rng;  ///< the caregiver's random generator, Rng::State()
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// The robot's hand positions at rest (robot frame, m), sensed once at the start of a run.
  virtual std::vector<Vec3> HomeHands() = 0;
  /// The object's name as people say it (for speech).
  virtual std::string ObjectName(const std::string& label) = 0;
  /// Attaches the robot's controllers and the caregiver for a decision step.
  virtual void BeginStep(int step) = 0;
  virtual StillLook Look() = 0;
  virtual void Say(const std::string& text) = 0;
  /// The caregiver's behaviours on an object (caregiver::ToJson of their outcomes).
  virtual nlohmann::json Present(const std::string& label) = 0;
  virtual nlohmann::json Show(const std::string& label) = 0;
  virtual nlohmann::json Manipulate(const std::string& label) = 0;
  /// The robot's action (action::ToJson of its outcome).
  virtual nlohmann::json Execute(const action::ActionRequest& request) = 0;
  /// Lets the world run for s seconds of simulated time.
  virtual void Settle(double s) = 0;
  /// Simulated time, s.
  virtual double Time() = 0;
  /// Ends the step: detaches the controllers, returns the state to save, and continues from
  /// that saved state exactly as a resumed run would.
  virtual RobotState EndStep() = 0;
  /// Restores a saved state (resumed runs), before the first BeginStep().
  virtual void Restore(const RobotState& state) = 0;
};

class PerceptionService {
 public:
  virtual ~PerceptionService() = default;
  /// Segments a still frame (ObserveStillScene, the robot's hands from the look's
  /// proprioception); the frame and the scene are kept for the calls below.
  virtual StillScene Observe(const StillLook& look) = 0;
  /// Recognises / learns object `object` of the last observed scene.
  virtual appearance::Recognition Recognize(size_t object) = 0;
  virtual appearance::LearnOutcome Learn(size_t object, const std::string& label) = 0;
  /// The appearance model's state (AppearanceModel::Serialize) and its restoration.
  virtual std::string SaveModel() = 0;
  virtual void RestoreModel(const std::string& bytes) = 0;
  /// Scores the current model with the evaluator (held-out data, never learned from).
  virtual nlohmann::json Evaluate(const ModelEvaluator& evaluator) = 0;
};

/// One decision of the curiosity module, with its names and the interests after it.
struct Decision {
  curiosity::Choice choice;
  std::string task, strategy;  ///< the chosen object label and strategy name
  nlohmann::json interest;     ///< CuriosityLearner::InterestMapJson() after choosing
};

class CuriosityService {
 public:
  virtual ~CuriosityService() = default;
  virtual Decision Choose() = 0;
  virtual void Report(int task, int strategy, double competence) = 0;
  virtual nlohmann::json SaveState() = 0;
  virtual void RestoreState(const nlohmann::json& state) = 0;
};

class MemoryService {
 public:
  virtual ~MemoryService() = default;
  virtual void Upsert(const memory::EntityRecord& entity) = 0;
  virtual std::optional<memory::EntityRecord> EntityLabelled(const std::string& label) = 0;
  virtual void SetTask(const std::string& task) = 0;
  virtual void SetPeoplePresent(const std::vector<std::string>& people) = 0;
  virtual void SetStep(int64_t step) = 0;
  virtual memory::Snapshot Snapshot() = 0;
};

/// The four modules of one run (not owned).
struct CuriosityModules {
  RobotInterface* robot = nullptr;
  PerceptionService* perception = nullptr;
  CuriosityService* curiosity = nullptr;
  MemoryService* memory = nullptr;
};

/// The config as the run uses it: selection rule and teacher profile follow strategy and
/// teacher; validated. Every module process resolves its config with this.
CuriosityExperimentConfig ResolveCuriosityConfig(const CuriosityExperimentConfig& config);

// ---- in-process implementations -----------------------------------------------------------------

/// The world (every object on the caregiver's shelf), the robot body, its action executor and
/// the caregiver, in this process.
class LocalRobot final : public RobotInterface {
 public:
  explicit LocalRobot(const CuriosityExperimentConfig& config);
  ~LocalRobot() override;
  std::vector<Vec3> HomeHands() override;
  std::string ObjectName(const std::string& label) override;
  void BeginStep(int step) override;
  StillLook Look() override;
  void Say(const std::string& text) override;
  nlohmann::json Present(const std::string& label) override;
  nlohmann::json Show(const std::string& label) override;
  nlohmann::json Manipulate(const std::string& label) override;
  nlohmann::json Execute(const action::ActionRequest& request) override;
  void Settle(double s) override;
  double Time() override;
  RobotState EndStep() override;
  void Restore(const RobotState& state) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Still-scene perception and the appearance model, in this process.
class LocalPerception final : public PerceptionService {
 public:
  explicit LocalPerception(const CuriosityExperimentConfig& config);
  StillScene Observe(const StillLook& look) override;
  appearance::Recognition Recognize(size_t object) override;
  appearance::LearnOutcome Learn(size_t object, const std::string& label) override;
  std::string SaveModel() override;
  void RestoreModel(const std::string& bytes) override;
  nlohmann::json Evaluate(const ModelEvaluator& evaluator) override;

 private:
  const ObjectCandidate& Object(size_t object) const;
  StillSceneConfig still_;
  appearance::AppearanceModel model_;
  RgbdFrame last_frame_;
  StillScene last_scene_;
};

/// The curiosity learner, in this process.
class LocalCuriosity final : public CuriosityService {
 public:
  explicit LocalCuriosity(const CuriosityExperimentConfig& config);
  Decision Choose() override;
  void Report(int task, int strategy, double competence) override;
  nlohmann::json SaveState() override;
  void RestoreState(const nlohmann::json& state) override;

 private:
  curiosity::CuriosityLearner learner_;
};

/// An EpisodicMemory in this process (in memory, or persisted when given a database).
class LocalMemory final : public MemoryService {
 public:
  LocalMemory() = default;
  explicit LocalMemory(memory::EpisodicMemory memory) : memory_(std::move(memory)) {}
  void Upsert(const memory::EntityRecord& entity) override { memory_.Upsert(entity); }
  std::optional<memory::EntityRecord> EntityLabelled(const std::string& label) override {
    return memory_.EntityLabelled(label);
  }
  void SetTask(const std::string& task) override { memory_.SetTask(task); }
  void SetPeoplePresent(const std::vector<std::string>& people) override { memory_.SetPeoplePresent(people); }
  void SetStep(int64_t step) override { memory_.SetStep(step); }
  memory::Snapshot Snapshot() override { return memory_.snapshot(); }

 private:
  memory::EpisodicMemory memory_;
};

}  // namespace macsi::experiments
