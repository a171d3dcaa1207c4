#include "services/common/dds.h"

#include <arpa/inet.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include "services/common/addressed_topics.h"
#include "services/common/dds_profiles.h"
#include "services/common/dds_security.h"

namespace btrl::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// Profiles are process-wide in Fast DDS: load them once.
Status LoadProfiles(const std::string& file) {
  static std::mutex mu;
  static std::string loaded;
  std::lock_guard<std::mutex> lock(mu);
  std::string path = file;
  if (path.empty()) {
    const char* env = std::getenv("BTRL_DDS_PROFILES");
    if (env != nullptr) path = env;
  }
  const std::string key = path.empty() ? "<built-in>" : path;
  if (loaded == key) return Status::Ok();
  if (!loaded.empty()) {
    return FailedPreconditionError("DDS profiles " + loaded + " are loaded; cannot switch to " + key);
  }
  auto* f = DomainParticipantFactory::get_instance();
  ReturnCode_t rc = path.empty()
                        ? f->load_XML_profiles_string(kBuiltinProfiles, std::strlen(kBuiltinProfiles))
                        : f->load_XML_profiles_file(path);
  if (rc != ReturnCode_t::RETCODE_OK) {
    return InvalidArgumentError("cannot load the DDS QoS profiles from " + key +
                                " (Fast DDS logs the XML error above)");
  }
  loaded = key;
  return Status::Ok();
}

// Answers whether one of the discovery servers (by GUID prefix) has been discovered; Fast DDS calls
// it on its discovery thread.
class ServerWatch final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit ServerWatch(std::vector<eprosima::fastrtps::rtps::GuidPrefix_t> servers) : servers_(std::move(servers)) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (info.status != Info::DISCOVERED_PARTICIPANT) return;
    for (const auto& prefix : servers_) {
      if (info.info.m_guid.guidPrefix != prefix) continue;
      std::lock_guard<std::mutex> l(mu_);
      answered_ = true;
      cv_.notify_all();
    }
  }

  bool WaitAnswered(double seconds) {
    std::unique_lock<std::mutex> l(mu_);
    return cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return answered_; });
  }

 private:
  const std::vector<eprosima::fastrtps::rtps::GuidPrefix_t> servers_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool answered_ = false;
};

std::string ServerList(const std::vector<DiscoveryServer>& servers) {
  std::string s;
  for (const DiscoveryServer& d : servers) s += (s.empty() ? "" : ", ") + d.ip + ":" + std::to_string(d.port);
  return s;
}

}  // namespace

