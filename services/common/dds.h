// A thin adapter over Fast DDS 2.9: one DomainParticipant per process, created from btrl's XML QoS
// profiles (deploy/dds/btrl_profiles.xml, compiled in; $BTRL_DDS_PROFILES overrides the file),
// typed writers and readers created by topic name and profile name, and a reader callback that
// hands each valid sample to the caller. No btrl logic here: services convert the generated types
// (idl/dds/btrl.idl) to core structs and back.
//
// Discovery is multicast (SIMPLE) by default. With discovery servers (DdsOptions::discovery_servers,
// deploy/dds/README.md) the participant is a Fast DDS CLIENT of `fastdds discovery` servers and
// Create waits until one of them answers, failing with the addresses after discovery_timeout_s.
// With peers (DdsOptions::peers) it stays SIMPLE but announces itself by unicast to the listed
// hosts instead of multicast: the way to run DDS-Security without multicast, since Fast DDS 2.9's
// discovery server cannot take part in the security handshake (that came in Fast DDS 2.10).
//
// Errors from Fast DDS (return codes, null entities) become Status values naming the topic and
// profile; nothing throws across this header.
//
// Thread safety: Participant methods are called from one thread at set-up; Writer::Write may be
// called from any thread (Fast DDS serialises); reader callbacks run on Fast DDS's listener thread
// and must return quickly (push to a queue). Destroying a Participant deletes its entities in
// reverse order of creation, after which no callback runs.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace btrl::dds {

// The domain of `btrl up` and the CLI unless --domain or $BTRL_DDS_DOMAIN says otherwise.
inline constexpr int kDefaultDomain = 73;

struct DdsOptions {
  int domain_id = kDefaultDomain;
  std::string participant_profile = "btrl_local";  // btrl_local (one host) | btrl_net | btrl_udp
  std::string profiles_file;  // empty: $BTRL_DDS_PROFILES, else the compiled-in profiles
  std::string name = "btrl";  // the participant's name, as other tools show it
  // DDS-Security (services/common/dds_security.h): a `btrl pki` directory and the identity in it.
  // Empty: $BTRL_DDS_SECURITY and $BTRL_DDS_IDENTITY; security is off when no directory is set.
  std::string security_dir;
  std::string security_identity;
  // Fast DDS discovery servers, "IP:PORT[,IP:PORT...]" (IPv4): the k-th entry (from 0) is the server
  // started as `fastdds discovery -i k -l IP -p PORT`, as in Fast DDS's $ROS_DISCOVERY_SERVER.
  // Empty: $BTRL_DDS_DISCOVERY_SERVER; unset too: multicast discovery.
  std::string discovery_servers;
  // With discovery servers: seconds Create waits for one of them to answer before it fails.
  double discovery_timeout_s = 10;
  // Hosts to announce this participant to by unicast, "IP[,IP...]" (IPv4), this host included when
  // other participants run here: SIMPLE discovery without multicast (kPeerParticipantIds per host).
  // Empty: $BTRL_DDS_PEERS; unset too: multicast. Excludes discovery_servers.
  std::string peers;
};

// The environment variable that names the unicast discovery peers when DdsOptions doesn't.
inline constexpr const char* kPeersEnv = "BTRL_DDS_PEERS";

// With peers, announcements go to the well-known metatraffic ports of participant ids
// 0..kPeerParticipantIds-1 on every peer host. A participant with a higher id on a host (more than
// this many on it) is still found: it announces itself to the others, who then answer it.
inline constexpr int kPeerParticipantIds = 32;

// Content-filtered readers (Participant::MakeReaderWhere) a writer filters for on its side; Fast
// DDS's default is 32, fewer than the workers of one sweep. A reader beyond it filters itself.
inline constexpr int kMaxFilteredReaders = 4096;

// The content filter class of MakeReaderWhere, registered on every Participant: the expression
// names a string member, the one parameter is the value it must equal. btrl's own, because Fast
// DDS's SQL filter needs TypeObjects and evaluates a sample through DynamicData: with it, five
// workers' filtered replies cost the learner more than the replies they saved (measured).
inline constexpr const char* kMemberFilter = "BTRL_MEMBER_EQUALS";

