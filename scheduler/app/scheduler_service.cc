#include "scheduler/app/scheduler_service.h"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <algorithm>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <variant>

#include "core/common/logging.h"
#include <google/protobuf/util/json_util.h>

#include "idl/checkpoint.pb.h"
#include "idl/service_status.pb.h"
#include "idl/dds/btrlPubSubTypes.h"
#include "scheduler/policy/placement_policy.h"
#include "scheduler/records/sweep_records.h"
#include "services/common/checkpoint_chunks.h"
#include "services/common/process.h"
#include "services/common/stale_link.h"
#include "services/common/topics.h"
#include "services/config/run_spec.h"
#include "services/config/sweep_config.h"
#include "services/train/run_options.h"
#include "services/train/run_setup.h"
#include "workers/sim/task.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"

namespace btrl::scheduler {
namespace {

namespace msg = btrl::msg;
namespace topics = btrl::dds::topics;

using Message = std::variant<msg::WorkerStatus, msg::LearnerStatus, msg::EpisodeSummary, msg::CheckpointChunk,
                             msg::SweepRequest>;

msg::EpisodeMode ModeOf(WorkKind k) {
  switch (k) {
    case WorkKind::kEvalCurve: return msg::MODE_EVAL_CURVE;
    case WorkKind::kEvalValidation: return msg::MODE_EVAL_VALIDATION;
    default: return msg::MODE_TRAIN;
  }
}

// A run as the service sees it. Its placement and its progress between checkpoints live in the
// PlacementPolicy while it is kActive; a run of a stopped sweep is out of the policy (kStopped) and
// goes back in from its last committed checkpoint when the sweep resumes.
struct RunState {
  int64_t id = 0, sweep_id = 0;
  config::RunSpec spec;
  train::TrainOptions options;
  std::string cell;  // serialised one-cell SweepConfig
  int checkpoint_every = 100;
  train::RunSetup setup;
  RunShape shape;
  enum Phase { kActive, kStopped, kDone, kFailed } phase = kActive;
  bool started = false;
  std::map<int64_t, dds::ChunkAssembly> chunks;  // by episodes_done
  std::map<WorkItem, int> failures;
  std::string last_error;
  // The placement last sent and when: sent again while its learner does not confirm it.
  std::optional<PlaceDecision> placement;
  double placed_at = 0;
  // The stall watch (CheckStalls): when train_done last moved, and its value then.
  double train_moved_at = 0;
  int64_t train_seen = -1;
  double stall_logged_at = 0;
};

struct SweepState {
  int64_t id = 0;
  std::string name;
  bool stopped = false;
  bool finished = false;
  std::vector<int64_t> runs;
  double started = 0;
  std::deque<std::pair<double, int64_t>> rate;  // (time, training episodes done) samples
};

struct WorkerState {
  uint64_t incarnation = 0;
  double last_seen = 0;
  uint64_t episodes_done = 0;
  double busy = 0;
  bool alive = true;
  bool registered = false;         // in the placement policy (alive and serving some task)
  bool hardware = false;           // a robot: only the hardware tasks it announces
  std::vector<std::string> pools;  // the tasks it serves, as registered
};

// The tasks (placement pools) worker status `s` may run: a hardware worker only the hardware tasks
// it announces, a simulation worker the simulated tasks it announces (all of this build's, for a
// worker that announces none). A simulation worker claiming a hardware task does not get it.
std::vector<std::string> PoolsOf(const msg::WorkerStatus& s) {
  std::vector<std::string> pools;
  for (const auto& t : s.tasks()) {
    if (sim::IsHardwareTask(t.to_string()) == s.hardware()) pools.push_back(t.to_string());
  }
  if (pools.empty() && s.tasks().empty() && !s.hardware()) {
    for (const std::string& t : sim::SimTasks().names()) {
      if (!sim::IsHardwareTask(t)) pools.push_back(t);
    }
  }
  std::sort(pools.begin(), pools.end());
  return pools;
}

struct LearnerView {
  uint64_t incarnation = 0;
  double last_seen = 0;
  int slots = 0;
  bool registered = false;  // in the placement policy
  int statuses = 0;         // heard since it (re)appeared
  double steps_per_s = 0;
  double busy = 0;
  std::map<int64_t, uint64_t> hosted;  // run -> epoch, as it reports
  std::map<int64_t, int64_t> hosted_done;  // run -> training episodes done there, as it reports
  std::map<std::pair<int64_t, uint64_t>, double> drops_sent;  // stale (run, epoch) -> when its drop went
};

}  // namespace

class SchedulerService::Impl {
 public:
  explicit Impl(const SchedulerOptions& o) : options_(o) {}
  ~Impl() { dds_.reset(); }
  Status Init();
  Status Run(const std::atomic<bool>* stop);

 private:
  // Makes the DDS participant, its writers and readers; Disconnect() deletes them (a write
  // in between does nothing).
  Status Connect();
  void Disconnect();
  // Re-creates the participant when, since it was made, no learner or worker has been heard
  // while runs wait to be placed: after a SIGKILL and restart on one host, or once at a job's
  // start, the learners and workers went on unheard for good (services/common/stale_link.h has
  // their side). Tries kLonelyS after the participant was made, then after 40, 80, 160 s, then
  // every 160 s; a learner or worker that does not exist yet costs a re-creation every few minutes.
  void RelinkIfLonely(double now);
  void HeardPeer() {
    heard_since_connect_ = true;
    lonely_wait_ = kLonelyS;
  }
  static constexpr double kLonelyS = 20.0;
  static constexpr double kLonelyMaxS = 160.0;
  void Push(Message m) {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(m));
    cv_.notify_one();
  }
  void Handle(const msg::WorkerStatus& s);
  void Handle(const msg::LearnerStatus& s);
  void Handle(const msg::EpisodeSummary& s);
  void Handle(const msg::CheckpointChunk& c);
  void Handle(const msg::SweepRequest& r);
  void Reply(const msg::SweepRequest& r, msg::ReplyCode code, const std::string& message, int64_t sweep);
  StatusOr<int64_t> Launch(const std::string& text, const std::string& source);
  Status LoadUnfinished();
  Status AddRun(int64_t sweep_id, int64_t run_id, const config::RunSpec& spec, const config::SweepConfig& config);
  // Puts run `r` into the placement policy from its newest committed checkpoint, dropping anything
  // the database holds after it.
  Status ResumeProgress(RunState& r);
  void CheckLiveness(double now);
  // Tells learner `id` to drop each run it reports that is not placed there at that epoch (any
  // more): a learner the scheduler gave up on (silent past its timeout) keeps its runs until then.
  void DropStaleRuns(const std::string& id, LearnerView& l);
  void SendDrop(const std::string& learner, int64_t run, uint64_t epoch);
  // Logs a placed run whose training has not moved for kStallS: what the scheduler has out, and
  // how far its learner says it is (a disagreement between the two shows there). A placement its
  // learner has not confirmed for kPlacementUnseenS is sent again (a sample can be lost while the
  // learner's reader is still being matched; the learner ignores a placement it already has).
  void CheckStalls(double now);
  static constexpr double kStallS = 10.0;
  static constexpr double kPlacementUnseenS = 10.0;
  // A live worker whose status does not show the lease it was sent this long ago never got it.
  static constexpr double kLeaseUnseenS = 3.0;
  void LoseLearner(const std::string& id, const std::string& why);
  // Takes an active run out of the policy (its sweep stopped, or it failed): its leases are
  // cancelled and its learner told to drop it.
  void Withdraw(RunState& r);
  // Carries out the policy's decisions: placements to learners, leases to workers.
  void Apply(const Decisions& d);
  Status SendPlacement(RunState& r, const PlaceDecision& p);
  void SendAssignment(const Lease& l);
  // Tells the workers of `ended` leases to stop them, but for the first `silent` ones (their worker
  // knows already, or is a process that is gone).
  void CancelAtWorkers(const std::vector<Lease>& ended, size_t silent = 0);
  void CancelLease(uint64_t lease_id) { CancelAtWorkers(policy_.FailLease(lease_id).leases); }
  // Writes what a result or checkpoint settled: commits, a finished run.
  void Settle(RunState& r, Settlement s);
  Status CommitOne(RunState& r, Commit c);
  void FailRun(RunState& r, const std::string& why);
  void FinishSweepIfDone(int64_t sweep_id);
  void PublishStatus(double now);

