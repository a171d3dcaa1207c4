#include "workers/app/worker_service.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "core/common/logging.h"
#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/local_channel.h"
#include "services/common/process.h"
#include "services/common/stale_link.h"
#include "services/common/topics.h"
#include "services/train/run_options.h"
#include "services/train/run_setup.h"
#include "workers/sim/task.h"

namespace btrl::worker {
namespace {

namespace msg = btrl::msg;
namespace topics = btrl::dds::topics;

msg::Transition ToMsg(const rollout::Transition& t) {
  msg::Transition m;
  m.index(t.index);
  m.obs(t.obs);
  m.action(t.action);
  m.reward(t.reward);
  m.next_obs(t.next_obs);
  m.terminal(t.terminal);
  return m;
}

// A run's task and actor, built once from its options.
struct RunActors {
  int64_t run_id = 0;
  train::RunSetup setup;
  std::unique_ptr<rollout::EpisodeActor> actor;
};

}  // namespace

class WorkerService::Impl {
 public:
  explicit Impl(const WorkerOptions& o) : options_(o) {}
  ~Impl() {
    actors_.clear();  // their worlds use hw_'s robot
    hw_.reset();
    dds_.reset();
  }

  Status Init();
  Status Run(const std::atomic<bool>* stop);
  // Call's resend schedule for an unanswered action request (best-effort topics): first after
  // kFirstResendS, doubling up to every kMaxResendS. A lost request costs about kFirstResendS; a
  // request the learner holds (its episode's predecessor still running) is repeated a few times.
  static constexpr double kFirstResendS = 0.2;
  static constexpr double kMaxResendS = 2.0;

 private:
  class RemotePolicy;
  class PendingSink;

  // The participant, its writers and readers; discovery_timeout_s > 0 overrides the options'.
  Status Connect(double discovery_timeout_s = 0);
  void OnAssignment(const msg::EpisodeAssignment& a);
  void OnReply(const msg::ActReply& r);
  void OnSweepStatus(const msg::SweepStatus& s);
  // Re-creates the participant when link_watch_ says the DDS link is stale.
  void RelinkIfStale();
  StatusOr<RunActors*> ActorsFor(const msg::EpisodeAssignment& a);
  void RunAssignment(const msg::EpisodeAssignment& a);
  // Sends `req` and waits for its reply (same lease and step), resending on RETRY.
  StatusOr<msg::ActReply> Call(msg::ActRequest req);
  // One exchange over DDS: the reply, or why none came by the deadline.
  StatusOr<msg::ActReply> CallDds(const msg::ActRequest& req, double deadline);
  // One exchange over the same-host channel; nullopt: no channel to the run's learner, or it
  // broke, so the exchange goes over DDS.
  StatusOr<std::optional<msg::ActReply>> CallLocal(const msg::ActRequest& req, double deadline);
  // A connection to the learner serving req's run placement, made on first use; null if there
  // is none (a learner on another host, an older one, or the channel not allowed).
  struct LocalLink {
    std::string learner_id;
    int64_t run_id = 0;
    uint64_t epoch = 0;
    dds::LocalConnection conn;
  };
  LocalLink* LinkFor(const msg::ActRequest& req);
  static constexpr size_t kMaxLinks = 8;
  static constexpr double kLinkRetryS = 5.0;  // after a failed connect to a learner
  bool Cancelled(uint64_t lease);
  bool Stopping() const { return stop_.load() || (external_stop_ != nullptr && external_stop_->load()); }
  void PublishStatus();

  WorkerOptions options_;
  uint64_t incarnation_ = service::NewIncarnation();
  std::unique_ptr<dds::Participant> dds_;
  dds::Writer<msg::ActRequest> request_w_;
  dds::Writer<msg::EpisodeSummary> summary_w_;
  dds::Writer<msg::WorkerStatus> status_w_;
  std::atomic<bool> stop_{false};
  const std::atomic<bool>* external_stop_ = nullptr;
  // Held by the status thread while it publishes and by RelinkIfStale while it swaps the participant.
  std::mutex dds_mu_;
  service::StaleLinkWatch link_watch_;
  int relinks_ = 0;
  // Action requests in a row that were sent but never answered within the action timeout. The
  // scheduler may hear this worker while a learner does not (after an outage, Fast DDS 2.9's
  // discovery can leave the learner without this worker's endpoints: the netns test saw one
  // worker fail the same episode 5 times, the run failing, while the other worker was served).
  int unanswered_calls_ = 0;
  static constexpr int kUnansweredRelink = 2;
  // Whether a learner's action reader is matched; if none has been for kUnmatchedRelinkS while
  // leases wait, tells link_watch_ (a worker the scheduler hears, and that hears it, but whose
  // pair with the learner never formed: slurm_sweep saw one fail every lease on "no learner
  // reader matched" for minutes, with DDS-Security on).
  bool LearnerMatched(double now);
  double unmatched_since_ = 0;
  static constexpr double kUnmatchedRelinkS = 10.0;