// Reads a string member from a serialised sample; false when the payload does not deserialise.
// `value` views the calling thread's last deserialised sample: valid until its next read.
using MemberReader =
    std::function<bool(eprosima::fastrtps::rtps::SerializedPayload_t& payload, std::string_view* value)>;

// Makes `member` of the DDS type `type_name` usable in MakeReaderWhere, process-wide: by readers,
// and by writers of the type filtering for such readers. Done for btrl's types by Participant::Create
// (services/common/addressed_topics.h).
void RegisterFilterMember(const std::string& type_name, const std::string& member, MemberReader read);

// RegisterFilterMember for PubSubType's type, `get` returning a std::string_view of the member of a
// deserialised sample.
template <typename PubSubType, typename Get>
void RegisterFilterMember(const std::string& member, Get get) {
  RegisterFilterMember(PubSubType().getName(), member,
                       [get](eprosima::fastrtps::rtps::SerializedPayload_t& payload, std::string_view* value) {
                         thread_local PubSubType type;
                         thread_local typename PubSubType::type sample;  // its buffers are reused
                         if (!type.deserialize(&payload, &sample)) return false;
                         *value = get(sample);
                         return true;
                       });
}

// Parses "IP[,IP...]"; an error names the entry that is not an IPv4 address.
StatusOr<std::vector<std::string>> ParsePeers(const std::string& list);

// The environment variable that names the discovery servers when DdsOptions doesn't.
inline constexpr const char* kDiscoveryServerEnv = "BTRL_DDS_DISCOVERY_SERVER";

// One discovery server: its position in the list is its `fastdds discovery -i` id.
struct DiscoveryServer {
  int id = 0;
  std::string ip;  // dotted IPv4
  int port = 0;    // UDP, 1..65535
};

// Parses "IP:PORT[,IP:PORT...]"; an error names the entry that is not an IPv4 address and port.
StatusOr<std::vector<DiscoveryServer>> ParseDiscoveryServers(const std::string& list);

// The profile for a robot bridge's participant given the process's profile: the same network
// without shared memory (btrl_local -> btrl_local_udp, btrl_net -> btrl_udp), so that a robot
// driver frozen or killed while holding a shared-memory lock cannot take this process down.
std::string WithoutSharedMemory(const std::string& profile);

// `o` with an empty discovery_servers taken from $BTRL_DDS_DISCOVERY_SERVER and empty peers from
// $BTRL_DDS_PEERS.
DdsOptions WithDiscoveryFromEnvironment(DdsOptions o);

// The domain id from $BTRL_DDS_DOMAIN, or kDefaultDomain.
int DomainFromEnvironment();

// `o` with an empty security_dir / security_identity taken from $BTRL_DDS_SECURITY /
// $BTRL_DDS_IDENTITY: the one place the environment is read for security.
DdsOptions WithSecurityFromEnvironment(DdsOptions o);

template <typename T>
class Writer {
 public:
  Writer() = default;
  explicit Writer(eprosima::fastdds::dds::DataWriter* w) : w_(w) {}
  // False if Fast DDS refused the sample (e.g. its history is full past max_blocking_time).
  bool Write(const T& sample) const {
    return w_ != nullptr && w_->write(const_cast<T*>(&sample));
  }
  // Subscribers currently matched (discovery done).
  int matched() const;
  eprosima::fastdds::dds::DataWriter* raw() const { return w_; }

 private:
  eprosima::fastdds::dds::DataWriter* w_ = nullptr;
};

class Participant {
 public:
  static StatusOr<std::unique_ptr<Participant>> Create(const DdsOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const DdsOptions& options() const { return options_; }
  eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }

