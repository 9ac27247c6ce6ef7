#include "macsi/memory/episodic_memory.h"

#include <sqlite3.h>

#include <sstream>

#include "macsi/common/error.h"

namespace macsi::memory {

const char* CategoryName(Category c) {
  switch (c) {
    case Category::kObject: return "object";
    case Category::kRobotPart: return "robot";
    case Category::kHumanPart: return "human";
    default: return "unknown";
  }
}

Category CategoryFromName(const std::string& n) {
  if (n == "object") return Category::kObject;
  if (n == "robot") return Category::kRobotPart;
  if (n == "human") return Category::kHumanPart;
  if (n == "unknown") return Category::kUnknown;
  Fail("unknown entity category '", n, "' (object, robot, human, unknown)");
}

namespace {
std::string JoinIds(const std::vector<int64_t>& ids) {
  std::ostringstream os;
  for (size_t i = 0; i < ids.size(); ++i) os << (i ? "," : "") << ids[i];
  return os.str();
}
std::vector<int64_t> SplitIds(const std::string& s) {
  std::vector<int64_t> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(std::stoll(item));
  return out;
}
std::string JoinNames(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}
}  // namespace

// One SQLite database in WAL mode; every write is its own committed transaction.
class SqliteStore {
 public:
  explicit SqliteStore(const std::filesystem::path& path) : path_(path.string()) {
    if (sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      Fail("memory database ", path_, ": cannot open: ", msg);
    }
    sqlite3_busy_timeout(db_, 2000);
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=FULL");
    Exec("CREATE TABLE IF NOT EXISTS macsi_memory_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    Exec("INSERT OR IGNORE INTO macsi_memory_meta VALUES ('format', 'macsi-episodic-memory-1')");
    Exec("CREATE TABLE IF NOT EXISTS entities (id INTEGER PRIMARY KEY, category TEXT NOT NULL, "
         "label TEXT NOT NULL, x REAL, y REAL, z REAL, last_seen REAL, on_table INTEGER, views TEXT)");
    Exec("CREATE TABLE IF NOT EXISTS scene (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    // refuse databases of another format
    sqlite3_stmt* st = Prepare("SELECT value FROM macsi_memory_meta WHERE key='format'");
    std::string format;
    if (sqlite3_step(st) == SQLITE_ROW) format = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    if (format != "macsi-episodic-memory-1") Fail("memory database ", path_, ": unknown format '", format, "'");
  }
  ~SqliteStore() { sqlite3_close(db_); }

  void Upsert(const EntityRecord& e) {
    sqlite3_stmt* st = Prepare("INSERT OR REPLACE INTO entities VALUES (?,?,?,?,?,?,?,?,?)");
    sqlite3_bind_int64(st, 1, e.id);
    sqlite3_bind_text(st, 2, CategoryName(e.category), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 3, e.label.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 4, e.position.x());
    sqlite3_bind_double(st, 5, e.position.y());
    sqlite3_bind_double(st, 6, e.position.z());
    sqlite3_bind_double(st, 7, e.last_seen_s);
    sqlite3_bind_int(st, 8, e.on_table ? 1 : 0);
    const std::string views = JoinIds(e.view_ids);
    sqlite3_bind_text(st, 9, views.c_str(), -1, SQLITE_TRANSIENT);
    Run(st);
  }
  void Remove(int64_t id) {
    sqlite3_stmt* st = Prepare("DELETE FROM entities WHERE id=?");
    sqlite3_bind_int64(st, 1, id);
    Run(st);
  }
  void SetScene(const std::string& key, const std::string& value) {
    sqlite3_stmt* st = Prepare("INSERT OR REPLACE INTO scene VALUES (?,?)");
    sqlite3_bind_text(st, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, value.c_str(), -1, SQLITE_TRANSIENT);
    Run(st);
  }
  void Load(std::map<int64_t, EntityRecord>& entities, std::string& task, std::vector<std::string>& people,
            int64_t& step) {
    sqlite3_stmt* st = Prepare("SELECT id, category, label, x, y, z, last_seen, on_table, views FROM entities");
    while (sqlite3_step(st) == SQLITE_ROW) {
      EntityRecord e;
      e.id = sqlite3_column_int64(st, 0);
      e.category = CategoryFromName(reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
      e.label = reinterpret_cast<const char*>(sqlite3_column_text(st, 2));
      e.position = Vec3(sqlite3_column_double(st, 3), sqlite3_column_double(st, 4), sqlite3_column_double(st, 5));
      e.last_seen_s = sqlite3_column_double(st, 6);
      e.on_table = sqlite3_column_int(st, 7) != 0;
      e.view_ids = SplitIds(reinterpret_cast<const char*>(sqlite3_column_text(st, 8)));
      entities[e.id] = e;
    }
    sqlite3_finalize(st);
    st = Prepare("SELECT key, value FROM scene");
    while (sqlite3_step(st) == SQLITE_ROW) {
      const std::string k = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      const std::string v = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
      if (k == "task") task = v;
      if (k == "step") step = std::stoll(v);
      if (k == "people") {
        people.clear();
        std::stringstream ss(v);
        std::string item;
        while (std::getline(ss, item)) people.push_back(item);
      }
    }
    sqlite3_finalize(st);
  }

 private:
  void Exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      Fail("memory database ", path_, ": ", msg);
    }
  }
  sqlite3_stmt* Prepare(const char* sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) != SQLITE_OK)
      Fail("memory database ", path_, ": ", sqlite3_errmsg(db_));
    return st;
  }
  void Run(sqlite3_stmt* st) {
    const int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) Fail("memory database ", path_, ": write failed: ", sqlite3_errmsg(db_));
  }
  std::string path_;
  sqlite3* db_ = nullptr;
};

EpisodicMemory::EpisodicMemory() = default;
EpisodicMemory::EpisodicMemory(const std::filesystem::path& database)
    : store_(std::make_unique<SqliteStore>(database)) {
  store_->Load(entities_, task_, people_, step_);
}
EpisodicMemory::~EpisodicMemory() = default;
EpisodicMemory::EpisodicMemory(EpisodicMemory&&) noexcept = default;
EpisodicMemory& EpisodicMemory::operator=(EpisodicMemory&&) noexcept = default;

void EpisodicMemory::Upsert(const EntityRecord& e) {
  if (store_) store_->Upsert(e);
  entities_[e.id] = e;
}

void EpisodicMemory::Remove(int64_t id) {
  if (store_) store_->Remove(id);
  entities_.erase(id);
}

std::optional<EntityRecord> EpisodicMemory::Entity(int64_t id) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) return std::nullopt;
  return it->second;
}

std::optional<EntityRecord> EpisodicMemory::EntityLabelled(const std::string& label) const {
  std::optional<EntityRecord> best;
  for (const auto& [id, e] : entities_)
    if (e.label == label && (!best || e.last_seen_s > best->last_seen_s)) best = e;
  return best;
}

void EpisodicMemory::SetTask(const std::string& task) {
  if (store_) store_->SetScene("task", task);
  task_ = task;
}

void EpisodicMemory::SetPeoplePresent(const std::vector<std::string>& people) {
  if (store_) store_->SetScene("people", JoinNames(people));
  people_ = people;
}

void EpisodicMemory::SetStep(int64_t step) {
  if (store_) store_->SetScene("step", std::to_string(step));
  step_ = step;
}

Snapshot EpisodicMemory::snapshot() const {
  Snapshot s;
  for (const auto& [id, e] : entities_) s.entities.push_back(e);
  s.current_task = task_;
  s.people_present = people_;
  s.step = step_;
  return s;
}

}  // namespace macsi::memory
