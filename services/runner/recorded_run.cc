#include "services/runner/recorded_run.h"

#include <unistd.h>

#include <chrono>

#include "core/rl/replay_buffer.h"
#include "services/train/trainer_checkpoint.h"

#include <algorithm>

namespace btrl::runner {

std::string DefaultWorkerName() {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return std::string(host[0] ? host : "localhost") + "/" + std::to_string(getpid());
}

// Collects the rows written with the next checkpoint and forwards events to the user's observer.
class RecordedRun::Recorder : public train::TrainerObserver {
 public:
  void OnEpisode(const train::EpisodeRecord& e) override {
    storage::EpisodeRow row;
    row.episode = e.episode;
    row.context_idx = e.context_index;
    row.episode_return = e.episode_return;
    row.outcome = std::string(tasks::OutcomeName(e.outcome));
    row.steps = e.steps;
    row.transitions = e.transitions;
    row.worker = worker;
    const auto now = std::chrono::steady_clock::now();
    row.wall_ms = std::chrono::duration<double, std::milli>(now - episode_start).count();
    episode_start = now;
    episodes.push_back(std::move(row));
    if (forward != nullptr) forward->OnEpisode(e);
  }
  void OnCurvePoint(const train::CurvePoint& p) override {
    curve.push_back({p.episode, p.mean_return, p.collisions, p.successes});
    if (forward != nullptr) forward->OnCurvePoint(p);
  }

  std::string worker;
  train::TrainerObserver* forward = nullptr;
  std::chrono::steady_clock::time_point episode_start;
  std::vector<storage::EpisodeRow> episodes;
  std::vector<storage::CurveRow> curve;
};

RecordedRun::~RecordedRun() = default;

StatusOr<std::unique_ptr<RecordedRun>> RecordedRun::Open(storage::ResultStore* store, int64_t run_id,
                                                         const train::TrainOptions& options,
                                                         const RecordedRunOptions& run_options) {
  if (run_options.checkpoint_every < 1) return InvalidArgumentError("checkpoint_every must be >= 1");
  BTRL_ASSIGN_OR_RETURN(std::string status, store->RunStatus(run_id));
  if (status == "finished") {
    return FailedPreconditionError("run " + std::to_string(run_id) + " is already finished");
  }
  std::unique_ptr<RecordedRun> r(new RecordedRun());
  r->store_ = store;
  r->run_id_ = run_id;
  r->run_options_ = run_options;
  if (r->run_options_.worker.empty()) r->run_options_.worker = DefaultWorkerName();
  BTRL_ASSIGN_OR_RETURN(r->trainer_, train::Trainer::Create(options));
  train::Trainer& t = *r->trainer_;
  BTRL_RETURN_IF_ERROR(store->SetContexts(run_id, storage::ContextSetKind::kTraining, t.training_contexts()));
  BTRL_RETURN_IF_ERROR(store->SetContexts(run_id, storage::ContextSetKind::kValidation, t.validation_contexts()));

  BTRL_ASSIGN_OR_RETURN(auto stored, store->LatestCheckpoint(run_id));
  if (stored.has_value()) {
    checkpoint::TrainerCheckpoint c;
    if (!c.ParseFromString(stored->state)) {
      return DataLossError("run " + std::to_string(run_id) + ": checkpoint at episode " +
                           std::to_string(stored->episode) + " does not parse");
    }
    const int64_t live_begin = std::max<int64_t>(0, stored->replay_rows - stored->replay_capacity);
    BTRL_ASSIGN_OR_RETURN(std::string rows, store->ReadReplayRows(run_id, live_begin, stored->replay_rows));
    Status s = train::RestoreCheckpoint(c, rows, &t);
    if (!s.ok()) return s.WithContext("run " + std::to_string(run_id) + ": resuming");
    r->resumed_from_ = stored->episode;
    r->replay_committed_ = stored->replay_rows;
  }
  // Rows are written only with checkpoints; anything past the one we resume from (there is some
  // only when a newer checkpoint was corrupt) is redone.
  BTRL_RETURN_IF_ERROR(store->DiscardAfter(run_id, r->resumed_from_));
  r->recorder_ = std::make_unique<Recorder>();
  r->recorder_->worker = r->run_options_.worker;
  return r;
}

Status RecordedRun::Checkpoint() {
  const auto start = std::chrono::steady_clock::now();
  train::Trainer& t = *trainer_;
  const checkpoint::TrainerCheckpoint c = train::CaptureCheckpoint(t);
  storage::CheckpointWrite w;
  w.episode = t.episodes_done();
  w.state = c.SerializeAsString();
  w.episodes = std::move(recorder_->episodes);
  w.curve = std::move(recorder_->curve);
  const rl::ReplayBuffer& rb = t.learner().table().buffer();
  w.replay_total_rows = rb.total_added();
  w.replay_capacity = rb.capacity();
  w.replay_first_row = std::max(replay_committed_, rb.total_added() - rb.capacity());
  w.replay_num_rows = rb.total_added() - w.replay_first_row;
  w.replay_data = train::ReplayRowBytes(t, w.replay_first_row, rb.total_added());
  recorder_->episodes.clear();
  recorder_->curve.clear();
  Status s = store_->CommitCheckpoint(run_id_, w);
  if (!s.ok()) return s.WithContext("checkpoint at episode " + std::to_string(w.episode));
  replay_committed_ = rb.total_added();
  ++checkpoints_written_;
  storage_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

Status RecordedRun::Fail(const Status& s) {
  (void)store_->MarkRunFailed(run_id_, s.ToString());
  return s;
}

Status RecordedRun::TrainUntil(int episodes, train::TrainerObserver* observer) {
  train::Trainer& t = *trainer_;
  if (!started_) {
    BTRL_RETURN_IF_ERROR(store_->RecordWorker(run_options_.worker, "", getpid()));
    BTRL_RETURN_IF_ERROR(store_->MarkRunStarted(run_id_));
    started_ = true;
  }
  recorder_->forward = observer;
  recorder_->episode_start = std::chrono::steady_clock::now();
  const int target = std::min(episodes, t.options().episodes);
  while (t.episodes_done() < target) {
    if (Status s = t.TrainEpisode(recorder_.get()); !s.ok()) return Fail(s);
    if (t.episodes_done() % run_options_.checkpoint_every == 0 ||
        t.episodes_done() == t.options().episodes) {
      if (Status c = Checkpoint(); !c.ok()) return Fail(c);
    }
  }
  return Status::Ok();
}

StatusOr<train::Evaluation> RecordedRun::Run(train::TrainerObserver* observer) {
  train::Trainer& t = *trainer_;
  BTRL_RETURN_IF_ERROR(TrainUntil(t.options().episodes, observer));
  if (t.options().episodes == 0 && t.curve().empty()) {
    // Nothing to train: still record the untrained policy's curve point with a checkpoint.
    if (Status s = t.TrainAll(recorder_.get()); !s.ok()) return Fail(s);
    if (Status c = Checkpoint(); !c.ok()) return Fail(c);
  }
  auto eval = t.Evaluate(t.validation_contexts());
  if (!eval.ok()) return Fail(eval.status());
  std::vector<storage::EvaluationRow> rows;
  for (const train::ContextResult& c : eval->contexts) {
    rows.push_back({c.index, c.context, c.episode_return, std::string(tasks::OutcomeName(c.outcome)), c.steps});
  }
  const auto start = std::chrono::steady_clock::now();
  if (Status s = store_->FinishRun(run_id_, rows); !s.ok()) return Fail(s);
  storage_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return eval;
}

}  // namespace btrl::runner