  // The same-host action channel (services/common/local_channel.h), used by the episode thread only.
  bool local_channel_ = false;
  std::list<LocalLink> links_;                   // most recently used first, at most kMaxLinks
  std::map<std::string, double> no_link_until_;  // learner id -> when to try connecting again

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<msg::EpisodeAssignment> queue_;
  uint64_t current_lease_ = 0;
  std::atomic<bool> cancel_current_{false};
  std::optional<msg::ActReply> reply_;
  std::list<RunActors> actors_;  // most recent first
  std::unique_ptr<HardwareSession> hw_;  // a hardware worker's robot and operator
  uint64_t episodes_done_ = 0;
  double busy_since_ = 0, busy_total_ = 0, busy_window_start_ = 0;
  double busy_fraction_ = 0;
};

WorkerService::WorkerService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WorkerService::~WorkerService() = default;
Status WorkerService::Run(const std::atomic<bool>* stop) { return impl_->Run(stop); }

StatusOr<std::unique_ptr<WorkerService>> WorkerService::Create(const WorkerOptions& options) {
  WorkerOptions o = options;
  if (o.worker_id.empty()) o.worker_id = service::HostName() + "/worker-" + std::to_string(getpid());
  if (o.worker_id.size() > 64) return InvalidArgumentError("worker id longer than 64 characters");
  if (!(o.action_timeout_s > 0)) return InvalidArgumentError("action timeout must be > 0");
  auto impl = std::make_unique<Impl>(o);
  BTRL_RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<WorkerService>(new WorkerService(std::move(impl)));
}

Status WorkerService::Impl::Init() {
  local_channel_ = options_.local_channel && dds::LocalChannelAllowed(options_.dds);
  BTRL_RETURN_IF_ERROR(Connect());
  // The robot bridge has a participant of its own, kept when the service one is re-created.
  if (options_.hardware.has_value()) {
    BTRL_ASSIGN_OR_RETURN(hw_, HardwareSession::Open(*options_.hardware, options_.dds, options_.worker_id, &stop_));
  }
  return Status::Ok();
}

Status WorkerService::Impl::Connect(double discovery_timeout_s) {
  dds::DdsOptions d = options_.dds;
  if (discovery_timeout_s > 0) d.discovery_timeout_s = std::min(d.discovery_timeout_s, discovery_timeout_s);
  d.name = "btrl worker " + options_.worker_id;
  BTRL_ASSIGN_OR_RETURN(dds_, dds::Participant::Create(d));
  BTRL_ASSIGN_OR_RETURN(request_w_, dds_->MakeWriter<msg::ActRequestPubSubType>(topics::kActRequest, "rpc"));
  BTRL_ASSIGN_OR_RETURN(summary_w_, dds_->MakeWriter<msg::EpisodeSummaryPubSubType>(topics::kEpisodeSummary, "control"));
  BTRL_ASSIGN_OR_RETURN(status_w_, dds_->MakeWriter<msg::WorkerStatusPubSubType>(topics::kWorkerStatus, "status"));
  BTRL_RETURN_IF_ERROR(dds_->MakeReaderWhere<msg::EpisodeAssignmentPubSubType>(
      topics::kAssign, "control", "worker_id", options_.worker_id,
      [this](const msg::EpisodeAssignment& a, const auto&) { OnAssignment(a); }));
  // Only this worker's assignments and replies: the scheduler's and learners' writers filter, so
  // another worker's episode wakes nothing here (every reply used to reach every worker).
  BTRL_RETURN_IF_ERROR(dds_->MakeReaderWhere<msg::ActReplyPubSubType>(
      topics::kActReply, "rpc", "worker_id", options_.worker_id,
      [this](const msg::ActReply& r, const auto&) { OnReply(r); }));
  // The scheduler's view of this worker, for RelinkIfStale. Optional: a DDS-Security identity
  // issued before workers were granted the sweep status may not read it.
  Status watch = dds_->MakeReader<msg::SweepStatusPubSubType>(
      topics::kSweepStatus, "status", [this](const msg::SweepStatus& s, const auto&) { OnSweepStatus(s); });
  service::WarnIfUnwatched("worker " + options_.worker_id, watch, relinks_ == 0);
  // A participant that cannot read the status has no silence to judge.
  link_watch_.Relinked(watch.ok() ? service::MonotonicSeconds() : 0);
  return Status::Ok();
}

void WorkerService::Impl::OnSweepStatus(const msg::SweepStatus& s) {
  if (s.protocol() != msg::kProtocolVersion) return;
  // The scheduler lists every worker it has heard, alive or not, up to the list's bound.
  bool heard = s.workers().size() >= topics::kStatusMaxWorkers;
  for (const msg::WorkerLoad& w : s.workers()) {
    if (w.worker_id().to_string() == options_.worker_id) heard = w.alive();
  }
  link_watch_.Heard(service::MonotonicSeconds(), heard);
}

// The DDS link went stale (services/common/stale_link.h): a new participant, discovered afresh.
// Only between episodes (an episode in flight fails on its action timeout first, and the
// scheduler hands it out again).
void WorkerService::Impl::RelinkIfStale() {
  if (unanswered_calls_ >= kUnansweredRelink) {
    link_watch_.Suspect(std::to_string(unanswered_calls_) + " action requests in a row got no reply from the learner");
    unanswered_calls_ = 0;
  }
  const std::optional<std::string> why = link_watch_.Check(service::MonotonicSeconds());
  if (!why.has_value()) return;
  BTRL_LOG(WARNING) << "worker " << options_.worker_id << ": " << *why
                    << ": the DDS link looks stale (a network outage?); re-creating the DDS participant";
  std::lock_guard<std::mutex> dds_lock(dds_mu_);
  ++relinks_;
  // Queued leases stay: the scheduler may still count on them (it hears this worker, or the sign
  // was its own), and a lease it took back only costs an episode whose summary it refuses. (Clearing
  // them lost leases the scheduler held for good: the netns test stalled with both workers idle.)
  dds_.reset();  // its listeners are gone before anything else is
  (void)service::Reconnect("worker " + options_.worker_id, [this] {
    Status st = Connect(/*discovery_timeout_s=*/2);
    if (!st.ok()) dds_.reset();
    return st;
  }, [this] { return Stopping(); });
}

bool WorkerService::Impl::LearnerMatched(double now) {
  if (request_w_.matched() > 0) {
    unmatched_since_ = 0;
    return true;
  }
  if (unmatched_since_ == 0) unmatched_since_ = now;
  if (now - unmatched_since_ >= kUnmatchedRelinkS) {
    link_watch_.Suspect("leases wait and no learner has matched this worker's action requests for " +
                        std::to_string(static_cast<int>(now - unmatched_since_)) + " s");
    unmatched_since_ = 0;
  }
  return false;
}

void WorkerService::Impl::OnAssignment(const msg::EpisodeAssignment& a) {
  if (a.protocol() != msg::kProtocolVersion || a.worker_id().to_string() != options_.worker_id ||
      a.worker_incarnation() != incarnation_) {
    return;
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (a.cancel()) {
    if (a.lease_id() == current_lease_) cancel_current_.store(true);
    for (auto it = queue_.begin(); it != queue_.end();) {
      it = it->lease_id() == a.lease_id() ? queue_.erase(it) : it + 1;
    }
  } else {
    queue_.push_back(a);
  }
  cv_.notify_all();
}

void WorkerService::Impl::OnReply(const msg::ActReply& r) {
  std::lock_guard<std::mutex> lock(mu_);
  if (r.lease_id() != current_lease_ || current_lease_ == 0) return;
  reply_ = r;
  cv_.notify_all();
}

bool WorkerService::Impl::Cancelled(uint64_t lease) {
  return cancel_current_.load() || Stopping();
}

// Sends a request and waits for its reply. The request and reply topics are best-effort and
// volatile (profile "rpc", deploy/dds/btrl_profiles.xml): a message can be lost on the network, and
// one written before the other side's endpoint has matched (discovery, and the DDS-Security
// handshake, can take seconds across hosts) is never delivered. So nothing is sent until a learner
// reader is matched, and an unanswered request is sent again after 0.2, 0.4, 0.8, 1.6 s and then
// every 2 s. A repeat is harmless: the learner answers a repeated (episode, step) from its cache,
// stores a repeated transition once (services/learner/run_server.h) and keeps one copy of a
// request it holds.
StatusOr<msg::ActReply> WorkerService::Impl::Call(msg::ActRequest req) {
  const double deadline = service::MonotonicSeconds() + options_.action_timeout_s;
  for (;;) {
    std::optional<msg::ActReply> local;
    if (local_channel_) {
      BTRL_ASSIGN_OR_RETURN(local, CallLocal(req, deadline));
    }
    msg::ActReply r;
    if (local.has_value()) {
      r = std::move(*local);
    } else {
      BTRL_ASSIGN_OR_RETURN(r, CallDds(req, deadline));
    }
    unanswered_calls_ = 0;
    if (r.code() == msg::REPLY_OK) return r;
    if (r.code() == msg::REPLY_REJECTED) return FailedPreconditionError("the learner refused: " + r.message().to_string());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // REPLY_RETRY
    if (service::MonotonicSeconds() > deadline) {
      return UnavailableError("the learner of run " + std::to_string(req.run_id()) + " was not ready within " +
                              std::to_string(options_.action_timeout_s) + " s: " + r.message().to_string());
    }
  }
}

StatusOr<msg::ActReply> WorkerService::Impl::CallDds(const msg::ActRequest& req, double deadline) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    reply_.reset();
  }
  double next_send = service::MonotonicSeconds();
  double resend_after = kFirstResendS;
  int sent = 0;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    if (Cancelled(req.lease_id())) return CancelledError("the episode's lease was cancelled");
    if (reply_.has_value() && reply_->step() == req.step()) break;
    reply_.reset();
    const double now = service::MonotonicSeconds();
    if (now > deadline) {
      if (sent > 0) ++unanswered_calls_;
      return UnavailableError("no reply from the learner of run " + std::to_string(req.run_id()) + " within " +
                              std::to_string(options_.action_timeout_s) + " s (" +
                              (sent == 0 ? "no learner reader matched" : "request sent " + std::to_string(sent) + " times") +
                              ")");
    }
    if (now >= next_send && request_w_.matched() > 0) {
      lock.unlock();
      const bool ok = request_w_.Write(req);
      lock.lock();
      if (!ok) return UnavailableError("could not publish the action request");
      ++sent;
      next_send = now + resend_after;
      resend_after = std::min(kMaxResendS, 2 * resend_after);
      continue;  // the reply may have come while unlocked
    }
    cv_.wait_for(lock, std::chrono::milliseconds(sent == 0 ? 5 : 50));
  }
  msg::ActReply r = *reply_;
  reply_.reset();
  return r;
}

