// Robot: what a BT node sees of an impedance-controlled end-effector moving in the task's x–z
// plane — its measured pose and wrench in, a Cartesian goal and stiffness out — with no transport
// behind it. The Bullet finger (workers/sim/pivoting_scene.h) implements it; a DDS robot bridge
// implements it for hardware; SafeRobot (safe_robot.h) wraps either with safety limits.
//
// Frame and units: the task frame (x along the table towards the wall, z up, origin on the table
// top), metres, metres per second, newtons, newtons per metre, microseconds on the robot's clock.
//
// Thread safety: none required by the interface; a Robot is used by the thread ticking one tree.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/common/status.h"

namespace btrl::robot {

struct Vec2 {
  double x = 0, z = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.z}; }
inline double Norm(Vec2 v) { return std::hypot(v.x, v.z); }

// One measurement of the end-effector.
struct RobotState {
  Vec2 position;             // the end-effector's centre [m]
  Vec2 velocity;             // [m/s]
  Vec2 force;                // external force the environment exerts on the end-effector [N]
  int64_t stamp_micros = 0;  // when it was measured, on the robot's clock
};

// What the impedance controller tracks until the next command: F = K (goal - x) - D v with D
// chosen by the controller (critically damped on the simulated finger).
struct CartesianCommand {
  Vec2 goal;                 // [m]
  Vec2 stiffness{800, 800};  // K per axis [N/m]
};

class Robot {
 public:
  virtual ~Robot() = default;
  // The latest measurement; Unavailable if none has arrived yet.
  virtual StatusOr<RobotState> State() = 0;
  // Replaces the controller's goal. An implementation may refuse (a SafeRobot whose limits
  // tripped, a bridge that lost its robot); the message says why.
  virtual Status Command(const CartesianCommand& command) = 0;
  // Stops the motion: the controller holds the last measured position. Never fails; safe to call
  // repeatedly.
  virtual void Stop() = 0;
};

}  // namespace btrl::robot
