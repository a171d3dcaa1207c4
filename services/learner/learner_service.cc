#include "services/learner/learner_service.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <thread>
#include <vector>

#include "core/common/logging.h"
#include "core/rl/math_setup.h"
#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/process.h"
#include "services/common/stale_link.h"
#include "services/common/checkpoint_chunks.h"
#include "services/common/local_channel.h"
#include "services/common/topics.h"
#include "services/learner/run_server.h"
#include "services/train/run_options.h"

namespace btrl::learner {
namespace {

namespace msg = btrl::msg;
namespace topics = btrl::dds::topics;

EpisodeMode ModeFrom(msg::EpisodeMode m) {
  switch (m) {
    case msg::MODE_EVAL_CURVE: return EpisodeMode::kEvalCurve;
    case msg::MODE_EVAL_VALIDATION: return EpisodeMode::kEvalValidation;
    default: return EpisodeMode::kTrain;
  }
}

rollout::Transition TransitionFrom(const msg::Transition& t) {
  rollout::Transition out;
  out.index = t.index();
  out.obs = t.obs();
  out.action = t.action();
  out.reward = t.reward();
  out.next_obs = t.next_obs();
  out.terminal = t.terminal();
  return out;
}

// The reply to `req`, addressed to its worker (whose reader filters on worker_id), code not set.
msg::ActReply ReplyTo(const msg::ActRequest& req, const std::string& learner_id) {
  msg::ActReply r;
  r.protocol(msg::kProtocolVersion);
  r.learner_id(learner_id);
  r.worker_id(req.worker_id());
  r.lease_id(req.lease_id());
  r.run_id(req.run_id());
  r.step(req.step());
  return r;
}

// Everything needed to (re)start a run on a slot.
struct Placement {
  int64_t run_id = 0;
  uint64_t epoch = 0;
  train::TrainOptions options;
  int checkpoint_every = 100;
  int64_t resume_episode = 0;
  std::string state;  // serialised LearnerState (resume only)
  std::string rows;   // replay rows for it
};

// A worker's connection over the same-host channel (services/common/local_channel.h). The slot
// serving its run owns it; held requests share it to be answered on it.
struct LocalPeer {
  dds::LocalConnection conn;
};

struct Work {
  enum Kind { kRequest, kPlace, kDrop } kind = kRequest;
  msg::ActRequest request;
  std::shared_ptr<LocalPeer> peer;  // kRequest: arrived on this connection (else over DDS)
  std::shared_ptr<Placement> place;
  int64_t run_id = 0;
};

struct HeldRequest {
  msg::ActRequest request;
  std::shared_ptr<LocalPeer> peer;
};

struct Assembly {
  uint32_t num_chunks = 0;
  std::vector<std::string> parts;
  uint32_t received = 0;
  uint64_t state_bytes = 0;
  int64_t episodes_done = 0;
};

}  // namespace

class LearnerService::Impl {
 public:
  explicit Impl(const LearnerOptions& o) : options_(o) {}
  ~Impl() { Shutdown(); }

  Status Init();
  Status Run(const std::atomic<bool>* stop);
  void Stop() { stop_.store(true); }

 private:
  struct RunEntry {
    uint64_t epoch = 0;
    std::unique_ptr<RunServer> server;
    std::deque<HeldRequest> held;
    bool trained = false;  // reported in trained_ (its last training episode is done)
  };
  struct Slot {
    std::thread thread;
    std::mutex mu;
    int wake_fd = -1;  // eventfd: Push signals it; the slot thread polls it beside its peers
    std::deque<Work> queue;
    std::map<int64_t, RunEntry> runs;  // slot thread only
    std::vector<std::shared_ptr<LocalPeer>> peers;  // slot thread only
    // Published view, guarded by view_mu.
    std::mutex view_mu;
    std::vector<msg::HostedRun> view;
    RejectCounters counters;
    int64_t gradient_steps = 0;
    double busy_s = 0;  // seconds spent on work, cumulative
  };

