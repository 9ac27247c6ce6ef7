#pragma once
/// A DDS domain participant with macsi's transport defaults, and the peer-liveliness watch.
///
/// One Participant per process (per node): it owns the Fast DDS DomainParticipant, its
/// publisher and subscriber, the registered types and topics. Fast DDS headers stay inside
/// the .cc files: modules and apps see only this interface.
///
/// Security default: loopback only. Discovery is unicast to 127.0.0.1 (no multicast socket is
/// opened), UDP binds 127.0.0.1, same-host data goes through shared memory. Multi-host is the
/// explicit choice `transport.loopback_only: false` with the interfaces to use and the peers'
/// addresses (see README.md, "Multi-host").

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "macsi/common/yaml_reader.h"

namespace macsi::middleware {

struct TransportConfig {
  /// Loopback only (the default): refuse every other interface.
  bool loopback_only = true;
  /// Multi-host (loopback_only false): IPv4 addresses of this host's interfaces to use (only
  /// these: add 127.0.0.1 to keep loopback too).
  std::vector<std::string> interfaces;
  /// Multi-host: IPv4 addresses of the other hosts (unicast discovery, no multicast).
  std::vector<std::string> peers;
  /// Same-host data through shared memory (Fast DDS SHM transport).
  bool shared_memory = true;
  /// Shared-memory segment per participant, bytes: holds several 640x480 RGB-D frames
  /// (2.15 MB each) in flight; see README.md for the measurements behind the default.
  uint32_t shm_segment_bytes = 64u << 20;
  /// UDP socket buffers, bytes (the kernel caps them at net.core.rmem_max / wmem_max): a
  /// 2 MB frame arrives as ~35 fragments in one burst.
  uint32_t udp_socket_buffer_bytes = 4u << 20;
  /// Participant lease: a peer that stops announcing itself is declared dead after this, s.
  double lease_duration_s = 1.0;
  /// Period of the participant announcements, s (a fraction of the lease).
  double announcement_period_s = 0.2;
  /// Participants per host that unicast discovery can find (ports probed per peer address).
  int max_participants_per_host = 32;
};

struct ParticipantConfig {
  /// DDS domain (0..232). The env variable MACSI_DOMAIN_ID overrides it when set.
  int domain_id = 0;
  TransportConfig transport;
};

/// Reads the `middleware:` section (domain_id, transport: {...}); unknown keys are errors.
void ReadParticipantConfig(YamlReader& r, ParticipantConfig* config);
/// config.domain_id, or MACSI_DOMAIN_ID when that is set (validated: 0..232).
int ResolveDomainId(const ParticipantConfig& config);

/// A peer participant appeared, left cleanly, or died (its lease expired).
struct PeerEvent {
  enum class Kind { kJoined, kLeft, kDied };
  Kind kind = Kind::kJoined;
  std::string name;  ///< the peer's participant (node) name
  std::string guid;  ///< its GUID prefix, to tell two peers of the same name apart
};
const char* PeerEventName(PeerEvent::Kind k);

/// Quality of service of one endpoint. The defaults match ROS 2's default profile (reliable,
/// keep last 10, volatile), so ROS 2 nodes can talk to ours.
struct TopicQos {
  bool reliable = true;
  /// Keep the last `depth` samples; 0 keeps all, up to 64 unacknowledged samples (Fast DDS 2.9
  /// then fails the write instead of blocking: Publish() returns false).
  int depth = 10;
  bool transient_local = false;
  /// Incoming messages larger than this are rejected with a log line, bytes.
  size_t max_message_bytes = 64u << 20;
  /// How long a reliable write may block when the history is full, s.
  double max_blocking_s = 1.0;

  /// ROS 2's sensor-data profile: best effort, keep last 5.
  static TopicQos SensorData() { return {.reliable = false, .depth = 5}; }
  /// Reliable, keep all: nothing is overwritten; Publish() fails when 64 samples are unacknowledged.
  static TopicQos KeepAll() { return {.depth = 0}; }
};

namespace internal {
class ParticipantImpl;
class ParticipantListener;
class WriterImpl;
class ReaderImpl;

/// A message being written: its size and how to write it (type-erased CDR codec).
struct OutgoingSample {
  size_t size = 0;
  std::function<void(uint8_t* buffer, size_t size)> write;
};
/// Where an incoming payload goes: bytes in, decoded (or rejected) out.
class IncomingSample {
 public:
  virtual ~IncomingSample() = default;
  /// Decodes the CDR payload (encapsulation header included); false + *error on failure.
  virtual bool Decode(const uint8_t* data, size_t size, std::string* error) = 0;
};
}  // namespace internal

/// Metadata of a received sample.
struct SampleInfo {
  std::string topic;       ///< DDS topic name ("rt/...")
  int64_t source_time_ns = 0;  ///< writer's timestamp, ns since the epoch
  size_t bytes = 0;        ///< serialised size
};

class Participant {
 public:
  using PeerCallback = std::function<void(const PeerEvent&)>;

  /// Joins the domain under `name` (the node name other processes will report).
  /// on_peer, if given, is called from a middleware thread for every peer event.
  Participant(const std::string& name, const ParticipantConfig& config, PeerCallback on_peer = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const std::string& name() const { return name_; }
  int domain_id() const { return domain_id_; }

  /// Names of the peers currently alive (several entries if several share a name).
  std::vector<std::string> AlivePeers() const;
  /// Waits until a peer of that name is alive; false on timeout.
  bool WaitForPeer(const std::string& name, double timeout_s) const;

  /// (DDS topic name, DDS type name) of every remote writer discovered so far.
  std::vector<std::pair<std::string, std::string>> DiscoveredTopics() const;

  internal::ParticipantImpl& impl() { return *impl_; }

 private:
  friend class internal::ParticipantListener;
  void OnPeer(const PeerEvent& e);
  void OnTopic(const std::string& topic, const std::string& type);

  std::string name_;
  int domain_id_ = 0;
  PeerCallback on_peer_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::multimap<std::string, std::string> alive_;  // name -> guid
  std::set<std::pair<std::string, std::string>> topics_;
  std::unique_ptr<internal::ParticipantImpl> impl_;
};

/// "camera/color/image_raw" or "/camera/color/image_raw" -> "rt/camera/color/image_raw";
/// names already prefixed (rt/, rq/, rr/: ROS 2 topics, service requests and replies) are kept.
std::string DdsTopicName(const std::string& ros_topic);
/// "rt/camera/color/image_raw" -> "/camera/color/image_raw"; other prefixes (rq/, rr/) kept.
std::string RosTopicName(const std::string& dds_topic);

/// Removes the shared-memory files (/dev/shm/fastrtps_*) whose owner process is gone,
/// as `fastdds shm clean` does (a live owner holds a lock on each). With domain_id >= 0 only
/// that domain's ports are touched (a live peer of another domain may still hold a dead port,
/// and freeing its number lets a new participant reuse it; see participant.cc). Returns the
/// number of files removed.
int CleanZombieSharedMemory(const std::string& dir = "/dev/shm", int domain_id = -1);

}  // namespace macsi::middleware
