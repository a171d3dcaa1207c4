// The rules of the pivoting task (SPEC.md §2.4), independent of any simulator or robot: the box
// dataset, the scene's fixed geometry, the context spaces, the training sets, rewards and the
// success and box-dropped predicates. Units: metres, kilograms, newtons, radians; plane x–z, z up,
// the table's top at z = 0, the wall's face at x = kWallX, the box between the finger and the wall.
//
// Two contexts: an episode is set up with the box (c_setup = [L], what the operator places and the
// scheduler hands out), and the upper-level policy observes the measured c = [x_1], the finger's x
// when the contact force first exceeds the threshold (AN1). The learner never sees L.
//
// Thread safety: constants and pure functions.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/tasks/context.h"

namespace btrl::tasks::pivoting {

// The 16 boxes (SPEC.md §2.4), lengths along x [m], ascending.
inline constexpr std::array<double, 16> kBoxLengths = {
    0.122, 0.125, 0.128, 0.130, 0.140, 0.145, 0.147, 0.152,
    0.155, 0.157, 0.165, 0.170, 0.178, 0.186, 0.195, 0.205};
inline constexpr double kBoxHeight = 0.05;        // along z (sim)
inline constexpr double kBoxDepth = 0.08;         // along y (sim; no role in the plane)
inline constexpr double kMinBoxMass = 0.015;      // the smallest box [kg]
inline constexpr double kMaxBoxMass = 0.087;      // the largest box [kg]

// Geometry of the scene.
inline constexpr double kWallX = 0.40;            // the wall's face; the box lies in [kWallX - L, kWallX]
inline constexpr double kFingerRadius = 0.01;     // the end-effector is a sphere
inline constexpr double kStartX = 0.05;           // AN1 starts here ...
inline constexpr double kStartZ = 0.025;          // ... at half the box height
inline constexpr double kApproachDx = 0.30;       // AN1 advances at most this far along +x
inline constexpr double kGoalX = 0.34;            // x_4: the finger beside the box standing at the wall
inline constexpr double kGoalTolerance = 0.01;    // |x - x_4| at the end of AN4 for success
inline constexpr double kContactForce = 3.0;      // ContactForceAbove's threshold in the tree [N]

// Success and box-dropped thresholds.
inline constexpr double kSuccessTilt = 80.0 * M_PI / 180.0;   // rotated at least this far
inline constexpr double kLiftedTilt = 10.0 * M_PI / 180.0;    // the box counts as lifted past this
inline constexpr double kDropFall = 20.0 * M_PI / 180.0;      // falling back this far is a drop

// Rewards (SPEC.md §2.4 fixes their kind, not their values; docs/pivoting.md explains these).
inline constexpr double kGoalWeight = 10.0;       // r_goal at x = x_4
inline constexpr double kGoalSigma = 0.05;        // r_goal's width [m]
inline constexpr double kShortMotion = 0.01;      // a commanded motion shorter than this ...
inline constexpr double kShortPenalty = -5.0;     // ... earns this
inline constexpr double kCompletionReward = 50.0; // once, on success
inline constexpr double kRewardScale = 0.1;       // SAC learns from reward * this

// The mass of a box of length L: linear from 15 g (12.2 cm) to 87 g (20.5 cm).
double BoxMass(double length);

// c_setup = [L] over the dataset's range; the episode's box is the dataset box of that length.
const ContextSpace& SetupSpace();
// c = [x_1], the finger's x at contact: AN1's reach [kStartX, kStartX + kApproachDx].
const ContextSpace& ObservedSpace();

// The dataset box with this length (to 1e-6 m), or InvalidArgument listing the lengths.
StatusOr<int> BoxIndex(double length);

// The training sets of Table 2 by name (pi_i, pi_es, pi_el), each 4 box lengths in cycle order.
struct TrainingSet {
  const char* name;
  std::array<double, 4> lengths;
};
std::span<const TrainingSet> TrainingSets();
// The named set as setup contexts, or InvalidArgument listing the names.
StatusOr<std::vector<Context>> TrainingContexts(const std::string& name);
// All 16 boxes as setup contexts, shortest first: every policy's evaluation set.
std::vector<Context> AllBoxes();

// r_goal = kGoalWeight exp(-(x - x_4)^2 / (2 sigma^2)) at the last point of a motion.
inline double GoalReward(double x) {
  const double e = x - kGoalX;
  return kGoalWeight * std::exp(-e * e / (2 * kGoalSigma * kGoalSigma));
}
// The reward of one finished motion: r_goal at its last point, plus kShortPenalty if the commanded
// motion (start to goal) was shorter than kShortMotion.
inline double MotionReward(double end_x, double commanded_length) {
  return GoalReward(end_x) + (commanded_length < kShortMotion ? kShortPenalty : 0.0);
}

// The box has dropped: it was lifted (its largest tilt so far >= kLiftedTilt) and has fallen back
// by kDropFall or more from there. Tilts in radians, 0 flat, pi/2 standing at the wall.
inline bool BoxDropped(double max_tilt, double tilt) {
  return max_tilt >= kLiftedTilt && tilt <= max_tilt - kDropFall;
}
// Success at the end of the tree: the finger reached x_4, the box stands (tilt >= 80 degrees) and
// did not drop on the way.
inline bool Succeeded(double finger_x, double tilt, bool dropped) {
  return !dropped && tilt >= kSuccessTilt && std::fabs(finger_x - kGoalX) <= kGoalTolerance;
}

}  // namespace btrl::tasks::pivoting
