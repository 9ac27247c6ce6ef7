#include "macsi/middleware/participant.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/middleware/participant_impl.h"

namespace macsi::middleware {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

void ReadParticipantConfig(YamlReader& r, ParticipantConfig* c) {
  r.Read("domain_id", &c->domain_id);
  r.Section("transport", [&](YamlReader& t) {
    TransportConfig& tc = c->transport;
    t.Read("loopback_only", &tc.loopback_only);
    t.Read("interfaces", &tc.interfaces);
    t.Read("peers", &tc.peers);
    t.Read("shared_memory", &tc.shared_memory);
    t.Read("shm_segment_bytes", &tc.shm_segment_bytes);
    t.Read("udp_socket_buffer_bytes", &tc.udp_socket_buffer_bytes);
    t.Read("lease_duration_s", &tc.lease_duration_s);
    t.Read("announcement_period_s", &tc.announcement_period_s);
    t.Read("max_participants_per_host", &tc.max_participants_per_host);
    t.Finish();
    if (!tc.loopback_only && tc.interfaces.empty())
      Fail(t.context(), ": loopback_only is false but no 'interfaces' are listed (the addresses to use)");
    if (!(tc.lease_duration_s > 0) || !(tc.announcement_period_s > 0) ||
        tc.announcement_period_s >= tc.lease_duration_s)
      Fail(t.context(), ": need 0 < announcement_period_s < lease_duration_s");
  });
  r.Finish();
  if (c->domain_id < 0 || c->domain_id > 232) Fail(r.context(), ": domain_id ", c->domain_id, " outside 0..232");
}

int ResolveDomainId(const ParticipantConfig& config) {
  if (const char* env = std::getenv("MACSI_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    const long d = std::strtol(env, &end, 10);
    if (*end != 0 || d < 0 || d > 232) Fail("MACSI_DOMAIN_ID='", env, "' is not a domain id in 0..232");
    return static_cast<int>(d);
  }
  return config.domain_id;
}

const char* PeerEventName(PeerEvent::Kind k) {
  switch (k) {
    case PeerEvent::Kind::kJoined: return "joined";
    case PeerEvent::Kind::kLeft: return "left";
    default: return "died";
  }
}

std::string DdsTopicName(const std::string& ros_topic) {
  for (const char* prefix : {"rt/", "rq/", "rr/"})
    if (ros_topic.rfind(prefix, 0) == 0) return ros_topic;
  return "rt/" + (ros_topic.rfind('/', 0) == 0 ? ros_topic.substr(1) : ros_topic);
}

std::string RosTopicName(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic;
}

namespace internal {

namespace {
eprosima::fastrtps::Duration_t Duration(double s) {
  const auto sec = static_cast<int32_t>(s);
  return eprosima::fastrtps::Duration_t(sec, static_cast<uint32_t>((s - sec) * 1e9));
}

rtps::Locator_t Udp(const std::string& address) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  if (!rtps::IPLocator::setIPv4(l, address)) Fail("middleware: '", address, "' is not an IPv4 address");
  l.port = 0;  // well-known ports computed by Fast DDS
  return l;
}

// Fast DDS's own log goes to spdlog at warning level and above.
class SpdlogConsumer : public dds::LogConsumer {
 public:
  void Consume(const dds::Log::Entry& e) override {
    // endpoints of a peer that left are unmatched: expected, not worth a warning
    if (e.message.find("Automatically unmatching") != std::string::npos) return;
    if (e.kind == dds::Log::Kind::Error) spdlog::error("fastdds: {} {}", e.context.category, e.message);
    else spdlog::warn("fastdds: {} {}", e.context.category, e.message);
  }
};
}  // namespace

// Fast DDS 2.9 derives a participant's ports (UDP and shared memory alike) from its
// participant id: 7400 + 250 * domain + 10 (+1 for user data) + 2 * id. A process that starts
// on the id of a killed one resets the killed one's shared-memory port, and live peers that
// still hold the old port never reach the new process (fixed upstream after 2.9). So pick the
// lowest id whose ports have no file in /dev/shm at all: neither live nor left by a dead process.
int ChooseParticipantId(int domain_id, int max_ids) {
  std::error_code ec;
  for (int id = 0; id < max_ids; ++id) {
    const int meta = 7400 + 250 * domain_id + 10 + 2 * id;
    bool used = false;
    for (int port : {meta, meta + 1})
      for (const char* suffix : {"", "_el", "_sl"})
        used = used || std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(port) + suffix, ec);
    if (!used) return id;
  }
  return -1;  // Fast DDS chooses
}

// The one place that touches Fast DDS's process-wide factory and log.
dds::DomainParticipantFactory& Factory() {
  static const bool log_set = [] {
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    dds::Log::SetVerbosity(dds::Log::Kind::Warning);
    return true;
  }();
  (void)log_set;
  return *dds::DomainParticipantFactory::get_instance();
}

class ParticipantListener : public dds::DomainParticipantListener {
 public:
  explicit ParticipantListener(Participant* owner) : owner_(owner) {}
  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    PeerEvent e;
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: e.kind = PeerEvent::Kind::kJoined; break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT: e.kind = PeerEvent::Kind::kLeft; break;
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: e.kind = PeerEvent::Kind::kDied; break;
      default: return;
    }
    e.name = info.info.m_participantName.to_string();
    std::ostringstream g;
    g << info.info.m_guid.guidPrefix;
    e.guid = g.str();
    owner_->OnPeer(e);
  }
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    owner_->OnTopic(info.info.topicName().to_string(), info.info.typeName().to_string());
  }

 private:
  Participant* owner_;
};