// The same schedule as CallDds (resends after 0.2 s, doubling up to 2 s), on the connection to the
// run's learner; the episode thread waits in the socket itself, so the learner's reply wakes it
// directly. Any failure of the connection hands the exchange to DDS, where the learner answers a
// repeat from its cache.
StatusOr<std::optional<msg::ActReply>> WorkerService::Impl::CallLocal(const msg::ActRequest& req, double deadline) {
  LocalLink* link = LinkFor(req);
  if (link == nullptr) return std::optional<msg::ActReply>();
  const std::string bytes = dds::Encode<msg::ActRequestPubSubType>(req);
  if (bytes.empty() || bytes.size() > dds::kLocalMaxMessage) return std::optional<msg::ActReply>();
  auto drop = [&] {
    links_.remove_if([&](const LocalLink& l) { return &l == link; });
    return std::optional<msg::ActReply>();
  };
  double next_send = service::MonotonicSeconds();
  double resend_after = kFirstResendS;
  int sent = 0;
  std::string in;
  for (;;) {
    if (Cancelled(req.lease_id())) return CancelledError("the episode's lease was cancelled");
    const double now = service::MonotonicSeconds();
    if (now > deadline) {
      ++unanswered_calls_;
      return UnavailableError("no reply from the learner of run " + std::to_string(req.run_id()) + " within " +
                              std::to_string(options_.action_timeout_s) + " s (request sent " + std::to_string(sent) +
                              " times on the same-host channel)");
    }
    if (now >= next_send) {
      if (!link->conn.Send(bytes)) return drop();
      ++sent;
      next_send = now + resend_after;
      resend_after = std::min(kMaxResendS, 2 * resend_after);
    }
    // Wake at least every 50 ms to see a cancelled lease.
    const int wait_ms = std::clamp(static_cast<int>((next_send - service::MonotonicSeconds()) * 1000) + 1, 1, 50);
    switch (link->conn.Receive(&in, wait_ms)) {
      case dds::LocalConnection::Received::kClosed: return drop();
      case dds::LocalConnection::Received::kTimeout: continue;
      case dds::LocalConnection::Received::kMessage: break;
    }
    msg::ActReply r;
    if (!dds::Decode<msg::ActReplyPubSubType>(in, &r)) return drop();
    if (r.lease_id() != req.lease_id() || r.step() != req.step()) continue;  // the answer to an earlier repeat
    return std::optional<msg::ActReply>(std::move(r));
  }
}

