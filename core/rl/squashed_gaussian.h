// The tanh-squashed diagonal Gaussian of SAC's actor (Stable-Baselines3's
// SquashedDiagGaussianDistribution), one sample row at a time, with its exact gradients.
//   u = mu + exp(ls) * eps,  a = tanh(u),
//   log pi(a) = sum_j [ -eps_j^2 / 2 - ls_j - log(2 pi) / 2 - log(1 - a_j^2 + 1e-6) ]
// (the last term is the change of variables through tanh, with SB3's epsilon 1e-6).
//
// Thread safety: pure functions.
#pragma once

#include <cmath>

namespace btrl::rl {

inline constexpr float kTanhLogProbEpsilon = 1e-6f;

// Fills action[0..dim) and returns log pi(action). log_std is already clamped.
inline float SampleSquashedGaussian(const float* mu, const float* log_std, const float* eps, int dim,
                                    float* action) {
  constexpr float kHalfLog2Pi = 0.91893853320467274178f;
  float logp = 0.0f;
  for (int j = 0; j < dim; ++j) {
    const float u = mu[j] + std::exp(log_std[j]) * eps[j];
    const float a = std::tanh(u);
    action[j] = a;
    logp += -0.5f * eps[j] * eps[j] - log_std[j] - kHalfLog2Pi -
            std::log(1.0f - a * a + kTanhLogProbEpsilon);
  }
  return logp;
}

// Gradients of L = dl_dlogp * log pi + sum_j dl_da_j * a_j w.r.t. mu and (clamped) log_std, for the
// reparameterised sample above (eps fixed). With g_j = 2 a_j (1 - a_j^2) / (1 - a_j^2 + 1e-6):
//   dlogp/dmu_j = g_j,   dlogp/dls_j = -1 + g_j s_j eps_j,   da_j/dmu_j = 1 - a_j^2,
//   da_j/dls_j = (1 - a_j^2) s_j eps_j, with s_j = exp(ls_j). (The Gaussian density term depends
// on mu only through u - mu = s eps, so its mu-gradient cancels.)
inline void SquashedGaussianBackward(const float* log_std, const float* eps, const float* action,
                                     const float* dl_da, float dl_dlogp, int dim, float* d_mu,
                                     float* d_log_std) {
  for (int j = 0; j < dim; ++j) {
    const float a = action[j];
    const float one_minus_a2 = 1.0f - a * a;
    const float g = 2.0f * a * one_minus_a2 / (one_minus_a2 + kTanhLogProbEpsilon);
    const float s_eps = std::exp(log_std[j]) * eps[j];
    const float du = dl_dlogp * g + dl_da[j] * one_minus_a2;  // dL/du through tanh and the correction
    d_mu[j] = du;
    d_log_std[j] = -dl_dlogp + du * s_eps;
  }
}

}  // namespace btrl::rl
