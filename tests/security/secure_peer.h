// Test helper: one Fast DDS participant on btrl's `btrl_local` QoS (shared memory + UDP on
// 127.0.0.1, deploy/dds/btrl_profiles.xml), with or without DDS-Security properties, that makes
// raw writers and counting readers by topic. Raw Fast DDS entities (not services/common/dds.h),
// so a test sees exactly what Fast DDS refuses: a null writer or reader.
//
// Intra-process delivery is switched off for the process, so participants in one test process
// talk through the transports, where the security plugins apply, as separate processes would.
//
// Thread safety: set-up from one thread; counters are atomic.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/rtps/attributes/PropertyPolicy.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace btrl::testing {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

// Loads btrl's QoS profiles and disables intra-process delivery; call once before any participant.
inline bool InitFastDds() {
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  return fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(BTRL_PROFILES_XML) ==
         ReturnCode::RETCODE_OK;
}

// Counts the valid samples `accept` takes (all when it is empty) and the matched writers.
class CountingListener final : public fdds::DataReaderListener {
 public:
  CountingListener(std::function<void*()> make_sample, std::function<void(void*)> free_sample,
                   std::function<bool(const void*)> accept)
      : make_(std::move(make_sample)), free_(std::move(free_sample)), accept_(std::move(accept)) {}
  void on_data_available(fdds::DataReader* reader) override {
    void* sample = make_();
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data && (!accept_ || accept_(sample))) received.fetch_add(1);
    }
    free_(sample);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    matched.store(s.current_count);
  }
  std::atomic<int64_t> received{0};
  std::atomic<int> matched{0};

 private:
  std::function<void*()> make_;
  std::function<void(void*)> free_;
  std::function<bool(const void*)> accept_;
};

// Counts what the participant's discovery and authentication callbacks report.
class PeerListener final : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) discovered.fetch_add(1);
  }
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      authorized.fetch_add(1);
    } else {
      unauthorized.fetch_add(1);
    }
  }
  std::atomic<int> discovered{0}, authorized{0}, unauthorized{0};
};

class SecurePeer {
 public:
  // nullptr if Fast DDS refused the participant (e.g. its own certificate failed validation).
  // `udp_only`: UDPv4 on 127.0.0.1 only (no shared memory), so that every byte is on `lo`.
  static std::unique_ptr<SecurePeer> Create(int domain, const std::string& name,
                                            const std::optional<eprosima::fastrtps::rtps::PropertyPolicy>& security,
                                            bool udp_only = false) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    if (f->get_participant_qos_from_profile("btrl_local", qos) != ReturnCode::RETCODE_OK) return nullptr;
    qos.name(name);
    if (udp_only) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.push_back("127.0.0.1");
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports.clear();
      qos.transport().user_transports.push_back(udp);
    }
    if (security) {
      for (const auto& p : security->properties()) qos.properties().properties().push_back(p);
    }
    std::unique_ptr<SecurePeer> peer(new SecurePeer());
    peer->p_ = f->create_participant(domain, qos, &peer->listener_, fdds::StatusMask::none());
    if (peer->p_ == nullptr) return nullptr;
    peer->pub_ = peer->p_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    peer->sub_ = peer->p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    return peer;
  }

  ~SecurePeer() {
    if (p_ == nullptr) return;
    for (auto* r : readers_) {
      r->set_listener(nullptr);
      sub_->delete_datareader(r);
    }
    for (auto* w : writers_) pub_->delete_datawriter(w);
    p_->delete_subscriber(sub_);
    p_->delete_publisher(pub_);
    for (auto* t : topics_) p_->delete_topic(t);
    p_->set_listener(nullptr);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }

  // A writer with data_writer profile `profile`, or nullptr if Fast DDS refused it.
  template <typename PubSubType>
  fdds::DataWriter* Writer(const std::string& topic, const std::string& profile) {
    fdds::Topic* t = TopicFor<PubSubType>(topic);
    if (t == nullptr) return nullptr;
    auto* w = pub_->create_datawriter_with_profile(t, profile);
    if (w != nullptr) writers_.push_back(w);
    return w;
  }

  // A reader counting the valid samples `accept` takes, or nullptr if Fast DDS refused it.
  template <typename PubSubType>
  CountingListener* Reader(const std::string& topic, const std::string& profile,
                           std::function<bool(const typename PubSubType::type&)> accept = {}) {
    using T = typename PubSubType::type;
    std::function<bool(const void*)> erased;
    if (accept) erased = [accept](const void* s) { return accept(*static_cast<const T*>(s)); };
    fdds::Topic* t = TopicFor<PubSubType>(topic);
    if (t == nullptr) return nullptr;
    auto listener = std::make_unique<CountingListener>([] { return static_cast<void*>(new T()); },
                                                       [](void* s) { delete static_cast<T*>(s); }, erased);
    auto* r = sub_->create_datareader_with_profile(t, profile, listener.get());
    if (r == nullptr) return nullptr;
    readers_.push_back(r);
    listeners_.push_back(std::move(listener));
    return listeners_.back().get();
  }

  fdds::DomainParticipant* raw() const { return p_; }
  const PeerListener& events() const { return listener_; }

 private:
  SecurePeer() = default;

  template <typename PubSubType>
  fdds::Topic* TopicFor(const std::string& name) {
    for (auto* t : topics_) {
      if (t->get_name() == name) return t;
    }
    fdds::TypeSupport type(new PubSubType());
    if (p_->find_type(type.get_type_name()) == nullptr) type.register_type(p_);
    auto* t = p_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t != nullptr) topics_.push_back(t);
    return t;
  }

  PeerListener listener_;
  fdds::DomainParticipant* p_ = nullptr;
  fdds::Publisher* pub_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  std::vector<fdds::Topic*> topics_;
  std::vector<fdds::DataWriter*> writers_;
  std::vector<fdds::DataReader*> readers_;
  std::vector<std::unique_ptr<CountingListener>> listeners_;
};

inline int Matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}

// Waits until pred() or timeout; returns pred().
inline bool WaitFor(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace btrl::testing