  SchedulerOptions options_;
  uint64_t incarnation_ = service::NewIncarnation();
  // Lease ids carry the incarnation in their high bits: a summary for a lease of an earlier
  // scheduler never matches one of this one.
  PlacementPolicy policy_{PolicyOptions{.lease_id_salt = incarnation_ << 32}};
  std::unique_ptr<storage::ResultStore> store_;
  std::unique_ptr<dds::Participant> dds_;
  dds::Writer<msg::EpisodeAssignment> assign_w_;
  dds::Writer<msg::RunPlacement> place_w_;
  dds::Writer<msg::CheckpointChunk> chunk_w_;
  dds::Writer<msg::SweepReply> reply_w_;
  dds::Writer<msg::SweepStatus> status_w_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Message> queue_;

  std::map<int64_t, SweepState> sweeps_;
  std::map<int64_t, RunState> runs_;
  std::map<std::string, WorkerState> workers_;
  std::map<std::string, LearnerView> learners_;
  uint64_t rejected_summaries_ = 0, rejected_workers_ = 0;
  std::map<std::pair<std::string, uint64_t>, msg::SweepReply> replies_;
  std::set<uint64_t> banned_;  // worker incarnations refused for claiming a taken id
  double last_status_ = 0, last_maintenance_ = 0;
  double connected_at_ = 0;       // when the current participant was made
  bool heard_since_connect_ = false;  // a learner or worker status arrived on it
  double lonely_wait_ = kLonelyS;
  const std::atomic<bool>* stop_ = nullptr;  // Run()'s
};

SchedulerService::SchedulerService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SchedulerService::~SchedulerService() = default;
Status SchedulerService::Run(const std::atomic<bool>* stop) { return impl_->Run(stop); }

StatusOr<std::unique_ptr<SchedulerService>> SchedulerService::Create(const SchedulerOptions& options) {
  SchedulerOptions o = options;
  if (o.db.empty()) return InvalidArgumentError("the scheduler needs a results database (--db FILE)");
  if (o.status_file.empty()) o.status_file = o.db + ".status.json";
  if (o.runs_per_slot < 1 || o.runs_per_slot > 16) {
    return InvalidArgumentError("runs per slot must be in 1..16, got " + std::to_string(o.runs_per_slot));
  }
  if (o.train_window < 1 || o.train_window > 2) {
    // The learner keeps the actions of the two newest training episodes for re-runs of a lost one.
    return InvalidArgumentError("the training window must be 1 or 2, got " + std::to_string(o.train_window));
  }
  auto impl = std::make_unique<Impl>(o);
  BTRL_RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<SchedulerService>(new SchedulerService(std::move(impl)));
}

Status SchedulerService::Impl::Init() {
  BTRL_ASSIGN_OR_RETURN(store_, storage::ResultStore::Open(options_.db));
  BTRL_RETURN_IF_ERROR(LoadUnfinished());
  return Connect();
}

