// Task: an immutable task definition as trainers and rollouts use it — its name, context space,
// reward scale, parsed Behavior Tree and a way to make worlds for its episodes — and the registry
// that builds one by name (SPEC.md §2).
//
//   obstacle2d            K parameterized MoveRelative ANs (K = 3 default, 3..6), Bullet world
//   obstacle2d-forbidden  the same with a forbidden band above the obstacle, K = 3..6
//
// The trees come from deploy/trees/<task>_k<K>.xml, compiled into the binary; TaskOptions::tree_file
// loads another file instead (it must use the task's node IDs).
//
// Thread safety: a Task is immutable and may be shared; each thread makes its own worlds.
#pragma once

#include <memory>
#include <string>

#include "core/bt/tree.h"
#include "core/common/status.h"
#include "core/tasks/context.h"
#include "workers/rollout/episode_world.h"

namespace btrl::sim {

struct TaskOptions {
  std::string name = "obstacle2d";
  int num_actions = 3;    // K: parameterized motions in the tree
  std::string tree_file;  // empty: the built-in tree for (name, K)
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const std::string& name() const = 0;
  virtual const tasks::ContextSpace& context_space() const = 0;
  // SAC learns from reward * reward_scale (SPEC.md §3).
  virtual double reward_scale() const = 0;
  virtual const bt::Tree& tree() const = 0;
  // Where the tree came from ("deploy/trees/obstacle2d_k3.xml" or the given file).
  virtual const std::string& tree_source() const = 0;
  // A world for this task's episodes; reuse it across episodes on one thread.
  virtual std::unique_ptr<rollout::EpisodeWorld> NewWorld() const = 0;
};

// Unknown names, a K outside the task's range and a tree that does not load are errors that say
// which names / values are valid.
StatusOr<std::unique_ptr<Task>> MakeTask(const TaskOptions& options);

// The text of a built-in tree ("obstacle2d_k3"), or NotFound.
StatusOr<std::string> BuiltinTree(const std::string& name);

}  // namespace btrl::sim
