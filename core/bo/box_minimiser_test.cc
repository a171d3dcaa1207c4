#include "core/bo/box_minimiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace btrl::bo {
namespace {

double Rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  const double a = 1 - x(0), b = x(1) - x(0) * x(0);
  if (g) {
    g->resize(2);
    (*g)(0) = -2 * a - 400 * x(0) * b;
    (*g)(1) = 200 * b;
  }
  return a * a + 100 * b * b;
}

TEST(BoxMinimiserTest, FindsTheRosenbrockMinimumInsideTheBox) {
  BoxMinimiserOptions o;
  o.max_iterations = 500;
  const BoxMinimum m = MinimiseInBox(Rosenbrock, Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(-2, -2),
                                     Eigen::Vector2d(2, 2), o);
  EXPECT_NEAR(m.x(0), 1.0, 1e-4);
  EXPECT_NEAR(m.x(1), 1.0, 1e-4);
  EXPECT_LT(m.value, 1e-8);
  EXPECT_TRUE(m.converged);
}

TEST(BoxMinimiserTest, StopsOnTheBoundWhenTheMinimumIsOutside) {
  // min of (x0 - 3)^2 + (x1 + 0.5)^2 over [0, 1]^2 is at (1, 0).
  const BoxObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = Eigen::Vector2d(2 * (x(0) - 3), 2 * (x(1) + 0.5));
    return (x(0) - 3) * (x(0) - 3) + (x(1) + 0.5) * (x(1) + 0.5);
  };
  const BoxMinimum m = MinimiseInBox(f, Eigen::Vector2d(0.2, 0.7), Eigen::Vector2d::Zero(),
                                     Eigen::Vector2d::Ones());
  EXPECT_EQ(m.x(0), 1.0);
  EXPECT_EQ(m.x(1), 0.0);
  EXPECT_TRUE(m.converged);
}

TEST(BoxMinimiserTest, ShortensStepsThatLeaveTheObjectivesDomain) {
  // f = x^2 - 4x + 4 for x < 1.5, +inf beyond: the constrained minimum is approached from the left.
  const BoxObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (x(0) >= 1.5) return std::numeric_limits<double>::infinity();
    if (g) *g = Eigen::VectorXd::Constant(1, 2 * x(0) - 4);
    return (x(0) - 2) * (x(0) - 2);
  };
  const BoxMinimum m = MinimiseInBox(f, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, -5),
                                     Eigen::VectorXd::Constant(1, 5));
  EXPECT_TRUE(std::isfinite(m.value));
  EXPECT_LT(m.x(0), 1.5);
  EXPECT_GT(m.x(0), 1.0);
}

TEST(BoxMinimiserTest, ReturnsANonFiniteStartUnchanged) {
  const BoxObjective f = [](const Eigen::VectorXd&, Eigen::VectorXd*) {
    return std::numeric_limits<double>::quiet_NaN();
  };
  const BoxMinimum m = MinimiseInBox(f, Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Zero(1),
                                     Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(m.converged);
  EXPECT_EQ(m.x(0), 0.5);
  EXPECT_EQ(m.evaluations, 1);
}

}  // namespace
}  // namespace btrl::bo
