#include "macsi/middleware/bag.h"

#include <sqlite3.h>

#include <chrono>
#include <mutex>
#include <set>

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::middleware {

namespace {

std::string RosName(const std::string& name) { return name.rfind('/', 0) == 0 ? name : "/" + name; }

void Check(sqlite3* db, int rc, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) Fail("bag: ", what, ": ", sqlite3_errmsg(db));
}

void Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    Fail("bag: ", sql, ": ", msg);
  }
}

const char* Text(sqlite3_stmt* st, int col) {
  const unsigned char* t = sqlite3_column_text(st, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

std::string RosbagQosProfile(const TopicQos& q) {
  // rosbag2's rendering of rmw_qos_profile_t (history 1 keep last / 2 keep all, reliability
  // 1 reliable / 2 best effort, durability 1 transient local / 2 volatile, liveliness 1 automatic)
  YAML::Emitter e;
  e << YAML::BeginSeq << YAML::BeginMap;
  e << YAML::Key << "history" << YAML::Value << (q.depth > 0 ? 1 : 2);
  e << YAML::Key << "depth" << YAML::Value << (q.depth > 0 ? q.depth : 0);
  e << YAML::Key << "reliability" << YAML::Value << (q.reliable ? 1 : 2);
  e << YAML::Key << "durability" << YAML::Value << (q.transient_local ? 1 : 2);
  for (const char* k : {"deadline", "lifespan"}) {
    e << YAML::Key << k << YAML::Value << YAML::BeginMap << YAML::Key << "sec" << YAML::Value << 2147483647
      << YAML::Key << "nsec" << YAML::Value << 4294967295u << YAML::EndMap;
  }
  e << YAML::Key << "liveliness" << YAML::Value << 1;
  e << YAML::Key << "liveliness_lease_duration" << YAML::Value << YAML::BeginMap << YAML::Key << "sec"
    << YAML::Value << 2147483647 << YAML::Key << "nsec" << YAML::Value << 4294967295u << YAML::EndMap;
  e << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value << false;
  e << YAML::EndMap << YAML::EndSeq;
  return e.c_str();
}

// ---- writer -----------------------------------------------------------------------------------

struct BagWriter::Db {
  sqlite3* db = nullptr;
  sqlite3_stmt* insert = nullptr;
  ~Db() {
    sqlite3_finalize(insert);
    sqlite3_close(db);
  }
};

BagWriter::BagWriter(const std::filesystem::path& folder) : folder_(folder), db_(std::make_unique<Db>()) {
  if (std::filesystem::exists(folder_)) Fail("bag: output folder ", folder_.string(), " already exists");
  EnsureDirectory(folder_);
  file_name_ = std::filesystem::absolute(folder_).lexically_normal().filename().string();
  if (file_name_.empty()) file_name_ = "bag";
  file_name_ += "_0.db3";
  const std::string path = (folder_ / file_name_).string();
  if (sqlite3_open(path.c_str(), &db_->db) != SQLITE_OK) Fail("bag: cannot create ", path);
  // as rosbag2's sqlite3 plugin: a single file, rollback journal in memory, batched commits
  Exec(db_->db, "PRAGMA journal_mode=MEMORY");
  Exec(db_->db, "PRAGMA synchronous=NORMAL");
  Exec(db_->db, "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL)");
  Exec(db_->db, "INSERT INTO schema VALUES (3, 'humble')");
  Exec(db_->db,
       "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
       "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)");
  Exec(db_->db,
       "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL,"
       "data BLOB NOT NULL)");
  Exec(db_->db, "CREATE INDEX timestamp_idx ON messages (timestamp ASC)");
  Check(db_->db, sqlite3_prepare_v2(db_->db, "INSERT INTO messages (topic_id,timestamp,data) VALUES (?,?,?)", -1,
                                    &db_->insert, nullptr),
        "prepare");
  Exec(db_->db, "BEGIN");
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (const std::exception& e) {
    spdlog::error("bag {}: {}", folder_.string(), e.what());
  }
}

int64_t BagWriter::AddTopic(const std::string& name, const std::string& ros_type, const std::string& qos) {
  MACSI_CHECK(db_, "bag already closed");
  const std::string n = RosName(name);
  auto it = topics_.find(n);
  if (it != topics_.end()) {
    if (it->second.type != ros_type) Fail("bag: topic ", n, " has type ", it->second.type, ", not ", ros_type);
    return it->second.id;
  }
  BagTopic t;
  t.id = static_cast<int64_t>(topics_.size()) + 1;
  t.name = n;
  t.type = ros_type;
  t.offered_qos_profiles = qos.empty() ? RosbagQosProfile(TopicQos{}) : qos;
  sqlite3_stmt* st = nullptr;
  Check(db_->db, sqlite3_prepare_v2(db_->db, "INSERT INTO topics VALUES (?,?,?,?,?)", -1, &st, nullptr), "prepare");
  sqlite3_bind_int64(st, 1, t.id);
  sqlite3_bind_text(st, 2, t.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 3, t.type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 4, t.serialization_format.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 5, t.offered_qos_profiles.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  Check(db_->db, rc, "add topic " + n);
  topics_[n] = t;
  return t.id;
}

void BagWriter::Write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, size_t size) {
  MACSI_CHECK(db_, "bag already closed");
  BagTopic* topic = nullptr;
  for (auto& [n, t] : topics_)
    if (t.id == topic_id) topic = &t;
  MACSI_CHECK(topic, "bag: unknown topic id ", topic_id);
  sqlite3_stmt* st = db_->insert;
  sqlite3_reset(st);
  sqlite3_bind_int64(st, 1, topic_id);
  sqlite3_bind_int64(st, 2, timestamp_ns);
  sqlite3_bind_blob64(st, 3, data, size, SQLITE_STATIC);
  Check(db_->db, sqlite3_step(st), "write message");
  ++topic->message_count;
  ++message_count_;
  start_ns_ = std::min(start_ns_, timestamp_ns);
  end_ns_ = std::max(end_ns_, timestamp_ns);
  if (++uncommitted_ >= 200) Commit();
}

void BagWriter::Commit() {
  Exec(db_->db, "COMMIT");
  Exec(db_->db, "BEGIN");
  uncommitted_ = 0;
}

void BagWriter::Close() {
  if (!db_) return;
  Exec(db_->db, "COMMIT");
  db_.reset();
  const int64_t start = message_count_ ? start_ns_ : 0;
  const int64_t duration = message_count_ ? end_ns_ - start_ns_ : 0;
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << 5;
  e << YAML::Key << "storage_identifier" << YAML::Value << "sqlite3";
  e << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << duration << YAML::EndMap;
  e << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start << YAML::EndMap;
  e << YAML::Key << "message_count" << YAML::Value << message_count_;
  e << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  std::vector<const BagTopic*> by_id;
  for (const auto& [n, t] : topics_) by_id.push_back(&t);
  std::sort(by_id.begin(), by_id.end(), [](auto* a, auto* b) { return a->id < b->id; });
  for (const BagTopic* t : by_id) {
    e << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << t->name;
    e << YAML::Key << "type" << YAML::Value << t->type;
    e << YAML::Key << "serialization_format" << YAML::Value << t->serialization_format;
    e << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted << t->offered_qos_profiles;
    e << YAML::EndMap << YAML::Key << "message_count" << YAML::Value << t->message_count << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << "";
  e << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << "";
  e << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq << file_name_ << YAML::EndSeq;
  e << YAML::Key << "files" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
  e << YAML::Key << "path" << YAML::Value << file_name_;
  e << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start << YAML::EndMap;
  e << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << duration << YAML::EndMap;
  e << YAML::Key << "message_count" << YAML::Value << message_count_;
  e << YAML::EndMap << YAML::EndSeq;
  e << YAML::EndMap << YAML::EndMap;
  WriteFileAtomic(folder_ / "metadata.yaml", std::string(e.c_str()) + "\n");
}

// ---- reader -----------------------------------------------------------------------------------

struct BagReader::Db {
  sqlite3* db = nullptr;
  sqlite3_stmt* messages = nullptr;
  std::map<int64_t, const BagTopic*> by_file_id;
  ~Db() {
    sqlite3_finalize(messages);
    sqlite3_close(db);
  }
};

BagReader::BagReader(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    const fs::path meta = path / "metadata.yaml";
    if (fs::exists(meta)) {
      const YAML::Node root = LoadYamlFile(meta);
      const YAML::Node info = root["rosbag2_bagfile_information"];
      if (!info) Fail("bag: ", meta.string(), ": no rosbag2_bagfile_information");
      const std::string storage = info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
      if (storage != "sqlite3") Fail("bag: ", meta.string(), ": storage '", storage, "' (only sqlite3 bags are read)");
      for (const auto& f : info["relative_file_paths"]) files_.push_back(path / f.as<std::string>());
    } else {
      for (const auto& e : fs::directory_iterator(path))
        if (e.path().extension() == ".db3") files_.push_back(e.path());
      std::sort(files_.begin(), files_.end());
    }
  } else if (fs::exists(path)) {
    files_.push_back(path);
  }
  if (files_.empty()) Fail("bag: ", path.string(), " is neither a bag folder nor a .db3 file");
  // topics: the union over the files, by name
  std::map<std::string, BagTopic> by_name;
  for (const auto& f : files_) {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(f.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db);
      Fail("bag: cannot open ", f.string());
    }
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT t.id,t.name,t.type,t.serialization_format,t.offered_qos_profiles,"
                               "(SELECT count(*) FROM messages m WHERE m.topic_id=t.id) FROM topics t",
                           -1, &st, nullptr) != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db);
      sqlite3_close(db);
      Fail("bag: ", f.string(), " is not a rosbag2 sqlite3 file: ", msg);
    }
    while (sqlite3_step(st) == SQLITE_ROW) {
      BagTopic& t = by_name[Text(st, 1)];
      t.name = Text(st, 1);
      t.type = Text(st, 2);
      t.serialization_format = Text(st, 3);
      t.offered_qos_profiles = Text(st, 4);
      t.message_count += sqlite3_column_int64(st, 5);
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
  }
  int64_t id = 1;
  for (auto& [n, t] : by_name) {
    t.id = id++;
    topics_.push_back(t);
  }
  Rewind();
}

