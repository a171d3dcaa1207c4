#include "scheduler/app/scheduler_service.h"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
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
#include "scheduler/policy/placement.h"
#include "scheduler/policy/run_progress.h"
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

struct RunState {
  int64_t id = 0, sweep_id = 0;
  config::RunSpec spec;
  train::TrainOptions options;
  std::string cell;  // serialised one-cell SweepConfig
  int checkpoint_every = 100;
  train::RunSetup setup;
  std::unique_ptr<RunProgress> progress;
  enum Phase { kPending, kPlaced, kDone, kFailed } phase = kPending;
  std::string learner;
  uint64_t epoch = 0;
  bool ready = false;
  bool started = false;
  std::map<int64_t, dds::ChunkAssembly> chunks;  // by episodes_done
  std::map<WorkItem, int> failures;
  std::string last_error;
  // The stall watch (CheckStalls): when train_done last moved, and its value then.
  double train_moved_at = 0;
  int64_t train_seen = -1;
  double stall_logged_at = 0;
};

struct SweepState {
  int64_t id = 0;
  std::string name;
  bool stopped = false;
  std::vector<int64_t> runs;
  double started = 0;
  int64_t episodes_total = 0;
  std::deque<std::pair<double, int64_t>> rate;  // (time, training episodes done) samples
};

struct WorkerState {
  uint64_t incarnation = 0;
  double last_seen = 0;
  uint64_t lease = 0;
  uint64_t episodes_done = 0;
  double busy = 0;
  bool alive = true;
  bool hardware = false;           // a robot: only the hardware tasks it announces
  std::set<std::string> tasks;     // announced; empty: any simulated task (an older worker)
};

// Whether worker `w` may run an episode of `task`: a hardware task (pivoting-hw) only on a hardware
// worker announcing it, a simulated task only on a simulation worker that has it.
bool Serves(const WorkerState& w, const std::string& task) {
  if (sim::IsHardwareTask(task)) return w.hardware && w.tasks.contains(task);
  return !w.hardware && (w.tasks.empty() || w.tasks.contains(task));
}

struct LearnerView {
  uint64_t incarnation = 0;
  double last_seen = 0;
  int slots = 0;
  double steps_per_s = 0;
  double busy = 0;
  std::map<int64_t, uint64_t> hosted;  // run -> epoch, as it reports
  std::map<int64_t, int64_t> hosted_done;  // run -> training episodes done there, as it reports
  std::map<std::pair<int64_t, uint64_t>, double> drops_sent;  // stale (run, epoch) -> when its drop went
};

struct Lease {
  int64_t run = 0;
  WorkItem item;
  std::string worker;
  double sent = 0;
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
  void CheckLiveness(double now);
  // Tells learner `id` to drop each run it reports that is not placed there at that epoch (any
  // more): a learner the scheduler gave up on (silent past its timeout) keeps its runs until then.
  void DropStaleRuns(const std::string& id, LearnerView& l);
  // Logs a placed run whose training has not moved for kStallS: what the scheduler has out, and
  // how far its learner says it is (a disagreement between the two shows there).
  void CheckStalls(double now);
  static constexpr double kStallS = 10.0;
  // A live worker whose status does not show the lease it was sent this long ago never got it.
  static constexpr double kLeaseUnseenS = 3.0;
  void LoseLearner(const std::string& id, const std::string& why);
  void Unplace(RunState& r, bool rewind = true);
  void Place(double now);
  Status SendPlacement(RunState& r);
  void Assign(double now);
  void CancelAheadOfLost();
  void CancelLease(uint64_t lease_id, bool send);
  void CommitReady();
  Status CommitOne(RunState& r, Commit c);
  void FailRun(RunState& r, const std::string& why);
  void PublishStatus(double now);
  Status ResumeProgress(RunState& r);