  // A writer of PubSubType's data type on `topic` with the data_writer profile `profile`.
  template <typename PubSubType>
  StatusOr<Writer<typename PubSubType::type>> MakeWriter(const std::string& topic,
                                                         const std::string& profile) {
    BTRL_ASSIGN_OR_RETURN(auto* t, FindOrCreateTopic(topic, new PubSubType()));
    BTRL_ASSIGN_OR_RETURN(auto* w, CreateWriter(t, profile));
    return Writer<typename PubSubType::type>(w);
  }

  // A reader of `topic` with the data_reader profile `profile`; `on_sample` is called on the
  // listener thread for every valid sample, in arrival order per writer.
  template <typename PubSubType>
  Status MakeReader(const std::string& topic, const std::string& profile,
                    std::function<void(const typename PubSubType::type&,
                                       const eprosima::fastdds::dds::SampleInfo&)> on_sample) {
    BTRL_ASSIGN_OR_RETURN(auto* t, FindOrCreateTopic(topic, new PubSubType()));
    auto listener = std::make_unique<TypedListener<typename PubSubType::type>>(std::move(on_sample));
    BTRL_RETURN_IF_ERROR(CreateReader(t, profile, listener.get()));
    listeners_.push_back(std::move(listener));
    return Status::Ok();
  }

  // A reader of `topic` that gets only the samples whose string member `member` (registered with
  // RegisterFilterMember) equals `value`: a content-filtered topic, so matched writers filter on
  // their side and a sample addressed to another reader neither travels nor wakes this process
  // (Fast DDS's writer-side filtering, for up to kMaxFilteredReaders readers per writer; the reader
  // filters what it still gets).
  template <typename PubSubType>
  Status MakeReaderWhere(const std::string& topic, const std::string& profile, const std::string& member,
                         const std::string& value,
                         std::function<void(const typename PubSubType::type&,
                                            const eprosima::fastdds::dds::SampleInfo&)> on_sample) {
    BTRL_ASSIGN_OR_RETURN(auto* t, FindOrCreateTopic(topic, new PubSubType()));
    BTRL_ASSIGN_OR_RETURN(auto* f, CreateFilteredTopic(t, member, value));
    auto listener = std::make_unique<TypedListener<typename PubSubType::type>>(std::move(on_sample));
    BTRL_RETURN_IF_ERROR(CreateReader(f, profile, listener.get()));
    listeners_.push_back(std::move(listener));
    return Status::Ok();
  }

 private:
  template <typename T>
  class TypedListener final : public eprosima::fastdds::dds::DataReaderListener {
   public:
    using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;
    explicit TypedListener(Callback cb) : cb_(std::move(cb)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) cb_(sample_, info);
      }
    }

   private:
    Callback cb_;
    T sample_;
  };

  explicit Participant(const DdsOptions& o) : options_(o) {}
  StatusOr<eprosima::fastdds::dds::Topic*> FindOrCreateTopic(const std::string& name,
                                                              eprosima::fastdds::dds::TopicDataType* type);
  StatusOr<eprosima::fastdds::dds::DataWriter*> CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                              const std::string& profile);
  StatusOr<eprosima::fastdds::dds::ContentFilteredTopic*> CreateFilteredTopic(eprosima::fastdds::dds::Topic* topic,
                                                                             const std::string& member,
                                                                             const std::string& value);
  Status CreateReader(eprosima::fastdds::dds::TopicDescription* topic, const std::string& profile,
                      eprosima::fastdds::dds::DataReaderListener* listener);

  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  DdsOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::Topic*> topics_;
  std::vector<eprosima::fastdds::dds::ContentFilteredTopic*> filtered_topics_;
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  std::vector<eprosima::fastdds::dds::DataReader*> readers_;
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataReaderListener>> listeners_;
  // Watches for the discovery servers; outlives participant_ (deleted after it).
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> server_watch_;
};

template <typename T>
int Writer<T>::matched() const {
  if (w_ == nullptr) return 0;
  eprosima::fastdds::dds::PublicationMatchedStatus s;
  w_->get_publication_matched_status(s);
  return s.current_count;
}

}  // namespace btrl::dds
