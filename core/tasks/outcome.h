// Outcome: how an episode ended. Persisted (SQLite `episodes.outcome`, checkpoint protos) by name:
// never rename a value, only add.
#pragma once

#include <optional>
#include <string_view>

namespace btrl::tasks {

enum class Outcome {
  kRunning,    // not finished
  kSuccess,    // the tree succeeded (obstacle2d: G reached without collision)
  kCollision,  // the robot touched the obstacle
  kForbidden,  // the robot entered the forbidden region (obstacle2d-forbidden)
  kTimeout,    // the way-point budget ran out (BT) or the time limit truncated it (flat SAC)
  kFailure,    // the tree failed for another reason (e.g. a box dropped in pivoting)
  kSafetyStop, // a robot safety limit stopped the motion (workspace, speed, force, stale state)
};

std::string_view OutcomeName(Outcome o);
std::optional<Outcome> OutcomeFromName(std::string_view name);

}  // namespace btrl::tasks
