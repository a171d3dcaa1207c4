// Adam: PyTorch's Adam (torch.optim.Adam, 1.13: no weight decay, no amsgrad) over one flat
// parameter tensor and its gradient, plus the same rule for a single scalar (SAC's log alpha).
// The update, per element, with t the step count after increment:
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
//
// Thread safety: none; owned by one learner.
#pragma once

#include <ATen/ATen.h>

#include <cstdint>

namespace btrl::rl {

struct AdamOptions {
  double lr = 3e-4;      // SB3 SAC default learning rate
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

class Adam {
 public:
  // params and grads: flat float32 tensors of equal size, not owned (they stay the network's).
  Adam(at::Tensor params, at::Tensor grads, AdamOptions options);

  void Step();

  int64_t step_count() const { return step_; }
  // Moments, for checkpoints (same size as params).
  at::Tensor& exp_avg() { return m_; }
  at::Tensor& exp_avg_sq() { return v_; }
  void set_step_count(int64_t s) { step_ = s; }

 private:
  at::Tensor params_, grads_, m_, v_;
  AdamOptions options_;
  int64_t step_ = 0;
};

// The same rule for one float parameter (LibTorch would spend more on dispatch than on math).
struct ScalarAdam {
  AdamOptions options;
  float m = 0.0f, v = 0.0f;
  int64_t step = 0;
  void Step(float* param, float grad);
};

}  // namespace btrl::rl
