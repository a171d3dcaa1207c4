// DDS-Security end to end on Fast DDS 2.9 (domain 230, shared memory + loopback): identities from
// `btrl pki` authenticate and exchange encrypted samples; a participant without a certificate or
// with a foreign CA's is shut out; Access-Permissions refuses a worker's writer on the weights and
// control topics and a reader-role's reader on weights; expired and revoked certificates are
// refused.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string_view>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/dds_security.h"
#include "services/common/topics.h"
#include "services/pki/pki_directory.h"
#include "tests/security/secure_peer.h"

namespace btrl {
namespace {

namespace fs = std::filesystem;
namespace topics = btrl::dds::topics;
using testing::Matched;
using testing::SecurePeer;
using testing::WaitFor;

constexpr int kDomain = 230;
constexpr double kMatchTimeoutS = 15;
// How long a refused peer is given to (not) match: several SPDP announcements and handshakes.
constexpr double kShutOutS = 4;

class DdsSecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(testing::InitFastDds()) << "cannot load " << BTRL_PROFILES_XML;
    root_ = new fs::path(fs::temp_directory_path() / ("btrl_dds_security_test_" + std::to_string(getpid())));
    fs::remove_all(*root_);
    ASSERT_TRUE(pki::InitPki(Dir(), {}).ok());
    for (auto [name, role, days] : {std::tuple{"learner1", pki::Role::kLearner, 30},
                                    {"worker1", pki::Role::kWorker, 30},
                                    {"reader1", pki::Role::kReader, 30},
                                    {"scheduler1", pki::Role::kScheduler, 30},
                                    {"old", pki::Role::kWorker, 0},
                                    {"gone", pki::Role::kWorker, 30}}) {
      auto e = pki::IssueIdentity(Dir(), name, {role, days});
      ASSERT_TRUE(e.ok()) << e.status();
    }
    ASSERT_TRUE(pki::RevokeIdentity(Dir(), "gone").ok());
    ASSERT_TRUE(pki::InitPki(Foreign(), {}).ok());
    ASSERT_TRUE(pki::IssueIdentity(Foreign(), "spy", {pki::Role::kLearner, 30}).ok());
    ASSERT_TRUE(pki::IssueIdentity(Foreign(), "injector", {pki::Role::kWorker, 30}).ok());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static std::string Dir() { return (*root_ / "sweep").string(); }
  static std::string Foreign() { return (*root_ / "foreign").string(); }

  // A participant with `name`'s identity, after the same checks the service makes.
  static std::unique_ptr<SecurePeer> Secure(const std::string& name) {
    const auto files = dds::LocateSecurityFiles(Dir(), name);
    Status s = dds::VerifySecurityFiles(files);
    EXPECT_TRUE(s.ok()) << s;
    return SecurePeer::Create(kDomain, name, dds::SecurityProperties(files));
  }

  static msg::TransitionBatch Batch(uint64_t seq) {
    msg::TransitionBatch b;
    b.protocol(msg::kProtocolVersion);
    b.worker_id("w");
    b.sequence_number(seq);
    msg::Transition t;
    t.obs(std::vector<float>(10, 0.5f));
    t.action(std::vector<float>(3, 0.1f));
    b.transitions().push_back(t);
    return b;
  }

  // Next to a secure learner and worker exchanging rt/btrl/transitions, `spy` reads and `injector`
  // writes that topic (they may be one participant, or two that match each other): the secure pair
  // matches only each other, the spy gets none of the worker's samples (sequence numbers < 1000)
  // and the learner takes none of the injector's (>= 1000).
  static void ExpectShutOut(SecurePeer* spy, SecurePeer* injector) {
    ASSERT_NE(spy, nullptr);
    ASSERT_NE(injector, nullptr);
    auto learner = Secure("learner1");
    auto worker = Secure("worker1");
    ASSERT_NE(learner, nullptr);
    ASSERT_NE(worker, nullptr);
    auto* got = learner->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
    auto* w = worker->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
    auto* stolen = spy->Reader<msg::TransitionBatchPubSubType>(
        topics::kTransitions, "stream", [](const msg::TransitionBatch& b) { return b.sequence_number() < 1000; });
    auto* injected = injector->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
    ASSERT_TRUE(got && w && stolen && injected);
    ASSERT_TRUE(WaitFor([&] { return Matched(w) >= 1; }, kMatchTimeoutS));
    std::this_thread::sleep_for(std::chrono::duration<double>(kShutOutS));
    EXPECT_EQ(Matched(w), 1) << "the secure writer matched the spy's reader";
    EXPECT_EQ(got->matched.load(), 1) << "the learner's reader matched the injector's writer";
    for (uint64_t i = 0; i < 10; ++i) {
      auto b = Batch(i);
      ASSERT_TRUE(w->write(&b));
      auto x = Batch(1000 + i);
      injected->write(&x);
    }
    ASSERT_TRUE(WaitFor([&] { return got->received.load() >= 10; }, kMatchTimeoutS));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(got->received.load(), 10) << "the learner took samples the injector wrote";
    EXPECT_EQ(stolen->received.load(), 0) << "the spy read the sweep's transitions";
    EXPECT_EQ(learner->events().authorized.load(), 1) << "only the worker authenticates with the learner";
  }