WorkerService::Impl::LocalLink* WorkerService::Impl::LinkFor(const msg::ActRequest& req) {
  const std::string learner = req.learner_id().to_string();
  for (auto it = links_.begin(); it != links_.end(); ++it) {
    if (it->learner_id == learner && it->run_id == req.run_id() && it->epoch == req.run_epoch()) {
      links_.splice(links_.begin(), links_, it);
      return &links_.front();
    }
  }
  const double now = service::MonotonicSeconds();
  auto retry = no_link_until_.find(learner);
  if (retry != no_link_until_.end() && now < retry->second) return nullptr;
  auto path = dds::LocalChannelPath(options_.dds.domain_id, learner);
  StatusOr<dds::LocalConnection> conn = path.ok() ? dds::LocalConnection::Connect(*path) : path.status();
  if (!conn.ok()) {
    if (retry == no_link_until_.end()) {
      BTRL_LOG(INFO) << "worker " << options_.worker_id << ": learner " << learner
                     << " over DDS only (no same-host channel: " << conn.status().message() << ")";
    }
    no_link_until_[learner] = now + kLinkRetryS;
    return nullptr;
  }
  no_link_until_.erase(learner);
  links_.push_front(LocalLink{learner, req.run_id(), req.run_epoch(), std::move(*conn)});
  if (links_.size() > kMaxLinks) links_.pop_back();
  return &links_.front();
}

