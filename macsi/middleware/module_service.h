#pragma once
/// Modules served over DDS as request/reply calls, step by step.
///
/// A module process (the sim, perception or curiosity node) runs a ModuleServer on service
/// "macsi/<module>": topics "rq/macsi/<module>Request" and "rr/macsi/<module>Reply" (ROS 2
/// service naming), types macsi_msgs/ModuleRequest and ModuleReply. The conductor of an
/// experiment holds one ModuleClient per module and makes one call at a time, so nothing a
/// module computes depends on message timing.
///
/// Calls are executed exactly once: the server handles requests on its node's thread in
/// arrival order, drops a resend of a request it is still handling and answers a resend of
/// the last one it handled from its cache. A client resends an unanswered request (a reply can
/// be lost only while the endpoints are still discovering each other) and gives up with a
/// precise error when the module's process is gone: its participant left or its lease expired
/// (about 1 s, see participant.h).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "macsi/middleware/messages.h"
#include "macsi/middleware/topic.h"

namespace macsi::middleware {

struct ModuleServiceTopics {
  std::string service;  ///< e.g. "macsi/sim"
  std::string request_topic() const { return "rq/" + service + "Request"; }
  std::string reply_topic() const { return "rr/" + service + "Reply"; }
};

/// The QoS of module calls: reliable, keep last 4, messages up to the shared-memory segment.
TopicQos ModuleServiceQos();

/// Handles one request: fills the reply's results, images and state. A thrown exception
/// becomes a reply with ok = false and the exception's message as error.
using ModuleHandler = std::function<void(const msg::ModuleRequest& request, msg::ModuleReply* reply)>;

class ModuleServer {
 public:
  ModuleServer(Participant& participant, const ModuleServiceTopics& topics, ModuleHandler handler);
  ~ModuleServer();

  /// Handles the requests that have arrived, waiting up to timeout_s for the first; returns the
  /// number handled. Call it from the node's loop (handlers run on the caller's thread).
  int Serve(double timeout_s);
  int64_t handled() const { return handled_; }

 private:
  ModuleHandler handler_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<msg::ModuleRequest> queue_;
  std::map<std::string, uint64_t> last_sequence_;       // per client, the last one handled
  std::map<std::string, msg::ModuleReply> last_reply_;  // per client
  int64_t handled_ = 0;
  std::unique_ptr<Publisher<msg::ModuleReply>> replies_;
  std::unique_ptr<Subscriber<msg::ModuleRequest>> requests_;
};

struct ModuleClientConfig {
  double retry_period_s = 2.0;  ///< resend an unanswered request after this, s
  double timeout_s = 600;       ///< give up on a call after this, s (a module may compute long)
};

class ModuleClient {
 public:
  /// peer: the participant name of the module's process (its node name), watched while waiting.
  /// client_name must be unique among the service's clients.
  ModuleClient(Participant& participant, const ModuleServiceTopics& topics, std::string peer,
               std::string client_name, const ModuleClientConfig& config = {});
  ~ModuleClient();

  /// Waits until the module's process is alive and its endpoints are matched; false on timeout.
  bool WaitForServer(double timeout_s) const;

  /// Sends a request (client and sequence filled in) and returns the reply. Throws
  /// macsi::Error when the module's process died or left, on timeout, or when the module
  /// answered ok = false (the message names the module and the operation).
  msg::ModuleReply Call(msg::ModuleRequest request);

  const std::string& peer() const { return peer_; }

 private:
  Participant& participant_;
  std::string peer_, name_;
  ModuleClientConfig config_;
  uint64_t next_sequence_ = 1;
  std::mutex mutex_;
  std::condition_variable replied_;
  std::map<uint64_t, msg::ModuleReply> replies_by_sequence_;
  uint64_t waiting_for_ = 0;
  std::unique_ptr<Publisher<msg::ModuleRequest>> requests_;
  std::unique_ptr<Subscriber<msg::ModuleReply>> replies_;
};

}  // namespace macsi::middleware