  static fs::path* root_;
};

fs::path* DdsSecurityTest::root_ = nullptr;

TEST_F(DdsSecurityTest, SameCaParticipantsAuthenticateAndExchangeTransitions) {
  auto learner = Secure("learner1");
  auto worker = Secure("worker1");
  ASSERT_NE(learner, nullptr);
  ASSERT_NE(worker, nullptr);
  auto* got = learner->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  auto* w = worker->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  ASSERT_NE(got, nullptr);
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(WaitFor([&] { return Matched(w) == 1; }, kMatchTimeoutS)) << "the secure pair never matched";
  for (uint64_t i = 0; i < 20; ++i) {
    auto b = Batch(i);
    ASSERT_TRUE(w->write(&b));
  }
  EXPECT_TRUE(WaitFor([&] { return got->received.load() == 20; }, kMatchTimeoutS)) << got->received.load();
  EXPECT_GE(learner->events().authorized.load(), 1);
  EXPECT_EQ(learner->events().unauthorized.load(), 0);
}

TEST_F(DdsSecurityTest, ParticipantWithoutCertificateIsShutOut) {
  auto plain = SecurePeer::Create(kDomain, "no certificate", std::nullopt);
  ExpectShutOut(plain.get(), plain.get());
}

TEST_F(DdsSecurityTest, ParticipantWithForeignCaCertificateIsShutOut) {
  // Valid identities, with the roles to read and write transitions, but from another sweep's CA.
  const auto spy_files = dds::LocateSecurityFiles(Foreign(), "spy");
  const auto injector_files = dds::LocateSecurityFiles(Foreign(), "injector");
  ASSERT_TRUE(dds::VerifySecurityFiles(spy_files).ok());
  ASSERT_TRUE(dds::VerifySecurityFiles(injector_files).ok());
  auto spy = SecurePeer::Create(kDomain, "spy", dds::SecurityProperties(spy_files));
  auto injector = SecurePeer::Create(kDomain, "injector", dds::SecurityProperties(injector_files));
  ExpectShutOut(spy.get(), injector.get());
}

TEST_F(DdsSecurityTest, WorkerMayPublishTransitionsButNeverWeightsOrControl) {
  auto worker = Secure("worker1");
  ASSERT_NE(worker, nullptr);
  EXPECT_NE(worker->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream"), nullptr);
  EXPECT_NE(worker->Writer<msg::ActRequestPubSubType>(topics::kActRequest, "stream"), nullptr);
  EXPECT_NE(worker->Writer<msg::EpisodeSummaryPubSubType>(topics::kEpisodeSummary, "control"), nullptr);
  EXPECT_EQ(worker->Writer<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights"), nullptr);
  EXPECT_EQ(worker->Writer<msg::EpisodeAssignmentPubSubType>(topics::kAssign, "control"), nullptr);
  EXPECT_EQ(worker->Writer<msg::RunPlacementPubSubType>(topics::kPlacement, "control"), nullptr);
  EXPECT_EQ(worker->Writer<msg::SweepRequestPubSubType>(topics::kSweepRequest, "control"), nullptr);
  EXPECT_EQ(worker->Writer<msg::ActReplyPubSubType>(topics::kActReply, "stream"), nullptr);
  EXPECT_NE(worker->Reader<msg::EpisodeAssignmentPubSubType>(topics::kAssign, "control"), nullptr);
}

TEST_F(DdsSecurityTest, ReaderRoleReadsStatusButNotWeightsAndWritesNothing) {
  auto scheduler = Secure("scheduler1");
  auto reader = Secure("reader1");
  ASSERT_NE(scheduler, nullptr);
  ASSERT_NE(reader, nullptr);
  EXPECT_EQ(reader->Reader<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights"), nullptr);
  EXPECT_EQ(reader->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream"), nullptr);
  EXPECT_EQ(reader->Writer<msg::WorkerStatusPubSubType>(topics::kWorkerStatus, "status"), nullptr);
  EXPECT_EQ(reader->Writer<msg::SweepRequestPubSubType>(topics::kSweepRequest, "control"), nullptr);
  auto* status = reader->Reader<msg::SweepStatusPubSubType>(topics::kSweepStatus, "status");
  ASSERT_NE(status, nullptr);
  auto* w = scheduler->Writer<msg::SweepStatusPubSubType>(topics::kSweepStatus, "status");
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(WaitFor([&] { return Matched(w) == 1; }, kMatchTimeoutS));
  msg::SweepStatus s;
  s.protocol(msg::kProtocolVersion);
  s.sweep_id(7);
  ASSERT_TRUE(w->write(&s));
  EXPECT_TRUE(WaitFor([&] { return status->received.load() == 1; }, kMatchTimeoutS));
}

// Every writer and reader each role's process creates (services/pki/roles.cc, from the service
// code) is allowed, with the QoS profile the service uses for that topic.
TEST_F(DdsSecurityTest, EachRoleMayCreateEveryEndpointItsProcessUses) {
  using Make = std::function<bool(SecurePeer&, bool writer)>;
  auto make = [](auto type_tag, const char* topic, const char* profile) -> Make {
    using PubSub = decltype(type_tag);
    return [topic, profile](SecurePeer& p, bool writer) {
      return writer ? p.Writer<PubSub>(topic, profile) != nullptr : p.Reader<PubSub>(topic, profile) != nullptr;
    };
  };
  const std::map<std::string, Make> endpoints = {
      {topics::kWorkerStatus, make(msg::WorkerStatusPubSubType(), topics::kWorkerStatus, "status")},
      {topics::kAssign, make(msg::EpisodeAssignmentPubSubType(), topics::kAssign, "control")},
      {topics::kActRequest, make(msg::ActRequestPubSubType(), topics::kActRequest, "stream")},
      {topics::kActReply, make(msg::ActReplyPubSubType(), topics::kActReply, "stream")},
      {topics::kTransitions, make(msg::TransitionBatchPubSubType(), topics::kTransitions, "stream")},
      {topics::kEpisodeSummary, make(msg::EpisodeSummaryPubSubType(), topics::kEpisodeSummary, "control")},
      {topics::kLearnerStatus, make(msg::LearnerStatusPubSubType(), topics::kLearnerStatus, "status")},
      {topics::kPlacement, make(msg::RunPlacementPubSubType(), topics::kPlacement, "control")},
      {topics::kCheckpointUp, make(msg::CheckpointChunkPubSubType(), topics::kCheckpointUp, "bulk")},
      {topics::kCheckpointDown, make(msg::CheckpointChunkPubSubType(), topics::kCheckpointDown, "bulk")},
      {topics::kWeights, make(msg::PolicyWeightsPubSubType(), topics::kWeights, "weights")},
      {topics::kSweepRequest, make(msg::SweepRequestPubSubType(), topics::kSweepRequest, "control")},
      {topics::kSweepReply, make(msg::SweepReplyPubSubType(), topics::kSweepReply, "control")},
      {topics::kSweepStatus, make(msg::SweepStatusPubSubType(), topics::kSweepStatus, "status")},
  };
  for (auto [name, role] : {std::pair{"scheduler1", pki::Role::kScheduler}, {"learner1", pki::Role::kLearner},
                            {"worker1", pki::Role::kWorker}, {"reader1", pki::Role::kReader}}) {
    auto peer = Secure(name);
    ASSERT_NE(peer, nullptr) << name;
    const pki::TopicGrants g = pki::GrantsFor(role);
    for (const auto& t : g.publish) EXPECT_TRUE(endpoints.at(t)(*peer, true)) << name << " writer on " << t;
    for (const auto& t : g.subscribe) EXPECT_TRUE(endpoints.at(t)(*peer, false)) << name << " reader on " << t;
    for (const auto& [t, mk] : endpoints) {
      if (!pki::MayPublish(g, t)) {
        EXPECT_FALSE(mk(*peer, true)) << name << " got a writer on " << t;
      }
      if (!pki::MaySubscribe(g, t)) {
        EXPECT_FALSE(mk(*peer, false)) << name << " got a reader on " << t;
      }
    }
  }
}

// Sniffs the loopback interface (AF_PACKET, needs CAP_NET_RAW) for `marker` while it lives.
class LoopbackSniffer {
 public:
  explicit LoopbackSniffer(std::string marker) : marker_(std::move(marker)) {
    fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval tv{0, 100000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (addr.sll_ifindex == 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      std::vector<char> buf(1 << 16);
      while (!stop_.load()) {
        const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
        if (n <= 0) continue;
        packets_.fetch_add(1);
        if (std::string_view(buf.data(), static_cast<size_t>(n)).find(marker_) != std::string_view::npos) {
          seen_.fetch_add(1);
        }
      }
    });
  }
  ~LoopbackSniffer() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  int seen() const { return seen_.load(); }
  int packets() const { return packets_.load(); }

 private:
  std::string marker_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<int> seen_{0}, packets_{0};
  std::thread thread_;
};

// Over UDP on loopback, a sample's text is on the wire in the clear without security and nowhere
// with it (data_protection_kind ENCRYPT: AES-GCM).
TEST_F(DdsSecurityTest, PayloadsAreEncryptedOnTheWire) {
  const std::string marker = "BTRL-CLEARTEXT-MARKER-7f3a";
  for (bool secure : {false, true}) {
    LoopbackSniffer sniffer(marker);
    if (!sniffer.ok()) GTEST_SKIP() << "no AF_PACKET socket on lo (needs CAP_NET_RAW)";
    auto props = [&](const char* name) -> std::optional<eprosima::fastrtps::rtps::PropertyPolicy> {
      if (!secure) return std::nullopt;
      return dds::SecurityProperties(dds::LocateSecurityFiles(Dir(), name));
    };
    auto learner = SecurePeer::Create(kDomain, "learner1", props("learner1"), /*udp_only=*/true);
    auto worker = SecurePeer::Create(kDomain, "worker1", props("worker1"), /*udp_only=*/true);
    ASSERT_TRUE(learner && worker);
    auto* got = learner->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
    auto* w = worker->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
    ASSERT_TRUE(got && w);
    ASSERT_TRUE(WaitFor([&] { return Matched(w) == 1; }, kMatchTimeoutS)) << "secure " << secure;
    for (uint64_t i = 0; i < 20; ++i) {
      auto b = Batch(i);
      b.worker_id(marker);
      ASSERT_TRUE(w->write(&b));
    }
    ASSERT_TRUE(WaitFor([&] { return got->received.load() == 20; }, kMatchTimeoutS)) << "secure " << secure;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (secure) {
      EXPECT_EQ(sniffer.seen(), 0) << "the marker crossed loopback in the clear with security on";
    } else {
      EXPECT_GE(sniffer.seen(), 20) << "the sniffer missed the plain samples (" << sniffer.packets() << " packets)";
    }
  }
}

TEST_F(DdsSecurityTest, ExpiredCertificateIsRefused) {
  const auto files = dds::LocateSecurityFiles(Dir(), "old");
  Status s = dds::VerifySecurityFiles(files);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("expired"), std::string::npos) << s;
  // Without our check, Fast DDS's PKI-DH refuses it too: no participant.
  EXPECT_EQ(SecurePeer::Create(kDomain, "old", dds::SecurityProperties(files)), nullptr);
}

TEST_F(DdsSecurityTest, RevokedCertificateIsRefusedInTheHandshake) {
  const auto files = dds::LocateSecurityFiles(Dir(), "gone");
  Status s = dds::VerifySecurityFiles(files);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("revoked"), std::string::npos) << s;
  // With the CRL Fast DDS refuses its own revoked identity...
  EXPECT_EQ(SecurePeer::Create(kDomain, "gone", dds::SecurityProperties(files)), nullptr);
  // ...and a revoked host that leaves the CRL out is refused by every peer that has it.
  auto gone = SecurePeer::Create(kDomain, "gone", dds::SecurityProperties(files, /*with_crl=*/false));
  ASSERT_NE(gone, nullptr);
  auto learner = Secure("learner1");
  ASSERT_NE(learner, nullptr);
  auto* got = learner->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  auto* injected = gone->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  ASSERT_TRUE(got && injected);
  EXPECT_TRUE(WaitFor([&] { return learner->events().unauthorized.load() >= 1; }, kMatchTimeoutS))
      << "the learner never reported an authentication failure";
  std::this_thread::sleep_for(std::chrono::duration<double>(1.0));
  EXPECT_EQ(Matched(injected), 0);
  auto b = Batch(1);
  injected->write(&b);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(got->received.load(), 0);
  EXPECT_EQ(learner->events().authorized.load(), 0);
}

TEST_F(DdsSecurityTest, MissingFilesAreNamed) {
  auto files = dds::LocateSecurityFiles(Dir(), "nobody");
  Status s = dds::CheckSecurityFilesExist(files);
  ASSERT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find(Dir() + "/identities/nobody/cert.pem"), std::string::npos) << s;
  EXPECT_NE(s.message().find("btrl pki issue"), std::string::npos) << s;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const size_t defaults = qos.properties().properties().size();
  Status e = dds::EnableSecurity((*root_ / "absent").string(), "learner1", &qos);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("ca.cert.pem"), std::string::npos) << e;
  EXPECT_EQ(qos.properties().properties().size(), defaults) << "a refused identity changed the QoS";
  ASSERT_TRUE(dds::EnableSecurity(Dir(), "learner1", &qos).ok());
  EXPECT_EQ(qos.properties().properties().size(), defaults + 10);
}

}  // namespace
}  // namespace btrl
