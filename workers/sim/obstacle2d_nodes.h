// The obstacle2d BT nodes (SPEC.md §2.1), acting on an Obstacle2dWorld:
//   MoveRelative(dx, dz)   action: target = position at start + (dx, dz), clamped to the workspace
//   MoveTo(goal = "x;z")   action: target = goal, clamped to the workspace
//   NotColliding           condition: the last way-point does not overlap the obstacle
//   NotInForbiddenRegion   condition: the robot is not in the band above the obstacle
// A motion emits one way-point per tick along the straight line to its target (ceil(L / 0.01)
// evenly spaced, the last exactly on the target) and reports SUCCESS on the tick after its last
// way-point, so the reactive conditions check every way-point before the next motion starts. A
// zero-length motion succeeds at once without a way-point. A motion fails when the world refuses a
// way-point (the 200-way-point budget is spent).
#pragma once

#include "core/bt/factory.h"
#include "core/common/status.h"

namespace btrl::sim {

// Registers the four node types above (host type Obstacle2dWorld).
Status RegisterObstacle2dNodes(bt::Factory& factory);

}  // namespace btrl::sim
