// The rules of the obstacle2d task (SPEC.md §2.1, §2.2), independent of any simulator: geometry,
// the way-point interpolation of a linear motion, rewards and outcomes. Units: metres, plane x–z.
// The Bullet world (workers/sim) answers "how far is the robot from the obstacle"; everything else
// is decided here.
//
// Thread safety: constants and pure functions.
#pragma once

#include <cmath>
#include <string>

#include "core/tasks/context.h"

namespace btrl::tasks::obstacle2d {

struct Vec2 {
  double x = 0, z = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
inline double Norm(Vec2 v) { return std::sqrt(v.x * v.x + v.z * v.z); }

inline constexpr Vec2 kStart{0.00, 0.05};
inline constexpr Vec2 kGoal{1.00, 0.05};
inline constexpr double kWorkspaceXMin = -0.50, kWorkspaceXMax = 1.50;
inline constexpr double kWorkspaceZMin = 0.00, kWorkspaceZMax = 1.00;
inline constexpr double kRobotRadius = 0.01;      // collision when d(p) < kRobotRadius
inline constexpr double kWaypointSpacing = 0.01;  // max distance between consecutive way-points
inline constexpr int kMaxSteps = 200;             // way-points per episode; the 201st never runs
inline constexpr double kCompletionWeight = 30.0; // w_s (see SPEC.md §2.1 for why not 1)
inline constexpr double kForbiddenHeight = 0.10;  // forbidden band above the obstacle (variant)
inline constexpr double kMoveBound = 0.50;        // |dx|, |dz| of a MoveRelative
inline constexpr double kFlatMoveBound = 0.05;    // |dx|, |dz| of one flat-SAC action
inline constexpr double kFlatGoalTolerance = 0.02;
inline constexpr double kRewardScale = 0.01;      // SAC learns from reward * this

// c = [h_o, w_o, x_o]: height, width and x of the bottom-left corner of the obstacle (z = 0).
const ContextSpace& Space();

struct Obstacle {
  double h, w, x;  // the rectangle [x, x + w] x [0, h]
};
inline Obstacle ObstacleOf(const Context& c) { return {c[0], c[1], c[2]}; }

inline Vec2 ClampToWorkspace(Vec2 p) {
  return {std::fmin(std::fmax(p.x, kWorkspaceXMin), kWorkspaceXMax),
          std::fmin(std::fmax(p.z, kWorkspaceZMin), kWorkspaceZMax)};
}

// Number of way-points of a straight move of length L: ceil(L / spacing), 0 for a zero-length move.
// A relative tolerance keeps exact multiples exact (0.05 / 0.01 must give 5, not 6).
inline int WaypointCount(double length) {
  if (length <= 0) return 0;
  return static_cast<int>(std::ceil(length / kWaypointSpacing - 1e-9));
}

// The k-th (1-based) of n evenly spaced way-points from `from` to `to`; the n-th is exactly `to`.
inline Vec2 Waypoint(Vec2 from, Vec2 to, int k, int n) {
  if (k == n) return to;
  const double t = static_cast<double>(k) / n;
  return {from.x + t * (to.x - from.x), from.z + t * (to.z - from.z)};
}

// Euclidean distance from p to the obstacle rectangle, 0 inside. The simulator computes this with
// Bullet; this closed form is the reference its tests compare against.
double DistanceToObstacle(const Obstacle& o, Vec2 p);

// r_g = 50 exp(-(0.5 / 0.4^2) (|p - G|^2 + 0.25)).
inline double GoalReward(Vec2 p) {
  const Vec2 e = p - kGoal;
  return 50.0 * std::exp(-(0.5 / (0.4 * 0.4)) * (e.x * e.x + e.z * e.z + 0.25));
}
// r_c = -1.5 / (7 (d + 0.03)^2).
inline double CollisionReward(double d) { return -1.5 / (7.0 * (d + 0.03) * (d + 0.03)); }
inline double WaypointReward(Vec2 p, double d) { return GoalReward(p) + CollisionReward(d); }
// w_s * (max_steps - n_steps), paid once on reaching G.
inline double CompletionReward(int n_steps) { return kCompletionWeight * (kMaxSteps - n_steps); }

// The forbidden band of the obstacle2d-forbidden variant: x in [x_o, x_o + w_o], z in (h_o, h_o + 0.1].
inline bool InForbiddenRegion(const Obstacle& o, Vec2 p) {
  return p.x >= o.x && p.x <= o.x + o.w && p.z > o.h && p.z <= o.h + kForbiddenHeight;
}

}  // namespace btrl::tasks::obstacle2d
