#pragma once
/// rosbag2-compatible recordings: a folder with metadata.yaml and one SQLite file
/// `<folder name>_0.db3` in the rosbag2 (Humble, schema version 3) layout:
///   schema(schema_version, ros_distro)
///   topics(id, name, type, serialization_format, offered_qos_profiles)
///   messages(id, topic_id, timestamp, data)   -- timestamp: ns since the epoch; data: CDR
/// Topic names are ROS names ("/camera/color/image_raw"), types ROS types
/// ("sensor_msgs/msg/Image"), serialization_format "cdr", data the CDR payload with its
/// 4-byte encapsulation header: what `ros2 bag record` writes and `ros2 bag play` reads.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "macsi/common/rgbd_source.h"
#include "macsi/middleware/participant.h"
#include "macsi/middleware/sensor_topics.h"

namespace macsi::middleware {

struct BagTopic {
  int64_t id = 0;
  std::string name;   ///< ROS name, leading '/'
  std::string type;   ///< ROS type, "pkg/msg/Name"
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;  ///< rosbag2's YAML list of QoS profiles
  int64_t message_count = 0;
};

struct BagMessage {
  const BagTopic* topic = nullptr;
  int64_t timestamp_ns = 0;
  std::vector<uint8_t> data;
};

/// rosbag2's YAML for one offered QoS profile.
std::string RosbagQosProfile(const TopicQos& qos);

class BagWriter {
 public:
  /// Creates the bag folder (it must not exist yet, as with ros2 bag record).
  explicit BagWriter(const std::filesystem::path& folder);
  /// Close()s if still open.
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Declares a topic (ROS name and type); returns its id. Declaring it again returns the id.
  int64_t AddTopic(const std::string& name, const std::string& ros_type, const std::string& qos_profiles = "");
  /// Appends one CDR message (header included) of a declared topic.
  void Write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, size_t size);
  void Write(int64_t topic_id, int64_t timestamp_ns, const std::vector<uint8_t>& data) {
    Write(topic_id, timestamp_ns, data.data(), data.size());
  }
  /// Encodes and appends a message of type Msg on topic name (declared on first use).
  template <typename Msg>
  void WriteMessage(const std::string& name, int64_t timestamp_ns, const Msg& m) {
    Write(AddTopic(name, std::string(Msg::kRosType)), timestamp_ns, EncodeCdr(m));
  }
  /// Commits the messages and writes metadata.yaml; the bag is complete after it.
  void Close();

  const std::filesystem::path& folder() const { return folder_; }
  int64_t message_count() const { return message_count_; }

 private:
  struct Db;
  void Commit();
  std::filesystem::path folder_;
  std::string file_name_;
  std::unique_ptr<Db> db_;
  std::map<std::string, BagTopic> topics_;
  int64_t message_count_ = 0;
  int64_t start_ns_ = INT64_MAX, end_ns_ = INT64_MIN;
  int64_t uncommitted_ = 0;
};

class BagReader {
 public:
  /// path: the bag folder (metadata.yaml names the files) or one .db3 file.
  explicit BagReader(const std::filesystem::path& path);
  ~BagReader();

  const std::vector<BagTopic>& topics() const { return topics_; }
  const BagTopic* FindTopic(const std::string& name) const;
  /// The next message in timestamp order (restricted to `only` topic names if set).
  bool Next(BagMessage* out);
  /// Starts again from the first message, reading only those topics (all when empty).
  void Rewind(const std::vector<std::string>& only = {});

 private:
  struct Db;
  std::vector<std::filesystem::path> files_;
  size_t file_index_ = 0;
  std::vector<BagTopic> topics_;
  std::vector<std::string> only_;
  std::unique_ptr<Db> db_;
  void Open(size_t file_index);
};

/// Frames replayed from a bag: `macsi perceive --source bag:FOLDER`. Reads the color, depth,
/// camera_info and (when recorded) frame_info topics, reassembles frames by stamp and yields
/// them in time order. Frames whose color image or camera info is missing are skipped;
/// depth is empty when the bag has no depth topic.
class BagRgbdSource : public RgbdSource {
 public:
  explicit BagRgbdSource(const std::filesystem::path& bag, const RgbdTopics& topics = {});
  ~BagRgbdSource() override;
  std::optional<RgbdFrame> Next() override;
  std::string Describe() const override;
  int64_t skipped() const { return skipped_; }

 private:
  struct Partial;
  std::optional<RgbdFrame> Assemble(Partial& p);
  std::filesystem::path path_;
  RgbdTopics topics_;
  BagReader reader_;
  bool has_depth_ = false, has_frame_info_ = false;
  std::map<std::pair<int32_t, uint32_t>, std::unique_ptr<Partial>> partial_;
  int64_t next_index_ = 0;
  int64_t skipped_ = 0;
};

/// Records DDS topics into a bag: for each ROS topic name it waits for a writer to be
/// discovered, learns its type, and stores every sample as received (ns timestamps of
/// arrival, system clock).
class BagRecorder {
 public:
  BagRecorder(Participant& participant, BagWriter& writer, std::vector<std::string> topics,
              const TopicQos& qos = {});
  ~BagRecorder();
  /// Subscribes to the topics whose type is known by now; returns how many are still pending.
  int Poll();
  int64_t recorded() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace macsi::middleware