namespace {

// The entries of a comma-separated list, empty ones included (so that "a," is an error).
std::vector<std::string> SplitCommas(const std::string& list) {
  std::vector<std::string> out;
  size_t begin = 0;
  while (begin <= list.size()) {
    size_t end = list.find(',', begin);
    if (end == std::string::npos) end = list.size();
    out.push_back(list.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

bool IsIpv4(const std::string& s) {
  in_addr addr{};
  return inet_pton(AF_INET, s.c_str(), &addr) == 1;
}

// The members RegisterFilterMember made filterable, by type name and member name.
class FilterMemberTable {
 public:
  void Add(const std::string& type, const std::string& member, MemberReader read) {
    std::lock_guard<std::mutex> lock(mu_);
    readers_[{type, member}] = std::make_shared<const MemberReader>(std::move(read));
  }
  std::shared_ptr<const MemberReader> Find(const std::string& type, const std::string& member) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = readers_.find({type, member});
    return it == readers_.end() ? nullptr : it->second;
  }

 private:
  mutable std::mutex mu_;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const MemberReader>> readers_;
};

FilterMemberTable& FilterMembers() {
  static auto* t = new FilterMemberTable;
  return *t;
}

// A sample passes when its member equals the value. Fast DDS may evaluate it on several threads.
class MemberEquals final : public eprosima::fastdds::dds::IContentFilter {
 public:
  MemberEquals(std::shared_ptr<const MemberReader> read, std::string value)
      : read_(std::move(read)), value_(std::move(value)) {}
  void set_value(std::string v) { value_ = std::move(v); }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    // A view of the payload: deserialising writes its encapsulation field, and the payload is the
    // writer's (or the reader's) own.
    SerializedPayload view;
    view.data = payload.data;
    view.length = payload.length;
    view.max_size = payload.max_size;
    view.encapsulation = payload.encapsulation;
    std::string_view v;
    const bool ok = (*read_)(view, &v);
    view.data = nullptr;  // not view's to free
    return ok && v == value_;
  }

 private:
  std::shared_ptr<const MemberReader> read_;
  std::string value_;
};

class MemberEqualsFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const eprosima::fastdds::dds::TopicDataType*,
                                     const char* expression, const ParameterSeq& parameters,
                                     eprosima::fastdds::dds::IContentFilter*& instance) override {
    if (parameters.length() != 1) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (expression == nullptr) {  // new parameters for an existing filter
      if (instance == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
      static_cast<MemberEquals*>(instance)->set_value(parameters[0]);
      return ReturnCode_t::RETCODE_OK;
    }
    auto read = FilterMembers().Find(type_name, expression);
    if (read == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;  // a peer's filter we do not know
    delete static_cast<MemberEquals*>(instance);
    instance = new MemberEquals(std::move(read), parameters[0]);
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, eprosima::fastdds::dds::IContentFilter* instance) override {
    delete static_cast<MemberEquals*>(instance);
    return ReturnCode_t::RETCODE_OK;
  }
};

MemberEqualsFactory& MemberFilterFactory() {
  static auto* f = new MemberEqualsFactory;
  return *f;
}

}  // namespace

void RegisterFilterMember(const std::string& type_name, const std::string& member, MemberReader read) {
  FilterMembers().Add(type_name, member, std::move(read));
}

StatusOr<std::vector<DiscoveryServer>> ParseDiscoveryServers(const std::string& list) {
  std::vector<DiscoveryServer> out;
  for (const std::string& entry : SplitCommas(list)) {
    const std::string what = "discovery server '" + entry + "' (entry " + std::to_string(out.size()) + " of '" + list +
                             "'): expected IPv4:PORT, e.g. 10.0.0.1:11811";
    const size_t colon = entry.rfind(':');
    if (colon == std::string::npos) return InvalidArgumentError(what);
    DiscoveryServer d;
    d.id = static_cast<int>(out.size());
    d.ip = entry.substr(0, colon);
    const std::string port = entry.substr(colon + 1);
    if (!IsIpv4(d.ip)) return InvalidArgumentError(what + " (bad address)");
    char* port_end = nullptr;
    const long p = port.empty() ? -1 : std::strtol(port.c_str(), &port_end, 10);
    if (p < 1 || p > 65535 || *port_end != '\0') return InvalidArgumentError(what + " (port must be 1..65535)");
    d.port = static_cast<int>(p);
    if (d.id > 255) return InvalidArgumentError("more than 256 discovery servers in '" + list + "'");
    out.push_back(d);
  }
  return out;
}

StatusOr<std::vector<std::string>> ParsePeers(const std::string& list) {
  std::vector<std::string> out = SplitCommas(list);
  for (size_t k = 0; k < out.size(); ++k) {
    if (!IsIpv4(out[k])) {
      return InvalidArgumentError("DDS peer '" + out[k] + "' (entry " + std::to_string(k) + " of '" + list +
                                  "'): expected an IPv4 address, e.g. 10.0.0.2");
    }
  }
  return out;
}

std::string WithoutSharedMemory(const std::string& profile) {
  if (profile == "btrl_local") return "btrl_local_udp";
  if (profile == "btrl_net") return "btrl_udp";
  return profile;
}

DdsOptions WithDiscoveryFromEnvironment(DdsOptions o) {
  const char* v = std::getenv(kDiscoveryServerEnv);
  if (o.discovery_servers.empty() && v != nullptr) o.discovery_servers = v;
  const char* peers = std::getenv(kPeersEnv);
  if (o.peers.empty() && peers != nullptr) o.peers = peers;
  return o;
}

int DomainFromEnvironment() {
  const char* env = std::getenv("BTRL_DDS_DOMAIN");
  if (env == nullptr || *env == '\0') return kDefaultDomain;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) return kDefaultDomain;
  return static_cast<int>(v);
}

DdsOptions WithSecurityFromEnvironment(DdsOptions o) {
  auto fill = [](std::string* field, const char* var) {
    const char* v = std::getenv(var);
    if (field->empty() && v != nullptr) *field = v;
  };
  fill(&o.security_dir, kSecurityDirEnv);
  fill(&o.security_identity, kSecurityIdentityEnv);
  return o;
}

