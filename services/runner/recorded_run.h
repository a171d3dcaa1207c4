// RecordedRun: one run trained against a results database — the run's row and context sets, the
// episode log, learning curve and checkpoints every `checkpoint_every` episodes (each committed
// atomically with the episodes, curve points and replay rows since the previous one), resume from
// the newest checkpoint, and the final validation evaluation. A killed process loses only the
// episodes since its last checkpoint; resuming redoes them identically (the trainer's state,
// random streams and replay buffer included), so a resumed run's rows equal an uninterrupted
// run's byte for byte.
//
// Thread safety: none; one run per thread.
#pragma once

#include <memory>
#include <string>

#include "core/common/status.h"
#include "services/train/trainer.h"
#include "storage/result_store.h"

namespace btrl::runner {

struct RecordedRunOptions {
  int checkpoint_every = 100;  // training episodes between checkpoints
  std::string worker;          // recorded with each episode; empty: "<host>/<pid>"
};

class RecordedRun {
 public:
  // The run `run_id` of `store` (a row FindOrCreateRun made), trained with `options`. Stores the
  // context sets (refusing ones that differ from what the run already has) and, when the run has a
  // checkpoint, restores it: the run continues from there. A finished run is refused.
  static StatusOr<std::unique_ptr<RecordedRun>> Open(storage::ResultStore* store, int64_t run_id,
                                                     const train::TrainOptions& options,
                                                     const RecordedRunOptions& run_options);

  ~RecordedRun();

  train::Trainer& trainer() { return *trainer_; }
  int64_t run_id() const { return run_id_; }
  // Episodes already done when Open returned (0 for a fresh run).
  int resumed_from() const { return resumed_from_; }
  // Wall time spent writing to the database (checkpoints and the final evaluation), and the
  // number of checkpoints written, since Open.
  double storage_seconds() const { return storage_seconds_; }
  int checkpoints_written() const { return checkpoints_written_; }

  // Trains the remaining episodes with checkpoints, evaluates on the validation contexts and
  // finishes the run. `observer` (may be null) also hears every episode and curve point. On an
  // error the run is marked failed with it (and can be resumed from its last checkpoint).
  StatusOr<train::Evaluation> Run(train::TrainerObserver* observer);

  // Trains until `episodes` are done (at most the run's total), checkpointing on the way, without
  // finishing the run — a time slice of a run, or a test's stand-in for a process that stops.
  Status TrainUntil(int episodes, train::TrainerObserver* observer);

 private:
  class Recorder;
  RecordedRun() = default;
  Status Checkpoint();
  Status Fail(const Status& s);
  bool started_ = false;

  storage::ResultStore* store_ = nullptr;
  int64_t run_id_ = 0;
  RecordedRunOptions run_options_;
  std::unique_ptr<train::Trainer> trainer_;
  std::unique_ptr<Recorder> recorder_;
  int resumed_from_ = 0;
  int64_t replay_committed_ = 0;  // replay rows already in the replay log
  double storage_seconds_ = 0;
  int checkpoints_written_ = 0;
};

// "<host>/<pid>".
std::string DefaultWorkerName();

}  // namespace btrl::runner
