// RunPlan: what a run's seed fixes before any learning — its training and validation contexts,
// which training context each episode uses, and the random stream each episode explores with
// (SPEC.md §3: every draw from a seed derived from (run seed, episode) and recorded).
//
// Episode streams are functions of (run seed, episode index) only, never of a run-wide sequence,
// so an episode draws the same numbers whichever process runs it, and a re-run of a lost episode
// repeats it exactly.
//
// Thread safety: values and pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/tasks/context.h"
#include "workers/rollout/task.h"

namespace btrl::rollout {

// The validation contexts are the same for every run: a Latin hypercube from this fixed seed.
inline constexpr uint64_t kValidationSeed = 20250520;

// How training episodes pick their context (sweep config `context_order`).
enum class ContextOrder {
  kUniform,  // one drawn uniformly per episode from the episode's own stream
  kCycle,    // episode e uses context e mod n, as the SB3 peer does
};
std::string_view ContextOrderName(ContextOrder o);
StatusOr<ContextOrder> ParseContextOrder(std::string_view name);

// The seeds a run's streams come from, recorded with its results (runs.seeds_json).
struct SeedPlan {
  uint64_t contexts;  // training-context Latin hypercube (shared by all methods of a seed)
  uint64_t init;      // network initialisation
  uint64_t episodes;  // parent of every episode's streams (context choice, exploration)
  uint64_t replay;    // minibatch sampling
  uint64_t update;    // the actor's reparameterisation noise in updates
};
SeedPlan DeriveSeeds(int64_t seed, int num_contexts);
// {"seed":..,"contexts":..,...}: the plan as stored with a run.
std::string SeedsJson(int64_t seed, const SeedPlan& plan);

struct RunPlan {
  int64_t seed = 0;
  SeedPlan seeds{};
  ContextOrder order = ContextOrder::kUniform;
  std::vector<tasks::Context> training;
  std::vector<tasks::Context> validation;

  // The training context index of training episode e (0-based).
  int ContextIndexForEpisode(int64_t episode) const;
  // The exploration stream of training episode e: warm-up actions and policy noise.
  Rng ExploreStream(int64_t episode) const;
};

RunPlan MakeRunPlan(const tasks::ContextSpace& space, int64_t seed, int num_contexts,
                    int num_validation, uint64_t validation_seed, ContextOrder order);

// The plan for a task: the Latin hypercubes above, or the task's fixed lists
// (Task::fixed_contexts), whose training set must then have num_contexts contexts (an error names
// the set and its size otherwise); num_validation and validation_seed do not apply to them.
StatusOr<RunPlan> MakeRunPlan(const Task& task, int64_t seed, int num_contexts, int num_validation,
                              uint64_t validation_seed, ContextOrder order);

}  // namespace btrl::rollout
