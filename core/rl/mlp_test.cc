#include "core/rl/mlp.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace btrl::rl {
namespace {

// The same network through autograd, from our flat layout.
torch::Tensor AutogradForward(const Mlp& net, const torch::Tensor& x, std::vector<torch::Tensor>* params) {
  torch::Tensor h = x;
  for (int64_t l = 0; l < net.num_layers(); ++l) {
    torch::Tensor w = net.weight(l).clone().requires_grad_(true);
    torch::Tensor b = net.bias(l).clone().requires_grad_(true);
    params->push_back(w);
    params->push_back(b);
    h = torch::addmm(b, h, w);
    if (l + 1 < net.num_layers()) h = torch::relu(h);
  }
  return h;
}

TEST(MlpTest, InitMatchesTorchLinearBounds) {
  Mlp net({6, 256, 2});
  Rng rng(1);
  net.InitLikeTorchLinear(rng);
  EXPECT_LE(net.weight(0).abs().max().item<float>(), 1.0f / std::sqrt(6.0f));
  EXPECT_LE(net.weight(1).abs().max().item<float>(), 1.0f / 16.0f);
  EXPECT_GT(net.weight(1).abs().max().item<float>(), 0.9f / 16.0f);
  EXPECT_EQ(net.num_params(), 6 * 256 + 256 + 256 * 2 + 2);
}

TEST(MlpTest, ForwardAndBackwardMatchAutograd) {
  Mlp net({5, 16, 12, 3});
  Rng rng(3);
  net.InitLikeTorchLinear(rng);
  torch::manual_seed(0);
  torch::Tensor x = torch::randn({7, 5});
  torch::Tensor upstream = torch::randn({7, 3});

  MlpTape tape;
  net.Forward(x, &tape);
  at::Tensor d_in;
  net.Backward(&tape, upstream, Mlp::WeightGrads::kWrite, &d_in, 2, 5);

  std::vector<torch::Tensor> params;
  torch::Tensor xr = x.clone().requires_grad_(true);
  torch::Tensor y = AutogradForward(net, xr, &params);
  (y * upstream).sum().backward();

  EXPECT_TRUE(torch::allclose(tape.output, y.detach(), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(d_in, xr.grad().narrow(1, 2, 3), 1e-5, 1e-6));
  std::vector<torch::Tensor> flat;
  for (auto& p : params) flat.push_back(p.grad().reshape({-1}));
  EXPECT_TRUE(torch::allclose(net.grads(), torch::cat(flat), 1e-5, 1e-6));
}

TEST(MlpTest, FrozenBackwardLeavesWeightGradsUntouched) {
  Mlp net({3, 8, 1});
  Rng rng(4);
  net.InitLikeTorchLinear(rng);
  net.grads().fill_(7.0f);
  MlpTape tape;
  net.Forward(torch::ones({2, 3}), &tape);
  at::Tensor d_in;
  net.Backward(&tape, torch::ones({2, 1}), Mlp::WeightGrads::kSkip, &d_in);
  EXPECT_TRUE(torch::all(net.grads() == 7.0f).item<bool>());
  EXPECT_EQ(d_in.size(1), 3);
}

TEST(MlpTest, HeadTapeBackpropagatesOnlyTheLeadingRows) {
  Mlp net({4, 8, 2});
  Rng rng(5);
  net.InitLikeTorchLinear(rng);
  torch::Tensor x = torch::randn({6, 4});
  MlpTape full, head;
  net.Forward(x, &full);
  head.ViewHeadOf(full, 3);
  torch::Tensor g = torch::randn({3, 2});
  net.Backward(&head, g, Mlp::WeightGrads::kWrite, nullptr);
  at::Tensor expected = net.grads().clone();
  MlpTape small;
  net.Forward(x.narrow(0, 0, 3).contiguous(), &small);
  net.Backward(&small, g, Mlp::WeightGrads::kWrite, nullptr);
  EXPECT_TRUE(torch::allclose(net.grads(), expected, 1e-6, 1e-7));
}

}  // namespace
}  // namespace btrl::rl
