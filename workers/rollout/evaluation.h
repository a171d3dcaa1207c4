// Evaluation: deterministic episodes of a policy, one per context, and their summary (mean return,
// collisions, successes), as the learning curve and the validation table use them (SPEC.md §3,
// §4). The aggregation is one function so the in-process trainer and the service's scheduler,
// which collects the same episodes from many workers, compute identical numbers.
//
// Thread safety: values and functions on the caller's objects.
#pragma once

#include <vector>

#include "core/tasks/context.h"
#include "core/tasks/outcome.h"
#include "workers/rollout/method.h"

namespace btrl::rollout {

struct ContextResult {
  int index = 0;  // into the evaluated context list
  tasks::Context context;
  double episode_return = 0;
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int steps = 0;
};

struct Evaluation {
  std::vector<ContextResult> contexts;  // in context order
  double mean_return = 0;
  int collisions = 0;
  int successes = 0;
};

// Fills mean_return, collisions and successes from e->contexts (summed in context order).
void Summarize(Evaluation* e);

// One deterministic episode per context with `policy` (no transitions recorded).
StatusOr<Evaluation> Evaluate(EpisodeActor& actor, Policy& policy,
                              const std::vector<tasks::Context>& contexts);

}  // namespace btrl::rollout
