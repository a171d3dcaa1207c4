#include "core/rl/adam.h"

#include <cmath>

#include "core/common/logging.h"
#include "core/rl/kernels.h"

namespace btrl::rl {

Adam::Adam(at::Tensor params, at::Tensor grads, AdamOptions options)
    : params_(std::move(params)), grads_(std::move(grads)), options_(options) {
  BTRL_CHECK_EQ(params_.numel(), grads_.numel());
  m_ = at::zeros_like(params_);
  v_ = at::zeros_like(params_);
}

void Adam::Step() {
  ++step_;
  const double bc1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  kernels::AdamStep(params_.data_ptr<float>(), grads_.data_ptr<float>(), m_.data_ptr<float>(),
                    v_.data_ptr<float>(), params_.numel(), static_cast<float>(options_.beta1),
                    static_cast<float>(options_.beta2), static_cast<float>(options_.lr / bc1),
                    static_cast<float>(std::sqrt(bc2)), static_cast<float>(options_.eps));
}

void ScalarAdam::Step(float* param, float grad) {
  ++step;
  const double bc1 = 1.0 - std::pow(options.beta1, static_cast<double>(step));
  const double bc2 = 1.0 - std::pow(options.beta2, static_cast<double>(step));
  // float arithmetic as a float32 tensor would do it, with double scalars as PyTorch passes them.
  m = static_cast<float>(m * options.beta1 + grad * (1.0 - options.beta1));
  v = static_cast<float>(v * options.beta2 + static_cast<double>(grad) * grad * (1.0 - options.beta2));
  const float denom = static_cast<float>(std::sqrt(v) / std::sqrt(bc2) + options.eps);
  *param = static_cast<float>(*param - (options.lr / bc1) * (m / denom));
}

}  // namespace btrl::rl
