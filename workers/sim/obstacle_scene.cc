#include "workers/sim/obstacle_scene.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>

#include "core/common/logging.h"

namespace btrl::sim {

namespace o2d = tasks::obstacle2d;

namespace {

// Half depth of the obstacle along y; any value > robot radius keeps the query planar.
constexpr double kHalfDepth = 1.0;

struct PenetrationCallback : btCollisionWorld::ContactResultCallback {
  bool touching = false;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    // Bullet also reports near misses within the contact threshold (positive distance).
    if (cp.getDistance() < 0) touching = true;
    return 0;
  }
};

}  // namespace

ObstacleScene::ObstacleScene()
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      world_(std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(), config_.get())),
      robot_shape_(std::make_unique<btSphereShape>(o2d::kRobotRadius)),
      robot_(std::make_unique<btCollisionObject>()),
      obstacle_(std::make_unique<btCollisionObject>()) {
  robot_->setCollisionShape(robot_shape_.get());
  world_->addCollisionObject(robot_.get());
  SetObstacle({0.1, 0.1, 0.4});
  world_->addCollisionObject(obstacle_.get());
}

ObstacleScene::~ObstacleScene() {
  world_->removeCollisionObject(obstacle_.get());
  world_->removeCollisionObject(robot_.get());
}

void ObstacleScene::SetObstacle(const o2d::Obstacle& o) {
  BTRL_CHECK(o.w > 0 && o.h > 0) << "obstacle must have positive size";
  auto shape = std::make_unique<btBoxShape>(btVector3(o.w / 2, kHalfDepth, o.h / 2));
  shape->setMargin(0);  // exact faces: the default 0.04 margin would round the box's corners
  obstacle_->setCollisionShape(shape.get());
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(o.x + o.w / 2, 0, o.h / 2));  // Bullet (x, y, z) = task (x, depth, z)
  obstacle_->setWorldTransform(t);
  obstacle_shape_ = std::move(shape);
  if (obstacle_->getBroadphaseHandle() != nullptr) world_->updateSingleAabb(obstacle_.get());
}

double ObstacleScene::Distance(o2d::Vec2 p) const {
  btGjkEpaSolver2::sResults results;
  // Signed distance from the robot sphere's surface to the box: + outside, - penetrating.
  const btScalar sd = btGjkEpaSolver2::SignedDistance(btVector3(p.x, 0, p.z), o2d::kRobotRadius,
                                                      obstacle_shape_.get(),
                                                      obstacle_->getWorldTransform(), results);
  // d(p) is measured from the centre; a centre inside the box has d = 0.
  return std::max(0.0, static_cast<double>(sd) + o2d::kRobotRadius);
}

bool ObstacleScene::ContactTest(o2d::Vec2 p) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(p.x, 0, p.z));
  robot_->setWorldTransform(t);
  world_->updateSingleAabb(robot_.get());
  PenetrationCallback cb;
  world_->contactPairTest(robot_.get(), obstacle_.get(), cb);
  return cb.touching;
}

}  // namespace btrl::sim