ParticipantImpl::ParticipantImpl(Participant* owner, const std::string& name, int domain_id,
                                 const TransportConfig& tc)
    : listener_(std::make_unique<ParticipantListener>(owner)) {
  dds::DomainParticipantQos q = Factory().get_default_participant_qos();
  q.name(name);
  q.transport().use_builtin_transports = false;
  if (tc.shared_memory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(tc.shm_segment_bytes);
    shm->max_message_size(tc.shm_segment_bytes);  // one frame = one message, no fragments
    q.transport().user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->receiveBufferSize = tc.udp_socket_buffer_bytes;
  udp->sendBufferSize = tc.udp_socket_buffer_bytes;
  udp->maxInitialPeersRange = static_cast<uint32_t>(tc.max_participants_per_host);
  // loopback only, or exactly the interfaces listed (a loopback locator offered to another host
  // is useless and its sends fail)
  const std::vector<std::string> interfaces =
      tc.loopback_only ? std::vector<std::string>{"127.0.0.1"} : tc.interfaces;
  udp->interfaceWhiteList = interfaces;
  q.transport().user_transports.push_back(udp);

  auto& b = q.wire_protocol().builtin;
  b.discovery_config.leaseDuration = Duration(tc.lease_duration_s);
  b.discovery_config.leaseDuration_announcementperiod = Duration(tc.announcement_period_s);
  // unicast discovery on the chosen interfaces only: no multicast socket at all
  b.metatrafficMulticastLocatorList.clear();
  b.metatrafficUnicastLocatorList.clear();
  for (const auto& a : interfaces) b.metatrafficUnicastLocatorList.push_back(Udp(a));
  // peers on this host are found through our own addresses, the others through theirs
  b.initialPeersList.clear();
  for (const auto& a : interfaces) b.initialPeersList.push_back(Udp(a));
  if (!tc.loopback_only)
    for (const auto& p : tc.peers) b.initialPeersList.push_back(Udp(p));
  b.avoid_builtin_multicast = true;

  q.wire_protocol().participant_id = ChooseParticipantId(domain_id, tc.max_participants_per_host);
  participant_ = Factory().create_participant(domain_id, q, listener_.get(), dds::StatusMask::none());
  if (!participant_) Fail("middleware: cannot create a DDS participant '", name, "' on domain ", domain_id);
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) Fail("middleware: cannot create a DDS publisher/subscriber");
}

ParticipantImpl::~ParticipantImpl() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  Factory().delete_participant(participant_);
}

