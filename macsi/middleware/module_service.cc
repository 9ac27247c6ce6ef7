#include "macsi/middleware/module_service.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"

namespace macsi::middleware {

TopicQos ModuleServiceQos() {
  TopicQos q;
  q.depth = 4;
  q.max_message_bytes = 64u << 20;
  q.max_blocking_s = 5;
  return q;
}

// ---- server -----------------------------------------------------------------------------------

ModuleServer::ModuleServer(Participant& p, const ModuleServiceTopics& t, ModuleHandler handler)
    : handler_(std::move(handler)) {
  replies_ = std::make_unique<Publisher<msg::ModuleReply>>(p, t.reply_topic(), ModuleServiceQos());
  requests_ = std::make_unique<Subscriber<msg::ModuleRequest>>(
      p, t.request_topic(),
      [this](msg::ModuleRequest&& r, const SampleInfo&) {
        {
          std::lock_guard lock(mutex_);
          // a resend of a request still waiting in the queue is dropped here
          for (const auto& q : queue_)
            if (q.client == r.client && q.sequence_number == r.sequence_number) return;
          queue_.push_back(std::move(r));
        }
        arrived_.notify_all();
      },
      ModuleServiceQos());
}

ModuleServer::~ModuleServer() {
  requests_.reset();  // no callback runs past this point
  replies_.reset();
}

int ModuleServer::Serve(double timeout_s) {
  int n = 0;
  for (;;) {
    msg::ModuleRequest r;
    {
      std::unique_lock lock(mutex_);
      if (queue_.empty() && n == 0)
        arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !queue_.empty(); });
      if (queue_.empty()) return n;
      r = std::move(queue_.front());
      queue_.pop_front();
    }
    ++n;
    auto last = last_sequence_.find(r.client);
    if (last != last_sequence_.end() && r.sequence_number <= last->second) {
      // a resend: answer the last call again from the cache, never run it twice
      if (r.sequence_number == last->second) replies_->Publish(last_reply_[r.client]);
      continue;
    }
    msg::ModuleReply reply;
    reply.client = r.client;
    reply.sequence_number = r.sequence_number;
    try {
      handler_(r, &reply);
      reply.ok = true;
    } catch (const std::exception& e) {
      reply = msg::ModuleReply{};
      reply.client = r.client;
      reply.sequence_number = r.sequence_number;
      reply.ok = false;
      reply.error = e.what();
      spdlog::error("module call {} from {}#{} failed: {}", r.op, r.client, r.sequence_number, e.what());
    }
    ++handled_;
    last_sequence_[r.client] = r.sequence_number;
    if (!replies_->Publish(reply)) spdlog::warn("reply to {}#{} ({}) not sent", r.client, r.sequence_number, r.op);
    last_reply_[r.client] = std::move(reply);
  }
}

// ---- client -----------------------------------------------------------------------------------

ModuleClient::ModuleClient(Participant& p, const ModuleServiceTopics& t, std::string peer, std::string client_name,
                           const ModuleClientConfig& config)
    : participant_(p), peer_(std::move(peer)), name_(std::move(client_name)), config_(config) {
  requests_ = std::make_unique<Publisher<msg::ModuleRequest>>(p, t.request_topic(), ModuleServiceQos());
  replies_ = std::make_unique<Subscriber<msg::ModuleReply>>(
      p, t.reply_topic(),
      [this](msg::ModuleReply&& r, const SampleInfo&) {
        if (r.client != name_) return;  // another client's reply
        {
          std::lock_guard lock(mutex_);
          if (r.sequence_number != waiting_for_) return;  // a late duplicate
          replies_by_sequence_[r.sequence_number] = std::move(r);
        }
        replied_.notify_all();
      },
      ModuleServiceQos());
}

ModuleClient::~ModuleClient() {
  replies_.reset();
  requests_.reset();
}

bool ModuleClient::WaitForServer(double timeout_s) const {
  return participant_.WaitForPeer(peer_, timeout_s) && requests_->WaitForSubscribers(1, timeout_s) &&
         replies_->WaitForPublishers(1, timeout_s);
}

msg::ModuleReply ModuleClient::Call(msg::ModuleRequest r) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  const auto alive = [&] {
    const std::vector<std::string> peers = participant_.AlivePeers();
    return std::find(peers.begin(), peers.end(), peer_) != peers.end();
  };
  r.client = name_;
  {
    std::lock_guard lock(mutex_);
    r.sequence_number = next_sequence_++;
    waiting_for_ = r.sequence_number;
  }
  const Clock::time_point deadline = Clock::now() + seconds(config_.timeout_s);
  Clock::time_point next_send = Clock::now();
  for (;;) {
    if (!alive())
      Fail("module '", peer_, "' is gone (its process died or stopped) during the call '", r.op, "'");
    if (Clock::now() >= deadline)
      Fail("module '", peer_, "' did not answer the call '", r.op, "' within ", config_.timeout_s, " s");
    // a request sent while no server is matched would be lost: wait for one first
    if (Clock::now() >= next_send && requests_->MatchedSubscribers() > 0) {
      requests_->Publish(r);
      next_send = Clock::now() + seconds(config_.retry_period_s);
    }
    std::unique_lock lock(mutex_);
    // wake up often enough to notice a dead module within the lease plus 0.1 s
    const Clock::time_point wake = std::min({deadline, next_send, Clock::now() + seconds(0.1)});
    if (replied_.wait_until(lock, wake, [&] { return replies_by_sequence_.count(r.sequence_number) > 0; })) {
      msg::ModuleReply reply = std::move(replies_by_sequence_[r.sequence_number]);
      replies_by_sequence_.clear();
      waiting_for_ = 0;
      if (!reply.ok) Fail("module '", peer_, "': ", r.op, ": ", reply.error);
      return reply;
    }
  }
}

}  // namespace macsi::middleware
