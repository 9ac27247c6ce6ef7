#pragma once
/// Episodic knowledge: the robot's "ego-sphere" (Ivaldi et al. 2014, §II): the entities in the
/// scene with their latest pose, category, label and the ids of their views (the appearance model
/// owns the views themselves), the current task and the people present.
///
/// EpisodicMemory is the in-process store. With a database path it persists every update to
/// SQLite (WAL mode) before the update call returns, so a restarted process loses nothing that
/// was acknowledged.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"

namespace macsi::memory {

/// What perception categorised an entity as.
enum class Category { kUnknown, kObject, kRobotPart, kHumanPart };
const char* CategoryName(Category c);
Category CategoryFromName(const std::string& name);

struct EntityRecord {
  int64_t id = 0;                     ///< perception's entity id
  Category category = Category::kUnknown;
  std::string label;                  ///< the caregiver's name for it, empty if none
  Vec3 position = Vec3::Zero();       ///< centroid of the visible surface, robot frame, m
  double last_seen_s = 0;             ///< time of the last observation, s
  bool on_table = false;
  std::vector<int64_t> view_ids;      ///< the appearance model's view ids of this entity
  bool operator==(const EntityRecord&) const = default;
};

struct Snapshot {
  std::vector<EntityRecord> entities;  ///< by increasing id
  std::string current_task;
  std::vector<std::string> people_present;
  int64_t step = 0;                    ///< the experiment's decision step
  bool operator==(const Snapshot&) const = default;
};

class SqliteStore;

class EpisodicMemory {
 public:
  /// In-process only.
  EpisodicMemory();
  /// Persisted to the SQLite database at path (created if absent; its content is loaded).
  /// Throws macsi::Error when the file is not a macsi memory database or cannot be opened.
  explicit EpisodicMemory(const std::filesystem::path& database);
  ~EpisodicMemory();
  EpisodicMemory(EpisodicMemory&&) noexcept;
  EpisodicMemory& operator=(EpisodicMemory&&) noexcept;

  /// Inserts or replaces an entity (durable before returning when persisted).
  void Upsert(const EntityRecord& entity);
  void Remove(int64_t id);
  std::optional<EntityRecord> Entity(int64_t id) const;
  /// The entity carrying a label, if any (the most recently seen when several do).
  std::optional<EntityRecord> EntityLabelled(const std::string& label) const;
  void SetTask(const std::string& task);
  void SetPeoplePresent(const std::vector<std::string>& people);
  void SetStep(int64_t step);

  Snapshot snapshot() const;
  bool persisted() const { return store_ != nullptr; }

 private:
  std::map<int64_t, EntityRecord> entities_;
  std::string task_;
  std::vector<std::string> people_;
  int64_t step_ = 0;
  std::unique_ptr<SqliteStore> store_;
};

}  // namespace macsi::memory