dds::Topic* ParticipantImpl::AcquireTopic(const std::string& topic, const std::string& type) {
  std::lock_guard lock(mutex_);
  auto it = types_.find(type);
  if (it == types_.end()) {
    dds::TypeSupport ts(new CdrTypeSupport(type));
    if (ts.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      Fail("middleware: cannot register type ", type);
    types_.emplace(type, ts);
  }
  auto& entry = topics_[topic];
  if (!entry.topic) {
    entry.topic = participant_->create_topic(topic, type, dds::TOPIC_QOS_DEFAULT);
    if (!entry.topic) Fail("middleware: cannot create topic ", topic, " of type ", type);
  } else if (entry.topic->get_type_name() != type) {
    Fail("middleware: topic ", topic, " already has type ", entry.topic->get_type_name(), ", not ", type);
  }
  ++entry.users;
  return entry.topic;
}

void ParticipantImpl::ReleaseTopic(dds::Topic* topic) {
  std::lock_guard lock(mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

// ---- type support -----------------------------------------------------------------------------

CdrTypeSupport::CdrTypeSupport(const std::string& name) {
  setName(name.c_str());
  m_typeSize = 64 * 1024;  // initial payload size; payloads grow as needed (realloc memory policy)
  m_isGetKeyDefined = false;
}

bool CdrTypeSupport::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<const OutgoingSample*>(data);
  if (payload->max_size < s->size) return false;
  s->write(payload->data, s->size);
  payload->length = static_cast<uint32_t>(s->size);
  payload->encapsulation = CDR_LE;
  return true;
}

bool CdrTypeSupport::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto* t = static_cast<ReadTarget*>(data);
  t->bytes = payload->length;
  t->error.clear();
  if (payload->length > t->max_bytes) {
    t->ok = false;
    t->error = "oversized: " + std::to_string(payload->length) + " bytes > limit " + std::to_string(t->max_bytes);
    return true;
  }
  try {
    t->ok = t->sample->Decode(payload->data, payload->length, &t->error);
  } catch (const std::exception& e) {  // e.g. bad_alloc: never let it reach the middleware thread
    t->ok = false;
    t->error = std::string("decode failed: ") + e.what();
  }
  return true;
}

std::function<uint32_t()> CdrTypeSupport::getSerializedSizeProvider(void* data) {
  const size_t n = static_cast<const OutgoingSample*>(data)->size;
  return [n] { return static_cast<uint32_t>(n); };
}

void* CdrTypeSupport::createData() { return new ReadTarget(); }
void CdrTypeSupport::deleteData(void* data) { delete static_cast<ReadTarget*>(data); }

}  // namespace internal

// ---- Participant ------------------------------------------------------------------------------

Participant::Participant(const std::string& name, const ParticipantConfig& config, PeerCallback on_peer)
    : name_(name), domain_id_(ResolveDomainId(config)), on_peer_(std::move(on_peer)) {
  impl_ = std::make_unique<internal::ParticipantImpl>(this, name, domain_id_, config.transport);
}

Participant::~Participant() { impl_.reset(); }

void Participant::OnPeer(const PeerEvent& e) {
  {
    std::lock_guard lock(mutex_);
    if (e.kind == PeerEvent::Kind::kJoined) {
      alive_.emplace(e.name, e.guid);
    } else {
      for (auto it = alive_.begin(); it != alive_.end(); ++it)
        if (it->second == e.guid) {
          alive_.erase(it);
          break;
        }
    }
  }
  changed_.notify_all();
  if (on_peer_) on_peer_(e);
}

void Participant::OnTopic(const std::string& topic, const std::string& type) {
  std::lock_guard lock(mutex_);
  topics_.emplace(topic, type);
}

std::vector<std::string> Participant::AlivePeers() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [n, g] : alive_) out.push_back(n);
  return out;
}

bool Participant::WaitForPeer(const std::string& name, double timeout_s) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return alive_.count(name) > 0; });
}

std::vector<std::pair<std::string, std::string>> Participant::DiscoveredTopics() const {
  std::lock_guard lock(mutex_);
  return {topics_.begin(), topics_.end()};
}

// ---- shared memory cleanup --------------------------------------------------------------------

namespace {
bool Locked(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDWR | O_APPEND);
  if (fd < 0) return true;  // cannot tell: leave it alone
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!locked) ::flock(fd, LOCK_UN);
  ::close(fd);
  return locked;
}
}  // namespace

int CleanZombieSharedMemory(const std::string& dir, int domain_id) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  // segments: fastrtps_<16 hex>_el guards fastrtps_<16 hex>; ports: fastrtps_port<N>_el|_sl
  // guards fastrtps_port<N> and its semaphore sem.fastrtps_port<N>_mutex
  static const std::regex segment_lock("^fastrtps_[0-9a-z]{16}_el$");
  static const std::regex port_lock("^fastrtps_port[0-9]{1,5}_(el|sl)$");
  int removed = 0;
  std::vector<fs::path> locks;
  for (const auto& e : fs::directory_iterator(dir, ec)) locks.push_back(e.path());
  for (const auto& p : locks) {
    const std::string f = p.filename().string();
    const bool seg = std::regex_match(f, segment_lock);
    const bool port = std::regex_match(f, port_lock);
    if (!seg && !port) continue;
    if (port && domain_id >= 0) {
      const int number = std::stoi(f.substr(13, f.size() - 16));
      const int first = 7400 + 250 * domain_id;
      if (number < first || number >= first + 250) continue;
    }
    if (!fs::exists(p, ec) || Locked(p)) continue;
    const std::string base = f.substr(0, f.size() - 3);
    std::vector<fs::path> victims = {p, p.parent_path() / base};
    if (port) victims.push_back(p.parent_path() / ("sem." + base + "_mutex"));
    for (const auto& v : victims)
      if (fs::remove(v, ec)) ++removed;
  }
  return removed;
}

}  // namespace macsi::middleware