  // The participant, its writers and readers; discovery_timeout_s > 0 overrides the options'.
  Status Connect(double discovery_timeout_s = 0);
  // Re-creates the participant when link_watch_ says the DDS link is stale (a network outage
  // longer than the participant lease; services/common/stale_link.h). The runs stay on their slots.
  void RelinkIfStale();
  void OnSweepStatus(const msg::SweepStatus& s);
  void Shutdown();
  void Push(int slot, Work w);
  void SlotLoop(int index);
  void HandleRequest(Slot& slot, const msg::ActRequest& req, const std::shared_ptr<LocalPeer>& peer);
  // Reads one request from a peer of the slot's and serves it; false: the peer is gone.
  bool ServeLocal(int index, const std::shared_ptr<LocalPeer>& peer, std::string* bytes);
  // The same-host channel's listener: accepts a connection and hands it, with its first request,
  // to the slot of the run it asks for.
  void AcceptLoop();
  // The slot serving `r`'s run, or -1 after answering it with the reason it is refused (on `peer`
  // when it came on one).
  int Route(const msg::ActRequest& r, const std::shared_ptr<LocalPeer>& peer);
  bool SendReply(const msg::ActReply& r, const std::shared_ptr<LocalPeer>& peer);
  void HandlePlace(Slot& slot, Placement& p);
  void AfterHandled(Slot& slot, int64_t run_id, RunEntry& e);
  void PublishCheckpoint(int64_t run_id, uint64_t epoch, const CheckpointOut& c);
  void PublishWeights(int64_t run_id, const rl::PolicySnapshot& s);
  void RejectReply(const msg::ActRequest& req, const std::string& why, const std::shared_ptr<LocalPeer>& peer);
  void UpdateView(Slot& slot, double busy_s);
  void OnRequest(const msg::ActRequest& r);
  void OnPlacement(const msg::RunPlacement& p);
  void OnChunk(const msg::CheckpointChunk& c);
  void TryPlace(int64_t run_id);
  void PublishStatus(double now);
  void Warn(const std::string& what);

  LearnerOptions options_;
  uint64_t incarnation_ = service::NewIncarnation();
  std::atomic<bool> stop_{false};
  std::atomic<bool> status_due_{false};  // publish before the next period (a run was placed)
  // Held shared by every thread that writes, exclusively by RelinkIfStale while it swaps dds_.
  // A DDS callback only tries it (the swap deletes the readers, which waits for their callbacks).
  std::shared_mutex dds_mu_;
  std::unique_ptr<dds::Participant> dds_;
  service::StaleLinkWatch link_watch_;
  dds::Writer<msg::ActReply> reply_w_;
  std::atomic<uint64_t> reply_write_failures_{0};  // action replies Fast DDS refused (logged on the 1st, every 1000th)
  dds::Writer<msg::LearnerStatus> status_w_;
  dds::Writer<msg::CheckpointChunk> chunk_w_;
  dds::Writer<msg::PolicyWeights> weights_w_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::optional<dds::LocalListener> listener_;  // the same-host channel, when allowed
  std::thread acceptor_;

  std::mutex route_mu_;  // guards the maps below
  std::map<int64_t, int> route_;  // run -> slot
  std::set<int64_t> trained_;     // runs past their last training episode (evaluations only)
  std::map<int64_t, uint64_t> epochs_;  // run -> placed epoch
  uint64_t scheduler_incarnation_ = 0;
  std::map<int64_t, std::shared_ptr<Placement>> waiting_;  // placements waiting for their checkpoint
  std::map<std::pair<int64_t, uint64_t>, Assembly> assembling_;

  std::atomic<uint64_t> rejected_unknown_{0}, rejected_malformed_{0}, rejected_stale_{0};
  std::mutex log_mu_;
  double last_warn_ = 0;
  int warn_suppressed_ = 0;
  int64_t last_steps_ = 0;
  double last_busy_ = 0;
  double last_status_ = 0;
  int relinks_ = 0;
};

LearnerService::LearnerService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LearnerService::~LearnerService() = default;
Status LearnerService::Run(const std::atomic<bool>* stop) { return impl_->Run(stop); }
void LearnerService::Stop() { impl_->Stop(); }

StatusOr<std::unique_ptr<LearnerService>> LearnerService::Create(const LearnerOptions& options) {
  LearnerOptions o = options;
  if (o.slots <= 0) o.slots = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.slots > 64) return InvalidArgumentError("--slots must be in 1..64, got " + std::to_string(o.slots));
  if (o.learner_id.empty()) o.learner_id = service::HostName() + "/learner-" + std::to_string(getpid());
  if (o.learner_id.size() > 64) return InvalidArgumentError("learner id longer than 64 characters");
  auto impl = std::make_unique<Impl>(o);
  BTRL_RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<LearnerService>(new LearnerService(std::move(impl)));
}

void LearnerService::Impl::Warn(const std::string& what) {
  std::lock_guard<std::mutex> lock(log_mu_);
  const double now = service::MonotonicSeconds();
  if (now - last_warn_ < 1.0) {
    ++warn_suppressed_;
    return;
  }
  BTRL_LOG(WARNING) << "learner " << options_.learner_id << ": " << what
                    << (warn_suppressed_ > 0 ? " (" + std::to_string(warn_suppressed_) + " more suppressed)" : "");
  warn_suppressed_ = 0;
  last_warn_ = now;
}

