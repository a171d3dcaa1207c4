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
#include <optional>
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
  // Tasks with fixed context lists (Task::fixed_contexts): the named training set; empty, the
  // task's default (pivoting-sim: pi_i). Tasks without reject a non-empty value.
  std::string training_set;
  // The flat-SAC environment (NewFlatEnv) observes its way-point budget and ends at it as a
  // terminal, instead of a bootstrapped truncation it cannot see (sim/flat_obstacle2d_env.h).
  bool flat_budget_observed = false;
  // The largest |dx|, |dz| of one flat-SAC action, m; unset: the task's own (obstacle2d: SPEC.md
  // §2.2's 0.05). Tasks without a flat environment reject a set value.
  std::optional<double> flat_action_bound;
  // The BT worlds of the obstacle2d tasks add the way-point budget left to the state a step-based
  // upper level observes (sim/obstacle2d_world.h).
  bool bt_budget_observed = false;
};

// A task's own context lists, for tasks whose variations are a fixed dataset rather than a range
// to sample (pivoting: 16 boxes). Contexts are Reset() contexts (context_space()).
struct FixedContexts {
  std::string training_set;                 // its name (pivoting: pi_i, pi_es, pi_el)
  std::vector<tasks::Context> training;     // trained on, in cycle order
  std::vector<tasks::Context> validation;   // every run's evaluation list
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const std::string& name() const = 0;
  // The space of the contexts episodes are set up with (EpisodeWorld::Reset).
  virtual const tasks::ContextSpace& context_space() const = 0;
  // The space of the context the upper-level policy observes (EpisodeWorld::context()): the same
  // by default; pivoting observes the measured x at contact instead of the box's length.
  virtual const tasks::ContextSpace& observed_context_space() const { return context_space(); }
  // The task's fixed training and validation lists; nullopt: runs sample Latin hypercubes over
  // context_space() (obstacle2d).
  virtual std::optional<FixedContexts> fixed_contexts() const { return std::nullopt; }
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
