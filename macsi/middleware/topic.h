#pragma once
/// Typed publishers and subscribers over a Participant, with ROS 2 naming: topic "x/y" is the
/// DDS topic "rt/x/y", message type "pkg/msg/Name" the DDS type "pkg::msg::dds_::Name_".
///
/// A subscriber decodes each sample with the checked CDR codec: a malformed sample, or one
/// larger than TopicQos::max_message_bytes, is dropped with one warning line (counted in
/// rejected()), never delivered and never a crash.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "macsi/middleware/cdr.h"
#include "macsi/middleware/messages.h"
#include "macsi/middleware/participant.h"

namespace macsi::middleware {

namespace internal {

class WriterHandle {
 public:
  WriterHandle(Participant& participant, const std::string& dds_topic, const std::string& dds_type,
               const TopicQos& qos);
  ~WriterHandle();
  bool Write(const OutgoingSample& sample);
  int Matched() const;
  bool WaitForMatched(int n, double timeout_s) const;
  /// Waits until every matched reliable reader acknowledged what was written.
  bool WaitForAcknowledgments(double timeout_s);

 private:
  std::unique_ptr<WriterImpl> impl_;
};

class ReaderHandle {
 public:
  using Deliver = std::function<void(IncomingSample& sample, const SampleInfo& info)>;
  ReaderHandle(Participant& participant, const std::string& dds_topic, const std::string& dds_type,
               const TopicQos& qos, std::unique_ptr<IncomingSample> slot, Deliver deliver);
  ~ReaderHandle();
  int Matched() const;
  bool WaitForMatched(int n, double timeout_s) const;
  int64_t received() const;
  int64_t rejected() const;

 private:
  std::unique_ptr<ReaderImpl> impl_;
};

template <typename Msg>
class Decoded final : public IncomingSample {
 public:
  bool Decode(const uint8_t* data, size_t size, std::string* error) override {
    msg = Msg{};
    return DecodeCdr(data, size, &msg, error);
  }
  Msg msg;
};

/// The payload bytes as they are (for recording).
class RawBytes final : public IncomingSample {
 public:
  bool Decode(const uint8_t* data, size_t size, std::string*) override {
    bytes.assign(data, data + size);
    return true;
  }
  std::vector<uint8_t> bytes;
};

}  // namespace internal

template <typename Msg>
class Publisher {
 public:
  /// topic: the ROS name ("camera/color/image_raw"); the DDS topic is "rt/" + topic.
  Publisher(Participant& participant, const std::string& topic, const TopicQos& qos = {})
      : writer_(participant, DdsTopicName(topic), DdsTypeName(Msg::kRosType), qos) {}

  /// Writes one message; false when the middleware refused it (e.g. blocked past max_blocking_s).
  bool Publish(const Msg& m) {
    CdrWriter count;
    count.Header();
    Write(count, m);
    internal::OutgoingSample s;
    s.size = count.size();
    s.write = [&m](uint8_t* buffer, size_t size) {
      CdrWriter w(buffer, size);
      w.Header();
      Write(w, m);
    };
    return writer_.Write(s);
  }
  int MatchedSubscribers() const { return writer_.Matched(); }
  bool WaitForSubscribers(int n, double timeout_s) const { return writer_.WaitForMatched(n, timeout_s); }
  bool WaitForAcknowledgments(double timeout_s) { return writer_.WaitForAcknowledgments(timeout_s); }

 private:
  internal::WriterHandle writer_;
};

template <typename Msg>
class Subscriber {
 public:
  /// Called on a middleware thread with each valid message; keep it short (queue the work).
  using Callback = std::function<void(Msg&& msg, const SampleInfo& info)>;

  Subscriber(Participant& participant, const std::string& topic, Callback callback, const TopicQos& qos = {})
      : reader_(participant, DdsTopicName(topic), DdsTypeName(Msg::kRosType), qos,
                std::make_unique<internal::Decoded<Msg>>(),
                [cb = std::move(callback)](internal::IncomingSample& s, const SampleInfo& info) {
                  cb(std::move(static_cast<internal::Decoded<Msg>&>(s).msg), info);
                }) {}

  int MatchedPublishers() const { return reader_.Matched(); }
  bool WaitForPublishers(int n, double timeout_s) const { return reader_.WaitForMatched(n, timeout_s); }
  /// Valid messages delivered, and messages rejected (malformed or oversized).
  int64_t received() const { return reader_.received(); }
  int64_t rejected() const { return reader_.rejected(); }

 private:
  internal::ReaderHandle reader_;
};

/// Writes already-serialised CDR payloads (replaying a bag) under any DDS type name.
class RawPublisher {
 public:
  RawPublisher(Participant& participant, const std::string& dds_topic, const std::string& dds_type,
               const TopicQos& qos = {});
  bool Publish(const std::vector<uint8_t>& cdr);
  bool WaitForSubscribers(int n, double timeout_s) const { return writer_.WaitForMatched(n, timeout_s); }
  bool WaitForAcknowledgments(double timeout_s) { return writer_.WaitForAcknowledgments(timeout_s); }

 private:
  internal::WriterHandle writer_;
};

/// Receives payloads of any type without decoding them (recording).
class RawSubscriber {
 public:
  using Callback = std::function<void(std::vector<uint8_t>&& cdr, const SampleInfo& info)>;
  RawSubscriber(Participant& participant, const std::string& dds_topic, const std::string& dds_type,
                Callback callback, const TopicQos& qos = {});
  int64_t received() const { return reader_.received(); }
  bool WaitForPublishers(int n, double timeout_s) const { return reader_.WaitForMatched(n, timeout_s); }

 private:
  internal::ReaderHandle reader_;
};

}  // namespace macsi::middleware
