// The mapping between a sweep config cell (idl/sweep_config.proto + a RunSpec) and the trainer's
// options, both ways: a sweep's runs train with TrainOptionsFor(config, spec), and a run started
// from `btrl train` flags is stored as the one-cell sweep SweepConfigFor(options) describes.
//
// Thread safety: pure functions.
#pragma once

#include "idl/sweep_config.pb.h"
#include "services/config/run_spec.h"
#include "services/train/trainer.h"

namespace btrl::runner {

// `config` must be validated with defaults applied (config::LoadSweepConfig does both).
StatusOr<train::TrainOptions> TrainOptionsFor(const config::SweepConfig& config,
                                              const config::RunSpec& spec);

// The one-cell sweep of a single run: its task, method, training-set size, K and seed.
config::SweepConfig SweepConfigFor(const train::TrainOptions& options, int checkpoint_every);

// The RunSpec of options (seed index 0 of a one-seed sweep whose base seed is the run's seed).
config::RunSpec RunSpecFor(const train::TrainOptions& options);

}  // namespace btrl::runner