  SchedulerOptions options_;
  uint64_t incarnation_ = service::NewIncarnation();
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
  std::map<uint64_t, Lease> leases_;
  uint64_t next_lease_ = 1;
  uint64_t next_epoch_ = 1;
  size_t rr_ = 0;
  uint64_t rejected_summaries_ = 0, rejected_workers_ = 0;
  std::map<std::pair<std::string, uint64_t>, msg::SweepReply> replies_;
  std::set<uint64_t> banned_;  // worker incarnations refused for claiming a taken id
  double last_status_ = 0, last_maintenance_ = 0;
  double connected_at_ = 0;       // when the current participant was made
  bool heard_since_connect_ = false;  // a learner or worker status arrived on it
  double lonely_wait_ = kLonelyS;
  const std::atomic<bool>* stop_ = nullptr;  // Run()'s
  bool place_due_ = false;
  bool train_lost_ = false;  // a training lease went back since the last Assign (see CancelAheadOfLost)  // a slot came free: place before the next maintenance period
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
  auto [it, inserted] = runs_.emplace(run_id, std::move(r));
  BTRL_RETURN_IF_ERROR(ResumeProgress(it->second));
  sweeps_[sweep_id].runs.push_back(run_id);
  sweeps_[sweep_id].episodes_total += it->second.options.episodes;
  return Status::Ok();
}

// (Re)starts a run's bookkeeping from its newest committed checkpoint, dropping anything after it.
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
  // The plan's sizes, not the options': a task with a dataset (pivoting) validates on its own list
  // (16 boxes) whatever num_validation says, and an item past the plan's list has no context.
  RunShape shape{r.options.episodes, r.options.eval_every, static_cast<int>(r.setup.plan.training.size()),
                 static_cast<int>(r.setup.plan.validation.size()), options_.train_window};
  r.progress = std::make_unique<RunProgress>(shape, committed, std::move(curve));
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
      if (stop) {
        for (int64_t id : it->second.runs) {
          RunState& run = runs_[id];
          if (run.phase == RunState::kPlaced) Unplace(run);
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
  auto it = workers_.find(s.worker_id().to_string());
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
    BTRL_LOG(WARNING) << "scheduler: refusing worker '" << s.worker_id().to_string() << "' (pid " << s.pid() << " on " << s.host().to_string()
                      << "): the id is held by a live worker";
    return;
  }
  WorkerState& w = workers_[s.worker_id().to_string()];
  if (w.incarnation != s.incarnation()) {
    if (w.lease != 0) CancelLease(w.lease, false);
    w = WorkerState{};
    w.incarnation = s.incarnation();
    (void)store_->RecordWorker(s.worker_id().to_string(), s.host().to_string(), s.pid());
  }
  w.last_seen = now;
  w.alive = true;
  if (w.lease != 0 && s.lease_id() != w.lease) {
    // Not running the lease it was sent kLeaseUnseenS ago: lost on the way (sent while the
    // worker's DDS link was stale, or while it re-created its participant). Without this the
    // lease, and the run's training behind it, waited for good (the netns test saw 150 s).
    auto l = leases_.find(w.lease);
    if (l != leases_.end() && now - l->second.sent > kLeaseUnseenS) {
      BTRL_LOG(WARNING) << "scheduler: worker " << s.worker_id().to_string() << " is not running lease " << w.lease
                        << " (run " << l->second.run << ", " << (l->second.item.kind == WorkKind::kTrain ? "training" : "evaluation")
                        << " episode " << l->second.item.episode << ") " << static_cast<int>(now - l->second.sent)
                        << " s after it was sent; it goes out again";
      CancelLease(w.lease, true);
    }
  }
  w.episodes_done = s.episodes_done();
  w.busy = s.busy_fraction();
  w.hardware = s.hardware();
  w.tasks.clear();
  for (const auto& t : s.tasks()) w.tasks.insert(t.to_string());
}

void SchedulerService::Impl::Handle(const msg::LearnerStatus& s) {
  if (s.protocol() != msg::kProtocolVersion) return;
  HeardPeer();
  auto it = learners_.find(s.learner_id().to_string());
  if (it != learners_.end() && it->second.incarnation != s.incarnation()) {
    LoseLearner(s.learner_id().to_string(), "it restarted");
  }
  LearnerView& l = learners_[s.learner_id().to_string()];
  l.incarnation = s.incarnation();
  l.last_seen = service::MonotonicSeconds();
  l.slots = s.slots();
  l.steps_per_s = s.gradient_steps_per_s();
  l.busy = s.busy_fraction();
  l.hosted.clear();
  l.hosted_done.clear();
  if (s.scheduler_incarnation() == incarnation_) {
    for (const msg::HostedRun& h : s.runs()) {
      l.hosted[h.run_id()] = h.run_epoch();
      l.hosted_done[h.run_id()] = h.episodes_done();
    }
  }
  DropStaleRuns(s.learner_id().to_string(), l);
  for (auto& [id, r] : runs_) {
    if (r.phase == RunState::kPlaced && r.learner == s.learner_id().to_string() && !r.ready) {
      auto h = l.hosted.find(id);
      if (h != l.hosted.end() && h->second == r.epoch) r.ready = true;
    }
  }
}