// Holds the transition completed since the last action, for the next request.
class WorkerService::Impl::PendingSink final : public rollout::TransitionSink {
 public:
  Status Accept(const rollout::Transition& t) override {
    pending = t;
    return Status::Ok();
  }
  std::optional<rollout::Transition> pending;
};

// A hardware worker's training episode: every transition, held until the episode ended unaborted.
class HeldSink final : public rollout::TransitionSink {
 public:
  Status Accept(const rollout::Transition& t) override {
    all.push_back(t);
    return Status::Ok();
  }
  std::vector<rollout::Transition> all;
};

class WorkerService::Impl::RemotePolicy final : public rollout::Policy {
 public:
  RemotePolicy(Impl* w, msg::ActRequest base, PendingSink* sink) : w_(w), base_(std::move(base)), sink_(sink) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    msg::ActRequest req = base_;
    req.step(step_);
    req.obs(std::vector<float>(obs.begin(), obs.end()));
    if (sink_ != nullptr && sink_->pending.has_value()) {
      req.transitions().push_back(ToMsg(*sink_->pending));
      sink_->pending.reset();
    }
    BTRL_ASSIGN_OR_RETURN(msg::ActReply r, w_->Call(std::move(req)));
    if (r.action().size() != action.size()) {
      return InvalidArgumentError("the learner sent " + std::to_string(r.action().size()) + " action values, expected " +
                                  std::to_string(action.size()));
    }
    std::copy(r.action().begin(), r.action().end(), action.begin());
    ++step_;
    return Status::Ok();
  }
  int step() const { return step_; }

 private:
  Impl* w_;
  msg::ActRequest base_;
  PendingSink* sink_;
  int step_ = 0;
};

