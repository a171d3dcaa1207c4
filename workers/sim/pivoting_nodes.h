// The pivoting BT nodes (SPEC.md §2.4, deploy/trees/pivoting.xml), acting on a PivotingWorld
// through its safety-limited robot:
//   MoveAlongX(dx)        action: goal = start + (dx, 0) (AN1, not learned)
//   MoveRelative(dx, dz)  action: goal = start + (dx, dz) (AN2, AN3, learned)
//   MoveToX(x, dz)        action: goal = (x, start z + dz) (AN4, dz learned, x = x_4 fixed)
//   ContactForceAbove(threshold)  condition: |F| measured on the end-effector > threshold [N]; the
//                         first time it holds, the world fixes the context x_1 at the finger's x
//   BoxNotDropped         condition: the box has not fallen back after being lifted
// A motion starts from the measured end-effector position and feeds the impedance controller one
// way-point per tick along the straight line to its goal at PivotingOptions::speed, then waits
// settle_ticks at the goal and succeeds; whether the finger got there is up to the physics (a
// goal inside the box presses on it). A finished or halted motion accrues its reward (the finger's
// x at its end, its commanded length). A halted motion stops the robot (it holds its position). A
// motion fails, and marks the episode kSafetyStop with the limit's message, when the robot
// refuses a command or a state (SafeRobot).
#pragma once

#include "core/bt/factory.h"
#include "core/common/status.h"

namespace btrl::sim {

// Registers the five node types above (host type PivotingWorld).
Status RegisterPivotingNodes(bt::Factory& factory);

}  // namespace btrl::sim
