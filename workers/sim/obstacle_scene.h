// ObstacleScene: the Bullet collision world of obstacle2d — a sphere robot (radius 0.01) and one
// box obstacle in the x–z plane — answering the two geometric questions of the task: the distance
// d(p) from the robot centre to the obstacle, and whether the robot touches it (d(p) < radius).
//
// The scene is built once per worker and re-shaped per episode (SetObstacle), because creating a
// btCollisionWorld (collision configuration, dispatcher, broadphase) costs far more than an
// episode. Distances come from Bullet's GJK/EPA signed-distance query between the robot sphere and
// the box (double-precision Bullet, box margin 0 so its faces are exact); ContactTest runs the
// world's own contact pipeline (btCollisionWorld::contactPairTest) and agrees with it.
//
// Thread safety: none; one scene per thread.
#pragma once

#include <memory>

#include "core/tasks/obstacle2d_rules.h"

class btBoxShape;
class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionWorld;
class btDefaultCollisionConfiguration;
class btSphereShape;

namespace btrl::sim {

class ObstacleScene {
 public:
  ObstacleScene();
  ~ObstacleScene();
  ObstacleScene(const ObstacleScene&) = delete;
  ObstacleScene& operator=(const ObstacleScene&) = delete;

  // The rectangle [x, x + w] x [0, h] (extruded along y so the 3-D query equals the 2-D one).
  void SetObstacle(const tasks::obstacle2d::Obstacle& o);

  // d(p): Euclidean distance from p to the obstacle, 0 when p is inside it.
  double Distance(tasks::obstacle2d::Vec2 p) const;

  // True when the robot sphere centred at p penetrates the obstacle, from Bullet's contact
  // pipeline (slower than Distance; used to cross-check and for debugging).
  bool ContactTest(tasks::obstacle2d::Vec2 p);

 private:
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::unique_ptr<btSphereShape> robot_shape_;
  std::unique_ptr<btBoxShape> obstacle_shape_;
  std::unique_ptr<btCollisionObject> robot_, obstacle_;
};

}  // namespace btrl::sim