StatusOr<RunActors*> WorkerService::Impl::ActorsFor(const msg::EpisodeAssignment& a) {
  for (auto it = actors_.begin(); it != actors_.end(); ++it) {
    if (it->run_id == a.run_id()) {
      actors_.splice(actors_.begin(), actors_, it);
      return &actors_.front();
    }
  }
  config::SweepConfig cell;
  if (!cell.ParseFromArray(a.run_options().data(), static_cast<int>(a.run_options().size()))) {
    return InvalidArgumentError("the run's options do not parse");
  }
  BTRL_ASSIGN_OR_RETURN(train::TrainOptions o, train::TrainOptionsFromCell(cell));
  RunActors r;
  r.run_id = a.run_id();
  if (hw_ == nullptr && sim::IsHardwareTask(o.task.name)) {
    return FailedPreconditionError("task " + o.task.name + " runs only on a hardware worker");
  }
  BTRL_ASSIGN_OR_RETURN(r.setup, train::BuildRunSetup(o));
  if (hw_ != nullptr) {
    BTRL_ASSIGN_OR_RETURN(r.setup.task, hw_->MakeTask(o.task));
  }
  BTRL_ASSIGN_OR_RETURN(r.actor, r.setup.method->NewActor(*r.setup.task, {.one_hot_index = o.one_hot_index}));
  actors_.push_front(std::move(r));
  while (actors_.size() > 8) actors_.pop_back();
  return &actors_.front();
}

void WorkerService::Impl::RunAssignment(const msg::EpisodeAssignment& a) {
  const double t0 = service::MonotonicSeconds();
  msg::EpisodeSummary s;
  s.protocol(msg::kProtocolVersion);
  s.worker_id(options_.worker_id);
  s.worker_incarnation(incarnation_);
  s.lease_id(a.lease_id());
  s.sweep_id(a.sweep_id());
  s.run_id(a.run_id());
  s.run_epoch(a.run_epoch());
  s.mode(a.mode());
  s.episode(a.episode());
  s.eval_version(a.eval_version());
  s.context_index(a.context_index());
  auto fail = [&](const Status& st) {
    if (hw_ != nullptr && !s.aborted()) {
      // Whatever failed (a learner error, the context), the robot must not keep moving.
      hw_->robot().StopBecause("the episode failed: " + st.message());
    }
    s.failed(true);
    s.error(st.ToString().substr(0, 511));
    s.wall_ms((service::MonotonicSeconds() - t0) * 1000);
    summary_w_.Write(s);
    BTRL_LOG(WARNING) << "worker " << options_.worker_id << ": run " << a.run_id() << " lease " << a.lease_id()
                      << " failed: " << st;
  };
  auto actors = ActorsFor(a);
  if (!actors.ok()) return fail(actors.status());
  const tasks::Context c(a.context_values().begin(), a.context_values().end());
  if (Status v = (*actors)->setup.task->context_space().Validate(c); !v.ok()) return fail(v);
  msg::ActRequest base;
  base.protocol(msg::kProtocolVersion);
  base.worker_id(options_.worker_id);
  base.learner_id(a.learner_id());
  base.lease_id(a.lease_id());
  base.run_id(a.run_id());
  base.run_epoch(a.run_epoch());
  base.mode(a.mode());
  base.episode(a.episode());
  base.eval_version(a.eval_version());
  const bool train = a.mode() == msg::MODE_TRAIN;
  // On a robot an aborted episode must leave nothing at the learner, so its transitions are held
  // back and delivered, in the order and messages central inference would have used, once it
  // ended (the learner chooses the episode's later actions without them: within one hardware
  // episode the policy lags by up to its 2 earlier transitions).
  const bool hold = train && hw_ != nullptr;
  PendingSink sink;
  HeldSink held;
  RemotePolicy policy(this, base, train && !hold ? &sink : nullptr);
  rollout::TransitionSink* episode_sink = !train ? nullptr : hold ? static_cast<rollout::TransitionSink*>(&held) : &sink;
  if (hw_ != nullptr) {
    char what[160];
    std::snprintf(what, sizeof(what), "run %lld %s %lld", static_cast<long long>(a.run_id()),
                  train ? "training episode" : "evaluation on context",
                  static_cast<long long>(train ? a.episode() : a.context_index()));
    hw_->BeginEpisode(&cancel_current_, what);
  }
  auto r = (*actors)->actor->Run(c, policy, episode_sink, &cancel_current_);
  if (hw_ != nullptr) {
    const std::string outcome = r.ok() ? std::string(tasks::OutcomeName(r->outcome)) : r.status().ToString();
    if (auto abort = hw_->EndEpisode(outcome, r.ok() ? r->reason : r.status().message())) {
      // Nothing of it is recorded: the learner is not told the episode ended, the scheduler gets
      // a failed summary marked aborted and hands the episode out again.
      s.aborted(true);
      return fail(CancelledError("aborted on hardware: " + *abort));
    }
  }
  if (!r.ok()) return fail(r.status());
  if (train) {
    for (size_t k = 1; k < held.all.size(); ++k) {  // hold: transition k - 1 with step k's request
      msg::ActRequest q = base;
      q.step(static_cast<int32_t>(k));
      q.obs(held.all[k - 1].next_obs);
      q.transitions().push_back(ToMsg(held.all[k - 1]));
      auto ack = Call(std::move(q));
      if (!ack.ok()) return fail(ack.status());
    }
    msg::ActRequest end = base;
    end.step(policy.step());
    end.end(true);
    if (sink.pending.has_value()) end.transitions().push_back(ToMsg(*sink.pending));
    if (!held.all.empty()) end.transitions().push_back(ToMsg(held.all.back()));
    auto ack = Call(std::move(end));
    if (!ack.ok()) return fail(ack.status());
    s.env_steps(ack->env_steps());
    s.gradient_steps(ack->gradient_steps());
  }
  s.episode_return(r->episode_return);
  s.outcome(std::string(tasks::OutcomeName(r->outcome)));
  s.steps(r->steps);
  s.transitions(r->transitions);
  s.wall_ms((service::MonotonicSeconds() - t0) * 1000);
  summary_w_.Write(s);
  ++episodes_done_;
}

