// Task: an immutable task definition as learners, workers and rollouts use it — its name,
// context space, reward scale, parsed Behavior Tree and the worlds its episodes run in — and the
// TaskRegistry that builds tasks by name. Simulators and robots register their tasks
// (workers/sim: obstacle2d, obstacle2d-forbidden); nothing above this layer knows which exist.
//
// Thread safety: a Task is immutable and may be shared; each thread makes its own worlds. A
// registry is filled once at start-up, then only read.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/bt/tree.h"
#include "core/common/status.h"
#include "core/tasks/context.h"
#include "workers/rollout/episode_world.h"
#include "workers/rollout/flat_env.h"

namespace btrl::rollout {

struct TaskOptions {
  std::string name = "obstacle2d";
  int num_actions = 3;    // K: parameterized motions in the tree
  std::string tree_file;  // empty: the task's built-in tree for K
  std::string tree_text;  // non-empty: the tree's XML itself (tree_file then only names it)
  std::string tree_id;    // the BehaviorTree to run of a multi-tree document ("": its main tree)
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
  virtual std::unique_ptr<EpisodeWorld> NewWorld() const = 0;
  // The flat (no BT) environment of the task for the flat-SAC baseline; Unimplemented where the
  // task has none.
  virtual StatusOr<std::unique_ptr<FlatEnv>> NewFlatEnv() const {
    return UnimplementedError("task " + name() + " has no flat (BT-free) environment");
  }
};

using TaskFactory = std::function<StatusOr<std::unique_ptr<Task>>(const TaskOptions&)>;

class TaskRegistry {
 public:
  // A second registration of a name is a bug (dies).
  void Register(const std::string& name, TaskFactory factory);
  // Unknown names are an error listing the known ones; the factory's own errors (K out of range,
  // a tree that does not load) pass through.
  StatusOr<std::unique_ptr<Task>> Make(const TaskOptions& options) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, TaskFactory> factories_;
};

}  // namespace btrl::rollout
