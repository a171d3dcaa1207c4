// The QoS profiles on a real Fast DDS participant pair (shared memory / loopback, own domain).
#include "services/common/dds.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/topics.h"

namespace btrl::dds {
namespace {

// Domains 180..189: the service scripts use 100..177 and 190..229.
DdsOptions TestOptions(const char* name) {
  DdsOptions o;
  o.domain_id = 180 + static_cast<int>(getpid() % 10);
  o.name = name;
  return o;
}

// Collects the distinct keys a reader saw, so a test can wait for a count.
class KeySet {
 public:
  void Add(const std::string& k) {
    std::lock_guard<std::mutex> l(mu_);
    keys_.insert(k);
    cv_.notify_all();
  }
  size_t WaitFor(size_t n, double seconds) {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return keys_.size() >= n; });
    return keys_.size();
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::set<std::string> keys_;
};

template <typename W>
void WaitMatched(const W& w) {
  for (int i = 0; i < 500 && w.matched() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(w.matched(), 0) << "the reader was not discovered";
}

TEST(DdsProfilesTest, StatusReachesTheReaderFromMoreThanTenInstances) {
  auto sub = Participant::Create(TestOptions("status-reader"));
  auto pub = Participant::Create(TestOptions("status-writer"));
  ASSERT_TRUE(sub.ok() && pub.ok());
  KeySet seen;
  ASSERT_TRUE((*sub)->MakeReader<msg::WorkerStatusPubSubType>(
                     topics::kWorkerStatus, "status",
                     [&](const msg::WorkerStatus& s, const auto&) { seen.Add(s.worker_id().to_string()); })
                  .ok());
  auto w = (*pub)->MakeWriter<msg::WorkerStatusPubSubType>(topics::kWorkerStatus, "status");
  ASSERT_TRUE(w.ok());
  WaitMatched(*w);
  constexpr int kWorkers = 40;  // Fast DDS keeps 10 instances per endpoint unless told otherwise
  for (int i = 0; i < kWorkers; ++i) {
    msg::WorkerStatus s;
    s.worker_id("worker-" + std::to_string(i));
    ASSERT_TRUE(w->Write(s)) << i;
  }
  EXPECT_EQ(seen.WaitFor(kWorkers, 10), static_cast<size_t>(kWorkers));
}

TEST(DdsProfilesTest, WeightsOfManyRunsAllArrive) {
  auto sub = Participant::Create(TestOptions("weights-reader"));
  auto pub = Participant::Create(TestOptions("weights-writer"));
  ASSERT_TRUE(sub.ok() && pub.ok());
  KeySet seen;
  ASSERT_TRUE((*sub)->MakeReader<msg::PolicyWeightsPubSubType>(
                     topics::kWeights, "weights",
                     [&](const msg::PolicyWeights& p, const auto&) { seen.Add(std::to_string(p.run_id())); })
                  .ok());
  auto w = (*pub)->MakeWriter<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights");
  ASSERT_TRUE(w.ok());
  WaitMatched(*w);
  constexpr int kRuns = 25;
  msg::PolicyWeights p;
  p.actor(std::vector<float>(70000, 0.5f));  // ~0.3 MB, fragmented
  for (int i = 0; i < kRuns; ++i) {
    p.run_id(i + 1);
    ASSERT_TRUE(w->Write(p)) << i;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(seen.WaitFor(kRuns, 15), static_cast<size_t>(kRuns));
}

// Action replies addressed to two workers: each worker's filtered reader gets its own and nothing
// else, while a reader without a filter still gets every one.
TEST(DdsFilterTest, AReaderWhereGetsOnlyTheSamplesAddressedToIt) {
  auto learner = Participant::Create(TestOptions("filter-writer"));
  auto workers = Participant::Create(TestOptions("filter-readers"));
  auto tap = Participant::Create(TestOptions("filter-tap"));
  ASSERT_TRUE(learner.ok() && workers.ok() && tap.ok());
  KeySet got_a, got_b, got_all;
  auto key = [](const msg::ActReply& r) { return r.worker_id().to_string() + "/" + std::to_string(r.step()); };
  ASSERT_TRUE((*workers)->MakeReaderWhere<msg::ActReplyPubSubType>(
                     topics::kActReply, "rpc", "worker_id", "host/worker-a",
                     [&](const msg::ActReply& r, const auto&) { got_a.Add(key(r)); })
                  .ok());
  ASSERT_TRUE((*workers)->MakeReaderWhere<msg::ActReplyPubSubType>(
                     topics::kActReply, "rpc", "worker_id", "host/worker-b",
                     [&](const msg::ActReply& r, const auto&) { got_b.Add(key(r)); })
                  .ok());
  ASSERT_TRUE((*tap)->MakeReader<msg::ActReplyPubSubType>(
                     topics::kActReply, "rpc", [&](const msg::ActReply& r, const auto&) { got_all.Add(key(r)); })
                  .ok());
  auto w = (*learner)->MakeWriter<msg::ActReplyPubSubType>(topics::kActReply, "rpc");
  ASSERT_TRUE(w.ok());
  for (int i = 0; i < 500 && w->matched() < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(w->matched(), 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the readers' filters reach the writer
  for (int i = 0; i < 9; ++i) {
    msg::ActReply r;
    r.step(i);
    r.worker_id(i % 3 == 0 ? "host/worker-a" : i % 3 == 1 ? "host/worker-b" : "host/worker-a2");
    ASSERT_TRUE(w->Write(r)) << i;
  }
  EXPECT_EQ(got_all.WaitFor(9, 10), 9u);
  EXPECT_EQ(got_a.WaitFor(3, 5), 3u);
  EXPECT_EQ(got_b.WaitFor(3, 5), 3u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // nothing else comes
  EXPECT_EQ(got_a.WaitFor(4, 0), 3u);  // not host/worker-a2's: the member must equal the value
  EXPECT_EQ(got_b.WaitFor(4, 0), 3u);
}

TEST(DdsFilterTest, AFilterOnAMemberNobodyRegisteredIsRefusedByName) {
  auto p = Participant::Create(TestOptions("filter-unknown"));
  ASSERT_TRUE(p.ok());
  Status st = (*p)->MakeReaderWhere<msg::ActReplyPubSubType>(topics::kActReply, "rpc", "learner_id", "x",
                                                             [](const msg::ActReply&, const auto&) {});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("learner_id"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("not a member registered"), std::string::npos) << st.message();
}

// A worker status written by `pub` reaches a reader of `sub` (within 5 s of matching, 10 s to arrive).
void ExpectStatusArrives(Participant& sub, Participant& pub, const std::string& id) {
  auto seen = std::make_shared<KeySet>();  // the reader outlives this call
  ASSERT_TRUE(sub.MakeReader<msg::WorkerStatusPubSubType>(
                     topics::kWorkerStatus, "status",
                     [seen](const msg::WorkerStatus& s, const auto&) { seen->Add(s.worker_id().to_string()); })
                  .ok());
  auto w = pub.MakeWriter<msg::WorkerStatusPubSubType>(topics::kWorkerStatus, "status");
  ASSERT_TRUE(w.ok());
  WaitMatched(*w);
  msg::WorkerStatus s;
  s.worker_id(id);
  ASSERT_TRUE(w->Write(s));
  EXPECT_EQ(seen->WaitFor(1, 10), 1u);
}

TEST(DiscoveryServersTest, ParsesAListOfAddressesWithTheirServerIds) {
  auto servers = ParseDiscoveryServers("10.0.0.1:11811,192.168.5.20:14520");
  ASSERT_TRUE(servers.ok()) << servers.status().message();
  ASSERT_EQ(servers->size(), 2u);
  EXPECT_EQ((*servers)[0].id, 0);
  EXPECT_EQ((*servers)[0].ip, "10.0.0.1");
  EXPECT_EQ((*servers)[0].port, 11811);
  EXPECT_EQ((*servers)[1].id, 1);
  EXPECT_EQ((*servers)[1].ip, "192.168.5.20");
  EXPECT_EQ((*servers)[1].port, 14520);
}

TEST(DiscoveryServersTest, RefusesEntriesThatAreNotIpv4AndPortNamingThem) {
  for (const char* bad : {"10.0.0.1", "10.0.0.1:", "10.0.0.1:0", "10.0.0.1:65536", "10.0.0.1:11811x",
                          "server:11811", "10.0.0.300:11811", "10.0.0.1:11811,", ",10.0.0.1:11811"}) {
    auto servers = ParseDiscoveryServers(bad);
    ASSERT_FALSE(servers.ok()) << bad;
    EXPECT_EQ(servers.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(servers.status().message().find("expected IPv4:PORT"), std::string::npos) << servers.status().message();
  }
  auto servers = ParseDiscoveryServers("10.0.0.1:11811,host:1");
  ASSERT_FALSE(servers.ok());
  EXPECT_NE(servers.status().message().find("'host:1' (entry 1"), std::string::npos) << servers.status().message();
}

TEST(DiscoveryServersTest, TheEnvironmentNamesTheServersOnlyWhenTheOptionsDoNot) {
  setenv(kDiscoveryServerEnv, "10.1.1.1:11811", 1);
  DdsOptions o;
  EXPECT_EQ(WithDiscoveryFromEnvironment(o).discovery_servers, "10.1.1.1:11811");
  o.discovery_servers = "10.2.2.2:11811";
  EXPECT_EQ(WithDiscoveryFromEnvironment(o).discovery_servers, "10.2.2.2:11811");
  unsetenv(kDiscoveryServerEnv);
  EXPECT_EQ(WithDiscoveryFromEnvironment(DdsOptions()).discovery_servers, "");
}

// Domains 60..64 for the discovery-server cases (tests/multihost uses 65..79).
DdsOptions ClientOptions(const char* name, int port) {
  DdsOptions o;
  o.domain_id = 60 + static_cast<int>(getpid() % 5);
  o.name = name;
  o.discovery_servers = "127.0.0.1:" + std::to_string(port);
  o.discovery_timeout_s = 5;
  return o;
}
// Below 7400, where no DDS domain puts its ports.
int TestPort() { return 5000 + 2 * static_cast<int>(getpid() % 1000); }

TEST(DiscoveryServersTest, AServerThatDoesNotAnswerFailsNamingItsAddressAfterTheTimeout) {
  const int port = TestPort();  // nothing listens there
  DdsOptions o = ClientOptions("lonely-client", port);
  o.discovery_timeout_s = 1.5;
  const auto t0 = std::chrono::steady_clock::now();
  auto p = Participant::Create(o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(p.status().message().find("no DDS discovery server answered within 1.5 s at 127.0.0.1:" +
                                      std::to_string(port)),
            std::string::npos)
      << p.status().message();
  EXPECT_GE(took, 1.4);
  EXPECT_LT(took, 5.0);
}

// A SERVER participant like `fastdds discovery -i 0 -l 127.0.0.1 -p PORT`, made here so the test
// needs no other process.
class LocalServer {
 public:
  explicit LocalServer(int port) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::DomainParticipantQos qos;
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, qos.wire_protocol().prefix);
    eprosima::fastrtps::rtps::Locator_t locator;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, "127.0.0.1");
    locator.port = static_cast<uint32_t>(port);
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(locator);
    server_ = fdds::DomainParticipantFactory::get_instance()->create_participant(0, qos);
  }
  ~LocalServer() {
    if (server_ != nullptr) eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(server_);
  }
  bool ok() const { return server_ != nullptr; }

 private:
  eprosima::fastdds::dds::DomainParticipant* server_ = nullptr;
};

TEST(DiscoveryServersTest, ClientsOfOneServerFindEachOtherAndExchangeData) {
  const int port = TestPort() + 1;
  LocalServer server(port);
  ASSERT_TRUE(server.ok());
  auto sub = Participant::Create(ClientOptions("ds-reader", port));
  auto pub = Participant::Create(ClientOptions("ds-writer", port));
  ASSERT_TRUE(sub.ok()) << sub.status().message();
  ASSERT_TRUE(pub.ok()) << pub.status().message();
  ExpectStatusArrives(**sub, **pub, "through-the-server");
}

TEST(DiscoveryServersTest, ABadServerListIsRefusedBeforeAnythingIsCreated) {
  DdsOptions o = ClientOptions("bad-list", 11811);
  o.discovery_servers = "localhost:11811";
  auto p = Participant::Create(o);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.status().message().find("'localhost:11811'"), std::string::npos) << p.status().message();
}

TEST(DiscoveryServersTest, ARemoteServerWithTheLoopbackOnlyProfileIsRefused) {
  DdsOptions o = ClientOptions("local-profile", 11811);
  o.discovery_servers = "10.9.9.9:11811";
  auto p = Participant::Create(o);  // btrl_local
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.status().message().find("use --dds-profile btrl_net"), std::string::npos) << p.status().message();
}

TEST(PeersTest, ParsesAddressesAndRefusesOthersNamingTheEntry) {
  auto peers = ParsePeers("10.0.0.1,192.168.5.20");
  ASSERT_TRUE(peers.ok()) << peers.status().message();
  EXPECT_EQ(*peers, (std::vector<std::string>{"10.0.0.1", "192.168.5.20"}));
  for (const char* bad : {"", "10.0.0.1:7410", "host", "10.0.0.300", "10.0.0.1,", ",10.0.0.1"}) {
    auto p = ParsePeers(bad);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_NE(p.status().message().find("expected an IPv4 address"), std::string::npos) << p.status().message();
  }
  auto p = ParsePeers("10.0.0.1,node2");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("'node2' (entry 1"), std::string::npos) << p.status().message();
}

TEST(PeersTest, TheEnvironmentNamesThePeersOnlyWhenTheOptionsDoNot) {
  setenv(kPeersEnv, "10.1.1.1", 1);
  DdsOptions o;
  EXPECT_EQ(WithDiscoveryFromEnvironment(o).peers, "10.1.1.1");
  o.peers = "10.2.2.2";
  EXPECT_EQ(WithDiscoveryFromEnvironment(o).peers, "10.2.2.2");
  unsetenv(kPeersEnv);
  EXPECT_EQ(WithDiscoveryFromEnvironment(DdsOptions()).peers, "");
}

TEST(PeersTest, PeersAndADiscoveryServerTogetherAreRefused) {
  DdsOptions o = TestOptions("both");
  o.peers = "127.0.0.1";
  o.discovery_servers = "127.0.0.1:11811";
  auto p = Participant::Create(o);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.status().message().find("two ways to discover"), std::string::npos) << p.status().message();
}

TEST(PeersTest, ARemotePeerWithTheLoopbackOnlyProfileIsRefused) {
  DdsOptions o = TestOptions("local-peer");
  o.peers = "10.9.9.9";
  auto p = Participant::Create(o);  // btrl_local
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("DDS peer 10.9.9.9 is not this host"), std::string::npos)
      << p.status().message();
}

// Unicast announcements to 127.0.0.1: both participants find each other and exchange data
// (tests/multihost/netns_sweep.sh --secure runs a sweep this way with multicast switched off).
TEST(PeersTest, ParticipantsAnnouncedByUnicastFindEachOtherAndExchangeData) {
  DdsOptions o = TestOptions("peer-reader");
  o.participant_profile = "btrl_udp";
  o.peers = "127.0.0.1";
  auto sub = Participant::Create(o);
  o.name = "peer-writer";
  auto pub = Participant::Create(o);
  ASSERT_TRUE(sub.ok()) << sub.status().message();
  ASSERT_TRUE(pub.ok()) << pub.status().message();
  ExpectStatusArrives(**sub, **pub, "by-unicast");
}

}  // namespace
}  // namespace btrl::dds
