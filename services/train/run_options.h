// The mapping between a sweep config cell (idl/sweep_config.proto + a RunSpec) and the trainer's
// options, both ways: a sweep's runs train with TrainOptionsFor(config, spec), and a run started
// from `btrl train` flags is stored as the one-cell sweep SweepConfigFor(options) describes.
//
// Thread safety: pure functions.
#pragma once

#include "idl/checkpoint.pb.h"
#include "idl/sweep_config.pb.h"
#include "services/config/run_spec.h"
#include "services/train/run_setup.h"

namespace btrl::train {

// `config` must be validated with defaults applied (config::LoadSweepConfig does both).
StatusOr<TrainOptions> TrainOptionsFor(const config::SweepConfig& config,
                                              const config::RunSpec& spec);

// The options of a one-cell sweep config (as SweepConfigFor makes and the service sends with a
// run): exactly one run, validated, defaults applied.
StatusOr<TrainOptions> TrainOptionsFromCell(const config::SweepConfig& cell);

// The one-cell sweep of a single run: its task, method, training-set size, K and seed.
config::SweepConfig SweepConfigFor(const TrainOptions& options, int checkpoint_every);

// A canonical description of everything that determines a run's results except its length (more
// episodes may be added on resume): the one-cell sweep config of the options with `episodes`,
// `name` and `checkpoint_every` cleared, in canonical text on one line. It comes from the options
// message, so a field added to the config is part of it without anyone listing it here.
std::string OptionsFingerprint(const TrainOptions& options);

// The layout of checkpoint::TrainerCheckpoint this btrl writes and reads (idl/checkpoint.proto).
inline constexpr int kCheckpointLayoutVersion = 2;

// Checks a checkpoint's layout version and options fingerprint against `options`
// (kFailedPrecondition naming the mismatch).
Status CheckCheckpointMatches(const checkpoint::TrainerCheckpoint& c, const TrainOptions& options);

// The RunSpec of options (seed index 0 of a one-seed sweep whose base seed is the run's seed).
config::RunSpec RunSpecFor(const TrainOptions& options);

}  // namespace btrl::train
