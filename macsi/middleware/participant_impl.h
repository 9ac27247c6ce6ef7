#pragma once
// Fast DDS internals of Participant, WriterHandle and ReaderHandle (middleware .cc files only).

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "macsi/middleware/participant.h"

namespace macsi::middleware::internal {

/// What a reader hands to take(): the type support decodes the payload into it.
struct ReadTarget {
  IncomingSample* sample = nullptr;
  size_t max_bytes = 0;
  size_t bytes = 0;
  bool ok = false;
  std::string error;
};

/// One type support for every CDR type: it serialises an OutgoingSample and decodes into a
/// ReadTarget, so the same registered type serves typed, view and raw endpoints alike.
class CdrTypeSupport : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit CdrTypeSupport(const std::string& name);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

eprosima::fastdds::dds::DomainParticipantFactory& Factory();

class ParticipantImpl {
 public:
  ParticipantImpl(Participant* owner, const std::string& name, int domain_id, const TransportConfig& transport);
  ~ParticipantImpl();

  /// The topic of that name (created on first use, shared by every endpoint, counted).
  eprosima::fastdds::dds::Topic* AcquireTopic(const std::string& topic, const std::string& type);
  void ReleaseTopic(eprosima::fastdds::dds::Topic* topic);

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }

 private:
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    int users = 0;
  };
  std::unique_ptr<ParticipantListener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::TypeSupport> types_;
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace macsi::middleware::internal
