// EpisodeWorld: what a rollout needs from the world one episode runs in (a simulation, a robot).
// It is the bt::Host the task's leaf nodes act on, plus what the learner observes: the episodic
// context c, the robot state x, the rewards earned and how the episode ended.
//
// Rewards are unscaled task rewards; they accrue as the nodes act (e.g. per way-point) and are
// collected with TakeReward(), so a caller can attribute them to the action that was running.
//
// The context c given to Reset sets the episode up (obstacle2d: the obstacle; pivoting: the box the
// operator places). context() is what the upper-level policy observes: the same c for most tasks,
// but a world may measure it during the episode (pivoting: the finger's x at contact), and then
// context_known() is false until it has.
//
// Thread safety: none; one episode, one thread.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/bt/host.h"
#include "core/bt/node_status.h"
#include "core/common/clock.h"
#include "core/common/status.h"
#include "core/tasks/context.h"
#include "core/tasks/outcome.h"

namespace btrl::rollout {

// A per-step record of an episode for debugging (`btrl rollout --csv`): named columns, one row per
// motion step.
struct TraceTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

class EpisodeWorld : public bt::Host {
 public:
  // Starts a new episode in context c. An invalid context is an error naming the dimension and
  // leaves the world unchanged.
  virtual Status Reset(const tasks::Context& c) = 0;
  // The context the upper-level policy observes (see above); always of the task's
  // observed_context_space() size, meaningful only while context_known().
  virtual const tasks::Context& context() const = 0;
  virtual bool context_known() const { return true; }
  // Size and value of the state x the upper-level policy observes (obstacle2d: [x, z]).
  virtual int state_dim() const = 0;
  virtual void State(std::span<float> x) const = 0;
  // Names of the state's components, for traces (obstacle2d: x, z).
  virtual std::vector<std::string> StateNames() const {
    std::vector<std::string> n;
    for (int i = 0; i < state_dim(); ++i) n.push_back("x" + std::to_string(i));
    return n;
  }
  // Per-step trace, recorded from the next Reset while on (worlds without one record nothing).
  virtual void RecordTrace(bool on) {}
  virtual TraceTable Trace() const { return {}; }
  // Reward accrued since the last call (0 if none).
  virtual double TakeReward() = 0;
  // Everything earned this episode so far (unscaled), whoever collected it.
  virtual double episode_return() const = 0;
  // Called after every tick of the tree (advance the clock, step physics).
  virtual void AfterTick() = 0;
  // Called once when the root returned kSuccess or kFailure: fixes the outcome and adds any
  // completion reward (collected by the next TakeReward()).
  virtual void Finish(bt::NodeStatus root) = 0;
  virtual tasks::Outcome outcome() const = 0;
  // Why a finished episode failed, in words ("safety: force 41.2 N exceeds ..."); empty if it
  // succeeded or the world gives no reason.
  virtual std::string outcome_reason() const { return {}; }
  // The episode's clock (simulated time in simulation, wall time on a robot).
  virtual const Clock& clock() const = 0;
  // Motion steps executed so far (obstacle2d: way-points).
  virtual int steps() const = 0;
};

}  // namespace btrl::rollout
