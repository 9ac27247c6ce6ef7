#include "macsi/middleware/memory_service.h"

#include <chrono>

#include <spdlog/spdlog.h>

namespace macsi::middleware {

namespace {
TopicQos ServiceQos() {
  TopicQos q;
  q.depth = 100;
  q.max_message_bytes = 16u << 20;
  return q;
}
}  // namespace

msg::EntityRecord ToMessage(const memory::EntityRecord& e) {
  msg::EntityRecord m;
  m.id = e.id;
  m.category = static_cast<uint8_t>(e.category);
  m.label = e.label;
  m.position = {e.position.x(), e.position.y(), e.position.z()};
  m.last_seen_s = e.last_seen_s;
  m.on_table = e.on_table;
  m.view_ids = e.view_ids;
  return m;
}

memory::EntityRecord FromMessage(const msg::EntityRecord& m) {
  memory::EntityRecord e;
  e.id = m.id;
  e.category = static_cast<memory::Category>(m.category);
  e.label = m.label;
  e.position = Vec3(m.position.x, m.position.y, m.position.z);
  e.last_seen_s = m.last_seen_s;
  e.on_table = m.on_table;
  e.view_ids = m.view_ids;
  return e;
}

// ---- server -----------------------------------------------------------------------------------

MemoryServer::MemoryServer(Participant& p, memory::EpisodicMemory& memory, const MemoryServiceTopics& t)
    : memory_(memory) {
  replies_ = std::make_unique<Publisher<msg::MemoryReply>>(p, t.reply_topic(), ServiceQos());
  requests_ = std::make_unique<Subscriber<msg::MemoryRequest>>(
      p, t.request_topic(),
      [this](msg::MemoryRequest&& r, const SampleInfo&) {
        const msg::MemoryReply reply = Handle(r);
        if (!replies_->Publish(reply)) spdlog::warn("memory: reply to {}#{} not sent", r.client, r.sequence_number);
      },
      ServiceQos());
}

MemoryServer::~MemoryServer() {
  requests_.reset();  // no handler runs past this point
  replies_.reset();
}

int64_t MemoryServer::handled() const {
  std::lock_guard lock(mutex_);
  return handled_;
}

msg::MemoryReply MemoryServer::Handle(const msg::MemoryRequest& r) {
  std::lock_guard lock(mutex_);
  msg::MemoryReply reply;
  reply.client = r.client;
  reply.sequence_number = r.sequence_number;
  try {
    switch (r.op) {
      case msg::kMemoryUpsert: memory_.Upsert(FromMessage(r.entity)); break;
      case msg::kMemoryRemove: memory_.Remove(r.id); break;
      case msg::kMemorySetTask: memory_.SetTask(r.text); break;
      case msg::kMemorySetPeople: memory_.SetPeoplePresent(r.people); break;
      case msg::kMemorySetStep: memory_.SetStep(r.step); break;
      case msg::kMemoryGetEntity:
      case msg::kMemoryGetLabelled: {
        const auto e = r.op == msg::kMemoryGetEntity ? memory_.Entity(r.id) : memory_.EntityLabelled(r.text);
        reply.found = e.has_value();
        if (e) reply.entity = ToMessage(*e);
        break;
      }
      case msg::kMemorySnapshot: {
        const memory::Snapshot s = memory_.snapshot();
        for (const auto& e : s.entities) reply.entities.push_back(ToMessage(e));
        reply.current_task = s.current_task;
        reply.people_present = s.people_present;
        reply.step = s.step;
        break;
      }
    }
    reply.ok = true;  // updates are durable at this point
  } catch (const std::exception& e) {
    reply.ok = false;
    reply.error = e.what();
    spdlog::error("memory: request {}#{} failed: {}", r.client, r.sequence_number, e.what());
  }
  ++handled_;
  return reply;
}

// ---- client -----------------------------------------------------------------------------------

MemoryClient::MemoryClient(Participant& p, const std::string& name, const MemoryClientConfig& config,
                           const MemoryServiceTopics& t)
    : name_(name), config_(config) {
  requests_ = std::make_unique<Publisher<msg::MemoryRequest>>(p, t.request_topic(), ServiceQos());
  replies_ = std::make_unique<Subscriber<msg::MemoryReply>>(
      p, t.reply_topic(),
      [this](msg::MemoryReply&& r, const SampleInfo&) {
        if (r.client != name_) return;  // another client's reply
        {
          std::lock_guard lock(mutex_);
          replies_by_sequence_[r.sequence_number] = std::move(r);
        }
        replied_.notify_all();
      },
      ServiceQos());
}

MemoryClient::~MemoryClient() {
  replies_.reset();
  requests_.reset();
}

bool MemoryClient::WaitForServer(double timeout_s) const {
  return requests_->WaitForSubscribers(1, timeout_s) && replies_->WaitForPublishers(1, timeout_s);
}

std::optional<msg::MemoryReply> MemoryClient::Call(msg::MemoryRequest r) {
  using Clock = std::chrono::steady_clock;
  r.client = name_;
  {
    std::lock_guard lock(mutex_);
    r.sequence_number = next_sequence_++;
  }
  const auto seconds = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  const Clock::time_point deadline = Clock::now() + seconds(config_.timeout_s);
  while (Clock::now() < deadline) {
    // a request sent while no server is matched would be lost: wait for one first
    if (requests_->MatchedSubscribers() > 0) requests_->Publish(r);
    std::unique_lock lock(mutex_);
    const Clock::time_point retry = std::min(deadline, Clock::now() + seconds(config_.retry_period_s));
    if (replied_.wait_until(lock, retry, [&] { return replies_by_sequence_.count(r.sequence_number) > 0; })) {
      msg::MemoryReply reply = std::move(replies_by_sequence_[r.sequence_number]);
      replies_by_sequence_.erase(r.sequence_number);
      return reply;
    }
  }
  return std::nullopt;
}

bool MemoryClient::Update(msg::MemoryRequest r) {
  const auto reply = Call(std::move(r));
  if (reply && !reply->ok) spdlog::warn("memory client {}: update refused: {}", name_, reply->error);
  return reply && reply->ok;
}

bool MemoryClient::Upsert(const memory::EntityRecord& e) {
  msg::MemoryRequest r;
  r.op = msg::kMemoryUpsert;
  r.entity = ToMessage(e);
  return Update(std::move(r));
}
bool MemoryClient::Remove(int64_t id) {
  msg::MemoryRequest r;
  r.op = msg::kMemoryRemove;
  r.id = id;
  return Update(std::move(r));
}
bool MemoryClient::SetTask(const std::string& task) {
  msg::MemoryRequest r;
  r.op = msg::kMemorySetTask;
  r.text = task;
  return Update(std::move(r));
}
bool MemoryClient::SetPeoplePresent(const std::vector<std::string>& people) {
  msg::MemoryRequest r;
  r.op = msg::kMemorySetPeople;
  r.people = people;
  return Update(std::move(r));
}
bool MemoryClient::SetStep(int64_t step) {
  msg::MemoryRequest r;
  r.op = msg::kMemorySetStep;
  r.step = step;
  return Update(std::move(r));
}

std::optional<std::optional<memory::EntityRecord>> MemoryClient::Entity(int64_t id) {
  msg::MemoryRequest r;
  r.op = msg::kMemoryGetEntity;
  r.id = id;
  const auto reply = Call(std::move(r));
  if (!reply || !reply->ok) return std::nullopt;
  if (!reply->found) return std::optional<memory::EntityRecord>();
  return std::optional<memory::EntityRecord>(FromMessage(reply->entity));
}

std::optional<std::optional<memory::EntityRecord>> MemoryClient::EntityLabelled(const std::string& label) {
  msg::MemoryRequest r;
  r.op = msg::kMemoryGetLabelled;
  r.text = label;
  const auto reply = Call(std::move(r));
  if (!reply || !reply->ok) return std::nullopt;
  if (!reply->found) return std::optional<memory::EntityRecord>();
  return std::optional<memory::EntityRecord>(FromMessage(reply->entity));
}

std::optional<memory::Snapshot> MemoryClient::Snapshot() {
  msg::MemoryRequest r;
  r.op = msg::kMemorySnapshot;
  const auto reply = Call(std::move(r));
  if (!reply || !reply->ok) return std::nullopt;
  memory::Snapshot s;
  for (const auto& e : reply->entities) s.entities.push_back(FromMessage(e));
  s.current_task = reply->current_task;
  s.people_present = reply->people_present;
  s.step = reply->step;
  return s;
}

}  // namespace macsi::middleware
