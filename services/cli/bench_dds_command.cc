// `btrl bench-dds`: the DDS figures the service depends on, measured between two processes on this
// host with btrl's QoS profiles (deploy/dds/btrl_profiles.xml):
//   - transitions/s from a worker-like writer to a learner-like reader on rt/btrl/transitions,
//     batched (1, 64, 512 per sample), with loss and duplicates counted by sequence number;
//   - the round trip of one central-inference action (ActRequest -> ActReply), p50/p99;
//   - policy-weight delivery latency (a 256x256 actor, ~0.3 MB) publish -> take, p50/p99.
// The reader side is a forked child, or with --reader-command any command that runs
// `btrl bench-dds --role reader` elsewhere (another host, a network namespace) and whose stdout
// carries the reader's report back. Weight latency compares two wall clocks: across hosts it is
// only as good as their synchronisation (one machine's namespaces share one clock).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "services/common/topics.h"

namespace btrl::cli {
namespace {

namespace msg = btrl::msg;
namespace topics = btrl::dds::topics;

double Pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

// The reader side: counts transitions, answers action requests, timestamps weights. Reports on
// the pipe: per phase "received duplicates" and at the end the weight latencies.
int Reader(const dds::DdsOptions& d, int report_fd) {
  auto p = dds::Participant::Create(d);
  if (!p.ok()) return FailWith("bench-dds reader", p.status());
  auto reply_w = (*p)->MakeWriter<msg::ActReplyPubSubType>(topics::kActReply, "rpc");
  if (!reply_w.ok()) return 1;
  std::mutex mu;
  std::condition_variable cv;
  uint64_t received = 0, dups = 0, next_seq = 0, phase_end = 0;
  std::vector<double> weight_ms;
  bool done = false;
  auto w = *reply_w;
  Status s1 = (*p)->MakeReader<msg::TransitionBatchPubSubType>(
      topics::kTransitions, "stream", [&](const msg::TransitionBatch& b, const auto&) {
        std::lock_guard<std::mutex> l(mu);
        if (b.episode() < 0) {  // end of a phase / of the bench
          phase_end = b.sequence_number();
          done = b.episode() == -2;
          cv.notify_all();
          return;
        }
        if (b.sequence_number() < next_seq) ++dups;
        next_seq = std::max(next_seq, b.sequence_number() + 1);
        received += b.transitions().size();
      });
  Status s2 = (*p)->MakeReader<msg::ActRequestPubSubType>(
      topics::kActRequest, "rpc", [&](const msg::ActRequest& r, const auto&) {
        msg::ActReply rep;
        rep.protocol(msg::kProtocolVersion);
        rep.lease_id(r.lease_id());
        rep.step(r.step());
        rep.action({0.1f, 0.2f});
        w.Write(rep);
      });
  Status s3 = (*p)->MakeReader<msg::PolicyWeightsPubSubType>(
      topics::kWeights, "weights", [&](const msg::PolicyWeights& pw, const auto&) {
        std::lock_guard<std::mutex> l(mu);
        weight_ms.push_back((service::WallNanos() - pw.published_ns()) / 1e6);
      });
  // With DDS-Security the reader runs as a learner identity, which may not read weights (no role
  // does at max_policy_lag 0): the weight phase is skipped then.
  const bool secure = !(*p)->options().security_dir.empty();
  if (!s1.ok() || !s2.ok() || (!s3.ok() && !secure)) return 1;
  std::unique_lock<std::mutex> l(mu);
  uint64_t reported = 0;
  while (!done) {
    cv.wait_for(l, std::chrono::milliseconds(100));
    if (phase_end != reported && !done) {
      reported = phase_end;
      char line[128];
      const int n = std::snprintf(line, sizeof(line), "%llu %llu\n", (unsigned long long)received,
                                  (unsigned long long)dups);
      if (write(report_fd, line, n) != n) return 1;
      received = dups = 0;
    }
  }
  std::string line = "weights";
  for (double v : weight_ms) line += " " + std::to_string(v);
  line += "\n";
  (void)!write(report_fd, line.data(), line.size());
  l.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}

}  // namespace

int BenchDdsCommand(const std::vector<std::string>& args) {
  dds::DdsOptions d;
  double seconds = 2;
  std::string role = "both", reader_command;
  Flags f("bench-dds");
  f.Double("seconds", &seconds, "seconds per throughput phase");
  f.String("role", &role, "both (writer + a reader it starts) | reader (the reader alone, reporting on stdout)");
  f.String("reader-command", &reader_command,
           "a shell command that runs `btrl bench-dds --role reader ...` elsewhere (e.g. `ip netns exec NS ...`, "
           "`ssh HOST ...`); default: a forked reader on this host");
  AddDdsFlags(f, &d);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (role == "reader") {
    const int out = dup(STDOUT_FILENO);  // the report; anything a library prints goes to stderr
    dup2(STDERR_FILENO, STDOUT_FILENO);
    return Reader(d, out);
  }
  if (role != "both") return Fail("bench-dds", "--role must be both or reader, got '" + role + "'", 2);
  FILE* report = nullptr;
  pid_t child = -1;
  if (!reader_command.empty()) {
    report = popen(reader_command.c_str(), "r");
    if (report == nullptr) return Fail("bench-dds", "cannot run --reader-command '" + reader_command + "'", 1);
  } else {
    int fds[2];
    if (pipe(fds) != 0) return Fail("bench-dds", "pipe failed", 1);
    child = fork();
    if (child == 0) {
      close(fds[0]);
      _exit(Reader(d, fds[1]));
    }
    close(fds[1]);
    report = fdopen(fds[0], "r");
  }
  auto p = dds::Participant::Create(d);
  if (!p.ok()) return FailWith("bench-dds", p.status());
  auto tw = (*p)->MakeWriter<msg::TransitionBatchPubSubType>(topics::kTransitions, "stream");
  auto rw = (*p)->MakeWriter<msg::ActRequestPubSubType>(topics::kActRequest, "rpc");
  auto ww = (*p)->MakeWriter<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights");
  // With DDS-Security the writer runs as a worker identity, which may not publish weights.
  const bool secure = !(*p)->options().security_dir.empty();
  if (!tw.ok() || !rw.ok() || (!ww.ok() && !secure)) return Fail("bench-dds", "cannot create writers", 1);
  const bool weights = ww.ok();
  std::mutex mu;
  std::condition_variable cv;
  std::optional<uint64_t> got_step;
  Status rs = (*p)->MakeReader<msg::ActReplyPubSubType>(topics::kActReply, "rpc",
                                                        [&](const msg::ActReply& r, const auto&) {
                                                          std::lock_guard<std::mutex> l(mu);
                                                          got_step = r.step();
                                                          cv.notify_all();
                                                        });
  if (!rs.ok()) return FailWith("bench-dds", rs);
  const double wait_until = service::MonotonicSeconds() + 10;
  while ((tw->matched() == 0 || rw->matched() == 0 || (weights && ww->matched() == 0)) &&
         service::MonotonicSeconds() < wait_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the reply path matches too
  std::printf("dds.profile                   %s, domain %d, %s%s%s\n", d.participant_profile.c_str(), d.domain_id,
              reader_command.empty() ? "two processes on one host" : "reader: ", reader_command.c_str(),
              dds::WithSecurityFromEnvironment(d).security_dir.empty() ? "" : ", DDS-Security on");
  uint64_t seq = 0;
  msg::Transition t;
  t.obs(std::vector<float>(6, 0.25f));
  t.action({0.1f, -0.3f});
  t.reward(12.5);
  t.next_obs(std::vector<float>(6, 0.3f));
  for (int batch : {1, 64, 512}) {
    msg::TransitionBatch b;
    b.protocol(msg::kProtocolVersion);
    b.run_id(1);
    b.episode(0);
    b.transitions(std::vector<msg::Transition>(batch, t));
    uint64_t sent = 0, retries = 0;
    const double t0 = service::MonotonicSeconds();
    while (service::MonotonicSeconds() - t0 < seconds) {
      b.sequence_number(seq);
      if (tw->Write(b)) {
        ++seq;
        sent += batch;
      } else {
        ++retries;  // history full: the reader is behind; reliable QoS blocks, nothing is dropped
      }
    }
    msg::TransitionBatch end;
    end.episode(-1);
    end.sequence_number(seq);
    while (!tw->Write(end)) {}
    unsigned long long received = 0, dups = 0;
    if (std::fscanf(report, "%llu %llu", &received, &dups) != 2) return Fail("bench-dds", "the reader died", 1);
    const double secs = service::MonotonicSeconds() - t0;
    std::printf("dds.transitions_per_s.b%-5d %.0f  (sent %llu, received %llu, lost %lld, duplicates %llu, writer waits %llu)\n",
                batch, received / secs, (unsigned long long)sent, received, (long long)sent - (long long)received, dups,
                (unsigned long long)retries);
  }
  std::vector<double> rtt;
  msg::ActRequest r;
  r.protocol(msg::kProtocolVersion);
  r.obs(std::vector<float>(6, 0.2f));
  for (int i = 0; i < 2000; ++i) {
    r.step(i);
    const double t0 = service::MonotonicSeconds();
    std::unique_lock<std::mutex> l(mu);
    got_step.reset();
    l.unlock();
    rw->Write(r);
    l.lock();
    if (!cv.wait_for(l, std::chrono::seconds(2), [&] { return got_step.has_value() && *got_step == static_cast<uint64_t>(i); })) {
      continue;
    }
    rtt.push_back((service::MonotonicSeconds() - t0) * 1e3);
  }
  std::printf("dds.action_round_trip_ms      p50 %.3f  p99 %.3f  (%zu of 2000 answered)\n", Pct(rtt, 0.5), Pct(rtt, 0.99),
              rtt.size());
  msg::PolicyWeights pw;
  pw.protocol(msg::kProtocolVersion);
  pw.obs_dim(6);
  pw.action_dim(2);
  pw.actor(std::vector<float>(6 * 256 + 256 + 256 * 256 + 256 + 256 * 4 + 4, 0.01f));
  for (int i = 0; weights && i < 40; ++i) {
    pw.run_id(i + 1);  // one instance per snapshot: keep-last 1 per run would let a new one replace it
    pw.version(i);
    pw.published_ns(service::WallNanos());
    ww->Write(pw);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  msg::TransitionBatch end;
  end.episode(-2);
  end.sequence_number(seq + 1);
  while (!tw->Write(end)) {}
  char buf[1 << 16];
  std::vector<double> lat;
  if (std::fscanf(report, " weights") == 0) {
    double v;
    while (std::fscanf(report, "%lf", &v) == 1) lat.push_back(v);
  }
  (void)buf;
  if (weights) {
    std::printf("dds.weights_latency_ms        p50 %.2f  p99 %.2f  (%zu of 40 snapshots of %zu floats)\n", Pct(lat, 0.5),
                Pct(lat, 0.99), lat.size(), pw.actor().size());
  } else {
    std::printf("dds.weights_latency_ms        skipped: this identity may not publish weights\n");
  }
  int status = 0;
  if (child > 0) {
    waitpid(child, &status, 0);
  } else {
    pclose(report);
  }
  return 0;
}

}  // namespace btrl::cli
