// Trainer checkpoints: the complete state of a run between two episodes — the run learner's state
// (networks, optimisers, its replay and update streams, the replay table's bookkeeping), the
// episodes done and the learning curve — as a btrl.checkpoint.TrainerCheckpoint
// (idl/checkpoint.proto), plus the replay rows in the byte layout of the replay log. Each
// component captures itself (RunLearner::Capture); this file only assembles them. Episode streams
// need no state: they are functions of (seed, episode). Restoring into a trainer created with the
// same options continues the run exactly as if it had never stopped.
//
// Thread safety: call between episodes on the trainer's thread.
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "idl/checkpoint.pb.h"
#include "services/train/run_options.h"
#include "services/train/trainer.h"

namespace btrl::train {

checkpoint::TrainerCheckpoint CaptureCheckpoint(const Trainer& trainer);

// Replay rows [from, to) (insertion indices) as bytes: per row the float32 fields
// (obs, action, reward, next_obs) little-endian, then one terminal byte.
std::string ReplayRowBytes(const Trainer& trainer, int64_t from, int64_t to);
int64_t ReplayRowSize(const Trainer& trainer);

// Restores into a trainer freshly created with the same options. `replay_rows` holds the live
// rows [max(0, total - capacity), total) in ReplayRowBytes layout. Fails on a layout, fingerprint
// or size mismatch (the trainer must then be discarded).
Status RestoreCheckpoint(const checkpoint::TrainerCheckpoint& c, std::string_view replay_rows,
                         Trainer* trainer);

}  // namespace btrl::train
