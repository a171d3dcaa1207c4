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

#include <memory>
#include <string>

#include "core/common/status.h"
#include "workers/rollout/task.h"

namespace btrl::sim {

// Adds this library's tasks to `registry`.
void RegisterSimTasks(rollout::TaskRegistry& registry);
// A process-wide registry holding the simulated tasks.
const rollout::TaskRegistry& SimTasks();
// SimTasks().Make(options).
StatusOr<std::unique_ptr<rollout::Task>> MakeTask(const rollout::TaskOptions& options);

// The text of a built-in tree ("obstacle2d_k3"), or NotFound.
StatusOr<std::string> BuiltinTree(const std::string& name);

}  // namespace btrl::sim
