#include "core/tasks/obstacle2d_rules.h"

namespace btrl::tasks::obstacle2d {

const ContextSpace& Space() {
  static const ContextSpace* space = new ContextSpace({
      {"h_o", 0.05, 0.50},
      {"w_o", 0.05, 0.30},
      {"x_o", 0.20, 0.60},
  });
  return *space;
}

double DistanceToObstacle(const Obstacle& o, Vec2 p) {
  const double dx = std::fmax(std::fmax(o.x - p.x, 0.0), p.x - (o.x + o.w));
  const double dz = std::fmax(std::fmax(0.0 - p.z, 0.0), p.z - o.h);
  return std::sqrt(dx * dx + dz * dz);
}

}  // namespace btrl::tasks::obstacle2d
