// Trainer checkpoints: the complete state of a run between two episodes — networks, optimiser
// moments and steps, log alpha, every random stream, counters, the learning curve and the replay
// buffer's bookkeeping — as a btrl.checkpoint.TrainerCheckpoint (idl/checkpoint.proto), plus the
// replay rows in the byte layout of the replay log. Restoring both into a trainer created with
// the same options continues the run exactly as if it had never stopped.
//
// Thread safety: call between episodes on the trainer's thread.
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "idl/checkpoint.pb.h"
#include "services/train/trainer.h"

namespace btrl::train {

inline constexpr int kCheckpointLayoutVersion = 1;

// A canonical description of everything that determines a run's results except its length
// (more episodes may be added on resume). Two runs with equal fingerprints are the same run.
std::string OptionsFingerprint(const TrainOptions& options);

checkpoint::TrainerCheckpoint CaptureCheckpoint(Trainer& trainer);

// Replay rows [from, to) (insertion indices) as bytes: per row the float32 fields
// (obs, action, reward, next_obs) little-endian, then one terminal byte.
std::string ReplayRowBytes(const Trainer& trainer, int64_t from, int64_t to);
int64_t ReplayRowSize(const Trainer& trainer);

// Restores into a trainer freshly created with the same options. `replay_rows` holds the live
// rows [max(0, total - capacity), total) in ReplayRowBytes layout. Fails, changing nothing that
// matters (the trainer must then be discarded), on a layout, fingerprint or size mismatch.
Status RestoreCheckpoint(const checkpoint::TrainerCheckpoint& c, std::string_view replay_rows,
                         Trainer* trainer);

}  // namespace btrl::train