StatusOr<std::unique_ptr<Participant>> Participant::Create(const DdsOptions& given) {
  const DdsOptions options = WithDiscoveryFromEnvironment(WithSecurityFromEnvironment(given));
  if (options.domain_id < 0 || options.domain_id > 232) {
    return InvalidArgumentError("DDS domain id must be in 0..232, got " + std::to_string(options.domain_id));
  }
  BTRL_RETURN_IF_ERROR(LoadProfiles(options.profiles_file));
  std::unique_ptr<Participant> p(new Participant(options));
  auto* f = DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (f->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    return InvalidArgumentError("no DDS participant profile named '" + options.participant_profile +
                                "' (deploy/dds/btrl_profiles.xml has btrl_local, btrl_net and btrl_udp)");
  }
  qos.name(options.name);
  const std::string& security_dir = options.security_dir;
  const std::string& identity = options.security_identity;
  if (!security_dir.empty()) {
    if (identity.empty()) {
      return InvalidArgumentError("DDS-Security is on (" + security_dir + ") but no identity is named: set $" +
                                  kSecurityIdentityEnv + " to an identity of `btrl pki list " + security_dir + "`");
    }
    BTRL_RETURN_IF_ERROR(EnableSecurity(security_dir, identity, &qos));
  }
  if (!options.peers.empty() && !options.discovery_servers.empty()) {
    return InvalidArgumentError("both DDS peers (" + options.peers + ") and discovery servers (" +
                                options.discovery_servers + ") are set: they are two ways to discover, give one "
                                "(--dds-peers / $" + kPeersEnv + " or --dds-discovery-server / $" +
                                kDiscoveryServerEnv + ")");
  }
  if (!options.peers.empty()) {
    BTRL_ASSIGN_OR_RETURN(const std::vector<std::string> peers, ParsePeers(options.peers));
    auto& initial = qos.wire_protocol().builtin.initialPeersList;
    initial.clear();
    const auto& ports = qos.wire_protocol().port;
    for (const std::string& ip : peers) {
      if (options.participant_profile == "btrl_local" && ip.rfind("127.", 0) != 0) {
        return InvalidArgumentError("DDS peer " + ip + " is not this host, and profile btrl_local reaches 127.0.0.1 "
                                    "only: use --dds-profile btrl_net (or btrl_udp)");
      }
      for (int id = 0; id < kPeerParticipantIds; ++id) {
        eprosima::fastrtps::rtps::Locator_t locator;  // UDPv4 by default
        eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, ip);
        // RTPS's well-known metatraffic unicast port of participant `id` on this domain.
        locator.port = ports.portBase + ports.domainIDGain * static_cast<uint32_t>(options.domain_id) +
                       ports.offsetd1 + ports.participantIDGain * static_cast<uint32_t>(id);
        initial.push_back(locator);
      }
    }
  }
  std::vector<DiscoveryServer> servers;
  if (!options.discovery_servers.empty()) {
    BTRL_ASSIGN_OR_RETURN(servers, ParseDiscoveryServers(options.discovery_servers));
    if (!(options.discovery_timeout_s > 0)) {
      return InvalidArgumentError("the discovery-server timeout must be > 0 seconds, got " +
                                  std::to_string(options.discovery_timeout_s));
    }
    for (const DiscoveryServer& d : servers) {
      if (options.participant_profile == "btrl_local" && d.ip.rfind("127.", 0) != 0) {
        return InvalidArgumentError("discovery server " + d.ip + ":" + std::to_string(d.port) +
                                    " is not on this host, and profile btrl_local reaches 127.0.0.1 only: "
                                    "use --dds-profile btrl_net (or btrl_udp)");
      }
    }
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    discovery.m_DiscoveryServers.clear();
    std::vector<eprosima::fastrtps::rtps::GuidPrefix_t> prefixes;
    for (const DiscoveryServer& d : servers) {
      eprosima::fastdds::rtps::RemoteServerAttributes server;
      eprosima::fastdds::rtps::get_server_client_default_guidPrefix(d.id, server.guidPrefix);
      eprosima::fastrtps::rtps::Locator_t locator;  // UDPv4 by default
      eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, d.ip);
      locator.port = static_cast<uint32_t>(d.port);
      server.metatrafficUnicastLocatorList.push_back(locator);
      discovery.m_DiscoveryServers.push_back(server);
      prefixes.push_back(server.guidPrefix);
    }
    p->server_watch_ = std::make_unique<ServerWatch>(std::move(prefixes));
  }
  p->participant_ = f->create_participant(options.domain_id, qos, p->server_watch_.get(),
                                          eprosima::fastdds::dds::StatusMask::none());
  if (p->participant_ == nullptr) {
    return UnavailableError("Fast DDS could not create a participant on domain " +
                            std::to_string(options.domain_id) + " with profile " + options.participant_profile +
                            (security_dir.empty() ? std::string()
                                                  : " and DDS-Security (run `btrl pki check " + security_dir + " " +
                                                        identity + "`)"));
  }
  // Before any endpoint: writers filter for the readers of MakeReaderWhere through it.
  RegisterAddressedTopics();
  if (p->participant_->register_content_filter_factory(kMemberFilter, &MemberFilterFactory()) !=
      ReturnCode_t::RETCODE_OK) {
    return InternalError("Fast DDS refused btrl's content filter " + std::string(kMemberFilter));
  }
  if (p->server_watch_ != nullptr &&
      !static_cast<ServerWatch*>(p->server_watch_.get())->WaitAnswered(options.discovery_timeout_s)) {
    char secs[32];
    std::snprintf(secs, sizeof(secs), "%g", options.discovery_timeout_s);
    return UnavailableError("no DDS discovery server answered within " + std::string(secs) + " s at " +
                            ServerList(servers) + " (is `fastdds discovery -i 0 -l " + servers[0].ip + " -p " +
                            std::to_string(servers[0].port) + "` running there, and the UDP port reachable?)");
  }
  p->publisher_ = p->participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  p->subscriber_ = p->participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (p->publisher_ == nullptr || p->subscriber_ == nullptr) {
    return UnavailableError("Fast DDS could not create a publisher/subscriber");
  }
  return p;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Readers first, so no listener runs while the rest goes away.
  for (auto it = readers_.rbegin(); it != readers_.rend(); ++it) {
    (*it)->set_listener(nullptr);
    subscriber_->delete_datareader(*it);
  }
  for (auto it = writers_.rbegin(); it != writers_.rend(); ++it) publisher_->delete_datawriter(*it);
  if (subscriber_ != nullptr) participant_->delete_subscriber(subscriber_);
  if (publisher_ != nullptr) participant_->delete_publisher(publisher_);
  for (auto it = filtered_topics_.rbegin(); it != filtered_topics_.rend(); ++it) {
    participant_->delete_contentfilteredtopic(*it);
  }
  for (auto it = topics_.rbegin(); it != topics_.rend(); ++it) participant_->delete_topic(*it);
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