BagReader::~BagReader() = default;

const BagTopic* BagReader::FindTopic(const std::string& name) const {
  const std::string n = RosName(name);
  for (const auto& t : topics_)
    if (t.name == n) return &t;
  return nullptr;
}

void BagReader::Rewind(const std::vector<std::string>& only) {
  only_.clear();
  for (const auto& n : only) only_.push_back(RosName(n));
  Open(0);
}

void BagReader::Open(size_t index) {
  db_.reset();
  file_index_ = index;
  if (index >= files_.size()) return;
  db_ = std::make_unique<Db>();
  const std::string f = files_[index].string();
  if (sqlite3_open_v2(f.c_str(), &db_->db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) Fail("bag: cannot open ", f);
  sqlite3_stmt* st = nullptr;
  Check(db_->db, sqlite3_prepare_v2(db_->db, "SELECT id,name FROM topics", -1, &st, nullptr), "topics of " + f);
  while (sqlite3_step(st) == SQLITE_ROW) {
    const BagTopic* t = FindTopic(Text(st, 1));
    const bool wanted = only_.empty() || std::find(only_.begin(), only_.end(), t->name) != only_.end();
    if (wanted) db_->by_file_id[sqlite3_column_int64(st, 0)] = t;
  }
  sqlite3_finalize(st);
  Check(db_->db, sqlite3_prepare_v2(db_->db, "SELECT topic_id,timestamp,data FROM messages ORDER BY timestamp,id", -1,
                                    &db_->messages, nullptr),
        "messages of " + f);
}

bool BagReader::Next(BagMessage* out) {
  while (db_) {
    const int rc = sqlite3_step(db_->messages);
    if (rc == SQLITE_ROW) {
      auto it = db_->by_file_id.find(sqlite3_column_int64(db_->messages, 0));
      if (it == db_->by_file_id.end()) continue;
      out->topic = it->second;
      out->timestamp_ns = sqlite3_column_int64(db_->messages, 1);
      const auto* p = static_cast<const uint8_t*>(sqlite3_column_blob(db_->messages, 2));
      out->data.assign(p, p + sqlite3_column_bytes(db_->messages, 2));
      return true;
    }
    Check(db_->db, rc, "read messages");
    Open(file_index_ + 1);
  }
  return false;
}

// ---- RGB-D from a bag -------------------------------------------------------------------------

struct BagRgbdSource::Partial {
  std::optional<msg::Image> color, depth;
  std::optional<msg::CameraInfo> info;
  std::optional<msg::FrameInfo> frame_info;
};

BagRgbdSource::BagRgbdSource(const std::filesystem::path& bag, const RgbdTopics& topics)
    : path_(bag), topics_(topics), reader_(bag) {
  auto need = [&](const std::string& name, std::string_view type, bool required) {
    const BagTopic* t = reader_.FindTopic(name);
    if (!t) {
      if (required) Fail("bag ", bag.string(), ": no topic ", RosName(name));
      return false;
    }
    if (t->type != type) Fail("bag ", bag.string(), ": topic ", t->name, " has type ", t->type, ", expected ", type);
    return true;
  };
  need(topics_.color, msg::Image::kRosType, true);
  need(topics_.camera_info, msg::CameraInfo::kRosType, true);
  has_depth_ = need(topics_.depth, msg::Image::kRosType, false);
  has_frame_info_ = need(topics_.frame_info, msg::FrameInfo::kRosType, false);
  std::vector<std::string> only = {topics_.color, topics_.camera_info};
  if (has_depth_) only.push_back(topics_.depth);
  if (has_frame_info_) only.push_back(topics_.frame_info);
  reader_.Rewind(only);
}

BagRgbdSource::~BagRgbdSource() = default;

std::string BagRgbdSource::Describe() const { return "bag:" + path_.string(); }

std::optional<RgbdFrame> BagRgbdSource::Assemble(Partial& p) {
  RgbdFrame f;
  f.bgr = FromImage(*p.color);
  if (f.bgr.type() != CV_8UC3) Fail("bag ", path_.string(), ": colour images must be bgr8 or rgb8");
  if (p.depth) f.depth = FromImage(*p.depth);
  f.camera.intrinsics = FromCameraInfo(*p.info);
  f.time_s = msg::Seconds(p.color->header.stamp);
  if (p.frame_info) {
    f.index = p.frame_info->index;
    f.camera.T_robot_camera = FromPose(p.frame_info->camera_pose);
  } else {
    f.index = next_index_;
  }
  ++next_index_;
  return f;
}

std::optional<RgbdFrame> BagRgbdSource::Next() {
  BagMessage m;
  while (reader_.Next(&m)) {
    std::string error;
    const std::string& n = m.topic->name;
    auto slot = [&](const msg::Header& h) -> Partial& {
      auto& p = partial_[{h.stamp.sec, h.stamp.nanosec}];
      if (!p) p = std::make_unique<Partial>();
      return *p;
    };
    std::pair<int32_t, uint32_t> key;
    bool ok = true;
    if (n == RosName(topics_.color) || n == RosName(topics_.depth)) {
      msg::Image im;
      ok = DecodeCdr(m.data, &im, &error);
      if (ok) {
        key = {im.header.stamp.sec, im.header.stamp.nanosec};
        (n == RosName(topics_.color) ? slot(im.header).color : slot(im.header).depth) = std::move(im);
      }
    } else if (n == RosName(topics_.camera_info)) {
      msg::CameraInfo ci;
      ok = DecodeCdr(m.data, &ci, &error);
      if (ok) key = {ci.header.stamp.sec, ci.header.stamp.nanosec}, slot(ci.header).info = std::move(ci);
    } else {
      msg::FrameInfo fi;
      ok = DecodeCdr(m.data, &fi, &error);
      if (ok) key = {fi.header.stamp.sec, fi.header.stamp.nanosec}, slot(fi.header).frame_info = std::move(fi);
    }
    if (!ok) {
      spdlog::warn("bag {}: skipped a malformed message on {}: {}", path_.string(), n, error);
      continue;
    }
    auto it = partial_.find(key);
    Partial& p = *it->second;
    const bool complete = p.color && p.info && (!has_depth_ || p.depth) && (!has_frame_info_ || p.frame_info);
    if (!complete) continue;
    // sets older than a complete one will not complete any more
    for (auto o = partial_.begin(); o != it;) {
      o = partial_.erase(o);
      ++skipped_;
    }
    std::optional<RgbdFrame> f = Assemble(p);
    partial_.erase(it);
    return f;
  }
  skipped_ += static_cast<int64_t>(partial_.size());
  partial_.clear();
  return std::nullopt;
}

// ---- recorder ---------------------------------------------------------------------------------

struct BagRecorder::State {
  Participant* participant = nullptr;
  BagWriter* writer = nullptr;
  TopicQos qos;
  std::vector<std::string> pending;  // ROS names
  std::mutex mutex;
  int64_t recorded = 0;
  std::vector<std::unique_ptr<RawSubscriber>> subscribers;
};

BagRecorder::BagRecorder(Participant& p, BagWriter& w, std::vector<std::string> topics, const TopicQos& qos)
    : state_(std::make_unique<State>()) {
  state_->participant = &p;
  state_->writer = &w;
  state_->qos = qos;
  for (auto& t : topics) state_->pending.push_back(RosName(t));
  Poll();
}

BagRecorder::~BagRecorder() { state_->subscribers.clear(); }

int BagRecorder::Poll() {
  State* s = state_.get();
  const auto discovered = s->participant->DiscoveredTopics();
  for (auto it = s->pending.begin(); it != s->pending.end();) {
    const std::string dds = DdsTopicName(*it);
    std::string type;
    for (const auto& [topic, t] : discovered)
      if (topic == dds) type = t;
    if (type.empty()) {
      ++it;
      continue;
    }
    int64_t id = 0;
    {
      std::lock_guard lock(s->mutex);
      id = s->writer->AddTopic(*it, RosTypeName(type), RosbagQosProfile(s->qos));
    }
    spdlog::info("record: {} ({})", *it, RosTypeName(type));
    s->subscribers.push_back(std::make_unique<RawSubscriber>(
        *s->participant, dds, type,
        [s, id](std::vector<uint8_t>&& cdr, const SampleInfo&) {
          const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
          std::lock_guard lock(s->mutex);
          s->writer->Write(id, now, cdr);
          ++s->recorded;
        },
        s->qos));
    it = s->pending.erase(it);
  }
  return static_cast<int>(s->pending.size());
}

int64_t BagRecorder::recorded() const {
  std::lock_guard lock(state_->mutex);
  return state_->recorded;
}

}  // namespace macsi::middleware