void WorkerService::Impl::PublishStatus() {
  msg::WorkerStatus s;
  s.protocol(msg::kProtocolVersion);
  s.worker_id(options_.worker_id);
  s.incarnation(incarnation_);
  s.host(service::HostName());
  s.pid(static_cast<uint32_t>(getpid()));
  if (hw_ != nullptr) {
    for (const std::string& t : hw_->tasks()) s.tasks().push_back(t);
  } else {
    for (const std::string& t : sim::SimTasks().names()) {
      if (!sim::IsHardwareTask(t)) s.tasks().push_back(t);
    }
  }
  s.hardware(hw_ != nullptr);
  {
    std::lock_guard<std::mutex> lock(mu_);
    s.lease_id(current_lease_);
    s.episodes_done(episodes_done_);
    s.busy_fraction(busy_fraction_);
  }
  status_w_.Write(s);
}

Status WorkerService::Impl::Run(const std::atomic<bool>* stop) {
  external_stop_ = stop;
  if (hw_ != nullptr && stop != nullptr) hw_->set_stop(stop);  // Ctrl-C aborts the episode on the robot
  auto stopped = [&] { return stop_.load() || (stop != nullptr && stop->load()); };
  std::thread status([&] {
    while (!stopped()) {
      {
        std::lock_guard<std::mutex> dds_lock(dds_mu_);
        if (dds_ != nullptr) PublishStatus();
      }
      for (int i = 0; i < 4 && !stopped(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  BTRL_LOG(INFO) << "worker " << options_.worker_id << " on DDS domain " << options_.dds.domain_id;
  busy_window_start_ = service::MonotonicSeconds();
  while (!stopped()) {
    RelinkIfStale();
    if (dds_ == nullptr) break;  // stopped while re-creating it
    msg::EpisodeAssignment a;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue_.empty() || stopped(); });
      const double now = service::MonotonicSeconds();
      if (now - busy_window_start_ > 1.0) {
        busy_fraction_ = std::min(1.0, busy_total_ / (now - busy_window_start_));
        busy_total_ = 0;
        busy_window_start_ = now;
      }
      if (queue_.empty()) continue;
      if (!LearnerMatched(now)) {
        // A lease waits, so its learner is up, but no learner reads this worker's requests: keep
        // the lease queued (not failed: that would count against the run) until one matches, or
        // until RelinkIfStale re-creates the participant (Suspect, kUnmatchedRelinkS).
        lock.unlock();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      a = queue_.front();
      queue_.pop_front();
      current_lease_ = a.lease_id();
      cancel_current_.store(false);
      reply_.reset();
    }
    const double t0 = service::MonotonicSeconds();
    RunAssignment(a);
    std::lock_guard<std::mutex> lock(mu_);
    busy_total_ += service::MonotonicSeconds() - t0;
    current_lease_ = 0;
  }
  stop_.store(true);
  status.join();
  return Status::Ok();
}

}  // namespace btrl::worker