StatusOr<eprosima::fastdds::dds::Topic*> Participant::FindOrCreateTopic(
    const std::string& name, eprosima::fastdds::dds::TopicDataType* type) {
  eprosima::fastdds::dds::TypeSupport support(type);
  for (auto* t : topics_) {
    if (t->get_name() == name) return t;
  }
  if (participant_->find_type(support.get_type_name()) == nullptr) {
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      return InternalError("cannot register DDS type " + support.get_type_name());
    }
  }
  auto* t = participant_->create_topic(name, support.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) return InternalError("cannot create DDS topic " + name);
  topics_.push_back(t);
  return t;
}

StatusOr<eprosima::fastdds::dds::DataWriter*> Participant::CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                                         const std::string& profile) {
  eprosima::fastdds::dds::DataWriterQos qos;
  eprosima::fastdds::dds::DataWriter* w = nullptr;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) == ReturnCode_t::RETCODE_OK) {
    qos.writer_resource_limits().reader_filters_allocation.maximum = kMaxFilteredReaders;
    w = publisher_->create_datawriter(topic, qos);
  }
  if (w == nullptr) {
    const bool secure = !options_.security_dir.empty();
    return (secure ? FailedPreconditionError : InvalidArgumentError)(
        "cannot create a DDS writer on " + topic->get_name() + " with profile '" + profile + "'" +
        (secure ? " (with DDS-Security on, this identity's permissions may not grant the topic)" : ""));
  }
  writers_.push_back(w);
  return w;
}

StatusOr<eprosima::fastdds::dds::ContentFilteredTopic*> Participant::CreateFilteredTopic(
    eprosima::fastdds::dds::Topic* topic, const std::string& member, const std::string& value) {
  if (!FilterMembers().Find(topic->get_type_name(), member)) {
    return InvalidArgumentError("cannot filter " + topic->get_name() + " on " + member + ": not a member registered for " +
                                topic->get_type_name());
  }
  const std::string name = topic->get_name() + "|" + member + "=" + value;
  auto* f = participant_->create_contentfilteredtopic(name, topic, member, {value}, kMemberFilter);
  if (f == nullptr) return InternalError("cannot create the DDS content filter " + name);
  filtered_topics_.push_back(f);
  return f;
}

Status Participant::CreateReader(eprosima::fastdds::dds::TopicDescription* topic, const std::string& profile,
                                 eprosima::fastdds::dds::DataReaderListener* listener) {
  auto* r = subscriber_->create_datareader_with_profile(topic, profile, listener);
  if (r == nullptr) {
    const bool secure = !options_.security_dir.empty();
    return (secure ? FailedPreconditionError : InvalidArgumentError)(
        "cannot create a DDS reader on " + topic->get_name() + " with profile '" + profile + "'" +
        (secure ? " (with DDS-Security on, this identity's permissions may not grant the topic)" : ""));
  }
  readers_.push_back(r);
  return Status::Ok();
}

}  // namespace btrl::dds
