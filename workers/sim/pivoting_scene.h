// PivotingScene: the Bullet rigid-body scene of the pivoting task (SPEC.md §2.4) — a table, a
// wall, one box and a spherical finger — and the finger's Cartesian impedance controller, stepped
// at 1 kHz. It implements robot::Robot: State() is the finger's pose, velocity and the contact
// force on it; Command() sets the controller's goal and stiffness.
//
// Physics (tuned so that a hand-found theta pivots the mid-size box; docs/pivoting.md):
//   - btDiscreteDynamicsWorld, gravity 9.81 m/s^2 along -z, fixed step 1 ms, 30 solver
//     iterations, collision margins 1 mm, no restitution;
//   - the box and the finger move only in the x–z plane (linear factor (1, 0, 1)); the box turns
//     only about y, the finger not at all;
//   - the finger: a 1 kg sphere of radius 0.01 m without gravity (a gravity-compensated
//     end-effector), driven by F = K (goal - x) - D v, D = 2 sqrt(K m) per axis (critical), the
//     force saturated at 40 N;
//   - friction coefficients (Bullet multiplies the two bodies'): finger 1.0, box 1.0, table 0.5,
//     wall 0.2, so finger-box 1.0, box-table 0.5, box-wall 0.2;
//   - the box: L x 0.08 x 0.05 m, mass BoxMass(L), lying flat on the table with its end face
//     touching the wall (x in [0.40 - L, 0.40]).
// The contact force is the sum over the finger's contact points of (normal + friction impulse) / dt,
// low-pass filtered with a 5 ms time constant as a wrist force-sensor driver would (an unfiltered
// impact lasts one step and reads as a ~50 N spike).
//
// Each Reset rebuilds the Bullet world, so an episode does not depend on the previous one (no
// warm-started contact caches): the same commands give the same trajectory bit for bit.
// Thread safety: none.
#pragma once

#include <memory>

#include "workers/robot/robot.h"

namespace btrl::sim {

struct PivotingPhysics {
  double dt = 0.001;               // [s]
  int solver_iterations = 30;
  double finger_mass = 1.0;        // [kg]
  double max_control_force = 40.0; // [N] per axis
  double finger_friction = 1.0;
  double box_friction = 1.0;
  double table_friction = 0.5;
  double wall_friction = 0.2;
  double margin = 0.001;           // collision margin of boxes [m]
  double force_filter_tau = 0.005; // the measured force is low-pass filtered (first order) [s]
};

class PivotingScene final : public robot::Robot {
 public:
  explicit PivotingScene(PivotingPhysics physics = {});
  ~PivotingScene() override;
  PivotingScene(const PivotingScene&) = delete;
  PivotingScene& operator=(const PivotingScene&) = delete;

  // A new scene: the box of length L and mass m flat against the wall, the finger at rest at
  // `finger`, its goal there with the default stiffness, time 0.
  void Reset(double length, double mass, robot::Vec2 finger);
  // One control period: the impedance force, a Bullet step of physics().dt, the contact force.
  void Step();

  int64_t micros() const { return micros_; }
  // The box's rotation about y [rad]: 0 flat, positive when its far end (away from the wall)
  // rises, pi/2 standing on end against the wall.
  double box_tilt() const;
  robot::Vec2 box_centre() const;
  const PivotingPhysics& physics() const { return physics_; }
  // What State() reports, without the Status.
  robot::RobotState Measure() const;
  // The controller's current goal.
  robot::Vec2 goal() const { return command_.goal; }

  // robot::Robot.
  StatusOr<robot::RobotState> State() override;
  Status Command(const robot::CartesianCommand& command) override;
  void Stop() override;

 private:
  struct Bullet;
  void MeasureContactForce();

  PivotingPhysics physics_;
  std::unique_ptr<Bullet> bullet_;
  robot::CartesianCommand command_;
  robot::Vec2 force_;
  int64_t micros_ = 0;
};

}  // namespace btrl::sim
