#include "workers/sim/obstacle_scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/random.h"

namespace btrl::sim {
namespace {

namespace o2d = tasks::obstacle2d;

TEST(ObstacleSceneTest, BulletDistanceMatchesTheClosedFormEverywhere) {
  ObstacleScene scene;
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const o2d::Obstacle o{rng.Uniform(0.05, 0.5), rng.Uniform(0.05, 0.3), rng.Uniform(0.2, 0.6)};
    scene.SetObstacle(o);
    for (int i = 0; i < 500; ++i) {
      const o2d::Vec2 p{rng.Uniform(-0.5, 1.5), rng.Uniform(0.0, 1.0)};
      ASSERT_NEAR(scene.Distance(p), o2d::DistanceToObstacle(o, p), 1e-9)
          << "p = (" << p.x << ", " << p.z << ")";
    }
  }
}

TEST(ObstacleSceneTest, PointsInsideTheBoxHaveDistanceZero) {
  ObstacleScene scene;
  scene.SetObstacle({0.3, 0.1, 0.4});
  EXPECT_EQ(scene.Distance({0.45, 0.15}), 0.0);
  EXPECT_NEAR(scene.Distance({0.4, 0.05}), 0.0, 1e-12);  // on the face
}

TEST(ObstacleSceneTest, ContactPipelineAgreesWithTheDistanceThreshold) {
  ObstacleScene scene;
  const o2d::Obstacle o{0.25, 0.15, 0.35};
  scene.SetObstacle(o);
  Rng rng(3);
  int touching = 0;
  for (int i = 0; i < 3000; ++i) {
    // Sample near the obstacle so both outcomes are common.
    const o2d::Vec2 p{rng.Uniform(0.3, 0.55), rng.Uniform(0.0, 0.32)};
    const double d = o2d::DistanceToObstacle(o, p);
    if (std::abs(d - o2d::kRobotRadius) < 1e-6) continue;  // on the threshold itself
    const bool expect = d < o2d::kRobotRadius;
    ASSERT_EQ(scene.ContactTest(p), expect) << "p = (" << p.x << ", " << p.z << "), d = " << d;
    touching += expect;
  }
  EXPECT_GT(touching, 500);
}

}  // namespace
}  // namespace btrl::sim
