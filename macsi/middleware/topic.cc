#include "macsi/middleware/topic.h"

#include <chrono>
#include <condition_variable>
#include <mutex>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/middleware/participant_impl.h"

namespace macsi::middleware {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace internal {

namespace {

eprosima::fastrtps::Duration_t Duration(double s) {
  const auto sec = static_cast<int32_t>(s);
  return eprosima::fastrtps::Duration_t(sec, static_cast<uint32_t>((s - sec) * 1e9));
}

// the endpoint QoS both sides share
template <typename Q>
void Apply(const TopicQos& t, Q* q) {
  q->reliability().kind = t.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q->durability().kind = t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (t.depth > 0) {
    q->history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q->history().depth = t.depth;
  } else {
    q->history().kind = dds::KEEP_ALL_HISTORY_QOS;
    q->resource_limits().max_samples = 64;  // Fast DDS 2.9 fails writes beyond, it does not block
    q->resource_limits().max_instances = 1;
    q->resource_limits().max_samples_per_instance = 64;
  }
  q->endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q->data_sharing().off();  // our types are unbounded (ROS 2 Image is)
}

// A condition the DDS listener threads signal when the match count changes.
class MatchCount {
 public:
  void Set(int n) {
    {
      std::lock_guard lock(mutex_);
      n_ = n;
    }
    cv_.notify_all();
  }
  int Get() const {
    std::lock_guard lock(mutex_);
    return n_;
  }
  bool WaitFor(int n, double timeout_s) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return n_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  int n_ = 0;
};

}  // namespace

class WriterImpl : public dds::DataWriterListener {
 public:
  WriterImpl(Participant& p, const std::string& topic, const std::string& type, const TopicQos& qos)
      : participant_(p.impl()), topic_name_(topic) {
    topic_ = participant_.AcquireTopic(topic, type);
    dds::DataWriterQos q = participant_.publisher()->get_default_datawriter_qos();
    Apply(qos, &q);
    q.reliability().max_blocking_time = Duration(qos.max_blocking_s);
    // a late-joining or restarted reader is noticed quickly
    q.reliable_writer_qos().times.heartbeatPeriod = Duration(0.1);
    writer_ = participant_.publisher()->create_datawriter(topic_, q, this, dds::StatusMask::publication_matched());
    if (!writer_) Fail("middleware: cannot create a writer on ", topic);
  }
  ~WriterImpl() override {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
    participant_.ReleaseTopic(topic_);
  }
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched_.Set(s.current_count);
  }
  bool Write(const OutgoingSample& s) {
    if (writer_->write(const_cast<OutgoingSample*>(&s))) return true;
    if (failures_++ % 100 == 0)
      spdlog::warn("middleware: a {}-byte write on {} failed ({} so far)", s.size, topic_name_, failures_);
    return false;
  }
  bool WaitAcks(double timeout_s) {
    return writer_->wait_for_acknowledgments(Duration(timeout_s)) == ReturnCode_t::RETCODE_OK;
  }
  MatchCount matched_;

 private:
  ParticipantImpl& participant_;
  std::string topic_name_;
  dds::Topic* topic_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  int64_t failures_ = 0;
};

class ReaderImpl : public dds::DataReaderListener {
 public:
  ReaderImpl(Participant& p, const std::string& topic, const std::string& type, const TopicQos& qos,
             std::unique_ptr<IncomingSample> slot, ReaderHandle::Deliver deliver)
      : participant_(p.impl()), topic_name_(topic), slot_(std::move(slot)), deliver_(std::move(deliver)) {
    target_.sample = slot_.get();
    target_.max_bytes = qos.max_message_bytes;
    topic_ = participant_.AcquireTopic(topic, type);
    dds::DataReaderQos q = participant_.subscriber()->get_default_datareader_qos();
    Apply(qos, &q);
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::subscription_matched();
    reader_ = participant_.subscriber()->create_datareader(topic_, q, this, mask);
    if (!reader_) Fail("middleware: cannot create a reader on ", topic);
  }
  ~ReaderImpl() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
    participant_.ReleaseTopic(topic_);
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched_.Set(s.current_count);
  }
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&target_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!target_.ok) {
        ++rejected_;
        spdlog::warn("middleware: {} rejected a {}-byte message: {}", topic_name_, target_.bytes, target_.error);
        continue;
      }
      ++received_;
      SampleInfo meta;
      meta.topic = topic_name_;
      meta.source_time_ns = static_cast<int64_t>(info.source_timestamp.seconds()) * 1000000000 +
                            info.source_timestamp.nanosec();
      meta.bytes = target_.bytes;
      try {
        deliver_(*slot_, meta);
      } catch (const std::exception& e) {  // a consumer's bug must not kill the middleware thread
        spdlog::error("middleware: {} handler failed: {}", topic_name_, e.what());
      }
    }
  }
  MatchCount matched_;
  std::atomic<int64_t> received_{0}, rejected_{0};

 private:
  ParticipantImpl& participant_;
  std::string topic_name_;
  std::unique_ptr<IncomingSample> slot_;
  ReaderHandle::Deliver deliver_;
  ReadTarget target_;
  dds::Topic* topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

WriterHandle::WriterHandle(Participant& p, const std::string& topic, const std::string& type, const TopicQos& qos)
    : impl_(std::make_unique<WriterImpl>(p, topic, type, qos)) {}
WriterHandle::~WriterHandle() = default;
bool WriterHandle::Write(const OutgoingSample& s) { return impl_->Write(s); }
int WriterHandle::Matched() const { return impl_->matched_.Get(); }
bool WriterHandle::WaitForMatched(int n, double t) const { return impl_->matched_.WaitFor(n, t); }
bool WriterHandle::WaitForAcknowledgments(double t) { return impl_->WaitAcks(t); }

ReaderHandle::ReaderHandle(Participant& p, const std::string& topic, const std::string& type, const TopicQos& qos,
                           std::unique_ptr<IncomingSample> slot, Deliver deliver)
    : impl_(std::make_unique<ReaderImpl>(p, topic, type, qos, std::move(slot), std::move(deliver))) {}
ReaderHandle::~ReaderHandle() = default;
int ReaderHandle::Matched() const { return impl_->matched_.Get(); }
bool ReaderHandle::WaitForMatched(int n, double t) const { return impl_->matched_.WaitFor(n, t); }
int64_t ReaderHandle::received() const { return impl_->received_; }
int64_t ReaderHandle::rejected() const { return impl_->rejected_; }

}  // namespace internal

RawPublisher::RawPublisher(Participant& p, const std::string& dds_topic, const std::string& dds_type,
                           const TopicQos& qos)
    : writer_(p, dds_topic, dds_type, qos) {}

bool RawPublisher::Publish(const std::vector<uint8_t>& cdr) {
  internal::OutgoingSample s;
  s.size = cdr.size();
  s.write = [&cdr](uint8_t* b, size_t n) { std::memcpy(b, cdr.data(), n); };
  return writer_.Write(s);
}

RawSubscriber::RawSubscriber(Participant& p, const std::string& dds_topic, const std::string& dds_type,
                             Callback callback, const TopicQos& qos)
    : reader_(p, dds_topic, dds_type, qos, std::make_unique<internal::RawBytes>(),
              [cb = std::move(callback)](internal::IncomingSample& s, const SampleInfo& info) {
                cb(std::move(static_cast<internal::RawBytes&>(s).bytes), info);
              }) {}

}  // namespace macsi::middleware
