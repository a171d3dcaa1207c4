// Runner tests run with the learner's math configuration (one thread, denormals flushed).
#include <gtest/gtest.h>

#include "core/rl/math_setup.h"

int main(int argc, char** argv) {
  btrl::rl::ConfigureLearnerMath();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
