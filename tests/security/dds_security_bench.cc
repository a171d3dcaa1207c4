// The cost of DDS-Security on the sweep's hot path: TransitionBatch samples of 64 transitions of
// ~100 bytes (obs 10, action 3, next_obs 10 floats: what a worker acting on a weight snapshot
// sends) from a worker process to a learner process on rt/btrl/transitions with btrl's "stream"
// QoS (reliable, keep-all), over shared memory + loopback on DDS domain 231, first without and
// then with security (PKI-DH, Access-Permissions, AES-GCM on data and submessages).
//
// Prints one line per mode: samples/s, transitions/s and MB/s at the reader, and fails if a
// mode delivers nothing or loses samples.
//
// usage: dds_security_bench [--samples N] [--reps R] [--udp]   (default 20000 samples per run, 1
// run per mode; with R > 1 the modes alternate R times; --udp: UDP on loopback, no shared memory)
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/dds_security.h"
#include "services/common/topics.h"
#include "services/pki/pki_directory.h"
#include "tests/security/secure_peer.h"

namespace btrl {
namespace {

namespace fs = std::filesystem;
namespace topics = btrl::dds::topics;
using testing::SecurePeer;

constexpr int kDomain = 231;
constexpr int kBatch = 64;
constexpr int64_t kWindow = 256;  // samples in flight before the writer waits for acknowledgements
bool g_udp_only = false;          // --udp: UDPv4 on 127.0.0.1 only, as between hosts (no shared memory)

std::optional<eprosima::fastrtps::rtps::PropertyPolicy> Security(const std::string& dir, const std::string& name) {
  if (dir.empty()) return std::nullopt;
  return dds::SecurityProperties(dds::LocateSecurityFiles(dir, name));
}

msg::TransitionBatch Batch(uint64_t seq) {
  msg::TransitionBatch b;
  b.protocol(msg::kProtocolVersion);
  b.worker_id("bench-worker");
  b.run_id(1);
  b.episode(static_cast<int64_t>(seq));
  b.sequence_number(seq);
  for (int i = 0; i < kBatch; ++i) {
    msg::Transition t;
    t.index(i);
    t.obs(std::vector<float>(10, 0.25f * i));
    t.action(std::vector<float>(3, -0.5f));
    t.reward(1.0);
    t.next_obs(std::vector<float>(10, 0.25f * (i + 1)));
    t.terminal(i == kBatch - 1);
    b.transitions().push_back(t);
  }
  return b;
}

// The learner process: counts samples, reports "received seconds" on `fd` once `n` arrived (or
// after a 60 s limit).
int Learner(const std::string& dir, int64_t n, int fd) {
  if (!testing::InitFastDds()) return 3;
  auto peer = SecurePeer::Create(kDomain, "bench learner", Security(dir, "learner"), g_udp_only);
  if (!peer) return 4;
  auto* got = peer->Reader<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  if (got == nullptr) return 5;
  const char ready = 'r';
  if (write(fd, &ready, 1) != 1) return 6;
  testing::WaitFor([&] { return got->received.load() >= 1; }, 60);
  const auto t0 = std::chrono::steady_clock::now();  // at the first sample
  testing::WaitFor([&] { return got->received.load() >= n; }, 60);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char line[128];
  const int len = std::snprintf(line, sizeof line, "%lld %.6f\n", static_cast<long long>(got->received.load()), s);
  if (write(fd, line, len) != len) return 7;
  // Stay until the writer is done so that its last samples are acknowledged.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

struct Child {
  pid_t pid = -1;
  int go_fd = -1;      // parent -> child: one byte starts it
  int report_fd = -1;  // child -> parent: 'r' when ready, then "received seconds"
};

// Forks a learner child that waits for the go byte before touching DDS. Called before this
// process makes any DDS entity, so no child inherits Fast DDS's threads.
Child SpawnLearner(const std::string& dir, int64_t n) {
  int go[2], report[2];
  if (pipe(go) != 0 || pipe(report) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(go[1]);
    close(report[0]);
    char c;
    if (read(go[0], &c, 1) != 1) _exit(0);  // the parent gave up
    _exit(Learner(dir, n, report[1]));
  }
  close(go[0]);
  close(report[1]);
  return {pid, go[1], report[0]};
}

// One mode: the learner child `c` and this process as the worker. Returns false on failure.
bool RunMode(const char* label, const std::string& dir, int64_t n, Child c) {
  const char go = 'g';
  char ready = 0;
  if (write(c.go_fd, &go, 1) != 1 || read(c.report_fd, &ready, 1) != 1) {
    std::fprintf(stderr, "%s: the learner process did not start\n", label);
    return false;
  }
  auto peer = SecurePeer::Create(kDomain, "bench worker", Security(dir, "worker"), g_udp_only);
  auto* w = peer ? peer->Writer<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream") : nullptr;
  if (w == nullptr) {
    std::fprintf(stderr, "%s: cannot create the worker's writer\n", label);
    kill(c.pid, SIGKILL);
    waitpid(c.pid, nullptr, 0);
    return false;
  }
  testing::WaitFor([&] { return testing::Matched(w) == 1; }, 30);
  msg::TransitionBatch b = Batch(0);
  const size_t bytes = msg::TransitionBatchPubSubType().getSerializedSizeProvider(&b)();
  // A bounded window of unacknowledged samples, as a worker batching transitions would keep:
  // blasting a keep-all reliable stream instead overflows the reader's transport queues and the
  // figure becomes one of NACK-driven repair under load, not of encryption.
  int64_t refused = 0;
  for (int64_t i = 0; i < n; ++i) {
    b.sequence_number(static_cast<uint64_t>(i));
    while (!w->write(&b)) ++refused;  // keep-all history full: wait for acknowledgements
    if ((i + 1) % kWindow == 0) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  }
  char line[128] = {0};
  ssize_t got = 0, r;
  while (got < static_cast<ssize_t>(sizeof line) - 1 && (r = read(c.report_fd, line + got, sizeof line - 1 - got)) > 0) {
    got += r;
  }
  close(c.report_fd);
  close(c.go_fd);
  int status = 0;
  waitpid(c.pid, &status, 0);
  long long received = 0;
  double s = 0;
  if (std::sscanf(line, "%lld %lf", &received, &s) != 2 || s <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s: the learner reported '%s' (exit %d)\n", label, line, WEXITSTATUS(status));
    return false;
  }
  // The clock starts at the first sample: rate over the remaining received - 1.
  const double rate = static_cast<double>(received - 1) / s;
  std::printf("%-7s %lld samples of %zu B (%d transitions) in %.3f s: %.0f samples/s, %.0f transitions/s, "
              "%.1f MB/s (writer retried %lld times on a full history)\n",
              label, received, bytes, kBatch, s, rate, rate * kBatch, rate * static_cast<double>(bytes) / 1e6,
              static_cast<long long>(refused));
  if (received < n) {
    std::fprintf(stderr, "%s: only %lld of %lld samples arrived\n", label, received, static_cast<long long>(n));
    return false;
  }
  return true;
}

}  // namespace
}  // namespace btrl

int main(int argc, char** argv) {
  int64_t n = 20000;
  int reps = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--samples") == 0 && i + 1 < argc) {
      n = std::atoll(argv[++i]);
    } else if (std::strcmp(argv[i], "--udp") == 0) {
      btrl::g_udp_only = true;
    } else if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
      reps = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--samples N] [--reps R] [--udp]\n", argv[0]);
      return 2;
    }
  }
  if (n < 2 || reps < 1) {
    std::fprintf(stderr, "--samples must be >= 2 and --reps >= 1\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("btrl_dds_security_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  btrl::Status s = btrl::pki::InitPki(dir.string(), {});
  if (s.ok()) s = btrl::pki::IssueIdentity(dir.string(), "learner", {btrl::pki::Role::kLearner, 1}).status();
  if (s.ok()) s = btrl::pki::IssueIdentity(dir.string(), "worker", {btrl::pki::Role::kWorker, 1}).status();
  if (!s.ok()) {
    std::fprintf(stderr, "cannot make the bench's PKI: %s\n", s.ToString().c_str());
    return 1;
  }
  // Plain and secure alternate `reps` times, so a change in the machine's load hits both. All
  // learners are forked before this process makes any DDS entity.
  std::vector<btrl::Child> children;
  for (int r = 0; r < 2 * reps; ++r) children.push_back(btrl::SpawnLearner(r % 2 == 0 ? "" : dir.string(), n));
  for (const auto& c : children) {
    if (c.pid < 0) {
      std::fprintf(stderr, "cannot start the bench's processes\n");
      return 1;
    }
  }
  if (!btrl::testing::InitFastDds()) {
    std::fprintf(stderr, "cannot load %s\n", BTRL_PROFILES_XML);
    return 1;
  }
  bool plain = true, secure = true;
  for (int r = 0; r < 2 * reps; ++r) {
    if (r % 2 == 0) {
      plain = btrl::RunMode("plain", "", n, children[r]) && plain;
    } else {
      secure = btrl::RunMode("secure", dir.string(), n, children[r]) && secure;
    }
  }
  fs::remove_all(dir);
  return plain && secure ? 0 : 1;
}
