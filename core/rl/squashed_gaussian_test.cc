#include "core/rl/squashed_gaussian.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::rl {
namespace {

TEST(SquashedGaussianTest, LogProbIncludesTheTanhCorrection) {
  // mu = 0.5, std = 0.5, eps = 1: u = 1, a = tanh(1); by hand
  // log pi = -1/2 - log 0.5 - log(2 pi)/2 - log(1 - tanh(1)^2 + 1e-6) = 0.141768.
  const float mu = 0.5f, ls = std::log(0.5f), eps = 1.0f;
  float a = 0;
  const float logp = SampleSquashedGaussian(&mu, &ls, &eps, 1, &a);
  EXPECT_NEAR(a, 0.761594156f, 1e-6);
  EXPECT_NEAR(logp, 0.141767927f, 1e-5);
}

TEST(SquashedGaussianTest, ZeroNoiseAtZeroMeanIsTheStandardDensityAtZero) {
  const float mu[2] = {0, 0}, ls[2] = {0, 0}, eps[2] = {0, 0};
  float a[2];
  EXPECT_NEAR(SampleSquashedGaussian(mu, ls, eps, 2, a), 2 * -0.918939533f, 1e-6);
  EXPECT_EQ(a[0], 0.0f);
}

TEST(SquashedGaussianTest, BackwardMatchesFiniteDifferences) {
  const float eps[2] = {0.3f, -1.2f};
  const float dl_da[2] = {0.7f, -0.4f};
  const float w = 0.25f;  // weight of log pi in the loss
  auto loss = [&](const float* mu, const float* ls) {
    float a[2];
    const float lp = SampleSquashedGaussian(mu, ls, eps, 2, a);
    return static_cast<double>(w) * lp + dl_da[0] * a[0] + dl_da[1] * a[1];
  };
  float mu[2] = {0.2f, -0.5f}, ls[2] = {-0.3f, 0.1f}, a[2];
  SampleSquashedGaussian(mu, ls, eps, 2, a);
  float d_mu[2], d_ls[2];
  SquashedGaussianBackward(ls, eps, a, dl_da, w, 2, d_mu, d_ls);
  const float h = 1e-3f;
  for (int j = 0; j < 2; ++j) {
    float mp[2] = {mu[0], mu[1]}, mm[2] = {mu[0], mu[1]};
    mp[j] += h;
    mm[j] -= h;
    EXPECT_NEAR(d_mu[j], (loss(mp, ls) - loss(mm, ls)) / (2 * h), 2e-3) << "mu " << j;
    float lp[2] = {ls[0], ls[1]}, lm[2] = {ls[0], ls[1]};
    lp[j] += h;
    lm[j] -= h;
    EXPECT_NEAR(d_ls[j], (loss(mu, lp) - loss(mu, lm)) / (2 * h), 2e-3) << "log_std " << j;
  }
}

}  // namespace
}  // namespace btrl::rl