Status LearnerService::Impl::Init() {
  for (int i = 0; i < options_.slots; ++i) {
    slots_.push_back(std::make_unique<Slot>());
    slots_.back()->wake_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (slots_.back()->wake_fd < 0) return InternalError(std::string("eventfd: ") + std::strerror(errno));
  }
  BTRL_RETURN_IF_ERROR(Connect());
  if (options_.local_channel && dds::LocalChannelAllowed(options_.dds)) {
    auto path = dds::LocalChannelPath(options_.dds.domain_id, options_.learner_id);
    StatusOr<dds::LocalListener> listener = path.ok() ? dds::LocalListener::Listen(*path) : path.status();
    if (listener.ok()) {
      listener_ = std::move(*listener);
      BTRL_LOG(INFO) << "learner " << options_.learner_id << ": workers on this host are served over "
                     << listener_->path() << " (the same-host action channel), others over DDS";
    } else {
      BTRL_LOG(WARNING) << "learner " << options_.learner_id << ": no same-host action channel, every worker over DDS: "
                        << listener.status().message();
    }
  }
  for (int i = 0; i < options_.slots; ++i) {
    slots_[i]->thread = std::thread([this, i] { SlotLoop(i); });
  }
  if (listener_.has_value()) acceptor_ = std::thread([this] { AcceptLoop(); });
  return Status::Ok();
}

