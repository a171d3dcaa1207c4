// The same-host action channel (local_channel.h): message encoding, the socket's message
// boundaries, timeouts and a peer that goes away, and who may listen where.
#include "services/common/local_channel.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <string>

#include "idl/dds/btrlPubSubTypes.h"

namespace btrl::dds {
namespace {

using Received = LocalConnection::Received;

msg::ActRequest Request() {
  msg::ActRequest r;
  r.protocol(msg::kProtocolVersion);
  r.worker_id("vm/worker-3");
  r.learner_id("vm/learner");
  r.lease_id(41);
  r.run_id(7);
  r.run_epoch(2);
  r.step(5);
  r.obs({0.5f, -1.25f, 3.0f});
  return r;
}

// A path of this test's own: the process id keeps parallel runs of the test apart.
std::string TestPath(const std::string& name) {
  auto p = LocalChannelPath(/*domain_id=*/188, "local_channel_test/" + name + "/" + std::to_string(getpid()));
  EXPECT_TRUE(p.ok()) << p.status().message();
  return p.ok() ? *p : "";
}

TEST(LocalChannelTest, EncodesAndDecodesTheIdlTypes) {
  const msg::ActRequest in = Request();
  const std::string bytes = Encode<msg::ActRequestPubSubType>(in);
  ASSERT_FALSE(bytes.empty());
  msg::ActRequest out;
  ASSERT_TRUE(Decode<msg::ActRequestPubSubType>(bytes, &out));
  EXPECT_EQ(out.worker_id().to_string(), "vm/worker-3");
  EXPECT_EQ(out.learner_id().to_string(), "vm/learner");
  EXPECT_EQ(out.lease_id(), 41u);
  EXPECT_EQ(out.run_epoch(), 2u);
  EXPECT_EQ(out.step(), 5);
  EXPECT_EQ(out.obs(), std::vector<float>({0.5f, -1.25f, 3.0f}));
  // Truncated bytes, and none, are not a message.
  EXPECT_FALSE(Decode<msg::ActRequestPubSubType>(std::string_view(bytes).substr(0, bytes.size() / 2), &out));
  EXPECT_FALSE(Decode<msg::ActRequestPubSubType>("", &out));
}

TEST(LocalChannelTest, DecodeRefusesASequenceBeyondItsBound) {
  msg::ActRequest none = Request();
  none.obs({});
  msg::ActRequest one = Request();
  one.obs({9.0f});
  const std::string a = Encode<msg::ActRequestPubSubType>(none);
  std::string b = Encode<msg::ActRequestPubSubType>(one);
  // The first byte where they differ is the observation's length field (0 against 1).
  size_t at = 0;
  while (at < a.size() && a[at] == b[at]) ++at;
  ASSERT_LT(at + 4, b.size());
  ASSERT_EQ(b[at], 1);
  const uint32_t beyond = 100000;  // its bound is 256
  std::memcpy(b.data() + at, &beyond, 4);
  msg::ActRequest back;
  EXPECT_FALSE(Decode<msg::ActRequestPubSubType>(b, &back));
}

TEST(LocalChannelTest, CarriesWholeMessagesBothWays) {
  const std::string path = TestPath("both-ways");
  auto listener = LocalListener::Listen(path);
  ASSERT_TRUE(listener.ok()) << listener.status().message();
  auto worker = LocalConnection::Connect(path);
  ASSERT_TRUE(worker.ok()) << worker.status().message();
  std::optional<LocalConnection> slot = listener->Accept(1000);
  ASSERT_TRUE(slot.has_value());

  std::string got;
  EXPECT_EQ(slot->Receive(&got, 0), Received::kTimeout);  // nothing sent yet
  ASSERT_TRUE(worker->Send("first"));
  ASSERT_TRUE(worker->Send("second, longer"));
  ASSERT_EQ(slot->Receive(&got, 1000), Received::kMessage);
  EXPECT_EQ(got, "first");  // message boundaries are kept
  ASSERT_EQ(slot->Receive(&got, 1000), Received::kMessage);
  EXPECT_EQ(got, "second, longer");
  ASSERT_TRUE(slot->Send(std::string(60000, 'r')));
  ASSERT_EQ(worker->Receive(&got, 1000), Received::kMessage);
  EXPECT_EQ(got.size(), 60000u);

  EXPECT_FALSE(worker->Send(std::string(kLocalMaxMessage + 1, 'x')));  // too large: DDS instead
  EXPECT_FALSE(worker->Send(""));
  // A peer that sends more than the largest message is cut off.
  const std::string over(kLocalMaxMessage + 10, 'o');
  ASSERT_EQ(send(worker->fd(), over.data(), over.size(), 0), static_cast<ssize_t>(over.size()));
  EXPECT_EQ(slot->Receive(&got, 1000), Received::kClosed);

  slot->Close();
  EXPECT_EQ(worker->Receive(&got, 1000), Received::kClosed);
  EXPECT_FALSE(worker->Send("after the learner went away"));
}

TEST(LocalChannelTest, OneLiveListenerPerPathAndTheFileGoesWithIt) {
  const std::string path = TestPath("one-listener");
  {
    auto first = LocalListener::Listen(path);
    ASSERT_TRUE(first.ok()) << first.status().message();
    auto second = LocalListener::Listen(path);
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.status().code(), StatusCode::kAlreadyExists);
    EXPECT_NE(second.status().message().find(path), std::string::npos) << second.status().message();
  }
  EXPECT_NE(access(path.c_str(), F_OK), 0) << "the listener's socket file outlived it";
  EXPECT_FALSE(LocalConnection::Connect(path).ok());
}

TEST(LocalChannelTest, ReplacesTheSocketFileOfADeadProcess) {
  const std::string path = TestPath("stale");
  // What a SIGKILLed learner leaves: a bound socket file nobody listens on.
  int fd = socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  close(fd);
  ASSERT_EQ(access(path.c_str(), F_OK), 0);
  EXPECT_FALSE(LocalConnection::Connect(path).ok());
  auto listener = LocalListener::Listen(path);
  ASSERT_TRUE(listener.ok()) << listener.status().message();
  EXPECT_TRUE(LocalConnection::Connect(path).ok());
}

TEST(LocalChannelTest, OnlyTheOneHostProfileWithoutSecurity) {
  DdsOptions o;
  o.participant_profile = "btrl_local";
  if (std::getenv("BTRL_DDS_SECURITY") == nullptr) {
    EXPECT_TRUE(LocalChannelAllowed(o));
  }
  o.security_dir = "/some/pki";
  EXPECT_FALSE(LocalChannelAllowed(o));
  o.security_dir.clear();
  o.participant_profile = "btrl_udp";  // network namespaces: every message on the network
  EXPECT_FALSE(LocalChannelAllowed(o));
  o.participant_profile = "btrl_net";
  EXPECT_FALSE(LocalChannelAllowed(o));
}

TEST(LocalChannelTest, PathsDifferByDomainAndLearner) {
  auto a = LocalChannelPath(1, "host/learner");
  auto b = LocalChannelPath(2, "host/learner");
  auto c = LocalChannelPath(1, "host/learner-2");
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_NE(*a, *b);
  EXPECT_NE(*a, *c);
  EXPECT_EQ(*a, *LocalChannelPath(1, "host/learner"));
  EXPECT_EQ(a->rfind("/tmp/btrl-" + std::to_string(getuid()) + "/", 0), 0u) << *a;
}

}  // namespace
}  // namespace btrl::dds
