#include "scheduler/records/sweep_records.h"

#include "core/common/build_info.h"
#include "core/common/commit_stamp.h"
#include "workers/rollout/run_plan.h"

namespace btrl::scheduler {

StatusOr<SweepRows> RecordSweep(storage::ResultStore* store, const std::string& name,
                                const std::string& config_text, const std::vector<config::RunSpec>& specs) {
  SweepRows rows;
  const std::string stamped = CommitStampLine(BuildCommit()) + config_text;
  BTRL_ASSIGN_OR_RETURN(rows.sweep, store->CreateSweep(name, stamped));
  for (const config::RunSpec& spec : specs) {
    const rollout::SeedPlan seeds = rollout::DeriveSeeds(spec.seed, spec.num_contexts);
    storage::RunRecord rec{rows.sweep,      spec.task,       spec.method, spec.num_contexts, spec.num_actions,
                           spec.seed_index, spec.seed,       rollout::SeedsJson(spec.seed, seeds)};
    BTRL_ASSIGN_OR_RETURN(int64_t run, store->FindOrCreateRun(rec));
    rows.runs.push_back(run);
  }
  return rows;
}

}  // namespace btrl::scheduler
