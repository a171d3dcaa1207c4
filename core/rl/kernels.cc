#include "core/rl/kernels.h"

#include <cmath>

// One body per ISA; the dynamic loader picks the best the CPU supports (GNU ifunc).
#define BTRL_KERNEL __attribute__((target_clones("avx512f", "avx2", "default")))

namespace btrl::rl::kernels {

BTRL_KERNEL void AddBias(float* __restrict out, const float* __restrict b, int64_t rows,
                         int64_t cols, bool relu) {
  for (int64_t r = 0; r < rows; ++r) {
    float* row = out + r * cols;
    if (relu) {
      for (int64_t c = 0; c < cols; ++c) {
        const float x = row[c] + b[c];
        row[c] = x < 0.0f ? 0.0f : x;  // NaN stays NaN, as torch.relu
      }
    } else {
      for (int64_t c = 0; c < cols; ++c) row[c] += b[c];
    }
  }
}

BTRL_KERNEL void ReluBackward(float* __restrict g, const float* __restrict h, int64_t n) {
  for (int64_t i = 0; i < n; ++i) g[i] = h[i] > 0.0f ? g[i] : 0.0f;
}

BTRL_KERNEL void ColumnSums(const float* __restrict g, int64_t rows, int64_t cols,
                            float* __restrict out) {
  for (int64_t c = 0; c < cols; ++c) out[c] = 0.0f;
  for (int64_t r = 0; r < rows; ++r) {
    const float* row = g + r * cols;
    for (int64_t c = 0; c < cols; ++c) out[c] += row[c];
  }
}

BTRL_KERNEL void AdamStep(float* __restrict p, const float* __restrict g, float* __restrict m,
                          float* __restrict v, int64_t n, float b1, float b2, float step_size,
                          float bc2_sqrt, float eps) {
  const float one_minus_b1 = 1.0f - b1, one_minus_b2 = 1.0f - b2;
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = m[i] * b1 + gi * one_minus_b1;
    const float vi = v[i] * b2 + (gi * gi) * one_minus_b2;
    m[i] = mi;
    v[i] = vi;
    p[i] -= step_size * (mi / (std::sqrt(vi) / bc2_sqrt + eps));
  }
}

BTRL_KERNEL void Polyak(float* __restrict t, const float* __restrict s, int64_t n, float tau) {
  const float keep = 1.0f - tau;
  for (int64_t i = 0; i < n; ++i) t[i] = t[i] * keep + s[i] * tau;
}

}  // namespace btrl::rl::kernels
