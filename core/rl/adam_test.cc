#include "core/rl/adam.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace btrl::rl {
namespace {

TEST(AdamTest, FirstStepMovesEachParameterByLrAgainstItsGradientSign) {
  // After one step m/(1-b1) = g and sqrt(v/(1-b2)) = |g|, so p -= lr * g / (|g| + eps).
  at::Tensor p = torch::tensor({1.0f, -2.0f, 0.5f});
  at::Tensor g = torch::tensor({0.3f, -4.0f, 0.0f});
  Adam adam(p, g, AdamOptions{.lr = 0.1});
  adam.Step();
  EXPECT_NEAR(p[0].item<float>(), 0.9f, 1e-6);
  EXPECT_NEAR(p[1].item<float>(), -1.9f, 1e-6);
  EXPECT_NEAR(p[2].item<float>(), 0.5f, 1e-7);
}

TEST(AdamTest, MatchesTorchOptimAdamOverManySteps) {
  torch::manual_seed(0);
  at::Tensor p = torch::randn({50});
  at::Tensor g = torch::zeros({50});
  torch::Tensor ref = p.clone().requires_grad_(true);
  torch::optim::Adam opt({ref}, torch::optim::AdamOptions(3e-4));
  Adam adam(p, g, AdamOptions{});
  for (int i = 0; i < 20; ++i) {
    torch::Tensor grad = torch::randn({50});
    g.copy_(grad);
    adam.Step();
    opt.zero_grad();
    ref.mutable_grad() = grad.clone();
    opt.step();
  }
  EXPECT_TRUE(torch::allclose(p, ref.detach(), 1e-6, 1e-7));
}

TEST(ScalarAdamTest, FollowsTheTensorRule) {
  at::Tensor p = torch::tensor({0.25f});
  at::Tensor g = torch::zeros({1});
  Adam adam(p, g, AdamOptions{});
  ScalarAdam scalar;
  float q = 0.25f;
  for (float grad : {0.5f, -1.0f, 2.0f, 0.1f}) {
    g.fill_(grad);
    adam.Step();
    scalar.Step(&q, grad);
    EXPECT_NEAR(q, p.item<float>(), 1e-7);
  }
}

}  // namespace
}  // namespace btrl::rl