Status LearnerService::Impl::Connect(double discovery_timeout_s) {
  dds::DdsOptions d = options_.dds;
  if (discovery_timeout_s > 0) d.discovery_timeout_s = std::min(d.discovery_timeout_s, discovery_timeout_s);
  d.name = "btrl learner " + options_.learner_id;
  BTRL_ASSIGN_OR_RETURN(dds_, dds::Participant::Create(d));
  BTRL_ASSIGN_OR_RETURN(reply_w_, dds_->MakeWriter<msg::ActReplyPubSubType>(topics::kActReply, "rpc"));
  BTRL_ASSIGN_OR_RETURN(status_w_, dds_->MakeWriter<msg::LearnerStatusPubSubType>(topics::kLearnerStatus, "status"));
  BTRL_ASSIGN_OR_RETURN(chunk_w_, dds_->MakeWriter<msg::CheckpointChunkPubSubType>(topics::kCheckpointUp, "bulk"));
  BTRL_ASSIGN_OR_RETURN(weights_w_, dds_->MakeWriter<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights"));
  // Only requests addressed to this learner: with several learners on a domain, the others' never
  // reach this process (filtered at the writers).
  BTRL_RETURN_IF_ERROR(dds_->MakeReaderWhere<msg::ActRequestPubSubType>(
      topics::kActRequest, "rpc", "learner_id", options_.learner_id,
      [this](const msg::ActRequest& r, const auto&) { OnRequest(r); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::RunPlacementPubSubType>(
      topics::kPlacement, "control", [this](const msg::RunPlacement& p, const auto&) { OnPlacement(p); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::CheckpointChunkPubSubType>(
      topics::kCheckpointDown, "bulk", [this](const msg::CheckpointChunk& c, const auto&) { OnChunk(c); }));
  // The scheduler's view of this learner, for RelinkIfStale. Optional: a DDS-Security identity
  // issued before learners were granted the sweep status may not read it.
  Status watch = dds_->MakeReader<msg::SweepStatusPubSubType>(
      topics::kSweepStatus, "status", [this](const msg::SweepStatus& s, const auto&) { OnSweepStatus(s); });
  service::WarnIfUnwatched("learner " + options_.learner_id, watch, relinks_ == 0);
  // A participant that cannot read the status has no silence to judge.
  link_watch_.Relinked(watch.ok() ? service::MonotonicSeconds() : 0);
  return Status::Ok();
}

void LearnerService::Impl::OnSweepStatus(const msg::SweepStatus& s) {
  if (s.protocol() != msg::kProtocolVersion) return;
  // The scheduler lists the slots of every learner it hears, up to the list's bound.
  bool heard = s.slots().size() >= topics::kStatusMaxSlots;
  for (const msg::SlotLoad& l : s.slots()) heard |= l.learner_id().to_string() == options_.learner_id;
  link_watch_.Heard(service::MonotonicSeconds(), heard);
}

void LearnerService::Impl::RelinkIfStale() {
  const std::optional<std::string> why = link_watch_.Check(service::MonotonicSeconds());
  if (!why.has_value()) return;
  BTRL_LOG(WARNING) << "learner " << options_.learner_id << ": " << *why
                    << ": the DDS link looks stale (a network outage?); re-creating the DDS participant";
  std::unique_lock<std::shared_mutex> lock(dds_mu_);
  ++relinks_;
  dds_.reset();  // its listeners are gone before anything else is
  const bool connected = service::Reconnect("learner " + options_.learner_id, [this] {
    Status st = Connect(/*discovery_timeout_s=*/2);
    if (!st.ok()) dds_.reset();
    return st;
  }, [this] { return stop_.load(); });
  if (!connected) return;
  status_due_.store(true);
}

void LearnerService::Impl::Shutdown() {
  stop_.store(true);
  for (auto& s : slots_) {
    if (s->wake_fd >= 0) eventfd_write(s->wake_fd, 1);
  }
  if (acceptor_.joinable()) acceptor_.join();
  for (auto& s : slots_) {
    if (s->thread.joinable()) s->thread.join();
    if (s->wake_fd >= 0) close(s->wake_fd);
    s->wake_fd = -1;
  }
  dds_.reset();  // readers first (see dds.h), so no callback touches the slots below
  slots_.clear();
}

void LearnerService::Impl::Push(int slot, Work w) {
  Slot& s = *slots_[slot];
  {
    std::lock_guard<std::mutex> lock(s.mu);
    s.queue.push_back(std::move(w));
  }
  eventfd_write(s.wake_fd, 1);
}

void LearnerService::Impl::RejectReply(const msg::ActRequest& req, const std::string& why,
                                      const std::shared_ptr<LocalPeer>& peer) {
  msg::ActReply r = ReplyTo(req, options_.learner_id);
  r.code(msg::REPLY_REJECTED);
  r.message(why.substr(0, 255));
  if (peer == nullptr || !peer->conn.Send(dds::Encode<msg::ActReplyPubSubType>(r))) {
    std::shared_lock<std::shared_mutex> lock(dds_mu_, std::try_to_lock);
    if (lock.owns_lock()) reply_w_.Write(r);  // else a relink is under way: the worker asks again
  }
  Warn("rejected a request for run " + std::to_string(req.run_id()) + " from " + req.worker_id().to_string() + ": " + why);
}

void LearnerService::Impl::OnRequest(const msg::ActRequest& r) {
  const int slot = Route(r, nullptr);
  if (slot < 0) return;
  Work w;
  w.kind = Work::kRequest;
  w.request = r;
  Push(slot, std::move(w));
}

int LearnerService::Impl::Route(const msg::ActRequest& r, const std::shared_ptr<LocalPeer>& peer) {
  if (r.protocol() != msg::kProtocolVersion) {
    ++rejected_malformed_;
    RejectReply(r, "protocol version " + std::to_string(r.protocol()) + ", this learner speaks " +
                       std::to_string(msg::kProtocolVersion), peer);
    return -1;
  }
  int slot = -1;
  uint64_t epoch = 0;
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    auto it = route_.find(r.run_id());
    if (it != route_.end()) {
      slot = it->second;
      epoch = epochs_[r.run_id()];
    }
  }
  if (slot < 0) {
    ++rejected_unknown_;
    RejectReply(r, "run " + std::to_string(r.run_id()) + " is not hosted by this learner", peer);
    return -1;
  }
  if (r.run_epoch() != epoch) {
    ++rejected_stale_;
    RejectReply(r, "run " + std::to_string(r.run_id()) + " placement " + std::to_string(r.run_epoch()) +
                       " is stale (serving placement " + std::to_string(epoch) + ")", peer);
    return -1;
  }
  return slot;
}

void LearnerService::Impl::AcceptLoop() {
  std::string bytes;
  while (!stop_.load()) {
    std::optional<dds::LocalConnection> c = listener_->Accept(/*timeout_ms=*/100);
    if (!c.has_value()) continue;
    auto peer = std::make_shared<LocalPeer>();
    peer->conn = std::move(*c);
    // The first request names the run, and so the slot that owns the connection from here.
    if (peer->conn.Receive(&bytes, /*timeout_ms=*/1000) != dds::LocalConnection::Received::kMessage) continue;
    msg::ActRequest r;
    if (!dds::Decode<msg::ActRequestPubSubType>(bytes, &r)) {
      ++rejected_malformed_;
      Warn("dropped a same-host connection whose first message is not an action request");
      continue;
    }
    const int slot = Route(r, peer);
    if (slot < 0) continue;
    Work w;
    w.kind = Work::kRequest;
    w.request = std::move(r);
    w.peer = std::move(peer);
    Push(slot, std::move(w));
  }
}

bool LearnerService::Impl::ServeLocal(int index, const std::shared_ptr<LocalPeer>& peer, std::string* bytes) {
  switch (peer->conn.Receive(bytes, /*timeout_ms=*/0)) {
    case dds::LocalConnection::Received::kClosed: return false;
    case dds::LocalConnection::Received::kTimeout: return true;
    case dds::LocalConnection::Received::kMessage: break;
  }
  msg::ActRequest r;
  if (!dds::Decode<msg::ActRequestPubSubType>(*bytes, &r)) {
    ++rejected_malformed_;
    Warn("closed a same-host connection that sent a message that is not an action request");
    return false;
  }
  const int slot = Route(r, peer);
  if (slot < 0) return true;
  if (slot != index) {
    // The run moved to another slot (dropped and placed again): answer over DDS and close, so the
    // worker connects again and the acceptor hands the new connection to that slot.
    Work w;
    w.kind = Work::kRequest;
    w.request = std::move(r);
    Push(slot, std::move(w));
    return false;
  }
  const double t0 = service::MonotonicSeconds();
  HandleRequest(*slots_[index], r, peer);
  UpdateView(*slots_[index], service::MonotonicSeconds() - t0);
  return true;
}

void LearnerService::Impl::OnPlacement(const msg::RunPlacement& p) {
  if (p.protocol() != msg::kProtocolVersion || p.learner_id().to_string() != options_.learner_id) return;
  std::vector<std::pair<int, int64_t>> drops;
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    if (p.scheduler_incarnation() != scheduler_incarnation_) {
      // A new scheduler: whatever the old one placed here is no longer wanted.
      for (const auto& [run, slot] : route_) drops.push_back({slot, run});
      route_.clear();
      epochs_.clear();
      trained_.clear();
      waiting_.clear();
      assembling_.clear();
      scheduler_incarnation_ = p.scheduler_incarnation();
    }
  }
  for (auto [slot, run] : drops) {
    Work w;
    w.kind = Work::kDrop;
    w.run_id = run;
    Push(slot, std::move(w));
  }
  if (p.drop()) {
    std::lock_guard<std::mutex> lock(route_mu_);
    // A drop names the placement it ends (0: whichever): one that was re-placed here since stays.
    if (p.run_epoch() != 0 && epochs_.contains(p.run_id()) && epochs_[p.run_id()] != p.run_epoch()) return;
    auto it = route_.find(p.run_id());
    if (it != route_.end()) {
      Work w;
      w.kind = Work::kDrop;
      w.run_id = p.run_id();
      Push(it->second, std::move(w));
      route_.erase(it);
      epochs_.erase(p.run_id());
      trained_.erase(p.run_id());
    }
    auto waiting = waiting_.find(p.run_id());
    if (waiting != waiting_.end() && (p.run_epoch() == 0 || waiting->second->epoch == p.run_epoch())) waiting_.erase(waiting);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    // The same placement again (the scheduler sends it again when this learner has not reported
    // it for a while): one already running or waiting for its checkpoint here stays as it is.
    auto e = epochs_.find(p.run_id());
    auto w = waiting_.find(p.run_id());
    if ((e != epochs_.end() && e->second == p.run_epoch() && route_.contains(p.run_id())) ||
        (w != waiting_.end() && w->second->epoch == p.run_epoch())) {
      return;
    }
  }
  config::SweepConfig cell;
  if (!cell.ParseFromArray(p.run_options().data(), static_cast<int>(p.run_options().size()))) {
    Warn("placement of run " + std::to_string(p.run_id()) + ": run options do not parse");
    return;
  }
  auto options = train::TrainOptionsFromCell(cell);
  if (!options.ok()) {
    Warn("placement of run " + std::to_string(p.run_id()) + ": " + options.status().message());
    return;
  }
  auto place = std::make_shared<Placement>();
  place->run_id = p.run_id();
  place->epoch = p.run_epoch();
  place->options = *options;
  place->checkpoint_every = p.checkpoint_every();
  place->resume_episode = p.resume_episode();
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    waiting_[p.run_id()] = place;
  }
  TryPlace(p.run_id());
}

void LearnerService::Impl::OnChunk(const msg::CheckpointChunk& c) {
  if (c.protocol() != msg::kProtocolVersion || c.learner_id().to_string() != options_.learner_id) return;
  if (c.num_chunks() == 0 || c.num_chunks() > 100000 || c.chunk() >= c.num_chunks()) {
    ++rejected_malformed_;
    Warn("malformed checkpoint chunk for run " + std::to_string(c.run_id()));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    Assembly& a = assembling_[{c.run_id(), c.run_epoch()}];
    if (a.num_chunks == 0) {
      a.num_chunks = c.num_chunks();
      a.parts.resize(c.num_chunks());
      a.state_bytes = c.state_bytes();
      a.episodes_done = c.episodes_done();
    }
    if (a.parts[c.chunk()].empty() && !c.data().empty()) {
      a.parts[c.chunk()].assign(reinterpret_cast<const char*>(c.data().data()), c.data().size());
      ++a.received;
    }
  }
  TryPlace(c.run_id());
}

// Starts a run once its placement (and, when resuming, its whole checkpoint) is here.
void LearnerService::Impl::TryPlace(int64_t run_id) {
  std::shared_ptr<Placement> place;
  int slot = 0;
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    auto it = waiting_.find(run_id);
    if (it == waiting_.end()) return;
    place = it->second;
    if (place->resume_episode > 0) {
      auto a = assembling_.find({run_id, place->epoch});
      if (a == assembling_.end() || a->second.received < a->second.num_chunks) return;
      std::string all;
      for (const std::string& part : a->second.parts) all += part;
      if (a->second.state_bytes > all.size() || a->second.episodes_done != place->resume_episode) {
        Warn("run " + std::to_string(run_id) + ": checkpoint does not match its placement");
        assembling_.erase(a);
        waiting_.erase(it);
        return;
      }
      place->state = all.substr(0, a->second.state_bytes);
      place->rows = all.substr(a->second.state_bytes);
      assembling_.erase(a);
    }
    waiting_.erase(it);
    // The least loaded slot (or the run's current one when re-placed).
    auto r = route_.find(run_id);
    if (r != route_.end()) {
      slot = r->second;
    } else {
      // A run that only serves its evaluations costs inference, not gradient steps: it does not
      // count against a slot, so the next run trains beside it instead of beside another trainer.
      std::vector<int> load(slots_.size(), 0);
      for (const auto& [run, s] : route_) load[s] += !trained_.contains(run);
      for (size_t s = 1; s < load.size(); ++s) {
        if (load[s] < load[slot]) slot = static_cast<int>(s);
      }
    }
    route_[run_id] = slot;
    epochs_[run_id] = place->epoch;
    trained_.erase(run_id);
  }
  Work w;
  w.kind = Work::kPlace;
  w.place = place;
  w.run_id = run_id;
  Push(slot, std::move(w));
}

void LearnerService::Impl::SlotLoop(int index) {
  rl::ConfigureLearnerMath();
  Slot& slot = *slots_[index];
  std::vector<pollfd> fds;
  std::string bytes;
  while (!stop_.load()) {
    Work w;
    bool have = false;
    {
      std::lock_guard<std::mutex> lock(slot.mu);
      if (!slot.queue.empty()) {
        w = std::move(slot.queue.front());
        slot.queue.pop_front();
        have = true;
      }
    }
    if (have) {
      if (w.peer != nullptr && std::find(slot.peers.begin(), slot.peers.end(), w.peer) == slot.peers.end()) {
        slot.peers.push_back(w.peer);  // a new connection the acceptor handed over
      }
      const double t0 = service::MonotonicSeconds();
      switch (w.kind) {
        case Work::kRequest: HandleRequest(slot, w.request, w.peer); break;
        case Work::kPlace: HandlePlace(slot, *w.place); break;
        case Work::kDrop: slot.runs.erase(w.run_id); break;
      }
      UpdateView(slot, service::MonotonicSeconds() - t0);
      if (slot.peers.empty()) continue;
    }
    // Requests on the slot's same-host connections: after each queued item without waiting, so a
    // busy queue does not starve them; with none queued, wait for either (the slot thread itself
    // is what a worker's request wakes).
    fds.assign(1, pollfd{slot.wake_fd, POLLIN, 0});
    for (const auto& p : slot.peers) fds.push_back(pollfd{p->conn.fd(), POLLIN, 0});
    if (poll(fds.data(), fds.size(), have ? 0 : /*timeout_ms=*/100) <= 0) continue;
    if (fds[0].revents != 0) {
      eventfd_t drained;
      eventfd_read(slot.wake_fd, &drained);
    }
    std::vector<std::shared_ptr<LocalPeer>> ready;
    for (size_t k = 1; k < fds.size(); ++k) {
      if (fds[k].revents != 0) ready.push_back(slot.peers[k - 1]);
    }
    for (const auto& p : ready) {
      if (!ServeLocal(index, p, &bytes)) p->conn.Close();
    }
    std::erase_if(slot.peers, [](const auto& p) { return !p->conn.open(); });
  }
}

void LearnerService::Impl::HandlePlace(Slot& slot, Placement& p) {
  auto server = RunServer::Create(p.options, p.checkpoint_every);
  if (!server.ok()) {
    Warn("cannot start run " + std::to_string(p.run_id) + ": " + server.status().message());
    return;
  }
  if (p.resume_episode > 0) {
    checkpoint::LearnerState state;
    if (!state.ParseFromString(p.state)) {
      Warn("run " + std::to_string(p.run_id) + ": the checkpoint's learner state does not parse");
      return;
    }
    if (Status s = (*server)->Restore(state, p.rows, p.resume_episode); !s.ok()) {
      Warn("run " + std::to_string(p.run_id) + ": cannot restore: " + s.message());
      return;
    }
  }
  RunEntry& e = slot.runs[p.run_id];
  e.epoch = p.epoch;
  e.server = std::move(*server);
  e.held.clear();
  e.trained = false;
  BTRL_LOG(INFO) << "learner " << options_.learner_id << ": run " << p.run_id << " placement " << p.epoch
                 << (p.resume_episode > 0 ? " resumed at episode " + std::to_string(p.resume_episode) : " started");
  status_due_.store(true);  // the scheduler hands out the run's episodes once it hears of it
}

bool LearnerService::Impl::SendReply(const msg::ActReply& r, const std::shared_ptr<LocalPeer>& peer) {
  if (peer != nullptr && peer->conn.open()) {
    if (peer->conn.Send(dds::Encode<msg::ActReplyPubSubType>(r))) return true;
    peer->conn.Close();  // the worker is gone or its connection broke: DDS, where it asks again
  }
  std::shared_lock<std::shared_mutex> lock(dds_mu_);
  return reply_w_.Write(r);
}

void LearnerService::Impl::HandleRequest(Slot& slot, const msg::ActRequest& req, const std::shared_ptr<LocalPeer>& peer) {
  auto it = slot.runs.find(req.run_id());
  if (it == slot.runs.end() || it->second.epoch != req.run_epoch()) {
    // Placed but not restored yet: ask the worker to retry.
    msg::ActReply r = ReplyTo(req, options_.learner_id);
    r.code(msg::REPLY_RETRY);
    r.message("run " + std::to_string(req.run_id()) + " is being restored");
    SendReply(r, peer);
    return;
  }
  RunEntry& e = it->second;
  const int64_t before = e.server->episodes_done();
  ActionRequest a;
  a.lease_id = req.lease_id();
  a.mode = ModeFrom(req.mode());
  a.episode = req.episode();
  a.eval_version = req.eval_version();
  a.step = req.step();
  a.obs = req.obs();
  if (!req.transitions().empty()) a.transition = TransitionFrom(req.transitions()[0]);
  a.end = req.end();
  auto reply = e.server->Handle(a);
  if (!reply.has_value()) {
    // A worker repeats an unanswered request (best-effort topics): keep one copy of each.
    const bool repeat = std::any_of(e.held.begin(), e.held.end(), [&](const HeldRequest& h) {
      return h.request.lease_id() == req.lease_id() && h.request.step() == req.step() && h.request.end() == req.end();
    });
    if (!repeat) e.held.push_back({req, peer});
    return;
  }
  msg::ActReply r = ReplyTo(req, options_.learner_id);
  r.code(reply->code == ReplyCode::kOk ? msg::REPLY_OK
                                       : reply->code == ReplyCode::kRetry ? msg::REPLY_RETRY : msg::REPLY_REJECTED);
  r.message(reply->message.substr(0, 255));
  r.action(reply->action);
  r.env_steps(reply->env_steps);
  r.gradient_steps(reply->gradient_steps);
  const bool written = SendReply(r, peer);
  if (!written && (++reply_write_failures_ == 1 || reply_write_failures_ % 1000 == 0)) {
    Warn("could not publish an action reply (" + std::to_string(reply_write_failures_) +
         " so far); the worker will ask again");
  }
  e.server->Settle();  // max_policy_lag > 0: train while the worker simulates the next step
  if (reply->code == ReplyCode::kRejected) {
    Warn("rejected " + req.worker_id().to_string() + "'s request (run " + std::to_string(req.run_id()) + ", episode " +
         std::to_string(req.episode()) + ", step " + std::to_string(req.step()) + "): " + reply->message);
  }
  AfterHandled(slot, req.run_id(), e);
  if (e.server->episodes_done() != before && !e.held.empty()) {
    std::deque<HeldRequest> held;
    held.swap(e.held);
    for (const HeldRequest& h : held) HandleRequest(slot, h.request, h.peer);
  }
}

void LearnerService::Impl::AfterHandled(Slot& slot, int64_t run_id, RunEntry& e) {
  if (!e.trained && e.server->episodes_done() == e.server->options().episodes) {
    e.trained = true;
    std::lock_guard<std::mutex> lock(route_mu_);
    trained_.insert(run_id);
  }
  if (auto c = e.server->TakeCheckpoint()) PublishCheckpoint(run_id, e.epoch, *c);
  if (auto w = e.server->TakeWeights()) PublishWeights(run_id, *w);
}

void LearnerService::Impl::PublishCheckpoint(int64_t run_id, uint64_t epoch, const CheckpointOut& c) {
  const std::string all = c.learner_state + c.replay_rows;
  const auto ranges = dds::ChunkRanges(all.size(), topics::kChunkBytes);
  const size_t n = ranges.size();
  for (size_t k = 0; k < n; ++k) {
    msg::CheckpointChunk m;
    m.protocol(msg::kProtocolVersion);
    m.learner_id(options_.learner_id);
    m.run_id(run_id);
    m.run_epoch(epoch);
    m.episodes_done(c.episodes_done);
    m.replay_first_row(c.replay_first_row);
    m.replay_total_rows(c.replay_total_rows);
    m.state_bytes(c.learner_state.size());
    m.chunk(static_cast<uint32_t>(k));
    m.num_chunks(static_cast<uint32_t>(n));
    m.data().assign(all.begin() + ranges[k].first, all.begin() + ranges[k].second);
    std::shared_lock<std::shared_mutex> lock(dds_mu_);
    if (!chunk_w_.Write(m)) Warn("could not publish checkpoint chunk " + std::to_string(k) + " of run " + std::to_string(run_id));
  }
}

void LearnerService::Impl::PublishWeights(int64_t run_id, const rl::PolicySnapshot& s) {
  msg::PolicyWeights w;
  w.protocol(msg::kProtocolVersion);
  w.run_id(run_id);
  w.version(s.version);
  w.obs_dim(s.obs_dim);
  w.action_dim(s.action_dim);
  std::vector<int32_t> hidden(s.hidden.begin(), s.hidden.end());
  w.hidden(hidden);
  w.log_std_min(s.log_std_min);
  w.log_std_max(s.log_std_max);
  w.actor(s.actor);
  w.published_ns(service::WallNanos());
  std::shared_lock<std::shared_mutex> lock(dds_mu_);
  weights_w_.Write(w);
}

void LearnerService::Impl::UpdateView(Slot& slot, double busy_s) {
  std::vector<msg::HostedRun> view;
  RejectCounters sum;
  int64_t steps = 0;
  for (auto& [run, e] : slot.runs) {
    msg::HostedRun h;
    h.run_id(run);
    h.run_epoch(e.epoch);
    h.episodes_done(e.server->episodes_done());
    h.env_steps(e.server->env_steps());
    h.gradient_steps(e.server->gradient_steps());
    h.ready(true);
    view.push_back(h);
    const RejectCounters& c = e.server->counters();
    sum.malformed += c.malformed;
    sum.stale += c.stale;
    sum.future += c.future;
    sum.duplicates += c.duplicates;
    sum.inserted += c.inserted;
    steps += e.server->gradient_steps();
  }
  std::lock_guard<std::mutex> lock(slot.view_mu);
  slot.view = std::move(view);
  // Counters of dropped runs stay counted.
  slot.counters.malformed = std::max(slot.counters.malformed, sum.malformed);
  slot.counters.stale = std::max(slot.counters.stale, sum.stale);
  slot.counters.future = std::max(slot.counters.future, sum.future);
  slot.counters.duplicates = std::max(slot.counters.duplicates, sum.duplicates);
  slot.counters.inserted = std::max(slot.counters.inserted, sum.inserted);
  slot.gradient_steps = steps;
  slot.busy_s += busy_s;
}

void LearnerService::Impl::PublishStatus(double now) {
  msg::LearnerStatus s;
  s.protocol(msg::kProtocolVersion);
  s.learner_id(options_.learner_id);
  s.incarnation(incarnation_);
  {
    std::lock_guard<std::mutex> lock(route_mu_);
    s.scheduler_incarnation(scheduler_incarnation_);
  }
  s.host(service::HostName());
  s.pid(static_cast<uint32_t>(getpid()));
  s.slots(static_cast<int32_t>(slots_.size()));
  RejectCounters c;
  int64_t steps = 0;
  double busy = 0;
  for (auto& slot : slots_) {
    std::lock_guard<std::mutex> lock(slot->view_mu);
    busy += slot->busy_s;
    for (const auto& h : slot->view) s.runs().push_back(h);
    c.malformed += slot->counters.malformed;
    c.stale += slot->counters.stale;
    c.future += slot->counters.future;
    c.duplicates += slot->counters.duplicates;
    c.inserted += slot->counters.inserted;
    steps += slot->gradient_steps;
  }
  const double dt = now - last_status_;
  s.gradient_steps_per_s(last_status_ > 0 && dt > 0 ? std::max<double>(0, steps - last_steps_) / dt : 0);
  s.busy_fraction(last_status_ > 0 && dt > 0 ? std::clamp((busy - last_busy_) / (dt * slots_.size()), 0.0, 1.0) : 0);
  last_steps_ = steps;
  last_busy_ = busy;
  last_status_ = now;
  s.rejected_malformed(c.malformed + rejected_malformed_.load());
  s.rejected_unknown_run(rejected_unknown_.load());
  s.rejected_stale(c.stale + rejected_stale_.load());
  s.rejected_future(c.future);
  s.duplicates(c.duplicates);
  s.inserted(c.inserted);
  status_w_.Write(s);
}

Status LearnerService::Impl::Run(const std::atomic<bool>* stop) {
  BTRL_LOG(INFO) << "learner " << options_.learner_id << ": " << options_.slots << " slots on DDS domain "
                 << options_.dds.domain_id;
  while (!stop_.load() && !(stop != nullptr && stop->load())) {
    RelinkIfStale();
    if (dds_ == nullptr) break;  // stopped while re-creating it
    status_due_.store(false);
    PublishStatus(service::MonotonicSeconds());
    for (int i = 0; i < 25 && !status_due_.load() && !stop_.load() && !(stop != nullptr && stop->load()); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  Shutdown();
  return Status::Ok();
}

}  // namespace btrl::learner