void SchedulerService::Impl::Handle(const msg::EpisodeSummary& s) {
  auto it = leases_.find(s.lease_id());
  if (s.protocol() != msg::kProtocolVersion || it == leases_.end() || it->second.worker != s.worker_id().to_string() ||
      workers_[s.worker_id().to_string()].incarnation != s.worker_incarnation() || it->second.run != s.run_id()) {
    ++rejected_summaries_;
    return;
  }
  const Lease lease = it->second;
  leases_.erase(it);
  WorkerState& w = workers_[s.worker_id().to_string()];
  if (w.lease == s.lease_id()) w.lease = 0;
  auto rit = runs_.find(lease.run);
  if (rit == runs_.end() || rit->second.progress == nullptr) return;
  RunState& r = rit->second;
  if (s.run_epoch() != r.epoch) {
    ++rejected_summaries_;
    return;
  }
  if (s.failed()) {
    r.progress->Lost(lease.item);
    train_lost_ |= lease.item.kind == WorkKind::kTrain;
    r.last_error = s.error().to_string();
    if (s.aborted() && w.hardware) {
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
    if (!r.progress->CompleteTrain(t)) ++rejected_summaries_;
    if (r.progress->train_done() == r.options.episodes) place_due_ = true;  // its slot is free for the next run
  } else {
    EvalResult e{s.context_index(), s.episode_return(), s.outcome().to_string(), s.steps()};
    if (!r.progress->CompleteEval(lease.item, e)) ++rejected_summaries_;
  }
}

void SchedulerService::Impl::Handle(const msg::CheckpointChunk& c) {
  auto it = runs_.find(c.run_id());
  if (c.protocol() != msg::kProtocolVersion || it == runs_.end() || it->second.epoch != c.run_epoch() ||
      it->second.progress == nullptr) {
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
  r.progress->OfferCheckpoint(std::move(pc));
}

void SchedulerService::Impl::CancelLease(uint64_t lease_id, bool send) {
  auto it = leases_.find(lease_id);
  if (it == leases_.end()) return;
  auto r = runs_.find(it->second.run);
  if (r != runs_.end() && r->second.progress != nullptr) {
    r->second.progress->Lost(it->second.item);
    train_lost_ |= it->second.item.kind == WorkKind::kTrain;
  }
  auto w = workers_.find(it->second.worker);
  if (send && w != workers_.end()) {
    msg::EpisodeAssignment a;
    a.protocol(msg::kProtocolVersion);
    a.worker_id(it->second.worker);
    a.worker_incarnation(w->second.incarnation);
    a.scheduler_incarnation(incarnation_);
    a.lease_id(lease_id);
    a.cancel(true);
    assign_w_.Write(a);
  }
  if (w != workers_.end() && w->second.lease == lease_id) w->second.lease = 0;
  leases_.erase(it);
}

// Takes a run off its learner: its leases are cancelled and the learner told to drop it. With
// `rewind`, the run goes back to pending from its last committed checkpoint; without, the caller
// decides its phase (a finished run).
void SchedulerService::Impl::Unplace(RunState& r, bool rewind) {
  std::vector<uint64_t> cancel;
  for (const auto& [id, l] : leases_) {
    if (l.run == r.id) cancel.push_back(id);
  }
  for (uint64_t id : cancel) CancelLease(id, true);
  if (!r.learner.empty()) {
    msg::RunPlacement p;
    p.protocol(msg::kProtocolVersion);
    p.learner_id(r.learner);
    p.scheduler_incarnation(incarnation_);
    p.run_id(r.id);
    p.run_epoch(r.epoch);
    p.drop(true);
    place_w_.Write(p);
  }
  r.ready = false;
  r.learner.clear();
  if (!rewind) return;
  r.phase = RunState::kPending;
  if (Status s = ResumeProgress(r); !s.ok()) FailRun(r, s.message());
}

void SchedulerService::Impl::LoseLearner(const std::string& id, const std::string& why) {
  int moved = 0;
  for (auto& [run_id, r] : runs_) {
    if (r.phase == RunState::kPlaced && r.learner == id) {
      r.learner.clear();  // nothing to tell a learner that is gone
      Unplace(r);
      ++moved;
    }
  }
  learners_.erase(id);
  BTRL_LOG(WARNING) << "scheduler: learner " << id << " lost (" << why << "); " << moved
                    << " runs go back to their last checkpoint";
}

void SchedulerService::Impl::CheckLiveness(double now) {
  for (auto& [id, w] : workers_) {
    if (w.alive && now - w.last_seen > options_.worker_timeout_s) {
      w.alive = false;
      if (w.lease != 0) {
        BTRL_LOG(WARNING) << "scheduler: worker " << id << " went silent; its episode is handed out again";
        // Sent although the worker may not hear it now: if it is only cut off, the reliable
        // writer delivers the cancel when the link is back and the worker drops the stale
        // episode at once instead of waiting for its learner to time out.
        CancelLease(w.lease, true);
      }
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
  int waiting = 0;
  for (const auto& [id, r] : runs_) {
    waiting += r.phase == RunState::kPending && !sweeps_[r.sweep_id].stopped;
  }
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
    auto r = runs_.find(run_id);
    if (r != runs_.end() && r->second.learner == id && r->second.epoch == epoch) continue;
    auto [sent, fresh] = l.drops_sent.try_emplace({run_id, epoch}, now);
    if (!fresh && now - sent->second < 2) continue;
    sent->second = now;
    BTRL_LOG(INFO) << "scheduler: learner " << id << " still hosts run " << run_id << " placement " << epoch
                   << ", which is no longer placed there; telling it to drop it";
    msg::RunPlacement p;
    p.protocol(msg::kProtocolVersion);
    p.learner_id(id);
    p.scheduler_incarnation(incarnation_);
    p.run_id(run_id);
    p.run_epoch(epoch);
    p.drop(true);
    place_w_.Write(p);
  }
}

void SchedulerService::Impl::CheckStalls(double now) {
  for (auto& [id, r] : runs_) {
    if (r.progress == nullptr) continue;
    const int64_t done = r.progress->train_done();
    if (r.phase != RunState::kPlaced || !r.ready || done != r.train_seen || done == r.options.episodes ||
        sweeps_[r.sweep_id].stopped) {
      r.train_seen = done;
      r.train_moved_at = now;
      continue;
    }
    if (now - r.train_moved_at < kStallS || now - r.stall_logged_at < kStallS) continue;
    r.stall_logged_at = now;
    std::string out;
    for (const auto& [lease_id, l] : leases_) {
      if (l.run != id) continue;
      auto w = workers_.find(l.worker);
      out += std::string(out.empty() ? "" : ", ") + (l.item.kind == WorkKind::kTrain ? "train " : "eval ") +
             std::to_string(l.item.episode) + " on " + l.worker + " for " + std::to_string(static_cast<int>(now - l.sent)) +
             " s" + (w != workers_.end() && w->second.alive ? "" : " (silent)");
    }
    std::string at_learner = "does not report it";
    if (auto lv = learners_.find(r.learner); lv != learners_.end()) {
      auto h = lv->second.hosted.find(id);
      if (h != lv->second.hosted.end()) {
        at_learner = "reports placement " + std::to_string(h->second) + " at " +
                     std::to_string(lv->second.hosted_done[id]) + " training episodes";
      }
    }
    BTRL_LOG(WARNING) << "scheduler: run " << id << " (placement " << r.epoch << "): no training episode back for "
                      << static_cast<int>(now - r.train_moved_at) << " s at " << done << " of " << r.options.episodes
                      << "; out: " << (out.empty() ? "nothing" : out) << "; learner " << r.learner << " " << at_learner;
  }
}

Status SchedulerService::Impl::SendPlacement(RunState& r) {
  r.epoch = next_epoch_++;
  std::string state, rows;
  int64_t resume = r.progress->committed();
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
  p.learner_id(r.learner);
  p.scheduler_incarnation(incarnation_);
  p.run_id(r.id);
  p.run_epoch(r.epoch);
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
      m.learner_id(r.learner);
      m.run_id(r.id);
      m.run_epoch(r.epoch);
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

void SchedulerService::Impl::Place(double now) {
  std::vector<int64_t> pending;
  for (auto& [id, r] : runs_) {
    if (r.phase == RunState::kPending && r.progress != nullptr && !sweeps_[r.sweep_id].stopped) pending.push_back(id);
  }
  if (pending.empty()) return;
  std::vector<LearnerSlots> slots;
  for (const auto& [id, l] : learners_) {
    // A run whose training is over only waits for its evaluations (inference, no gradient
    // steps): its slot takes the next run meanwhile.
    int hosted = 0;
    for (const auto& [rid, r] : runs_) {
      hosted += r.phase == RunState::kPlaced && r.learner == id && r.progress != nullptr &&
                r.progress->train_done() < r.options.episodes;
    }
    slots.push_back({id, l.slots * options_.runs_per_slot, hosted});
  }
  for (const auto& [run_id, learner] : PlaceRuns(pending, slots)) {
    RunState& r = runs_[run_id];
    r.learner = learner;
    r.phase = RunState::kPlaced;
    r.ready = false;
    if (Status s = SendPlacement(r); !s.ok()) FailRun(r, s.message());
  }
}

// A run whose next training episode went back (its worker was lost) while a later one is out: the
// later lease's worker only waits at the learner for the lost one, so it is cancelled and handed
// out again in order; otherwise, with every worker waiting, nobody would re-run the lost episode.
// Safe at any point: the learner replays an episode's served actions to a re-run of it.
void SchedulerService::Impl::CancelAheadOfLost() {
  std::vector<uint64_t> cancel;
  for (const auto& [id, l] : leases_) {
    if (l.item.kind != WorkKind::kTrain) continue;
    auto it = runs_.find(l.run);
    if (it == runs_.end() || it->second.progress == nullptr) continue;
    const RunProgress& p = *it->second.progress;
    const std::optional<WorkItem> next = p.NextTrain();
    if (l.item.episode > p.train_done() && next.has_value() && next->episode == p.train_done()) cancel.push_back(id);
  }
  for (uint64_t id : cancel) CancelLease(id, true);
}

void SchedulerService::Impl::Assign(double now) {
  if (train_lost_ && options_.train_window > 1) CancelAheadOfLost();
  train_lost_ = false;
  std::vector<RunState*> ready;
  for (auto& [id, r] : runs_) {
    if (r.phase == RunState::kPlaced && r.ready && !sweeps_[r.sweep_id].stopped) ready.push_back(&r);
  }
  if (ready.empty()) return;
  bool sim_exhausted = false;  // a simulation worker found nothing: no other one will
  for (auto& [wid, w] : workers_) {
    if (!w.alive || w.lease != 0) continue;
    if (!w.hardware && sim_exhausted) continue;
    // Evaluation work first (it runs in parallel), then each run's next training episode, then the
    // episodes leased ahead (their workers wait at the learner), round-robin over runs.
    RunState* pick = nullptr;
    WorkItem item;
    for (int pass = 0; pass < 3 && pick == nullptr; ++pass) {
      for (size_t k = 0; k < ready.size() && pick == nullptr; ++k) {
        RunState* r = ready[(rr_ + k) % ready.size()];
        if (!Serves(w, r->options.task.name)) continue;
        std::optional<WorkItem> next;
        if (pass == 0) {
          auto items = r->progress->Ready(1);
          if (!items.empty() && items[0].kind != WorkKind::kTrain) next = items[0];
        } else {
          next = r->progress->NextTrain();
          if (next.has_value() && (next->episode == r->progress->train_done()) != (pass == 1)) next.reset();
        }
        if (!next.has_value()) continue;
        pick = r;
        item = *next;
      }
    }
    if (pick == nullptr) {
      // Workers differ in the tasks they serve (a robot takes only its own): look at the others.
      if (!w.hardware) sim_exhausted = true;
      continue;
    }
    ++rr_;
    const uint64_t lease_id = next_lease_++ ^ (incarnation_ << 32);
    msg::EpisodeAssignment a;
    a.protocol(msg::kProtocolVersion);
    a.worker_id(wid);
    a.worker_incarnation(w.incarnation);
    a.scheduler_incarnation(incarnation_);
    a.lease_id(lease_id);
    a.sweep_id(pick->sweep_id);
    a.run_id(pick->id);
    a.run_epoch(pick->epoch);
    a.learner_id(pick->learner);
    a.mode(ModeOf(item.kind));
    const rollout::RunPlan& plan = pick->setup.plan;
    if (item.kind == WorkKind::kTrain) {
      a.episode(item.episode);
      item.context_index = 0;
      const int c = plan.ContextIndexForEpisode(item.episode);
      a.context_index(c);
      a.context_values(plan.training[c]);
    } else {
      a.eval_version(item.episode);
      a.context_index(item.context_index);
      a.context_values(item.kind == WorkKind::kEvalCurve ? plan.training[item.context_index]
                                                         : plan.validation[item.context_index]);
    }
    a.run_options(std::vector<uint8_t>(pick->cell.begin(), pick->cell.end()));
    pick->progress->Leased(item);
    leases_[lease_id] = {pick->id, item, wid, now};
    w.lease = lease_id;
    assign_w_.Write(a);
  }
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
  std::vector<uint64_t> cancel;
  for (const auto& [id, l] : leases_) {
    if (l.run == r.id) cancel.push_back(id);
  }
  for (uint64_t id : cancel) CancelLease(id, true);
  (void)store_->MarkRunFailed(r.id, why);
  r.phase = RunState::kFailed;
  r.progress.reset();
}

void SchedulerService::Impl::CommitReady() {
  for (auto& [id, r] : runs_) {
    if (r.progress == nullptr || (r.phase != RunState::kPlaced && r.phase != RunState::kPending)) continue;
    while (auto c = r.progress->TakeCommit()) {
      if (Status s = CommitOne(r, std::move(*c)); !s.ok()) {
        FailRun(r, "committing a checkpoint: " + s.message());
        break;
      }
    }
    if (r.progress != nullptr && r.progress->Finished()) {
      std::vector<storage::EvaluationRow> rows;
      const auto v = *r.progress->Validation();
      for (const EvalResult& e : v) {
        rows.push_back({e.context_index, r.setup.plan.validation[e.context_index], e.episode_return, e.outcome, e.steps});
      }
      if (Status s = store_->FinishRun(r.id, rows); !s.ok()) {
        FailRun(r, "finishing: " + s.message());
        continue;
      }
      Unplace(r, /*rewind=*/false);  // drop it from its learner
      r.phase = RunState::kDone;
      r.progress.reset();
      BTRL_LOG(INFO) << "scheduler: run " << r.id << " finished";
    }
  }
  for (auto& [sid, s] : sweeps_) {
    bool all = !s.runs.empty();
    for (int64_t id : s.runs) all = all && (runs_[id].phase == RunState::kDone || runs_[id].phase == RunState::kFailed);
    if (all && s.episodes_total >= 0) {
      (void)store_->FinishSweep(sid);
      s.episodes_total = -1;  // finished marker
      BTRL_LOG(INFO) << "scheduler: sweep " << sid << " finished";
    }
  }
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
        case RunState::kPending: ++pending; break;
        case RunState::kPlaced: ++running; break;
        case RunState::kDone: ++done; break;
        case RunState::kFailed: ++failed; break;
      }
      if (r.progress != nullptr) {
        episodes += r.progress->train_done();
        total += r.options.episodes;
      } else if (r.phase == RunState::kDone) {
        episodes += r.options.episodes;
        total += r.options.episodes;
      }
    }
    s.rate.push_back({now, episodes});
    while (s.rate.size() > 2 && now - s.rate.front().first > 10.0) s.rate.pop_front();
    const double dt = s.rate.back().first - s.rate.front().first;
    const double eps = dt > 0.5 ? (s.rate.back().second - s.rate.front().second) / dt : 0;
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
      Place(now);
      last_maintenance_ = now;
    } else if (place_due_) {
      Place(now);
    }
    place_due_ = false;
    CommitReady();
    Assign(now);
    if (now - last_status_ > 0.5) {
      PublishStatus(now);
      last_status_ = now;
    }
  }
  PublishStatus(service::MonotonicSeconds());
  return Status::Ok();
}

}  // namespace btrl::scheduler
