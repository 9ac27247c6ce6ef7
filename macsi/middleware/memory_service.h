#pragma once
/// The episodic memory module served over the middleware, and its client.
///
/// Requests and replies follow the ROS 2 service topic naming: "rq/<service>Request" and
/// "rr/<service>Reply" (service "macsi/memory"), types macsi_msgs/MemoryRequest and
/// MemoryReply. An update is acknowledged (reply ok) only after EpisodicMemory made it
/// durable (SQLite WAL, synchronous=FULL), so a restarted server loses nothing acknowledged.
/// Clients retry until a reply arrives: every operation is idempotent, so a retry of an
/// update the server applied before dying is harmless.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "macsi/memory/episodic_memory.h"
#include "macsi/middleware/messages.h"
#include "macsi/middleware/topic.h"

namespace macsi::middleware {

struct MemoryServiceTopics {
  std::string service = "macsi/memory";
  std::string request_topic() const { return "rq/" + service + "Request"; }
  std::string reply_topic() const { return "rr/" + service + "Reply"; }
};

msg::EntityRecord ToMessage(const memory::EntityRecord& e);
memory::EntityRecord FromMessage(const msg::EntityRecord& m);

/// Serves one EpisodicMemory. Requests are handled on a middleware thread, one at a time.
class MemoryServer {
 public:
  MemoryServer(Participant& participant, memory::EpisodicMemory& memory, const MemoryServiceTopics& topics = {});
  ~MemoryServer();
  int64_t handled() const;

 private:
  msg::MemoryReply Handle(const msg::MemoryRequest& request);
  memory::EpisodicMemory& memory_;
  mutable std::mutex mutex_;
  int64_t handled_ = 0;
  std::unique_ptr<Publisher<msg::MemoryReply>> replies_;
  std::unique_ptr<Subscriber<msg::MemoryRequest>> requests_;
};

struct MemoryClientConfig {
  double retry_period_s = 0.5;  ///< resend an unanswered request after this, s
  double timeout_s = 10;        ///< give up after this, s
};

class MemoryClient {
 public:
  /// client_name must be unique among the clients of the service (e.g. node name + pid).
  MemoryClient(Participant& participant, const std::string& client_name, const MemoryClientConfig& config = {},
               const MemoryServiceTopics& topics = {});
  ~MemoryClient();

  /// Sends a request (its client and sequence are filled in) and waits for the reply;
  /// nullopt when none came within the timeout.
  std::optional<msg::MemoryReply> Call(msg::MemoryRequest request);

  /// Updates: true once acknowledged (durable on the server).
  bool Upsert(const memory::EntityRecord& entity);
  bool Remove(int64_t id);
  bool SetTask(const std::string& task);
  bool SetPeoplePresent(const std::vector<std::string>& people);
  bool SetStep(int64_t step);
  /// Queries: nullopt on timeout; Entity() gives an empty optional inside when absent.
  std::optional<std::optional<memory::EntityRecord>> Entity(int64_t id);
  std::optional<std::optional<memory::EntityRecord>> EntityLabelled(const std::string& label);
  std::optional<memory::Snapshot> Snapshot();

  /// Waits until the server's endpoints are matched.
  bool WaitForServer(double timeout_s) const;

 private:
  bool Update(msg::MemoryRequest r);
  std::string name_;
  MemoryClientConfig config_;
  uint64_t next_sequence_ = 1;
  std::mutex mutex_;
  std::condition_variable replied_;
  std::map<uint64_t, msg::MemoryReply> replies_by_sequence_;
  std::unique_ptr<Publisher<msg::MemoryRequest>> requests_;
  std::unique_ptr<Subscriber<msg::MemoryReply>> replies_;
};

}  // namespace macsi::middleware