Status SchedulerService::Impl::Connect() {
  connected_at_ = service::MonotonicSeconds();
  heard_since_connect_ = false;
  dds::DdsOptions d = options_.dds;
  d.name = "btrl scheduler";
  BTRL_ASSIGN_OR_RETURN(dds_, dds::Participant::Create(d));
  BTRL_ASSIGN_OR_RETURN(assign_w_, dds_->MakeWriter<msg::EpisodeAssignmentPubSubType>(topics::kAssign, "control"));
  BTRL_ASSIGN_OR_RETURN(place_w_, dds_->MakeWriter<msg::RunPlacementPubSubType>(topics::kPlacement, "control"));
  BTRL_ASSIGN_OR_RETURN(chunk_w_, dds_->MakeWriter<msg::CheckpointChunkPubSubType>(topics::kCheckpointDown, "bulk"));
  BTRL_ASSIGN_OR_RETURN(reply_w_, dds_->MakeWriter<msg::SweepReplyPubSubType>(topics::kSweepReply, "control"));
  BTRL_ASSIGN_OR_RETURN(status_w_, dds_->MakeWriter<msg::SweepStatusPubSubType>(topics::kSweepStatus, "status"));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::WorkerStatusPubSubType>(
      topics::kWorkerStatus, "status", [this](const msg::WorkerStatus& m, const auto&) { Push(m); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::LearnerStatusPubSubType>(
      topics::kLearnerStatus, "status", [this](const msg::LearnerStatus& m, const auto&) { Push(m); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::EpisodeSummaryPubSubType>(
      topics::kEpisodeSummary, "control", [this](const msg::EpisodeSummary& m, const auto&) { Push(m); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::CheckpointChunkPubSubType>(
      topics::kCheckpointUp, "bulk", [this](const msg::CheckpointChunk& m, const auto&) { Push(m); }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<msg::SweepRequestPubSubType>(
      topics::kSweepRequest, "control", [this](const msg::SweepRequest& m, const auto&) { Push(m); }));
  return Status::Ok();
}


Status SchedulerService::Impl::AddRun(int64_t sweep_id, int64_t run_id, const config::RunSpec& spec,
                                      const config::SweepConfig& config) {
  RunState r;
  r.id = run_id;
  r.sweep_id = sweep_id;
  r.spec = spec;
  BTRL_ASSIGN_OR_RETURN(r.options, train::TrainOptionsFor(config, spec));
  r.checkpoint_every = config.checkpoint_every();
  r.cell = train::SweepConfigFor(r.options, r.checkpoint_every).SerializeAsString();
  BTRL_ASSIGN_OR_RETURN(r.setup, train::BuildRunSetup(r.options));
  BTRL_RETURN_IF_ERROR(store_->SetContexts(run_id, storage::ContextSetKind::kTraining, r.setup.plan.training));
  BTRL_RETURN_IF_ERROR(store_->SetContexts(run_id, storage::ContextSetKind::kValidation, r.setup.plan.validation));
  // The plan's sizes, not the options': a task with a dataset (pivoting) validates on its own list
  // (16 boxes) whatever num_validation says, and an item past the plan's list has no context.
  r.shape = {r.options.episodes, r.options.eval_every, static_cast<int>(r.setup.plan.training.size()),
             static_cast<int>(r.setup.plan.validation.size()), options_.train_window};
  SweepState& sweep = sweeps_[sweep_id];
  auto [it, inserted] = runs_.emplace(run_id, std::move(r));
  if (sweep.stopped) {
    it->second.phase = RunState::kStopped;  // it goes into the policy when the sweep resumes
  } else {
    BTRL_RETURN_IF_ERROR(ResumeProgress(it->second));
  }
  sweep.runs.push_back(run_id);
  return Status::Ok();
}

Status SchedulerService::Impl::ResumeProgress(RunState& r) {
  BTRL_ASSIGN_OR_RETURN(auto stored, store_->LatestCheckpoint(r.id));
  int64_t committed = 0;
  std::vector<CurveResult> curve;
  if (stored.has_value()) {
    checkpoint::TrainerCheckpoint c;
    if (!c.ParseFromString(stored->state)) {
      return DataLossError("run " + std::to_string(r.id) + ": its checkpoint does not parse");
    }
    BTRL_RETURN_IF_ERROR(train::CheckCheckpointMatches(c, r.options));
    committed = stored->episode;
    for (const auto& p : c.curve()) curve.push_back({p.episode(), p.mean_return(), p.collisions(), p.successes()});
  }
  BTRL_RETURN_IF_ERROR(store_->DiscardAfter(r.id, static_cast<int>(committed)));
  BTRL_RETURN_IF_ERROR(policy_.AddRun(r.id, r.shape, committed, std::move(curve), r.options.task.name));
  r.phase = RunState::kActive;
  r.chunks.clear();
  return Status::Ok();
}

Status SchedulerService::Impl::LoadUnfinished() {
  BTRL_ASSIGN_OR_RETURN(auto reader, storage::ResultReader::Open(options_.db));
  BTRL_ASSIGN_OR_RETURN(auto sweeps, reader->Sweeps());
  for (const storage::SweepInfo& sw : sweeps) {
    if (!sw.finished_at.empty()) continue;
    auto cfg = config::SweepConfigFromText(sw.config_text, "sweep " + std::to_string(sw.id));
    if (!cfg.ok()) {
      BTRL_LOG(WARNING) << "scheduler: sweep " << sw.id << " has a config this btrl cannot read: " << cfg.status();
      continue;
    }
    storage::RunFilter f;
    f.sweep = sw.id;
    BTRL_ASSIGN_OR_RETURN(auto runs, reader->Runs(f));
    SweepState& s = sweeps_[sw.id];
    s.id = sw.id;
    s.name = sw.name;
    s.stopped = !sw.stopped_at.empty();  // `btrl sweep stop` outlives a scheduler restart
    s.started = service::MonotonicSeconds();
    for (const storage::RunInfo& ri : runs) {
      if (ri.status == "finished" || ri.status == "failed") {
        s.runs.push_back(ri.id);
        RunState done;
        done.id = ri.id;
        done.sweep_id = sw.id;
        done.phase = ri.status == "finished" ? RunState::kDone : RunState::kFailed;
        runs_.emplace(ri.id, std::move(done));
        continue;
      }
      config::RunSpec spec{ri.record.task, ri.record.method, ri.record.num_contexts, ri.record.num_actions,
                           ri.record.seed_index, ri.record.seed};
      if (Status st = AddRun(sw.id, ri.id, spec, cfg->config); !st.ok()) {
        BTRL_LOG(WARNING) << "scheduler: run " << ri.id << " cannot resume: " << st;
      }
    }
    FinishSweepIfDone(sw.id);  // every run ended before the last scheduler could say so
    BTRL_LOG(INFO) << "scheduler: sweep " << sw.id << " (" << sw.name << ") "
                   << (s.stopped ? "is stopped (since " + sw.stopped_at + "; `btrl sweep resume` continues it)"
                                 : "resumes")
                   << " with " << s.runs.size() << " runs";
  }
  return Status::Ok();
}

StatusOr<int64_t> SchedulerService::Impl::Launch(const std::string& text, const std::string& source) {
  BTRL_ASSIGN_OR_RETURN(config::LoadedSweepConfig loaded, config::SweepConfigFromText(text, source));
  BTRL_ASSIGN_OR_RETURN(std::vector<config::RunSpec> specs, config::ExpandRuns(loaded.config));
  // Every run must build before anything is written: a bad cell leaves no half-made sweep.
  for (const config::RunSpec& spec : specs) {
    BTRL_ASSIGN_OR_RETURN(train::TrainOptions o, train::TrainOptionsFor(loaded.config, spec));
    BTRL_RETURN_IF_ERROR(train::BuildRunSetup(o).status());
  }
  BTRL_ASSIGN_OR_RETURN(SweepRows rows, RecordSweep(store_.get(), loaded.config.name(), text, specs));
  const int64_t sweep = rows.sweep;
  SweepState& s = sweeps_[sweep];
  s.id = sweep;
  s.name = loaded.config.name();
  s.started = service::MonotonicSeconds();
  for (size_t i = 0; i < specs.size(); ++i) {
    BTRL_RETURN_IF_ERROR(AddRun(sweep, rows.runs[i], specs[i], loaded.config));
  }
  BTRL_LOG(INFO) << "scheduler: sweep " << sweep << " (" << s.name << ") launched with " << specs.size() << " runs";
  return sweep;
}

void SchedulerService::Impl::Reply(const msg::SweepRequest& r, msg::ReplyCode code, const std::string& message,
                                   int64_t sweep) {
  msg::SweepReply rep;
  rep.protocol(msg::kProtocolVersion);
  rep.client_id(r.client_id().to_string());
  rep.request_id(r.request_id());
  rep.code(code);
  rep.message(message.substr(0, 2047));
  rep.sweep_id(sweep);
  reply_w_.Write(rep);
  replies_[{r.client_id().to_string(), r.request_id()}] = rep;
}


void SchedulerService::Impl::Handle(const msg::SweepRequest& r) {
  // Clients resend until they hear back (the reply may beat discovery); answer a resend with the
  // same reply instead of acting twice.
  auto seen = replies_.find({r.client_id().to_string(), r.request_id()});
  if (seen != replies_.end()) {
    reply_w_.Write(seen->second);
    return;
  }
  if (r.protocol() != msg::kProtocolVersion) {
    return Reply(r, msg::REPLY_REJECTED, "protocol version " + std::to_string(r.protocol()) + " is not spoken here", 0);
  }
  switch (r.command()) {
    case msg::SWEEP_LAUNCH: {
      auto id = Launch(r.config_text(), r.config_source().to_string().empty() ? "sweep config" : r.config_source().to_string());
      if (!id.ok()) return Reply(r, msg::REPLY_REJECTED, id.status().message(), 0);
      return Reply(r, msg::REPLY_OK, "sweep " + std::to_string(*id) + " launched", *id);
    }
    case msg::SWEEP_STOP:
    case msg::SWEEP_RESUME: {
      auto it = sweeps_.find(r.sweep_id());
      if (it == sweeps_.end()) {
        return Reply(r, msg::REPLY_REJECTED, "no unfinished sweep " + std::to_string(r.sweep_id()), 0);
      }
      const bool stop = r.command() == msg::SWEEP_STOP;
      if (Status st = store_->SetSweepStopped(r.sweep_id(), stop); !st.ok()) {
        return Reply(r, msg::REPLY_REJECTED, "cannot record the " + std::string(stop ? "stop" : "resume") + ": " + st.message(), 0);
      }
      it->second.stopped = stop;
      for (int64_t id : it->second.runs) {
        RunState& run = runs_[id];
        if (stop && run.phase == RunState::kActive) {
          Withdraw(run);
          run.phase = RunState::kStopped;
        } else if (!stop && run.phase == RunState::kStopped) {
          if (Status st = ResumeProgress(run); !st.ok()) FailRun(run, "resuming: " + st.message());
        }
      }
      return Reply(r, msg::REPLY_OK, std::string("sweep ") + std::to_string(r.sweep_id()) + (stop ? " stopped" : " resumed"),
                   r.sweep_id());
    }
    case msg::SWEEP_STATUS:
      return Reply(r, msg::REPLY_OK, "see " + options_.status_file, r.sweep_id());
  }
}


void SchedulerService::Impl::Handle(const msg::WorkerStatus& s) {
  if (s.protocol() != msg::kProtocolVersion) return;
  HeardPeer();
  const double now = service::MonotonicSeconds();
  const std::string id = s.worker_id().to_string();
  auto it = workers_.find(id);
  if (banned_.contains(s.incarnation())) {
    ++rejected_workers_;
    return;
  }
  if (it != workers_.end() && it->second.alive && it->second.incarnation != s.incarnation() &&
      now - it->second.last_seen < options_.worker_timeout_s) {
    // Another live process claims this id: refuse the newcomer for good (a worker that really
    // restarted comes back with a fresh incarnation once the old one has gone silent).
    ++rejected_workers_;
    banned_.insert(s.incarnation());
    BTRL_LOG(WARNING) << "scheduler: refusing worker '" << id << "' (pid " << s.pid() << " on " << s.host().to_string()
                      << "): the id is held by a live worker";
    return;
  }
  WorkerState& w = workers_[id];
  const std::vector<std::string> pools = PoolsOf(s);
  if (w.incarnation != s.incarnation()) {
    // A new process under this id: the old one's lease is gone with it (nothing to tell it).
    if (w.registered) CancelAtWorkers(policy_.LoseWorker(id).leases, 1);
    w = WorkerState{};
    w.incarnation = s.incarnation();
    (void)store_->RecordWorker(id, s.host().to_string(), s.pid());
    if (pools.empty()) {
      BTRL_LOG(WARNING) << "scheduler: worker " << id << " on " << s.host().to_string() << " serves no task it may run ("
                        << (s.hardware() ? "a hardware worker announcing no hardware task" : "a simulation worker announcing only hardware tasks")
                        << "); it gets no episodes";
    }
  } else if (w.registered && pools != w.pools) {
    BTRL_LOG(INFO) << "scheduler: worker " << id << " now announces other tasks; registering it again";
    CancelAtWorkers(policy_.LoseWorker(id).leases);
    w.registered = false;
  }
  w.last_seen = now;
  w.alive = true;
  w.hardware = s.hardware();
  w.episodes_done = s.episodes_done();
  w.busy = s.busy_fraction();
  if (!w.registered && !pools.empty()) {
    if (Status st = policy_.AddWorker(id, s.host().to_string(), pools); !st.ok()) {
      ++rejected_workers_;
      BTRL_LOG(WARNING) << "scheduler: worker " << id << " not taken: " << st;
      return;
    }
    w.registered = true;
    w.pools = pools;
  }
  const Lease* l = policy_.leases().LeaseOf(id);
  if (l != nullptr && s.lease_id() != l->id && now - l->granted_at > kLeaseUnseenS) {
    // Not running the lease it was sent kLeaseUnseenS ago: lost on the way (sent while the
    // worker's DDS link was stale, or while it re-created its participant). Without this the
    // lease, and the run's training behind it, waited for good (the netns test saw 150 s).
    BTRL_LOG(WARNING) << "scheduler: worker " << id << " is not running lease " << l->id << " (run " << l->run << ", "
                      << (l->item.kind == WorkKind::kTrain ? "training" : "evaluation") << " episode " << l->item.episode
                      << ") " << static_cast<int>(now - l->granted_at) << " s after it was sent; it goes out again";
    CancelLease(l->id);
  }
}

void SchedulerService::Impl::Handle(const msg::LearnerStatus& s) {
  if (s.protocol() != msg::kProtocolVersion) return;
  HeardPeer();
  const std::string id = s.learner_id().to_string();
  auto it = learners_.find(id);
  if (it != learners_.end() && it->second.incarnation != s.incarnation()) LoseLearner(id, "it restarted");
  LearnerView& l = learners_[id];
  l.incarnation = s.incarnation();
  l.last_seen = service::MonotonicSeconds();
  l.slots = s.slots();
  l.steps_per_s = s.gradient_steps_per_s();
  l.busy = s.busy_fraction();
  // Placed on from its second status on (a quarter second later): by then its other readers have
  // matched too, so the first placement is not sent before the learner can hear it.
  if (!l.registered && ++l.statuses >= 2) {
    // One learner process per host in a cluster; a host-less status (a hand-made client) is
    // still one place of its own.
    const std::string host = s.host().to_string().empty() ? id : s.host().to_string();
    if (Status st = policy_.AddLearner(id, host, s.slots() * options_.runs_per_slot); !st.ok()) {
      if (it == learners_.end()) BTRL_LOG(WARNING) << "scheduler: learner " << id << " not taken: " << st;
      return;
    }
    l.registered = true;
  }
  l.hosted.clear();
  l.hosted_done.clear();
  if (s.scheduler_incarnation() == incarnation_) {
    for (const msg::HostedRun& h : s.runs()) {
      l.hosted[h.run_id()] = h.run_epoch();
      l.hosted_done[h.run_id()] = h.episodes_done();
    }
  }
  DropStaleRuns(id, l);
  for (const auto& [run, epoch] : l.hosted) {
    // The placement is loaded: its episodes may go out (a no-op once confirmed).
    const std::string* at = policy_.LearnerOf(run);
    if (at != nullptr && *at == id && policy_.EpochOf(run) == epoch) policy_.RunLoaded(run, epoch);
  }
}

void SchedulerService::Impl::Handle(const msg::EpisodeSummary& s) {
  const Lease* found = policy_.leases().Find(s.lease_id());
  auto w = workers_.find(s.worker_id().to_string());
  if (s.protocol() != msg::kProtocolVersion || found == nullptr || found->worker != s.worker_id().to_string() ||
      w == workers_.end() || w->second.incarnation != s.worker_incarnation() || found->run != s.run_id() ||
      found->run_epoch != s.run_epoch()) {
    ++rejected_summaries_;
    return;
  }
  const Lease lease = *found;
  RunState& r = runs_.at(lease.run);
  if (s.failed()) {
    CancelAtWorkers(policy_.FailLease(lease.id).leases, 1);  // its own worker knows
    r.last_error = s.error().to_string();
    if (s.aborted() && w->second.hardware) {
      // A hardware episode the operator or a lost robot bridge stopped: not the run's fault. Only
      // a hardware worker may say so; from a simulation worker it counts as a failure.
      BTRL_LOG(INFO) << "scheduler: run " << r.id << ": episode aborted on " << s.worker_id().to_string() << ": "
                     << s.error().to_string() << "; it goes out again";
      return;
    }
    if (++r.failures[lease.item] >= options_.max_item_failures) {
      FailRun(r, "an episode failed " + std::to_string(options_.max_item_failures) + " times; last: " + s.error().to_string());
    }
    return;
  }
  Settlement settled;
  if (lease.item.kind == WorkKind::kTrain) {
    TrainResult t;
    t.episode = s.episode();
    t.context_index = s.context_index();
    t.episode_return = s.episode_return();
    t.outcome = s.outcome().to_string();
    t.steps = s.steps();
    t.transitions = s.transitions();
    t.env_steps = s.env_steps();
    t.gradient_steps = s.gradient_steps();
    t.worker = s.worker_id().to_string();
    t.wall_ms = s.wall_ms();
    settled = policy_.CompleteTrain(lease.id, t);
  } else {
    settled = policy_.CompleteEval(lease.id, {s.context_index(), s.episode_return(), s.outcome().to_string(), s.steps()});
  }
  if (!settled.accepted) ++rejected_summaries_;
  Settle(r, std::move(settled));
}

void SchedulerService::Impl::Handle(const msg::CheckpointChunk& c) {
  auto it = runs_.find(c.run_id());
  if (c.protocol() != msg::kProtocolVersion || it == runs_.end() || it->second.phase != RunState::kActive ||
      c.run_epoch() == 0 || policy_.EpochOf(c.run_id()) != c.run_epoch()) {
    return;
  }
  RunState& r = it->second;
  dds::ChunkAssembly& a = r.chunks[c.episodes_done()];
  const dds::ChunkMeta meta{c.num_chunks(), c.state_bytes(), c.replay_first_row(), c.replay_total_rows()};
  if (!a.Add(c.chunk(), meta, std::string_view(reinterpret_cast<const char*>(c.data().data()), c.data().size()))) {
    BTRL_LOG(WARNING) << "scheduler: run " << c.run_id() << ": checkpoint chunk " << c.chunk() << " of "
                      << c.num_chunks() << " at episode " << c.episodes_done() << " contradicts the others; ignored";
    return;
  }
  if (!a.complete()) return;
  PendingCheckpoint pc;
  pc.episodes_done = c.episodes_done();
  pc.replay_first_row = a.meta().replay_first_row;
  pc.replay_total_rows = a.meta().replay_total_rows;
  const bool whole = a.Take(&pc.learner_state, &pc.replay_rows);
  r.chunks.erase(c.episodes_done());
  if (!whole) {
    BTRL_LOG(WARNING) << "scheduler: run " << c.run_id() << ": the checkpoint at episode " << c.episodes_done()
                      << " is shorter than its learner state; ignored";
    return;
  }
  Settle(r, policy_.OfferCheckpoint(r.id, c.run_epoch(), std::move(pc)));
}

void SchedulerService::Impl::CancelAtWorkers(const std::vector<Lease>& ended, size_t silent) {
  for (size_t k = silent; k < ended.size(); ++k) {
    const Lease& l = ended[k];
    auto w = workers_.find(l.worker);
    if (w == workers_.end()) continue;
    msg::EpisodeAssignment a;
    a.protocol(msg::kProtocolVersion);
    a.worker_id(l.worker);
    a.worker_incarnation(w->second.incarnation);
    a.scheduler_incarnation(incarnation_);
    a.lease_id(l.id);
    a.cancel(true);
    assign_w_.Write(a);
  }
}

void SchedulerService::Impl::SendDrop(const std::string& learner, int64_t run, uint64_t epoch) {
  msg::RunPlacement p;
  p.protocol(msg::kProtocolVersion);
  p.learner_id(learner);
  p.scheduler_incarnation(incarnation_);
  p.run_id(run);
  p.run_epoch(epoch);
  p.drop(true);
  place_w_.Write(p);
}

void SchedulerService::Impl::Withdraw(RunState& r) {
  const std::string* at = policy_.LearnerOf(r.id);
  const std::string learner = at != nullptr ? *at : "";
  const uint64_t epoch = policy_.EpochOf(r.id);
  CancelAtWorkers(policy_.RemoveRun(r.id));
  if (!learner.empty()) SendDrop(learner, r.id, epoch);
  r.chunks.clear();
}

void SchedulerService::Impl::LoseLearner(const std::string& id, const std::string& why) {
  // Nothing to tell a learner that is gone; its runs' leases are cancelled at their workers.
  const Displaced d = policy_.LoseLearner(id);
  CancelAtWorkers(d.leases);
  for (int64_t run : d.runs) runs_.at(run).chunks.clear();
  learners_.erase(id);
  BTRL_LOG(WARNING) << "scheduler: learner " << id << " lost (" << why << "); " << d.runs.size()
                    << " runs go back to their last checkpoint";
}

void SchedulerService::Impl::CheckLiveness(double now) {
  for (auto& [id, w] : workers_) {
    if (w.alive && now - w.last_seen > options_.worker_timeout_s) {
      w.alive = false;
      if (!w.registered) continue;
      w.registered = false;
      const Displaced d = policy_.LoseWorker(id);
      if (!d.leases.empty()) BTRL_LOG(WARNING) << "scheduler: worker " << id << " went silent; its episode is handed out again";
      // Sent although the worker may not hear it now: if it is only cut off, the reliable
      // writer delivers the cancel when the link is back and the worker drops the stale
      // episode at once instead of waiting for its learner to time out.
      CancelAtWorkers(d.leases);
    }
  }
  std::vector<std::string> lost;
  for (const auto& [id, l] : learners_) {
    if (now - l.last_seen > options_.learner_timeout_s) lost.push_back(id);
  }
  for (const std::string& id : lost) LoseLearner(id, "silent for " + std::to_string(options_.learner_timeout_s) + " s");
}

void SchedulerService::Impl::RelinkIfLonely(double now) {
  if (heard_since_connect_ || now - connected_at_ < lonely_wait_) return;
  const size_t waiting = policy_.pending_runs();
  if (waiting == 0) return;
  BTRL_LOG(WARNING) << "scheduler: no learner or worker heard in the " << static_cast<int>(now - connected_at_)
                    << " s since the DDS participant was made, with " << waiting
                    << " run(s) waiting; re-creating the DDS participant (next try after "
                    << static_cast<int>(std::min(2 * lonely_wait_, kLonelyMaxS)) << " s)";
  lonely_wait_ = std::min(2 * lonely_wait_, kLonelyMaxS);
  Disconnect();  // the old listeners are gone before the new participant is made
  (void)service::Reconnect("scheduler", [this] {
    Status st = Connect();
    if (!st.ok()) Disconnect();
    return st;
  }, [this] { return stop_ != nullptr && stop_->load(); });
}

void SchedulerService::Impl::Disconnect() {
  assign_w_ = {};
  place_w_ = {};
  chunk_w_ = {};
  reply_w_ = {};
  status_w_ = {};
  dds_.reset();
}

void SchedulerService::Impl::DropStaleRuns(const std::string& id, LearnerView& l) {
  const double now = service::MonotonicSeconds();
  for (auto it = l.drops_sent.begin(); it != l.drops_sent.end();) {
    it = now - it->second > 10 ? l.drops_sent.erase(it) : std::next(it);
  }
  for (const auto& [run_id, epoch] : l.hosted) {
    const std::string* at = policy_.LearnerOf(run_id);
    if (at != nullptr && *at == id && policy_.EpochOf(run_id) == epoch) continue;
    auto [sent, fresh] = l.drops_sent.try_emplace({run_id, epoch}, now);
    if (!fresh && now - sent->second < 2) continue;
    sent->second = now;
    BTRL_LOG(INFO) << "scheduler: learner " << id << " still hosts run " << run_id << " placement " << epoch
                   << ", which is no longer placed there; telling it to drop it";
    SendDrop(id, run_id, epoch);
  }
}

void SchedulerService::Impl::CheckStalls(double now) {
  for (auto& [id, r] : runs_) {
    if (r.phase == RunState::kActive && r.placement.has_value() && policy_.EpochOf(id) == r.placement->epoch &&
        !policy_.IsLoaded(id) && now - r.placed_at > kPlacementUnseenS) {
      std::string reports = "nothing (not heard)";
      if (auto lv = learners_.find(r.placement->learner); lv != learners_.end()) {
        reports.clear();
        for (const auto& [run, epoch] : lv->second.hosted) {
          reports += (reports.empty() ? "" : ", ") + std::to_string(run) + "@" + std::to_string(epoch);
        }
        if (reports.empty()) reports = "no runs";
      }
      BTRL_LOG(WARNING) << "scheduler: run " << id << " placement " << r.placement->epoch << " on learner "
                        << r.placement->learner << " not confirmed " << static_cast<int>(now - r.placed_at)
                        << " s after it was sent (the learner reports " << reports << "); sending it again";
      if (Status st = SendPlacement(r, *r.placement); !st.ok()) {
        FailRun(r, st.message());
        continue;
      }
      r.placed_at = now;
    }
    const RunProgress* p = r.phase == RunState::kActive ? policy_.Progress(id) : nullptr;
    const int64_t done = p != nullptr ? p->train_done() : -1;
    if (p == nullptr || !policy_.IsLoaded(id) || done != r.train_seen || done == r.options.episodes) {
      r.train_seen = done;
      r.train_moved_at = now;
      continue;
    }
    if (now - r.train_moved_at < kStallS || now - r.stall_logged_at < kStallS) continue;
    r.stall_logged_at = now;
    std::string out;
    for (uint64_t lease_id : policy_.leases().LeaseIdsOf(id)) {
      const Lease* l = policy_.leases().Find(lease_id);
      if (l == nullptr) continue;
      auto w = workers_.find(l->worker);
      out += std::string(out.empty() ? "" : ", ") + (l->item.kind == WorkKind::kTrain ? "train " : "eval ") +
             std::to_string(l->item.episode) + " on " + l->worker + " for " +
             std::to_string(static_cast<int>(now - l->granted_at)) + " s" +
             (w != workers_.end() && w->second.alive ? "" : " (silent)");
    }
    const std::string learner = policy_.LearnerOf(id) != nullptr ? *policy_.LearnerOf(id) : "";
    std::string at_learner = "does not report it";
    if (auto lv = learners_.find(learner); lv != learners_.end()) {
      auto h = lv->second.hosted.find(id);
      if (h != lv->second.hosted.end()) {
        at_learner = "reports placement " + std::to_string(h->second) + " at " +
                     std::to_string(lv->second.hosted_done[id]) + " training episodes";
      }
    }
    BTRL_LOG(WARNING) << "scheduler: run " << id << " (placement " << policy_.EpochOf(id) << "): no training episode back for "
                      << static_cast<int>(now - r.train_moved_at) << " s at " << done << " of " << r.options.episodes
                      << "; out: " << (out.empty() ? "nothing" : out) << "; learner " << learner << " " << at_learner;
  }
}

Status SchedulerService::Impl::SendPlacement(RunState& r, const PlaceDecision& pd) {
  std::string state, rows;
  const int64_t resume = pd.resume_episode;
  if (resume > 0) {
    BTRL_ASSIGN_OR_RETURN(auto stored, store_->LatestCheckpoint(r.id));
    if (!stored.has_value() || stored->episode != resume) {
      return DataLossError("run " + std::to_string(r.id) + ": checkpoint " + std::to_string(resume) + " is gone");
    }
    checkpoint::TrainerCheckpoint c;
    if (!c.ParseFromString(stored->state)) return DataLossError("run " + std::to_string(r.id) + ": checkpoint does not parse");
    state = c.learner().SerializeAsString();
    const int64_t live = std::max<int64_t>(0, stored->replay_rows - stored->replay_capacity);
    BTRL_ASSIGN_OR_RETURN(rows, store_->ReadReplayRows(r.id, live, stored->replay_rows));
  }
  msg::RunPlacement p;
  p.protocol(msg::kProtocolVersion);
  p.learner_id(pd.learner);
  p.scheduler_incarnation(incarnation_);
  p.run_id(r.id);
  p.run_epoch(pd.epoch);
  p.run_options(std::vector<uint8_t>(r.cell.begin(), r.cell.end()));
  p.checkpoint_every(r.checkpoint_every);
  p.resume_episode(resume);
  const std::string all = state + rows;
  p.checkpoint_bytes(all.size());
  place_w_.Write(p);
  if (resume > 0) {
    const size_t n = std::max<size_t>(1, (all.size() + topics::kChunkBytes - 1) / topics::kChunkBytes);
    for (size_t k = 0; k < n; ++k) {
      msg::CheckpointChunk m;
      m.protocol(msg::kProtocolVersion);
      m.learner_id(pd.learner);
      m.run_id(r.id);
      m.run_epoch(pd.epoch);
      m.episodes_done(resume);
      m.state_bytes(state.size());
      m.chunk(static_cast<uint32_t>(k));
      m.num_chunks(static_cast<uint32_t>(n));
      const size_t from = k * topics::kChunkBytes;
      const size_t len = std::min(topics::kChunkBytes, all.size() - std::min(all.size(), from));
      m.data().assign(all.begin() + from, all.begin() + from + len);
      chunk_w_.Write(m);
    }
  }
  if (!r.started) {
    BTRL_RETURN_IF_ERROR(store_->MarkRunStarted(r.id));
    r.started = true;
  }
  return Status::Ok();
}


void SchedulerService::Impl::Apply(const Decisions& d) {
  for (const PlaceDecision& p : d.placements) {
    RunState& r = runs_.at(p.run);
    if (Status s = SendPlacement(r, p); !s.ok()) {
      FailRun(r, s.message());
      continue;
    }
    r.placement = p;
    r.placed_at = service::MonotonicSeconds();
    if (!r.started) {
      if (Status s = store_->MarkRunStarted(r.id); !s.ok()) BTRL_LOG(WARNING) << "scheduler: run " << r.id << ": " << s;
      r.started = true;
    }
  }
  for (const Lease& l : d.assignments) SendAssignment(l);
}

void SchedulerService::Impl::SendAssignment(const Lease& l) {
  const RunState& r = runs_.at(l.run);
  const std::string* learner = policy_.LearnerOf(l.run);
  msg::EpisodeAssignment a;
  a.protocol(msg::kProtocolVersion);
  a.worker_id(l.worker);
  a.worker_incarnation(workers_.at(l.worker).incarnation);
  a.scheduler_incarnation(incarnation_);
  a.lease_id(l.id);
  a.sweep_id(r.sweep_id);
  a.run_id(r.id);
  a.run_epoch(l.run_epoch);
  a.learner_id(learner != nullptr ? *learner : "");
  a.mode(ModeOf(l.item.kind));
  const rollout::RunPlan& plan = r.setup.plan;
  if (l.item.kind == WorkKind::kTrain) {
    a.episode(l.item.episode);
    const int c = plan.ContextIndexForEpisode(l.item.episode);
    a.context_index(c);
    a.context_values(plan.training[c]);
  } else {
    a.eval_version(l.item.episode);
    a.context_index(l.item.context_index);
    a.context_values(l.item.kind == WorkKind::kEvalCurve ? plan.training[l.item.context_index]
                                                         : plan.validation[l.item.context_index]);
  }
  a.run_options(std::vector<uint8_t>(r.cell.begin(), r.cell.end()));
  assign_w_.Write(a);
}

void SchedulerService::Impl::Settle(RunState& r, Settlement s) {
  CancelAtWorkers(s.ended);
  for (Commit& c : s.commits) {
    if (Status st = CommitOne(r, std::move(c)); !st.ok()) {
      FailRun(r, "committing a checkpoint: " + st.message());
      return;
    }
  }
  if (!s.finished.has_value()) return;
  // The policy has forgotten the run; drop it from the learner that hosted it.
  if (!s.learner.empty()) SendDrop(s.learner, r.id, 0);
  std::vector<storage::EvaluationRow> rows;
  for (const EvalResult& e : *s.finished) {
    rows.push_back({e.context_index, r.setup.plan.validation[e.context_index], e.episode_return, e.outcome, e.steps});
  }
  if (Status st = store_->FinishRun(r.id, rows); !st.ok()) {
    FailRun(r, "finishing: " + st.message());
    return;
  }
  r.phase = RunState::kDone;
  r.chunks.clear();
  BTRL_LOG(INFO) << "scheduler: run " << r.id << " finished";
  FinishSweepIfDone(r.sweep_id);
}

Status SchedulerService::Impl::CommitOne(RunState& r, Commit c) {
  checkpoint::TrainerCheckpoint tc;
  tc.set_layout_version(train::kCheckpointLayoutVersion);
  tc.set_options_fingerprint(train::OptionsFingerprint(r.options));
  tc.set_episodes_done(static_cast<int32_t>(c.checkpoint.episodes_done));
  if (!tc.mutable_learner()->ParseFromString(c.checkpoint.learner_state)) {
    return DataLossError("run " + std::to_string(r.id) + ": the learner's checkpoint does not parse");
  }
  for (const CurveResult& p : c.full_curve) {
    auto* q = tc.add_curve();
    q->set_episode(static_cast<int32_t>(p.episode));
    q->set_mean_return(p.mean_return);
    q->set_collisions(p.collisions);
    q->set_successes(p.successes);
  }
  storage::CheckpointWrite w;
  w.episode = static_cast<int>(c.checkpoint.episodes_done);
  w.state = tc.SerializeAsString();
  for (const TrainResult& t : c.episodes) {
    w.episodes.push_back({static_cast<int>(t.episode), t.context_index, t.episode_return, t.outcome, t.steps,
                          t.transitions, t.worker, t.wall_ms});
  }
  for (const CurveResult& p : c.curve) {
    w.curve.push_back({static_cast<int>(p.episode), p.mean_return, p.collisions, p.successes});
  }
  w.replay_first_row = c.checkpoint.replay_first_row;
  w.replay_total_rows = c.checkpoint.replay_total_rows;
  w.replay_num_rows = c.checkpoint.replay_total_rows - c.checkpoint.replay_first_row;
  w.replay_data = std::move(c.checkpoint.replay_rows);
  w.replay_capacity = r.options.buffer_size;
  return store_->CommitCheckpoint(r.id, w);
}


void SchedulerService::Impl::FailRun(RunState& r, const std::string& why) {
  BTRL_LOG(ERROR) << "scheduler: run " << r.id << " failed: " << why;
  if (r.phase == RunState::kActive) Withdraw(r);
  (void)store_->MarkRunFailed(r.id, why);
  r.phase = RunState::kFailed;
  r.chunks.clear();
  FinishSweepIfDone(r.sweep_id);
}

void SchedulerService::Impl::FinishSweepIfDone(int64_t sweep_id) {
  SweepState& s = sweeps_[sweep_id];
  if (s.finished || s.runs.empty()) return;
  for (int64_t id : s.runs) {
    const RunState& r = runs_[id];
    if (r.phase != RunState::kDone && r.phase != RunState::kFailed) return;
  }
  (void)store_->FinishSweep(sweep_id);
  s.finished = true;
  BTRL_LOG(INFO) << "scheduler: sweep " << sweep_id << " finished";
}

void SchedulerService::Impl::PublishStatus(double now) {
  status::ServiceStatus file;
  file.set_unix_time(static_cast<double>(service::WallNanos()) * 1e-9);
  file.set_scheduler_pid(getpid());
  // What every sweep's status carries, and all a status of no sweep (sweep 0) says.
  msg::SweepStatus common;
  common.protocol(msg::kProtocolVersion);
  common.rejected_summaries(rejected_summaries_);
  common.rejected_workers(rejected_workers_);
  std::vector<msg::SlotLoad>& slots = common.slots();
  for (const auto& [lid, l] : learners_) {
    if (slots.size() == topics::kStatusMaxSlots) break;  // past the bound the sample would not be sent
    msg::SlotLoad& sl = slots.emplace_back();
    sl.learner_id(lid);
    sl.slots(l.slots);
    sl.runs(static_cast<int32_t>(l.hosted.size()));
    sl.gradient_steps_per_s(l.steps_per_s);
    sl.busy_fraction(l.busy);
  }
  std::vector<msg::WorkerLoad>& workers = common.workers();
  for (const auto& [wid, w] : workers_) {
    if (workers.size() == topics::kStatusMaxWorkers) break;
    msg::WorkerLoad& wl = workers.emplace_back();
    wl.worker_id(wid);
    wl.alive(w.alive);
    wl.busy_fraction(w.busy);
    wl.episodes_done(w.episodes_done);
  }
  for (auto& [sid, s] : sweeps_) {
    msg::SweepStatus st = common;
    st.sweep_id(sid);
    st.name(s.name.substr(0, 255));
    int pending = 0, running = 0, done = 0, failed = 0;
    int64_t episodes = 0, total = 0;
    for (int64_t id : s.runs) {
      const RunState& r = runs_[id];
      switch (r.phase) {
        case RunState::kActive: policy_.IsPlaced(id) ? ++running : ++pending; break;
        case RunState::kStopped: ++pending; break;
        case RunState::kDone: ++done; break;
        case RunState::kFailed: ++failed; break;
      }
      const RunProgress* p = r.phase == RunState::kActive ? policy_.Progress(id) : nullptr;
      if (p != nullptr) {
        episodes += p->train_done();
        total += r.options.episodes;
      } else if (r.phase == RunState::kDone) {
        episodes += r.options.episodes;
        total += r.options.episodes;
      } else if (r.phase == RunState::kStopped) {
        total += r.options.episodes;  // its episodes to come (those done count again on resume)
      }
    }
    // A stopped sweep has no rate: its runs went back to their checkpoints, so its count fell.
    if (s.stopped) s.rate.clear();
    s.rate.push_back({now, episodes});
    while (s.rate.size() > 2 && now - s.rate.front().first > 10.0) s.rate.pop_front();
    const double dt = s.rate.back().first - s.rate.front().first;
    const double eps = dt > 0.5 ? std::max(0.0, (s.rate.back().second - s.rate.front().second) / dt) : 0;
    const double eta = eps > 0 ? (total - episodes) / eps : -1;
    st.runs_total(static_cast<int32_t>(s.runs.size()));
    st.runs_pending(pending);
    st.runs_running(running);
    st.runs_done(done);
    st.runs_failed(failed);
    st.stopped(s.stopped);
    st.episodes_done(episodes);
    st.episodes_total(total);
    st.episodes_per_s(eps);
    st.eta_s(eta);
    st.wall_s(now - s.started);
    status::SweepProgress* p = file.add_sweeps();
    p->set_id(static_cast<int32_t>(sid));
    p->set_name(s.name);
    p->set_runs(static_cast<int32_t>(s.runs.size()));
    p->set_pending(pending);
    p->set_running(running);
    p->set_done(done);
    p->set_failed(failed);
    p->set_stopped(s.stopped);
    p->set_episodes_done(static_cast<int32_t>(episodes));
    p->set_episodes_total(static_cast<int32_t>(total));
    p->set_episodes_per_s(eps);
    p->set_eta_s(eta);
    p->set_wall_s(now - s.started);
    status_w_.Write(st);
  }
  if (sweeps_.empty()) {
    // No sweep: a status of sweep 0 all the same, so learners and workers can tell a scheduler
    // that does not hear them, or that they do not hear, from one with nothing to say
    // (services/common/stale_link.h).
    status_w_.Write(common);  // sweep_id 0
  }
  for (const auto& [lid, l] : learners_) {
    status::LearnerLoad* p = file.add_learners();
    p->set_id(lid);
    p->set_slots(l.slots);
    p->set_runs(static_cast<int32_t>(l.hosted.size()));
    p->set_gradient_steps_per_s(l.steps_per_s);
    p->set_busy(l.busy);
  }
  for (const auto& [wid, w] : workers_) {
    status::WorkerLoad* p = file.add_workers();
    p->set_id(wid);
    p->set_alive(w.alive);
    p->set_busy(w.busy);
    p->set_episodes(static_cast<int32_t>(w.episodes_done));
  }
  file.set_rejected_summaries(static_cast<uint32_t>(rejected_summaries_));
  file.set_rejected_workers(static_cast<uint32_t>(rejected_workers_));
  std::string js;
  google::protobuf::util::JsonPrintOptions jo;
  jo.preserve_proto_field_names = true;
  jo.always_print_primitive_fields = true;
  if (!google::protobuf::util::MessageToJsonString(file, &js, jo).ok()) return;
  const std::string tmp = options_.status_file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << js << "\n";
  }
  std::rename(tmp.c_str(), options_.status_file.c_str());
}


Status SchedulerService::Impl::Run(const std::atomic<bool>* stop) {
  stop_ = stop;
  BTRL_LOG(INFO) << "scheduler: results in " << options_.db << ", DDS domain " << options_.dds.domain_id
                 << ", status in " << options_.status_file;
  while (!(stop != nullptr && stop->load())) {
    std::deque<Message> batch;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return !queue_.empty(); });
      batch.swap(queue_);
    }
    for (Message& m : batch) std::visit([this](auto& v) { Handle(v); }, m);
    const double now = service::MonotonicSeconds();
    if (now - last_maintenance_ > 0.1) {
      CheckLiveness(now);
      CheckStalls(now);
      RelinkIfLonely(now);
      last_maintenance_ = now;
    }
    Apply(policy_.Decide(now));
    if (now - last_status_ > 0.5) {
      PublishStatus(now);
      last_status_ = now;
    }
  }
  PublishStatus(service::MonotonicSeconds());
  return Status::Ok();
}

}  // namespace btrl::scheduler
