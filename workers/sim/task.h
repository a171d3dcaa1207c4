// The simulated tasks (SPEC.md §2) and their registration:
//
//   obstacle2d            K parameterized MoveRelative ANs (K = 3 default, 3..6), Bullet world,
//                         plus the flat-SAC environment (§2.2)
//   obstacle2d-forbidden  the same with a forbidden band above the obstacle, K = 3..6
//   pivoting-sim          SPEC.md §2.4 in Bullet dynamics (pivoting_world.h), K = 3; contexts are
//                         the 16 boxes (training sets pi_i, pi_es, pi_el: TaskOptions::training_set)
//
// The trees come from deploy/trees/<task>_k<K>.xml (pivoting: pivoting.xml), compiled into the binary;
// TaskOptions::tree_file (or tree_text) loads another tree instead (it must use the task's node
// IDs).
//
// Thread safety: RegisterSimTasks fills a registry before use; SimTasks() is built once, on first
// use, and then only read.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "workers/rollout/task.h"

namespace btrl::sim {

// Tasks that run only on a robot (a hardware worker, workers/app/hardware_session.h): pivoting-hw.
// They are registered here too, with simulated worlds, so the scheduler and the learner can plan
// their runs; simulation workers never announce them, so the scheduler never gives them one.
const std::vector<std::string>& HardwareTaskNames();
bool IsHardwareTask(const std::string& name);

// The pivoting task (pivoting-sim, pivoting-hw) with worlds from `new_world` (a world over a
// robot) instead of the Bullet scene.
StatusOr<std::unique_ptr<rollout::Task>> MakePivotingTask(
    const rollout::TaskOptions& options, std::function<std::unique_ptr<rollout::EpisodeWorld>()> new_world);

// Adds this library's tasks to `registry`.
void RegisterSimTasks(rollout::TaskRegistry& registry);
// A process-wide registry holding the simulated tasks.
const rollout::TaskRegistry& SimTasks();
// SimTasks().Make(options).
StatusOr<std::unique_ptr<rollout::Task>> MakeTask(const rollout::TaskOptions& options);

// The text of a built-in tree ("obstacle2d_k3"), or NotFound.
StatusOr<std::string> BuiltinTree(const std::string& name);

}  // namespace btrl::sim
